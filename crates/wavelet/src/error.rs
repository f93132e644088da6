//! The crate's error type.

/// Everything that can go wrong in the wavelet stage.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WaveletError {
    /// A parameter is outside its allowed range (or not finite).
    #[error("invalid `{field}` = {value}: must be {allowed}")]
    InvalidParameter {
        /// Name of the parameter.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// An input sample is NaN or infinite.
    #[error("`{field}` sample {index} is not finite ({value})")]
    NonFinite {
        /// Which input.
        field: String,
        /// Index of the sample (0-based).
        index: usize,
        /// Its value.
        value: f64,
    },
    /// Two inputs that must match in length do not.
    #[error("`{field}` has {found} samples, expected {expected}")]
    LengthMismatch {
        /// Which input.
        field: String,
        /// Its length.
        found: usize,
        /// The length required.
        expected: usize,
    },
    /// A ratio or logarithm needs positive values.
    #[error("`{field}` sample {index} is {value}: must be > 0")]
    NotPositive {
        /// Which input.
        field: String,
        /// Index (0-based).
        index: usize,
        /// Its value.
        value: f64,
    },
    /// Positions must increase.
    #[error("positions must increase: sample {index} ({value} m) is not after the previous one")]
    NotIncreasing {
        /// Index (0-based).
        index: usize,
        /// The position.
        value: f64,
    },
    /// A moving window holds no sample.
    #[error("window starting at {start} m holds no sample: positions too sparse for the window")]
    EmptyWindow {
        /// Start of the window (m).
        start: f64,
    },
}

/// [`panhead_check::min`] as this crate's error.
pub(crate) fn check_min(
    field: &str,
    value: f64,
    lo: f64,
    inclusive: bool,
) -> Result<(), WaveletError> {
    Ok(panhead_check::min(field, value, lo, inclusive)?)
}

panhead_check::from_violation!(WaveletError);

pub(crate) fn check_finite(field: &str, x: &[f64]) -> Result<(), WaveletError> {
    match panhead_check::first_non_finite(x) {
        Some((index, value)) => Err(WaveletError::NonFinite {
            field: field.to_string(),
            index,
            value,
        }),
        None => Ok(()),
    }
}
