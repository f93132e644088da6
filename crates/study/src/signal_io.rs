//! Reading one signal from a CSV column or a `.npy` vector (through the datasets crate's
//! ndarray-npy reader), and writing one.

use std::path::Path;

use crate::error::StudyError;

fn bad(path: &Path, line: usize, message: impl Into<String>) -> StudyError {
    StudyError::Input {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

const NPY_MAGIC: &[u8] = b"\x93NUMPY";

/// Reads a signal: `.npy` (float64 or float32, 1-D or one column) by its magic bytes or
/// extension, otherwise text with one number per line (blank lines ignored; a single CSV
/// column).
pub fn read_signal(path: &Path) -> Result<Vec<f64>, StudyError> {
    let io = |source| StudyError::Io {
        path: path.to_path_buf(),
        source,
    };
    let bytes = std::fs::read(path).map_err(io)?;
    // A `.npy` file is known by its magic bytes whatever its name.
    let values = if bytes.starts_with(NPY_MAGIC)
        || path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("npy"))
    {
        read_npy(path, &bytes)?
    } else {
        let text = String::from_utf8(bytes).map_err(|e| {
            bad(
                path,
                0,
                format!(
                    "neither text (invalid UTF-8 at byte {}) nor a .npy file",
                    e.utf8_error().valid_up_to()
                ),
            )
        })?;
        let mut v = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let cell = line.trim();
            if cell.is_empty() {
                continue;
            }
            let x: f64 = cell
                .parse()
                .map_err(|_| bad(path, i + 1, format!("`{cell}` is not a number")))?;
            if !x.is_finite() {
                return Err(bad(path, i + 1, format!("`{cell}` is not finite")));
            }
            v.push(x);
        }
        v
    };
    if values.is_empty() {
        return Err(bad(path, 0, "no samples"));
    }
    Ok(values)
}

/// A float vector of a `.npy` file (ndarray-npy): float64 or float32, 1-D or one column
/// (or row) of a 2-D array, C or Fortran order, native byte order. The file's bytes are
/// viewed in place, so a header that claims more data than the file holds is refused
/// before any allocation.
fn read_npy(path: &Path, bytes: &[u8]) -> Result<Vec<f64>, StudyError> {
    let columns = panhead_datasets::recording::npy_columns(bytes).map_err(|why| {
        bad(
            path,
            0,
            format!(
                "not a float64 or float32 vector (1-D, or one column of a 2-D array, in \
                 this machine's byte order): {why}"
            ),
        )
    })?;
    // One column, or one row (each column then holds a single sample).
    let (cols, rows) = (columns.len(), columns.first().map_or(0, Vec::len));
    if cols > 1 && rows > 1 {
        return Err(bad(
            path,
            0,
            format!("a 2-D array must be one column or one row, shape is [{rows}, {cols}]"),
        ));
    }
    let values: Vec<f64> = columns.concat();
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(bad(
            path,
            0,
            format!("element {i} is not finite ({})", values[i]),
        ));
    }
    Ok(values)
}

/// Writes one value per line.
pub fn write_column(path: &Path, values: &[f64]) -> Result<(), StudyError> {
    let mut text = String::with_capacity(values.len() * 20);
    for v in values {
        text.push_str(&format!("{v}\n"));
    }
    crate::output::write_file(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("panhead-sig-prop-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d.join(name)
    }

    /// A `.npy`-shaped file: the magic, a version, a header length, a header of chosen
    /// text and a body of bytes, any of which may be wrong.
    fn npy_like() -> impl Strategy<Value = Vec<u8>> {
        let header = prop_oneof![
            Just("{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }".to_string()),
            Just("{'descr': '>f8', 'fortran_order': False, 'shape': (3,), }".to_string()),
            Just("{'descr': '<f8', 'fortran_order': True, 'shape': (3,), }".to_string()),
            Just("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }".to_string()),
            Just("{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999,), }".to_string()),
            "\\PC{0,60}",
        ];
        (
            0u8..4,
            header,
            any::<u16>(),
            any::<bool>(),
            proptest::collection::vec(any::<u8>(), 0..64),
        )
            .prop_map(|(version, h, len, honest, body)| {
                let mut b = b"\x93NUMPY".to_vec();
                b.extend([version, 0]);
                let l = if honest { h.len() as u16 } else { len };
                b.extend(l.to_le_bytes());
                b.extend(h.as_bytes());
                b.extend(body);
                b
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn any_file_reads_or_is_an_error(
            bytes in proptest::collection::vec(any::<u8>(), 0..64),
            npy in npy_like(),
            text in "\\PC{0,80}",
        ) {
            for (name, content) in [("a.npy", &bytes), ("b.npy", &npy), ("c.bin", &npy), ("d.txt", &bytes)] {
                let p = scratch(name);
                std::fs::write(&p, content).unwrap();
                let _ = read_signal(&p);
            }
            let p = scratch("e.txt");
            std::fs::write(&p, &text).unwrap();
            if let Ok(v) = read_signal(&p) {
                prop_assert!(v.iter().all(|x| x.is_finite()));
            }
        }
    }
}
