//! The crate's error type.

/// Everything that can go wrong when building or solving a catenary model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OclError {
    /// A configuration value is outside its allowed range (or not finite).
    #[error("invalid `{field}` = {value}: must be {allowed}")]
    InvalidParameter {
        /// Dotted path of the field, e.g. `contact_wire.tension`.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A list in the configuration or an input has the wrong length.
    #[error("`{field}` has {found} entries, expected {expected}")]
    WrongLength {
        /// Name of the list.
        field: String,
        /// Its length.
        found: usize,
        /// The length required.
        expected: usize,
    },
    /// A longitudinal position lies outside the modelled line.
    #[error("position x = {x} m is outside the line [{min}, {max}] m")]
    OutsideLine {
        /// Requested position (m).
        x: f64,
        /// Start of the line (m).
        min: f64,
        /// End of the line (m).
        max: f64,
    },
    /// An index (support, dropper) does not exist.
    #[error("{what} index {index} does not exist (there are {count})")]
    NoSuchIndex {
        /// What is indexed.
        what: &'static str,
        /// The index given.
        index: usize,
        /// How many there are.
        count: usize,
    },
    /// A matrix that must be positive definite is not (an unsupported structure).
    #[error("matrix not positive definite at pivot {pivot}: is the structure supported?")]
    NotPositiveDefinite {
        /// Row where the factorisation failed.
        pivot: usize,
    },
    /// The dropper slack/taut active set did not settle.
    #[error("static dropper slack iteration did not converge in {iterations} iterations")]
    SlackNotConverged {
        /// Iterations spent.
        iterations: usize,
    },
    /// A configuration document could not be parsed (syntax, type or unknown key).
    #[error("configuration: {0}")]
    Parse(String),
    /// The design of dropper lengths failed (e.g. a dropper would need compression).
    #[error("initial static problem failed: {0}")]
    Design(String),
}

panhead_check::from_violation!(OclError);
