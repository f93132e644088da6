//! The crate's error type.

/// Everything that can go wrong when a signal is recorded through a sensor model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SensorError {
    /// A parameter is outside its allowed range (or not finite).
    #[error("invalid `{field}` = {value}: must be {allowed}")]
    InvalidParameter {
        /// Name of the parameter (`sensors.noise_rms`, ...).
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// An input sample is NaN or infinite.
    #[error("input sample {index} is not finite ({value})")]
    NonFinite {
        /// Index of the sample (0-based).
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The signal is too short to record (fewer than two samples).
    #[error("a signal of {0} samples is too short to record (at least 2)")]
    TooShort(usize),
    /// Half or more of the recorded samples sit on the full-scale rails: the range is
    /// far too small for the signal.
    #[error("{clipped} of {samples} samples of sensor {sensor} clip at ±{range} m/s² (`sensors.range_m_s2`): at most half may; raise the range")]
    Clipped {
        /// The sensor's index.
        sensor: u64,
        /// The full-scale range (m/s²).
        range: f64,
        /// Samples clipped.
        clipped: usize,
        /// Samples recorded.
        samples: usize,
    },
}

panhead_check::from_violation!(SensorError);
