//! Standard output that never panics: a closed pipe ends the program quietly and any
//! other write failure (a full disk) is a clear error, where `println!` would panic.

use std::fmt;
use std::io::{self, Write};

use serde::Serialize;

use crate::error::StudyError;

/// Buffered standard output.
pub struct Out {
    w: io::BufWriter<io::Stdout>,
}

impl Out {
    /// Standard output.
    pub fn stdout() -> Self {
        Self {
            w: io::BufWriter::new(io::stdout()),
        }
    }

    /// Writes one line.
    pub fn line(&mut self, args: fmt::Arguments<'_>) -> Result<(), StudyError> {
        self.w.write_fmt(args).map_err(StudyError::Stdout)?;
        self.w.write_all(b"\n").map_err(StudyError::Stdout)
    }

    /// Writes `value`'s text ([`fmt::Display`], a report's table) and a newline.
    pub fn show(&mut self, value: &dyn fmt::Display) -> Result<(), StudyError> {
        self.line(format_args!("{value}"))
    }

    /// Writes `data` as JSON when `json`, else `text`: a command's `--json` switch.
    pub fn report<T: Serialize + ?Sized>(
        &mut self,
        json: bool,
        data: &T,
        text: &dyn fmt::Display,
    ) -> Result<(), StudyError> {
        if json {
            self.json(data)
        } else {
            self.show(text)
        }
    }

    /// Writes `value` as pretty JSON and a newline.
    pub fn json<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), StudyError> {
        let text = serde_json::to_string_pretty(value)?;
        self.line(format_args!("{text}"))
    }

    /// Flushes what is buffered.
    pub fn flush(&mut self) -> Result<(), StudyError> {
        self.w.flush().map_err(StudyError::Stdout)
    }
}

/// Writes one line of progress or a message to stderr. A closed or failing stderr is
/// ignored: a reader that went away is no reason to stop the work or to panic, as
/// `eprintln!` does.
pub fn note(args: fmt::Arguments<'_>) {
    let mut e = io::stderr().lock();
    let _ = e.write_fmt(args).and_then(|()| e.write_all(b"\n"));
}

/// [`note`] without the newline (a progress line redrawn with `\r`).
pub fn note_inline(args: fmt::Arguments<'_>) {
    let mut e = io::stderr().lock();
    let _ = e.write_fmt(args).and_then(|()| e.flush());
}

/// A `progress(done, total)` for batches of runs: `runs done: N/M` redrawn on stderr when
/// it is a terminal, nothing otherwise.
pub fn runs_progress() -> impl Fn(usize, usize) + Sync {
    let tty = std::io::IsTerminal::is_terminal(&io::stderr());
    move |done, total| {
        if tty {
            note_inline(format_args!("\rruns done: {done}/{total}"));
            if done == total {
                note(format_args!(""));
            }
        }
    }
}

/// Writes `bytes` to `path` through a temporary name in the same folder and a rename, so
/// an interrupted write never leaves a partial file.
pub fn write_file(path: &std::path::Path, bytes: &[u8]) -> Result<(), StudyError> {
    Ok(panhead_datasets::write_atomic(path, bytes)?)
}

/// Checks before long work that `path` can be written: its folder exists and is a folder.
pub fn check_writable(path: &std::path::Path) -> Result<(), StudyError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => std::path::Path::new("."),
    };
    if dir.is_dir() {
        Ok(())
    } else {
        Err(StudyError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!("its folder {} does not exist", dir.display()),
            ),
        })
    }
}

/// The one guard against writing over what a command reads: refuses the output `out`
/// (given as flag `flag`) when it is one of the `inputs` (`(flag, path)`) or lies inside
/// an input folder. Paths are compared canonical, so `./r.csv`, `r.csv` and a link to it
/// are the same file; an output that does not exist yet is its folder's canonical path
/// and its name. Then checks that `out`'s folder exists ([`check_writable`]).
pub fn check_output(
    flag: &str,
    out: &std::path::Path,
    inputs: &[(&str, &std::path::Path)],
) -> Result<(), StudyError> {
    check_writable(out)?;
    let target = out.canonicalize().ok().or_else(|| {
        let name = out.file_name()?;
        let dir = match out.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => std::path::Path::new("."),
        };
        dir.canonicalize().ok().map(|d| d.join(name))
    });
    let Some(target) = target else {
        return Ok(());
    };
    for (input_flag, input) in inputs {
        let Ok(input_path) = input.canonicalize() else {
            continue;
        };
        let clash = if target == input_path {
            Some("is")
        } else if input_path.is_dir() && target.starts_with(&input_path) {
            Some("lies inside")
        } else {
            None
        };
        if let Some(how) = clash {
            return Err(StudyError::Usage(format!(
                "{flag} {} {how} the input {input_flag} {}: choose another output (nothing written)",
                out.display(),
                input.display()
            )));
        }
    }
    Ok(())
}
