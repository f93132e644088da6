//! The datasets stage's error type.

/// Everything the datasets stage can fail with.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DatasetError {
    /// Work stopped because another run of the same call failed (that run's error is the
    /// one returned; this one only travels inside).
    #[error("stopped: another run failed")]
    Interrupted,
    /// Stopped on request ([`crate::generate_until`]).
    #[error("stopped on request: the finished runs are kept, and a rerun resumes from them")]
    Stopped,
    /// The catenary model rejected its input.
    #[error(transparent)]
    Ocl(#[from] panhead_ocl_model::OclError),
    /// A pantograph model rejected its input.
    #[error(transparent)]
    Pantograph(#[from] panhead_pantograph::PantographError),
    /// The interaction solver failed.
    #[error(transparent)]
    Solver(#[from] panhead_interaction_solver::SolverError),
    /// The wavelet stage rejected its input.
    #[error(transparent)]
    Wavelet(#[from] panhead_wavelet::WaveletError),
    /// The sensor model rejected its input.
    #[error(transparent)]
    Sensor(#[from] panhead_sensor::SensorError),
    /// The features stage rejected its input.
    #[error(transparent)]
    Features(#[from] panhead_features::FeatureError),
    /// A parameter is outside its allowed range.
    #[error("{field} = {value}: must be {allowed}")]
    InvalidParameter {
        /// The parameter.
        field: String,
        /// Its value.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// A configuration could not be parsed.
    #[error("configuration: {0}")]
    Parse(String),
    /// A scenario name that cannot be part of file and seed names.
    #[error("scenario name {0:?}: must be non-empty letters, digits, '-' or '_'")]
    InvalidName(String),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// A dataset file is damaged or does not belong.
    #[error("{}: {message}", path.display())]
    Corrupt {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The output folder holds another dataset.
    #[error("{} holds another dataset ({found}), not {expected}: choose another folder", dir.display())]
    OtherDataset {
        /// The folder.
        dir: std::path::PathBuf,
        /// What it holds.
        found: String,
        /// What was asked for.
        expected: String,
    },
    /// A shard that is not `I/N` with 0 ≤ I < N.
    #[error("shard {0:?}: must be I/N with 0 ≤ I < N, e.g. 0/4")]
    InvalidShard(String),
    /// The merged folders miss a simulation.
    #[error("the merged folders do not hold simulation {missing} of {count}: merge every shard")]
    Incomplete {
        /// The first missing index.
        missing: u64,
        /// The dataset's size.
        count: u64,
    },
    /// A Parquet file could not be made.
    #[error("parquet: {0}")]
    Parquet(String),
    /// A run lacks a sensor the pipeline needs.
    #[error("the run has no sensor named {0:?} (the flexible-strip pantograph's sensors are leading_right, leading_left, trailing_right, trailing_left; another pantograph's are named by a SensorMap)")]
    MissingSensor(String),
    /// A [`crate::process::SensorMap`] that cannot name four distinct traces.
    #[error("sensor map: {0}")]
    InvalidSensorMap(String),
    /// A strip-mass estimate that the signals cannot give.
    #[error("strip mass: {0}")]
    StripMass(String),
}

/// Fails with `field = value: must be allowed` unless `ok` and `value` is finite
/// ([`panhead_check::holds`]).
pub(crate) fn check(field: &str, value: f64, ok: bool, allowed: &str) -> Result<(), DatasetError> {
    Ok(panhead_check::holds(field, value, ok, allowed)?)
}

panhead_check::from_violation!(DatasetError);
