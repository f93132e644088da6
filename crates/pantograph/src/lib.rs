//! # panhead-pantograph
//!
//! Pantograph models for pantograph–catenary interaction: the EN 50318 lumped reference
//! model ([`LumpedPantograph`]) and the paper's model with two flexible contact strips
//! ([`FlexiblePantograph`]), both behind the [`Pantograph`] trait that the interaction
//! solver uses.
//!
//! ## Conventions
//! - SI units; vertical displacements positive up; lateral `y` positive to the right
//!   looking in the direction of travel, measured from the strip centre.
//! - Each model gives constant `M`, `C`, `K` (dense, small), the static uplift vector
//!   `f_sta` (EN 50367: `9.7·10⁻⁴·V² + 70` N on the lowest mass), its contact points with
//!   their longitudinal offsets, and the row `N_c(y)` that maps the coordinates to the
//!   vertical displacement at lateral `y` on strip `c`; a contact force `f` acts as
//!   `N_c(y)ᵀ·f`, and a sensor's acceleration is `N_c(y_s)·q̈`.
//! - Strip modes are computed from a beam FE model of the strip ([`strip`]), free–free,
//!   mass-normalised, kept below a cutoff (300 Hz by default).
//!
//! ## Example
//! ```
//! use panhead_pantograph::{natural_frequencies, FlexibleConfig, FlexiblePantograph, Pantograph};
//!
//! # fn main() -> Result<(), panhead_pantograph::PantographError> {
//! let p = FlexiblePantograph::new(&FlexibleConfig::default())?;
//! assert!((p.strip().mass - 3.9).abs() < 0.05);
//! // Acceleration of the right sensor of the leading strip: a row over the coordinates.
//! let right = p.sensors().iter().position(|s| s.name == "leading_right").unwrap();
//! assert_eq!(p.sensor_shape(right)?.len(), p.dofs());
//! let f = natural_frequencies(&p)?;
//! assert!(f[0] > 0.0 && f[0] < 2.0);
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

mod error;
pub mod flexible;
pub mod frame;
pub mod lumped;
pub mod model;
pub mod section;
pub mod strip;
mod summary;

pub use error::PantographError;
pub use flexible::{FlexibleConfig, FlexiblePantograph, DEFAULT_ATTACHMENT_DAMPING};
pub use lumped::{LumpedConfig, LumpedPantograph};
pub use model::{
    accelerance, natural_frequencies, static_uplift, ContactPoint, Pantograph, Sensor,
};
/// nalgebra, whose matrix and vector types appear in this crate's signatures.
pub use nalgebra;
pub use strip::{StripConfig, StripModel};
pub use summary::PantographSummary;
