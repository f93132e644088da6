//! The crate's error type.

/// Everything that can go wrong when computing features.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FeatureError {
    /// A parameter is outside its allowed range.
    #[error("invalid `{field}` = {value}: must be {allowed}")]
    InvalidParameter {
        /// Name of the parameter.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A signal sample is NaN or infinite.
    #[error("`{field}` sample {index} is not finite")]
    NonFinite {
        /// Which signal.
        field: String,
        /// Index (0-based).
        index: usize,
    },
    /// Signals that must share a grid have different lengths.
    #[error("`{field}` has {found} samples, expected {expected}")]
    LengthMismatch {
        /// Which signal.
        field: String,
        /// Its length.
        found: usize,
        /// The length required.
        expected: usize,
    },
    /// A spectrum has fewer dominant peaks than the features need.
    #[error("the PSD of `{field}` has {found} local maxima, at least 2 are needed")]
    TooFewPeaks {
        /// Which signal.
        field: String,
        /// How many it has.
        found: usize,
    },
    /// The wavelet stage failed.
    #[error(transparent)]
    Wavelet(#[from] panhead_wavelet::WaveletError),
    /// CSV input or output failed.
    #[error("csv: {0}")]
    Csv(String),
}

pub(crate) fn check_finite(field: &str, x: &[f64]) -> Result<(), FeatureError> {
    match panhead_check::first_non_finite(x) {
        Some((index, _)) => Err(FeatureError::NonFinite {
            field: field.into(),
            index,
        }),
        None => Ok(()),
    }
}
