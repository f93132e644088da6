//! The crate's error type.

/// Everything that can go wrong when building or querying a pantograph model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PantographError {
    /// A parameter is outside its allowed range (or not finite).
    #[error("invalid `{field}` = {value}: must be {allowed}")]
    InvalidParameter {
        /// Dotted path of the field, e.g. `lumped.m1`.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A lateral position lies off the contact strip's graphite.
    #[error("lateral position y = {y} m is off the strip (|y| ≤ {half_length} m)")]
    OffStrip {
        /// Requested lateral position (m).
        y: f64,
        /// Half length of the graphite band (m).
        half_length: f64,
    },
    /// A contact point or sensor index does not exist.
    #[error("{what} index {index} does not exist (there are {count})")]
    NoSuchIndex {
        /// What is indexed.
        what: &'static str,
        /// The index given.
        index: usize,
        /// How many there are.
        count: usize,
    },
    /// A configuration document could not be parsed (syntax, type or unknown key).
    #[error("configuration: {0}")]
    Parse(String),
    /// A matrix decomposition failed.
    #[error("numerical failure: {0}")]
    Numerical(String),
}

/// [`panhead_check::min`] as this crate's error.
pub(crate) fn check_min(
    field: &str,
    value: f64,
    lo: f64,
    inclusive: bool,
) -> Result<(), PantographError> {
    Ok(panhead_check::min(field, value, lo, inclusive)?)
}

panhead_check::from_violation!(PantographError);
