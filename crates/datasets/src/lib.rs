//! # panhead-datasets
//!
//! The paper's study above the solver (Blanco et al. 2022, §§3–5): the line (the EN 50318
//! simple catenary over 14 spans, 770 m, 13 steady arms), runs of the flexible-strip
//! pantograph on it in batches over all cores, the signal pipeline from strip
//! accelerations to windowed SAWP and `Rt_stag`, the paper's trend figures as checks, and
//! each strip's mass from its first bending mode ([`strip_mass`], checked by
//! [`validate_strip_mass`]).
//!
//! ## Conventions
//! - SI units; `x` along the line, `y` to the right looking towards +x (a wire at `+y`
//!   lies on the `right` sensors' side).
//! - The strips are named `leading` and `trailing`, their sensors `<strip>_right` and
//!   `<strip>_left` (at `y = ±0.55 m`).
//! - Runs start at rest `margin` past the first support; windows and features cover the
//!   section from half a span past the first support to half a span before the last.
//! - Results depend neither on the number of threads nor on how runs are batched.
//!
//! ## Example
//! ```no_run
//! use panhead_datasets::{validate_stagger, StaggerValidation};
//!
//! # fn main() -> Result<(), panhead_datasets::DatasetError> {
//! let report = validate_stagger(&StaggerValidation::default(), 2, &|_, _| {})?;
//! for c in &report.checks {
//!     println!("Fig. {}: {} = {:.3} ({})", c.figure, c.quantity, c.value, if c.pass { "pass" } else { "FAIL" });
//! }
//! # Ok(())
//! # }
//! ```
//!
//! A recording diagnosed section by section (the models are the `panhead` program's
//! business; this gives their inputs):
//! ```no_run
//! use panhead_datasets::{recording_sections, Recording, RecordingColumns, SectionLayout, StudySetup};
//!
//! # fn main() -> Result<(), panhead_datasets::DatasetError> {
//! let setup = StudySetup::default();
//! let rec = Recording::read("run.csv".as_ref(), &RecordingColumns::default(), None)?;
//! rec.check_rate("run.csv".as_ref(), setup.processing.band.fmax)?;
//! for s in recording_sections(&rec, &setup, &SectionLayout::of(&setup.line))? {
//!     println!("{:?} m at {:.1} km/h: {} steady arms", s.range, s.mean_speed_kmh, s.arms.len());
//! }
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

pub mod batch;
pub mod dataset;
pub mod diagnosis;
pub mod dispersion;
pub mod en50318;
mod error;
mod files;
pub mod gain_reference;
pub mod line;
pub mod mass_validation;
pub mod output;
mod parquet_read;
mod pool;
pub mod process;
pub mod recording;
pub mod run_config;
pub mod runner;
pub mod scenario;
mod setup;
pub mod simulation;
pub mod solver_bench;
pub mod strip_mass;
pub mod summary;
pub mod supports;
pub mod table;
pub mod trends;

pub use dataset::{
    bench, generate, generate_until, info, merge, records, study_bench, study_lane_width,
    write_atomic, DatasetSpec, DetectionStats, FolderInfo, GenerateOptions, Manifest, RunRecord,
    Shard, SpeedBench, StudyBench,
};
pub use diagnosis::{recording_gain_offsets, recording_sections, RecordingSection, SectionLayout};
pub use dispersion::{dispersion, DispersionCase, DispersionConfig, Randomness};
pub use error::DatasetError;
pub use gain_reference::GainReference;
pub use line::{Line, LineConfig};
pub use mass_validation::{
    validate_strip_mass, MassCheck, MassTable, MassValidation, MASS_RMSE_MAX,
};
pub use process::{
    interference_band, Processing, Processor, RunWindows, SensorMap, StripInput, StripTrace,
    BAND_CLEARANCE, DEFAULT_BAND, STRIPS,
};
pub use recording::{Recording, RecordingColumns, RecordingMeta};
pub use runner::{run_cases, RunCase};
pub use scenario::{
    simulation_seed, Conditions, RecordingConditions, Scenario, SimulationDraw, SpeedVariation,
    StaggerDraw,
};
pub use setup::{mass_scaled_columns, DEFAULT_WIRE_SHARE};
pub use simulation::{
    detect_arms, simulate, simulate_installed, table3_names, table3_names_of, table3_of,
    table4_feature_names, table4_rows, ArmTruth, Detection, RunConfig, SimulationResult, StudyLine,
    StudySetup, DEFAULT_SATURATION, STRIP_MASS_COLUMN,
};
pub use strip_mass::{
    estimate_strip_mass, estimate_strip_mass_balanced, StripMass, StripMassEstimate,
};
pub use trends::{
    known_disagreement, measure, speed_sweep, validate_stagger, StaggerReport, StaggerTable,
    StaggerValidation, TraceMeasures, TrendCheck, TrendSeries,
};
