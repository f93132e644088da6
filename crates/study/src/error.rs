//! Errors of the study and of the commands over it.

use std::path::PathBuf;

/// Everything the study (and a command over it) can fail with.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A model rejected its input or failed.
    #[error(transparent)]
    Ocl(#[from] panhead_ocl_model::OclError),
    /// A pantograph model rejected its input or failed.
    #[error(transparent)]
    Pantograph(#[from] panhead_pantograph::PantographError),
    /// The interaction solver failed.
    #[error(transparent)]
    Solver(#[from] panhead_interaction_solver::SolverError),
    /// The wavelet stage rejected its input.
    #[error(transparent)]
    Wavelet(#[from] panhead_wavelet::WaveletError),
    /// The model search failed or rejected its input.
    #[error(transparent)]
    Ml(#[from] panhead_ml::MlError),
    /// An input file's content is bad.
    #[error("{}{}: {message}", path.display(), if *line > 0 { format!(", line {line}") } else { String::new() })]
    Input {
        /// The file.
        path: PathBuf,
        /// Line number (1-based), 0 when the file as a whole is bad.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// The datasets stage failed or rejected its input.
    #[error(transparent)]
    Datasets(#[from] panhead_datasets::DatasetError),
    /// Standard output could not be written (a closed pipe ends the program quietly).
    #[error("standard output: {0}")]
    Stdout(std::io::Error),
    /// Options that do not fit together or a value out of range.
    #[error("{0}")]
    Usage(String),
    /// JSON output failed.
    #[error("json: {0}")]
    Json(#[from] serde_json::Error),
}

/// Reads a whole text file, naming it on error.
pub fn read_text(path: &std::path::Path) -> Result<String, StudyError> {
    std::fs::read_to_string(path).map_err(|source| StudyError::Io {
        path: path.to_path_buf(),
        source,
    })
}
