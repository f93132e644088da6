//! # panhead-interaction-solver
//!
//! Dynamic pantograph–catenary interaction (paper Section 2.4 and Appendix A): Newmark's
//! average acceleration, penalty contact at every contact point, droppers that slacken by
//! balancing forces so the system matrices never change, and the fast method of Gregori
//! et al. 2017: `K_int` factored once, influence columns of `K_int⁻¹` cached, and a small
//! contact/slack system solved per step with an active-set iteration.
//!
//! ## Conventions
//! - SI units. Catenary coordinates are whatever the [`Structure`] uses (for
//!   `panhead-ocl-model`: absolute heights from the CW design level); pantograph
//!   coordinates are displacements from its zero position, whose height is set so the
//!   pantograph starts statically pressed on the wire.
//! - Contact gap `δ = w_p − w_c − wear`; force `k_cont·δ` when `δ > 0`, up on the wire and
//!   down on the pantograph.
//! - Samples are taken at every step, t = Δt, 2Δt, …; positions come with them so later
//!   stages can work in the distance domain.
//! - A run starts at rest, in static equilibrium with its initial forces; rows of the
//!   catenary still at rest (ahead of the wave front, to 1e-20 N) are left out of each
//!   step's passes ([`IntegrationParameters::rest_tolerance`], counted in
//!   [`RunStats::rows_updated`]).
//!
//! ## Your own structure
//! The solver sees the catenary through [`Structure`], the linear core of a model: banded
//! [`SymBanded`] `M` and `K`, Rayleigh coefficients, the constant load, the tension-only
//! members ([`TensionOnly`]), the contact wire's [`StructurePoint`] at `x`, the extent. The
//! static states are derived from these ([`Simulation::static_state`]); the requirements
//! are on the trait. `examples/taut_string.rs` implements it for a taut string with this
//! crate's types only. A new structure can be checked against
//! [`reference::reference_contact_forces`], the dense full-system path that the fast path
//! is tested against (small models only: it solves the whole system every iteration).
//!
//! ## Many runs on one structure
//! [`Simulation::run_batch`] and [`Simulation::run_stream`] advance runs together in lanes
//! that share the factor and the influence columns, a lane refilled as soon as its run
//! ends; each run's result is bit for bit that of the run alone, at any width and beside
//! any runs. Runs of different installations share one structure through a
//! [`StructureVariant`] (an extra constant load and shifted tension-only lengths, such as
//! a catenary's mast heights and dropper lengths): a [`Run`] job carries its own.
//!
//! ## Example
//! ```
//! use panhead_interaction_solver::{IntegrationParameters, LineGeometry, PantographRun, Simulation};
//! use panhead_ocl_model::{Catenary, CatenaryConfig};
//! use panhead_pantograph::{LumpedConfig, LumpedPantograph};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let mut config = CatenaryConfig::default();
//! config.geometry.spans = 3;
//! config.mesh.contact_wire_elements = 4;
//! config.mesh.messenger_wire_elements = 2;
//! let cat = Catenary::new(&config)?;
//! let panto = LumpedPantograph::new(&LumpedConfig::default())?;
//! let sim = Simulation::new(&cat, IntegrationParameters::default())?;
//! // 200 km/h throughout; `SpeedProfile::over_time` / `over_position` make it vary.
//! let run = [PantographRun::constant(&panto, 10.0, 200.0)];
//! let out = sim.run(&run, &LineGeometry::straight(), 0.5)?;
//! let f = &out.contacts[0].force;
//! let mean = f.iter().sum::<f64>() / f.len() as f64;
//! assert!(mean > 50.0 && mean < 200.0);
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

mod error;
mod influence;
pub mod motion;
pub mod output;
pub mod params;
pub mod reference;
pub mod setup;
pub mod solver;
mod statics;
mod step;
pub mod structure;

pub use error::{ModelError, SolverError};
pub use motion::{ProfileBasis, SpeedProfile, Trajectory};
/// nalgebra, whose matrix and vector types appear in this crate's signatures.
pub use nalgebra;
pub use output::{
    ContactTrace, EnergyTrace, ObservedTrace, RunOutput, RunStats, SensorTrace, SlackEvent,
};
/// The banded storage of [`Structure`]'s matrices and its Cholesky factor (defined in
/// `panhead-ocl-model`, re-exported so that an outside structure needs only this crate).
pub use panhead_ocl_model::banded::{BandedCholesky, SymBanded};
pub use params::IntegrationParameters;
pub use setup::{LineGeometry, PantographRun};
pub use solver::{
    check_run_steps, l2_cache_bytes, lane_width_for_cache, Run, RunSpec, Simulation, StepOutcome,
    Stepper, LANES, LANE_CACHE_FACTOR, LANE_WIDTHS, MAX_RUN_STEPS,
};
pub use structure::{Structure, StructurePoint, StructureVariant, TensionOnly, MAX_POINT_DOFS};
