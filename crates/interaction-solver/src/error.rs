//! The crate's error type.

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

pub(crate) fn check_min(
    field: &str,
    value: f64,
    lo: f64,
    inclusive: bool,
) -> Result<(), SolverError> {
    let ok = value.is_finite() && if inclusive { value >= lo } else { value > lo };
    if ok {
        Ok(())
    } else {
        Err(SolverError::InvalidParameter {
            field: field.to_string(),
            value,
            allowed: format!("finite and {} {lo}", if inclusive { "≥" } else { ">" }),
        })
    }
}
