//! Where the steady arms stand, from the strips' vertical motion: the span's elasticity
//! varies from the supports to mid-span, so the pantograph's heave has a component of the
//! span's period whose phase is tied to the supports whatever the stagger. Its lag behind
//! the supports depends on the speed (the pantograph's frame filters the span's passing
//! frequency, 0.25–1.8 Hz at 50–350 km/h); [`DEFAULT_HEAVE_LAG`] holds it for the default
//! line and pantograph, [`fit_heave_lag`] measures it for any.
//!
//! Steady-arm detection puts its comb of one arm per span there
//! ([`StudySetup::detection_at`], [`RunWindows::heave_peak`],
//! [`panhead_features::DetectionConfig::teeth`]), so a run
//! of little stagger, whose `Rt_stag` extrema are noise, still finds its arms where they
//! are.

use panhead_ocl_model::{StaggerConfig, StaggerGeometry};

use crate::error::DatasetError;
use crate::line::Line;
use crate::process::{Processor, RunWindows};
use crate::runner::{run_cases, RunCase};
use crate::setup::StudySetup;

pub use crate::setup::DEFAULT_HEAVE_LAG;

/// The speeds of [`DEFAULT_HEAVE_LAG`] (km/h).
pub fn default_heave_lag_speeds() -> Vec<f64> {
    DEFAULT_HEAVE_LAG.iter().map(|r| r[0]).collect()
}

/// How far (m, in `[0, span)`) the heave's span-period peak of `windows` lies after the
/// supports of `line` (evenly spaced, the first at `line.supports()[0]`).
pub fn heave_lag(windows: &RunWindows, line: &Line, spacing: f64) -> Option<f64> {
    let span = line.span();
    let peak = windows.heave_peak(spacing, span)?;
    Some((peak - line.supports()[0]).rem_euclid(span))
}

/// Measures the heave's lag behind the supports ([`heave_lag`]) at each of `speeds`
/// (km/h) on `setup`'s line and pantograph with no randomness: the nominal line, a
/// centred 0.2 m zig-zag, constant speed. Returns rows `[speed_kmh, lag_m]` for
/// `detection_heave_lag`.
pub fn fit_heave_lag(
    setup: &StudySetup,
    speeds: &[f64],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<[f64; 2]>, DatasetError> {
    let line = Line::new(&setup.line)?;
    let stagger = StaggerGeometry::new(&StaggerConfig::default(), line.supports(), &[], &[])?;
    let cases: Vec<RunCase> = speeds
        .iter()
        .map(|&speed_kmh| RunCase {
            speed_kmh,
            pantograph: setup.pantograph.clone(),
            stagger: stagger.clone(),
            wear: None,
        })
        .collect();
    let spacing = setup.processing.window.hop();
    let consume = |_i: usize, out| {
        let w = Processor::new(setup.processing)?.process(&out, 0, line.section())?;
        heave_lag(&w, &line, spacing).ok_or(DatasetError::InvalidParameter {
            field: "heave".into(),
            value: f64::NAN,
            allowed: "a span-period component (a run over at least a span)".into(),
        })
    };
    let lags = run_cases(
        &line,
        setup.integration,
        &cases,
        threads,
        &consume,
        progress,
    )?;
    Ok(speeds.iter().zip(lags).map(|(&v, l)| [v, l]).collect())
}
