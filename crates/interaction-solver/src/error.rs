//! The crate's error type.

use std::sync::Arc;

/// Everything that can go wrong in an interaction run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolverError {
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
    /// A pantograph would leave the modelled line.
    #[error("pantograph {pantograph} contact at x = {x} m leaves the line [{min}, {max}] m")]
    OutsideLine {
        /// Index of the pantograph.
        pantograph: usize,
        /// The position (m).
        x: f64,
        /// Start of the line (m).
        min: f64,
        /// End of the line (m).
        max: f64,
    },
    /// The contact/slack active set did not settle within the iteration limit.
    #[error("step {step}: contact/slack active set did not converge in {iterations} iterations")]
    ActiveSetNotConverged {
        /// Time step index.
        step: usize,
        /// Iterations spent.
        iterations: usize,
    },
    /// The static active set (tension-only elements slack or taut) did not settle.
    #[error("static problem: slack set did not settle in {iterations} iterations")]
    StaticNotConverged {
        /// Iterations spent.
        iterations: usize,
    },
    /// An outside structure model failed ([`crate::Structure`] implementors report
    /// their own errors through [`SolverError::structure`]).
    #[error("structure model: {0}")]
    Structure(#[source] ModelError),
    /// The catenary model failed.
    #[error(transparent)]
    Ocl(#[from] panhead_ocl_model::OclError),
    /// A pantograph model failed.
    #[error(transparent)]
    Pantograph(#[from] panhead_pantograph::PantographError),
    /// A dense linear solve failed.
    #[error("singular {0} matrix")]
    Singular(&'static str),
}

impl SolverError {
    /// Wraps an outside model's error, e.g. in a [`crate::Structure`] implementation.
    pub fn structure(e: impl std::error::Error + Send + Sync + 'static) -> Self {
        Self::Structure(ModelError(Arc::new(e)))
    }
}

/// An outside model's error, shared so that [`SolverError`] stays `Clone`; two are equal
/// when their messages are.
#[derive(Debug, Clone)]
pub struct ModelError(pub Arc<dyn std::error::Error + Send + Sync>);

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

/// Transparent: it shows, and has the source of, the model's error.
impl std::error::Error for ModelError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

impl PartialEq for ModelError {
    fn eq(&self, other: &Self) -> bool {
        self.to_string() == other.to_string()
    }
}

/// [`panhead_check::min`] as this crate's error.
pub(crate) fn check_min(
    field: &str,
    value: f64,
    lo: f64,
    inclusive: bool,
) -> Result<(), SolverError> {
    Ok(panhead_check::min(field, value, lo, inclusive)?)
}

panhead_check::from_violation!(SolverError);
