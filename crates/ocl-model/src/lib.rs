//! # panhead-ocl-model
//!
//! The EN 50318 simple AC overhead contact line (OCL) as 2D finite elements, its initial
//! static problem, its static elasticity, installation randomness and stagger geometry.
//!
//! ## Conventions
//! - Units: SI throughout (m, kg, s, N). Reports in mm and mm/N say so in their names.
//! - Axes: `x` along the line (m) from the first support; vertical `z` positive up; lateral
//!   `y` positive to the right looking towards +x (see [`stagger`]).
//! - Coordinates are absolute: `q` holds vertical positions measured from the CW design
//!   level (the CW height at the first and last dropper of a span) and slopes `dw/dx`.
//! - DoF order: all nodes of both wires sorted by `x`, CW first at equal `x`, two DoFs per
//!   node (`w`, then `θ`); see [`Layout`]. Matrices are symmetric banded
//!   ([`banded::SymBanded`]), half-bandwidth 7 with the paper's mesh.
//! - Static problem (paper Eq. 2): `K_c·q = f_g + f_bal`, the balancing forces coming from
//!   the mast heights `k_s·h_mast`, the steady arms and the dropper lengths `k_d·L_d`.
//!   Droppers carry tension only; [`Catenary::solve_static`] lets them slacken.
//! - Ends: both wires are pinned at the first and last support by stiff anchor springs;
//!   analyse spans away from the ends.
//!
//! ## Example
//! ```
//! use panhead_ocl_model::{Catenary, CatenaryConfig};
//!
//! # fn main() -> Result<(), panhead_ocl_model::OclError> {
//! let mut config = CatenaryConfig::default();
//! config.geometry.spans = 4;
//! let cat = Catenary::new(&config)?;
//! // Installed length of the first dropper of the third span (m).
//! let first = cat.droppers().iter().position(|d| d.span == 2).unwrap();
//! let length = cat.installed_lengths()[first];
//! assert!((length - 1.023).abs() < 0.01);
//! // Elasticity at mid-span under a 100 N uplift force (m/N).
//! let e = cat.elasticity(2.0 * 55.0 + 27.5, 100.0)?;
//! assert!(e > 0.3e-3 && e < 0.5e-3);
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

pub mod banded;
pub mod beam;
pub mod config;
mod design;
mod error;
pub mod installation;
mod layout;
pub mod model;
pub mod stagger;
pub mod validation;

pub use config::CatenaryConfig;
pub use error::OclError;
pub use installation::{InstallationConfig, InstallationSample, LineCounts, WearProfile};
pub use layout::{Layout, Wire, WireMesh};
pub use model::{check_dropper_offsets, Catenary, Dropper, StaticState, Support, WirePoint};
pub use stagger::{StaggerConfig, StaggerGeometry, SteadyArmOffset};
