//! What `panhead simulate` writes to `summary.json`: one run's conditions, its steady
//! arms as installed and as found, its Table 3 row and its strips' mass.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::error::DatasetError;
use crate::scenario::SimulationDraw;
use crate::simulation::{table3_names_of, ArmTruth, Detection, SimulationResult, StudySetup};
use crate::strip_mass::{recorded_strip_mass, StripMassEstimate};

/// One run summed up (fields in the file's order, alphabetical).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// The detections on the leading strip's `Rt_stag`.
    pub detected: Vec<Detection>,
    /// Table 3's features by name (with the setup's `strip_mass` column when on).
    pub features: BTreeMap<String, f64>,
    /// The simulation's seed.
    pub seed: u64,
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// Stagger amplitude (m).
    pub st_amp_m: f64,
    /// Stagger centre (m).
    pub st_ct_m: f64,
    /// The steady arms inside the evaluated section, as installed.
    pub steady_arms: Vec<ArmTruth>,
    /// Each strip's mass from its recorded accelerations ([`crate::strip_mass`]), `None`
    /// when the run cannot give it.
    pub strip_mass: Option<StripMassEstimate>,
    /// Why `strip_mass` is `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub strip_mass_error: Option<String>,
}

/// The summary of `result`, the run of `draw` on `setup` kept with its raw traces
/// (`simulate(.., keep_run = true)`); the strips are weighed from what their sensors
/// recorded, as `infer` weighs a recording's.
pub fn run_summary(
    setup: &StudySetup,
    draw: &SimulationDraw,
    result: &SimulationResult,
) -> Result<RunSummary, DatasetError> {
    let run = result.run.as_ref().ok_or_else(|| {
        DatasetError::StripMass("the run's raw traces were not kept (keep_run)".into())
    })?;
    let c = &draw.conditions;
    let mass = recorded_strip_mass(
        setup,
        run,
        c.speed_kmh,
        (&draw.sensors, c.seed),
        &result.windows,
    );
    Ok(RunSummary {
        detected: result.detected.clone(),
        features: table3_names_of(setup)
            .into_iter()
            .zip(result.table3.iter().copied())
            .collect(),
        seed: c.seed,
        speed_kmh: c.speed_kmh,
        st_amp_m: c.st_amp,
        st_ct_m: c.st_ct,
        steady_arms: result.arms.clone(),
        strip_mass_error: mass.as_ref().err().map(ToString::to_string),
        strip_mass: mass.ok(),
    })
}

/// Writes one run's folder as `panhead simulate` does: `signals` and `windows` (`.csv` and
/// `.parquet`) and `summary.json` ([`run_summary`]), each to a temporary name and renamed.
/// `result` must hold its run ([`simulate`](crate::simulate) with `keep_run`).
pub fn write_run_folder(
    dir: &std::path::Path,
    setup: &StudySetup,
    draw: &SimulationDraw,
    result: &SimulationResult,
) -> Result<(), DatasetError> {
    let run = result
        .run
        .as_ref()
        .ok_or_else(|| DatasetError::InvalidParameter {
            field: "keep_run".into(),
            value: 0.0,
            allowed: "true: the run's signals are written".into(),
        })?;
    crate::output::signals_table(run, &result.stagger)?.write(dir, "signals")?;
    crate::output::windows_table(&result.windows)?.write(dir, "windows")?;
    let summary = run_summary(setup, draw, result)?;
    // Through a `Value`, whose maps sort their keys: the file as it always was.
    let json = |e: serde_json::Error| DatasetError::Parse(e.to_string());
    let mut text =
        serde_json::to_vec_pretty(&serde_json::to_value(&summary).map_err(json)?).map_err(json)?;
    text.push(b'\n');
    crate::files::write_atomic(&dir.join("summary.json"), &text)
}
