//! Rust errors as Python exceptions: one rule for every function.

use std::fmt::Display;

use panhead_datasets::DatasetError;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::PyErr;

/// A bad value: `ValueError` with the library's message (it names the field and the
/// allowed range).
pub fn value(e: impl Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A dataset error: `OSError` for the file system, `ValueError` for everything else.
pub fn dataset(e: DatasetError) -> PyErr {
    match e {
        DatasetError::Io { .. } => PyOSError::new_err(e.to_string()),
        e => value(e),
    }
}

/// A study error: `OSError` for the file system, `ValueError` for everything else.
pub fn study(e: panhead_study::StudyError) -> PyErr {
    match e {
        panhead_study::StudyError::Io { .. } => PyOSError::new_err(e.to_string()),
        panhead_study::StudyError::Datasets(e) => dataset(e),
        e => value(e),
    }
}
