//! What `panhead validate stagger` runs and reports: its settings, checks and series.

use serde::Serialize;

use crate::dispersion::{DispersionCase, DispersionConfig};
use crate::simulation::StudySetup;

/// What `panhead validate stagger` runs.
#[derive(Debug, Clone, PartialEq)]
pub struct StaggerValidation {
    /// The line, pantograph, integration, processing and Table 4's reading
    /// (`deviation_saturation_m`, checked against Fig. 11's extremes when set): the
    /// study's own setup, so the checks run what the datasets run.
    pub setup: StudySetup,
    /// Speeds of the Fig. 8 sweep (km/h); 40 and 300 must be among them for Fig. 18b.
    pub sweep_speeds: Vec<f64>,
    /// Speed of the stagger studies, Figs. 10–11 (km/h): the paper's Section 3 states
    /// 300 km/h on each of its figures that gives a speed (Figs. 4–6, and Fig. 7 analyses
    /// Fig. 6's run) and none on Figs. 8–11.
    pub trace_speed: f64,
    /// Speed of the pantograph-feature studies, Figs. 13–15 (km/h): 275, as the paper's
    /// Figs. 13 and 14 state.
    pub study_speed: f64,
    /// Stagger amplitudes of Fig. 11 (m).
    pub amplitudes: Vec<f64>,
    /// Graphite heights of Fig. 13 (m).
    pub graphite_heights: Vec<f64>,
    /// Stiffness of one attachment, Fig. 14 (N/m); `k3` is four times it.
    pub attachment_stiffnesses: Vec<f64>,
    /// Fig. 17's dispersion study (with randomness, so run through the datasets' batch
    /// path); `None` leaves it out.
    pub dispersion: Option<DispersionConfig>,
}

impl Default for StaggerValidation {
    fn default() -> Self {
        Self {
            setup: StudySetup::default(),
            sweep_speeds: vec![
                40.0, 70.0, 95.0, 97.5, 100.0, 102.5, 105.0, 150.0, 200.0, 250.0, 300.0,
            ],
            trace_speed: 300.0,
            study_speed: 275.0,
            amplitudes: vec![0.05, 0.10, 0.15, 0.20, 0.25, 0.30],
            graphite_heights: vec![0.010, 0.015, 0.020, 0.025],
            attachment_stiffnesses: vec![1250.0, 1750.0, 2250.0],
            dispersion: Some(DispersionConfig::default()),
        }
    }
}

impl StaggerValidation {
    /// The default checks on `setup`'s line, pantograph, integration and processing.
    pub fn with_setup(setup: &StudySetup) -> Self {
        Self {
            setup: setup.clone(),
            ..Self::default()
        }
    }
}

/// One check beside the paper's value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrendCheck {
    /// The paper's figure or section.
    pub figure: String,
    /// What is measured.
    pub quantity: String,
    /// Speed of the run(s) (km/h).
    pub speed_kmh: f64,
    /// The measured value.
    pub value: f64,
    /// The paper's value, where it gives one.
    pub paper: Option<f64>,
    /// Lowest accepted value (`None`: unbounded).
    pub min: Option<f64>,
    /// Highest accepted value (`None`: unbounded).
    pub max: Option<f64>,
    /// Whether the value lies within `[min, max]` (NaN never does).
    pub pass: bool,
}

impl TrendCheck {
    pub(super) fn new(
        figure: &str,
        quantity: String,
        speed_kmh: f64,
        value: f64,
        paper: Option<f64>,
        min: f64,
        max: f64,
    ) -> Self {
        Self {
            figure: figure.into(),
            quantity,
            speed_kmh,
            value,
            paper,
            min: min.is_finite().then_some(min),
            max: max.is_finite().then_some(max),
            pass: value >= min && value <= max,
        }
    }
}

/// The measured series behind the parameter studies: the mean |extreme| (half of mean
/// max − mean min) of each strip against a parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrendSeries {
    /// The paper's figure.
    pub figure: String,
    /// The parameter and its unit.
    pub parameter: String,
    /// Its values.
    pub values: Vec<f64>,
    /// Mean |extreme| of the leading strip at each value.
    pub leading: Vec<f64>,
    /// Mean |extreme| of the trailing strip at each value.
    pub trailing: Vec<f64>,
}

/// The checks and the series behind them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaggerReport {
    /// Every check.
    pub checks: Vec<TrendCheck>,
    /// The parameter studies' series.
    pub series: Vec<TrendSeries>,
    /// Fig. 17's cases, when run.
    pub dispersion: Vec<DispersionCase>,
}

/// What one run's `Rt_stag` shows, per strip in [`STRIPS`](crate::STRIPS) order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TraceMeasures {
    /// Correlation of `Rt_stag` with the wire's lateral position.
    pub correlation: [f64; 2],
    /// Mean of the relative maxima at the arms registering right.
    pub mean_max: [f64; 2],
    /// Mean of the relative minima at the arms registering left.
    pub mean_min: [f64; 2],
    /// Mean of `Rt_stag` over the section.
    pub mean: [f64; 2],
    /// Steady arms inside the section.
    pub arms: usize,
    /// Arms the detection missed (leading strip).
    pub missed: usize,
    /// Detections matching no arm (leading strip).
    pub false_detections: usize,
}
