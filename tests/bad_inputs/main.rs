//! The bad-input corpus: for every command, inputs that once crashed, exhausted memory or
//! passed silently. Each case must end with exit code 2 (bad input) and a message naming
//! the problem, no panic, and no output file left behind; a closed stdout ends a command
//! quietly. Cases grow with every command.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("panhead-bad-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// One case: files to lay down (name, content), the arguments (`{d}` is the scratch
/// folder), a text the message must hold, and an output that must not exist.
pub(crate) struct Case {
    pub(crate) files: &'static [(&'static str, &'static str)],
    pub(crate) args: &'static [&'static str],
    pub(crate) needle: &'static str,
    pub(crate) no_output: Option<&'static str>,
}

const SIGNAL: &str = "sig.txt";

mod cases_config;
mod cases_run;
mod recordings;

fn expand(arg: &str, d: &Path) -> String {
    arg.replace("{d}", d.to_str().unwrap())
}

#[test]
fn every_bad_input_is_a_clear_error() {
    let d = scratch();
    let signal: String = (0..4000)
        .map(|i| format!("{}\n", (i as f64 * 0.05).sin()))
        .collect();
    std::fs::write(d.join(SIGNAL), signal).unwrap();
    let mut failures = Vec::new();
    for case in cases_run::CASES.iter().chain(cases_config::CASES) {
        for (name, text) in case.files {
            let path = d.join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
        let args: Vec<String> = case.args.iter().map(|a| expand(a, &d)).collect();
        let o = Command::new(env!("CARGO_BIN_EXE_panhead"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        let left = case.no_output.filter(|p| d.join(p).exists());
        if o.status.code() != Some(2)
            || err.contains("panicked")
            || !err.contains(case.needle)
            || left.is_some()
        {
            failures.push(format!(
                "{}: exit {:?}, stderr {err:?}{}",
                case.args.join(" "),
                o.status.code(),
                left.map_or(String::new(), |p| format!(", left {p}"))
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A reader that closes the pipe (`| head -1`) ends the program quietly, not with a panic.
#[test]
fn a_closed_stdout_is_not_a_crash() {
    let d = scratch();
    std::fs::write(
        d.join("t.csv"),
        "a,b,y\n1,2,3\n2,3,4\n3,4,5\n4,5,6\n5,6,7\n6,7,8\n",
    )
    .unwrap();
    let data = d.join("t.csv");
    let runs: Vec<Vec<String>> = vec![
        vec!["validate".into(), "static".into(), "--json".into()],
        vec!["pantograph".into()],
        vec![
            "ml".into(),
            "cv".into(),
            "--data".into(),
            data.to_string_lossy().into(),
            "--target".into(),
            "y".into(),
            "--task".into(),
            "regression".into(),
            "--folds".into(),
            "3".into(),
            "--max-models".into(),
            "2".into(),
        ],
    ];
    for args in runs {
        let mut child = spawn_piped(&args);
        drop(child.stdout.take());
        let mut err = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        let status = child.wait().unwrap();
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(status.code(), Some(0), "{args:?}: {err}");
    }
}

/// With stdout and stderr both gone (a reader of `2>&1 | head` that went away), the
/// progress and the error message are lost, never a panic: the exit code still says it.
#[test]
fn a_closed_stderr_is_not_a_crash() {
    let d = scratch();
    let fixture = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/");
    let study = d.join("closed-stderr-study");
    let runs: Vec<(Vec<String>, i32)> = vec![
        (
            vec![
                "reproduce".into(),
                "--config".into(),
                format!("{fixture}tiny_reproduce.toml"),
                "--out".into(),
                study.to_string_lossy().into(),
            ],
            0,
        ),
        (
            vec![
                "infer".into(),
                "--recording".into(),
                d.join("no-such.csv").to_string_lossy().into(),
                "--models".into(),
                d.to_string_lossy().into(),
            ],
            2,
        ),
    ];
    for (args, code) in runs {
        let mut child = spawn_piped(&args);
        drop(child.stdout.take());
        drop(child.stderr.take());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(code), "{args:?}");
    }
    assert!(study.join("checksums.json").is_file());
}

/// A model file of an older format is refused on load, naming the file (the check of a
/// file whose parts disagree is in `crates/ml/tests/models.rs`).
#[test]
fn an_old_model_file_is_refused() {
    let d = scratch().join("model");
    std::fs::create_dir_all(&d).unwrap();
    let rows: String = (0..60)
        .map(|i| {
            let (a, b) = ((i % 7) as f64, (i % 5) as f64);
            format!("{a},{b},{}\n", 2.0 * a - b)
        })
        .collect();
    std::fs::write(d.join("t.csv"), format!("a,b,y\n{rows}")).unwrap();
    let p = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_panhead"))
            .args(args)
            .output()
            .unwrap()
    };
    let (data, model) = (d.join("t.csv"), d.join("m.json"));
    let (data, model) = (data.to_str().unwrap(), model.to_str().unwrap());
    let o = p(&[
        "ml",
        "train",
        "--data",
        data,
        "--target",
        "y",
        "--task",
        "regression",
        "--folds",
        "3",
        "--max-models",
        "1",
        "--save",
        model,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(model).unwrap()).unwrap();
    v["format"] = serde_json::json!("panhead-ml/1");
    let old = d.join("old.json");
    std::fs::write(&old, v.to_string()).unwrap();
    let out = d.join("p.csv");
    let o = p(&[
        "ml",
        "predict",
        "--model",
        old.to_str().unwrap(),
        "--data",
        data,
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("retrain") && err.contains("old.json"), "{err}");
    assert!(!out.exists());
}

/// `panhead ARGS` started with its stdout and stderr piped to this test.
fn spawn_piped(args: &[String]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}
