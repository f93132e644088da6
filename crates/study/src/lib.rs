//! # panhead-study
//!
//! The paper's study as a library (Blanco et al. 2022, §§4–6): [`reproduce`]'s
//! [`Study`](reproduce::Study) (`Study::from_profile(profile, dir)?.run()?`) makes the
//! datasets of Table 2, searches the stagger regressors (`M_St_amp`, `M_St_ct`), the
//! faulty steady-arm classifier (`M_SA`) and the per-arm lateral model (`M_y`), scores
//! them by CV and on Scenario 3, draws the paper's figures and writes `report.md` and
//! `results.json`; [`infer`] applies a finished study's models to a recording;
//! [`robustness`] sweeps a monitoring train's recording conditions, a study per level
//! (`panhead validate robustness`). The `panhead` program is a thin shell over these
//! (`panhead reproduce`, `panhead infer`); the `cli` feature gives their options clap's
//! flags.
//!
//! ## Conventions
//! - SI units; speeds in km/h; positions along the line in m.
//! - A study lives in one folder (layout: [`reproduce`]); every stage resumes from what
//!   the folder holds, and results depend neither on threads nor on resume points.
//! - Errors are [`StudyError`]: each names the file or option and what is wrong.
//!
//! ## Examples
//! A small study: `cargo run --release -p panhead-study --example small_study`. A
//! recording diagnosed with a finished study's models:
//! ```no_run
//! use panhead_study::infer::diagnose;
//! use panhead_datasets::RecordingColumns;
//!
//! # fn main() -> Result<(), panhead_study::StudyError> {
//! // The models of `panhead reproduce --profile quick --out reproduce-quick`.
//! let d = diagnose(
//!     "reproduce-quick".as_ref(),
//!     "docs/examples/recording.csv".as_ref(),
//!     &RecordingColumns::default(),
//!     None,
//! )?;
//! for arm in &d.arms {
//!     println!("{:.1} m: P(faulty) = {:.2}", arm.x_m, arm.p_faulty);
//! }
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

pub mod error;
pub mod infer;
pub mod options;
pub mod output;
pub mod reproduce;
pub mod robustness;
pub mod signal_io;

pub use error::StudyError;
