//! The crate's error type.

/// Everything that can go wrong when loading data, searching models or predicting.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MlError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A CSV file is malformed (ragged rows, no header, no rows).
    #[error("{source_name}: {message}")]
    Csv {
        /// Where the table came from.
        source_name: String,
        /// What is wrong, with the line where known.
        message: String,
    },
    /// The target column is not in the header.
    #[error("target column `{target}` is not in the header (columns: {columns})")]
    MissingTarget {
        /// The column asked for.
        target: String,
        /// The header, comma separated.
        columns: String,
    },
    /// A column asked for (a model's feature, an ignored column) is not in the header.
    #[error("{source_name}: no column `{column}` (columns: {columns})")]
    MissingColumn {
        /// Where the table came from.
        source_name: String,
        /// The column asked for.
        column: String,
        /// The header, comma separated.
        columns: String,
    },
    /// A feature cell is not a finite number.
    #[error("line {line}, column `{column}`: `{value}` is not a finite number")]
    NonNumeric {
        /// 1-based line in the file (the header is line 1).
        line: usize,
        /// Column name.
        column: String,
        /// The cell as written.
        value: String,
    },
    /// A classification target cell is not a class label.
    #[error(
        "line {line}, target `{column}`: `{value}` is not a class label (0/1 or healthy/faulty)"
    )]
    BadLabel {
        /// 1-based line in the file.
        line: usize,
        /// Target column name.
        column: String,
        /// The cell as written.
        value: String,
    },
    /// Classification needs both classes.
    #[error("the target holds a single class ({class}); classification needs both 0 and 1")]
    SingleClass {
        /// The only class present.
        class: u8,
    },
    /// Too few rows for the requested folds.
    #[error("{rows} rows cannot be split into {folds} folds: every fold needs at least one row (and, for classification, a row of each class, found {min_class} in the rarer class)")]
    TooFewRows {
        /// Rows in the table.
        rows: usize,
        /// Folds asked for.
        folds: usize,
        /// Rows of the rarer class (equal to `rows` for regression).
        min_class: usize,
    },
    /// A parameter is outside its allowed range.
    #[error("invalid `{field}` = {value}: must be {allowed}")]
    InvalidParameter {
        /// Name of the parameter.
        field: String,
        /// The offending value.
        value: String,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A model failed to fit.
    #[error("model `{model}` failed: {message}")]
    Fit {
        /// The model's name.
        model: String,
        /// The underlying library's message.
        message: String,
    },
    /// The columns given for prediction are not the model's features.
    #[error("feature mismatch: the model was trained on [{expected}] but the data has [{found}]")]
    FeatureMismatch {
        /// The model's features, in order.
        expected: String,
        /// The data's feature columns, in order.
        found: String,
    },
    /// A model file cannot be parsed or has an unknown format.
    #[error("model file {path}: {message}")]
    ModelFile {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, MlError>;

/// Checks `value` against `[min, max]`, naming the field in the error
/// ([`panhead_check::range`]).
pub(crate) fn check_range(field: &str, value: f64, min: f64, max: f64) -> Result<()> {
    Ok(panhead_check::range(field, value, min, max)?)
}

impl From<panhead_check::Violation> for MlError {
    fn from(v: panhead_check::Violation) -> Self {
        MlError::InvalidParameter {
            field: v.field,
            value: v.value.to_string(),
            allowed: v.allowed,
        }
    }
}
