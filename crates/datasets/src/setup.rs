//! The study's fixed part: the line, the pantograph, the integration, the processing and
//! the detection thresholds that every simulation of a study shares ([`StudySetup`]).

use panhead_features::DetectionConfig;
use panhead_interaction_solver::IntegrationParameters;
use panhead_ocl_model::LineCounts;
use panhead_pantograph::FlexibleConfig;
use serde::{Deserialize, Serialize};

use crate::error::{check, DatasetError};
use crate::line::{Line, LineConfig};
use crate::process::{table3_names, Processing, RunWindows};

/// Everything fixed across the simulations of a study: the line, the pantograph, the
/// integration and the signal processing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[non_exhaustive]
pub struct StudySetup {
    /// The line (paper: 14 spans).
    pub line: LineConfig,
    /// The pantograph (the paper's flexible-strip model).
    pub pantograph: FlexibleConfig,
    /// Time integration and contact.
    pub integration: IntegrationParameters,
    /// SAWP band and windows.
    pub processing: Processing,
    /// Prominence of the relative extrema of Table 3's features 7–8; paper 0.2.
    pub extremum_prominence: f64,
    /// Steady-arm detection: minimum prominence; paper 0.15.
    pub detection_prominence: f64,
    /// Steady-arm detection: minimum width at half prominence (m); paper 10.
    pub detection_width: f64,
    /// Table 4's reading of `Rt_stag` as a lateral position: the node `y₀` of each strip
    /// (leading, trailing; m) in `rt = g·artanh(y/y₀)`, or `None` for the straight line
    /// `rt = g·y` ([`panhead_features::table4_deviation`]). Default
    /// [`DEFAULT_SATURATION`]; files written before it existed (manifests, profiles) read
    /// as `None` ([`StudySetup::legacy_json`]).
    pub deviation_saturation_m: Option<[f64; 2]>,
    /// Steady-arm detection keeps at most one arm per span of the line, on a comb fitted
    /// to the run ([`panhead_features::one_per_span`]); `false`: every extremum that
    /// passes the thresholds (the paper's rule). Default `true`; files written before it
    /// existed read as `false` ([`StudySetup::legacy_json`]).
    pub detection_one_per_span: bool,
    /// Table 4's reading of `Rt_stag` fits each run's constant offset beside its gain
    /// (`rt = g·f(y) + c`, [`panhead_features::table4_deviation_calibrated`]): what a
    /// right/left gain error of a strip's sensors does to `Rt_stag`. Default `false` (the
    /// reading through the origin, today's rows); left out of files when `false`.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub deviation_offset: bool,
    /// Table 4's reading of `Rt_stag` from one calibration instead of each run's gain:
    /// rows `[speed_kmh, y₀ leading, g leading, y₀ trailing, g trailing]` (km/h, m, –),
    /// speeds increasing, read as `y = y₀·tanh(rt/g)` with `y₀` and `g` interpolated
    /// linearly in the run's (or section's) speed and held at the ends
    /// ([`panhead_features::table4_deviation_fixed`]). Fitted on nominal-line runs
    /// (`scripts/analysis/noise_budget.py fixed`); it replaces `deviation_saturation_m`'s
    /// per-run gain and `deviation_offset`. Default `None` (today's rows); left out of
    /// files when `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deviation_calibration: Option<Vec<[f64; 5]>>,
    /// Steady-arm detection's comb of one arm per span placed from the run's own heave
    /// instead of fitted to the `Rt_stag` extrema: rows `[speed_kmh, lag_m]`, speeds
    /// increasing, the distance by which the span-period component of the leading strip's
    /// heave acceleration peaks after a support (interpolated linearly in the run's speed,
    /// held at the ends; [`crate::supports`]). Used with `detection_one_per_span`. Default
    /// [`DEFAULT_HEAVE_LAG`]; an empty list, or files written before it
    /// existed (manifests, profiles; [`StudySetup::legacy_json`]), fit the comb to the
    /// extrema.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detection_heave_lag: Option<Vec<[f64; 2]>>,
    /// How much of the wire a gain reference's offset reads, for the strip-mass estimate:
    /// rows `[speed_kmh, ρ leading, ρ trailing]`, speeds increasing, interpolated linearly
    /// in the run's (or section's) speed and held at the ends. The reference band sees the
    /// wire a little (offset `c = G + k·centre` for sensors' gain offset `G`, while the
    /// calibrated run-mean `Rt_stag` is `m = (s − k)·centre`), so `G = c − ρ·m` with
    /// `ρ = k/(s − k)` ([`StudySetup::sensor_gain_offsets`]). Used only with
    /// `processing.gain_reference`; an empty list reads `G = c`. Default
    /// [`DEFAULT_WIRE_SHARE`]; left out of files at its default.
    #[serde(skip_serializing_if = "is_default_wire_share")]
    pub gain_wire_share: Vec<[f64; 3]>,
    /// Table 3 gains a 37th column, `strip_mass`: the run's strip-mass factor (the mean
    /// of its two strips') estimated from its own recorded accelerations
    /// ([`crate::strip_mass::recorded_strip_mass`]), so that the stagger models can read
    /// how heavy or worn strips scale `Rt_stag`. `infer` gives every section the
    /// recording's estimate. Default `false` (the paper's 36 columns); left out of files
    /// when `false`.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub table3_strip_mass: bool,
    /// Table 3 read as at the nominal strip mass: rows `[speed_kmh, p₁, …, p₂₀]`, speeds
    /// increasing, `p` the exponent of `|feature| ∝ μ^p` of each of the 20 columns
    /// [`mass_scaled_columns`] (each strip's SAWP and `Rt_stag` columns) against the
    /// strip-mass factor μ, fitted on nominal-line runs with scattered strip mass
    /// (`python3 scripts/analysis/mass_exponent.py exponents`, `docs/robustness.md`). Each
    /// of those columns is multiplied by `μ̂^−p`, μ̂ the run's (or the recording's)
    /// strip-mass estimate, the one `table3_strip_mass` reports, with `p` interpolated
    /// linearly in the run's (or section's) speed and held at the ends
    /// ([`StudySetup::scale_table3_by_mass`]). Default `None` (Table 3 as measured); left
    /// out of files when `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table3_mass_exponents: Option<Vec<[f64; 21]>>,
}

/// The Table 3 columns that `table3_mass_exponents` scales, in its rows' order: each
/// strip's SAWP and `Rt_stag` columns (the levels a strip's mass sets), not its PSD
/// peaks.
pub fn mass_scaled_columns() -> Vec<String> {
    table3_names()
        .into_iter()
        .filter(|n| is_mass_scaled(n))
        .collect()
}

fn is_mass_scaled(column: &str) -> bool {
    column.contains("_sawp_") || column.contains("_rt_")
}

/// The default `gain_wire_share`: `ρ = k/(s − k)` of each strip from the slopes per metre
/// of centre of Table 3's `rt_mean` in the gain reference's default band (`k`) and in the
/// default SAWP band (`s`), fitted across Scenario 1's runs on the default line and
/// pantograph (`python3 scripts/analysis/gain_reference.py SPEED 16 ref`, seed 3;
/// `docs/robustness.md`). A property of the line and pantograph, not of any dataset.
pub const DEFAULT_WIRE_SHARE: [[f64; 3]; 3] = [
    [100.0, -0.0582, -0.0694],
    [200.0, -0.0556, -0.0578],
    [300.0, -0.1438, -0.1190],
];

fn is_default_wire_share(rows: &[[f64; 3]]) -> bool {
    rows == DEFAULT_WIRE_SHARE
}

/// The largest |p| `table3_mass_exponents` takes: the measured ones lie within ±1.5.
const MAX_MASS_EXPONENT: f64 = 3.0;

/// The default `deviation_saturation_m`: `y₀` of `rt = g·artanh(y/y₀)` fitted (least
/// squares, `g` free) to the mean extremes of `Rt_stag` against `St_amp` 0.05–0.30 m on
/// the nominal line at 300 km/h (Fig. 11's runs of `panhead validate stagger`, default
/// band): 0.460 m for the leading strip, 0.386 m for the trailing one
/// (`docs/lateral-signal.md`). A property of the line and pantograph, not of any dataset.
pub const DEFAULT_SATURATION: [f64; 2] = [0.460, 0.386];

/// The default `detection_heave_lag`: rows `[speed_kmh, lag_m]`, the distance (m) by which
/// the span-period component of the leading strip's heave acceleration peaks after a
/// support, on the default line and pantograph with no randomness (a centred 0.2 m
/// zig-zag; [`crate::supports::fit_heave_lag`] at these speeds, `cargo run --release -p
/// panhead-datasets --example heave_lag`). The step between 150 and 160 km/h is the
/// pantograph frame's resonance with the span's passing frequency (0.76–0.81 Hz). A
/// property of the line and pantograph, not of any dataset.
pub const DEFAULT_HEAVE_LAG: [[f64; 2]; 14] = [
    [50.0, 27.96],
    [80.0, 28.15],
    [100.0, 28.56],
    [120.0, 28.07],
    [140.0, 28.38],
    [150.0, 27.19],
    [160.0, 21.38],
    [170.0, 22.88],
    [180.0, 24.61],
    [200.0, 24.99],
    [230.0, 22.80],
    [260.0, 24.21],
    [300.0, 23.82],
    [350.0, 24.56],
];

impl Default for StudySetup {
    fn default() -> Self {
        Self {
            line: LineConfig::default(),
            pantograph: FlexibleConfig::default(),
            integration: IntegrationParameters::default(),
            processing: Processing::default(),
            extremum_prominence: 0.2,
            detection_prominence: 0.15,
            detection_width: 10.0,
            deviation_saturation_m: Some(DEFAULT_SATURATION),
            detection_one_per_span: true,
            deviation_offset: false,
            deviation_calibration: None,
            detection_heave_lag: Some(DEFAULT_HEAVE_LAG.to_vec()),
            gain_wire_share: DEFAULT_WIRE_SHARE.to_vec(),
            table3_strip_mass: false,
            table3_mass_exponents: None,
        }
    }
}

impl StudySetup {
    /// The counts of the line the draws need.
    pub fn counts(&self) -> Result<LineCounts, DatasetError> {
        let line = Line::new(&self.line)?;
        Ok(LineCounts {
            steady_arms: line.steady_arms().len(),
            droppers: line.catenary().droppers().len(),
            length: line.supports()[line.supports().len() - 1],
        })
    }

    /// Reads a setup written as JSON before `deviation_saturation_m`,
    /// `detection_one_per_span` or `detection_heave_lag` existed as what it was made with:
    /// a missing key of the object `setup` is set to `null` (the straight-line reading; the
    /// comb fitted to the extrema) or `false` (every extremum). Readers of stored manifests
    /// and profiles call this first; files a user writes (TOML) take the current defaults
    /// instead.
    pub fn legacy_json(setup: &mut serde_json::Value) {
        if let Some(map) = setup.as_object_mut() {
            map.entry("deviation_saturation_m")
                .or_insert(serde_json::Value::Null);
            map.entry("detection_one_per_span")
                .or_insert(serde_json::Value::Bool(false));
            map.entry("detection_heave_lag")
                .or_insert(serde_json::Value::Null);
        }
    }

    /// Checks what can be checked without building the line.
    pub fn validate(&self) -> Result<(), DatasetError> {
        self.line.catenary.validate()?;
        self.integration.validate()?;
        self.processing.validate()?;
        panhead_features::check_saturation(self.deviation_saturation_m)?;
        if let Some(rows) = &self.deviation_calibration {
            if rows.is_empty() {
                return Err(DatasetError::InvalidParameter {
                    field: "setup.deviation_calibration".into(),
                    value: 0.0,
                    allowed: "at least one row [speed_kmh, y0, g, y0, g]".into(),
                });
            }
            check_speed_rows("setup.deviation_calibration", rows)?;
            for (i, r) in rows.iter().enumerate() {
                for (k, v) in ["y0_leading", "g_leading", "y0_trailing", "g_trailing"]
                    .iter()
                    .zip(&r[1..])
                {
                    let field = format!("setup.deviation_calibration[{i}].{k}");
                    check(&field, *v, *v > 0.0, "finite and > 0")?;
                }
            }
        }
        if let Some(rows) = &self.detection_heave_lag {
            check_speed_rows("setup.detection_heave_lag", rows)?;
            let span = self.line.catenary.geometry.span_length;
            for (i, r) in rows.iter().enumerate() {
                let field = format!("setup.detection_heave_lag[{i}].lag_m");
                let allowed = format!("from 0 to below the span, {span} m");
                check(&field, r[1], (0.0..span).contains(&r[1]), &allowed)?;
            }
        }
        check_speed_rows("setup.gain_wire_share", &self.gain_wire_share)?;
        for (i, r) in self.gain_wire_share.iter().enumerate() {
            for (k, v) in ["leading", "trailing"].iter().zip(&r[1..]) {
                let field = format!("setup.gain_wire_share[{i}].{k}");
                check(&field, *v, v.abs() < 1.0, "from -1 to 1, exclusive")?;
            }
        }
        if let Some(rows) = &self.table3_mass_exponents {
            let field = "setup.table3_mass_exponents";
            check(
                field,
                0.0,
                !rows.is_empty(),
                "at least one row [speed_kmh, 20 exponents]",
            )?;
            check_speed_rows(field, rows)?;
            let names = mass_scaled_columns();
            for (i, r) in rows.iter().enumerate() {
                for (name, v) in names.iter().zip(&r[1..]) {
                    let field = format!("{field}[{i}].{name}");
                    check(&field, *v, v.abs() <= MAX_MASS_EXPONENT, "from -3 to 3")?;
                }
            }
        }
        for (field, v) in [
            ("setup.extremum_prominence", self.extremum_prominence),
            ("setup.detection_prominence", self.detection_prominence),
            ("setup.detection_width", self.detection_width),
        ] {
            check(field, v, v >= 0.0, "finite and ≥ 0")?;
        }
        Ok(())
    }

    /// Each strip's sensor gain offset `G = 2·log10(g_r/g_l)` (leading first) in `windows`,
    /// processed at `speed_kmh`: the gain reference's offset less
    /// [`StudySetup::gain_wire_share`]'s share of the strip's calibrated run-mean
    /// `Rt_stag`; `None` without a gain reference.
    pub fn sensor_gain_offsets(&self, windows: &RunWindows, speed_kmh: f64) -> Option<[f64; 2]> {
        let c = windows.gain_offsets()?;
        let rho = at_speed(&self.gain_wire_share, speed_kmh).map_or([0.0; 2], |r| [r[1], r[2]]);
        Some([0, 1].map(|s| {
            let rt = &windows.strips[s].rt;
            c[s] - rho[s] * rt.iter().sum::<f64>() / rt.len().max(1) as f64
        }))
    }

    /// Whether Table 3 needs the run's strip-mass estimate: for its `strip_mass` column or
    /// for `table3_mass_exponents`.
    pub fn reads_strip_mass(&self) -> bool {
        self.table3_strip_mass || self.table3_mass_exponents.is_some()
    }

    /// Multiplies each of [`mass_scaled_columns`] in `row` (Table 3's first 36 values) by
    /// `factor^−p`, `p` from `table3_mass_exponents` at `speed_kmh`; nothing without it.
    pub fn scale_table3_by_mass(
        &self,
        row: &mut [f64],
        factor: f64,
        speed_kmh: f64,
    ) -> Result<(), DatasetError> {
        let Some(p) = self
            .table3_mass_exponents
            .as_ref()
            .and_then(|rows| at_speed(rows, speed_kmh))
        else {
            return Ok(());
        };
        check(
            "strip-mass estimate",
            factor,
            factor > 0.0,
            "finite and > 0 to scale Table 3 (table3_mass_exponents)",
        )?;
        let scaled = table3_names().into_iter().enumerate();
        let scaled = scaled.filter(|(_, n)| is_mass_scaled(n)).map(|(i, _)| i);
        for (i, p) in scaled.zip(&p[1..]) {
            row[i] *= factor.powf(-p);
        }
        Ok(())
    }

    /// `deviation_calibration` at `speed_kmh`: `[[y₀, g] leading, [y₀, g] trailing]`,
    /// linear between rows and held beyond them; `None` when not set.
    pub fn deviation_fixed(&self, speed_kmh: f64) -> Option<[[f64; 2]; 2]> {
        let r = at_speed(self.deviation_calibration.as_ref()?, speed_kmh)?;
        Some([[r[1], r[2]], [r[3], r[4]]])
    }

    /// `detection_heave_lag` at `speed_kmh` (m), linear between rows and held beyond them;
    /// `None` when not set or empty.
    pub fn heave_lag(&self, speed_kmh: f64) -> Option<f64> {
        Some(at_speed(self.detection_heave_lag.as_ref()?, speed_kmh)?[1])
    }

    /// The steady-arm detection this setup asks for.
    pub fn detection(&self) -> DetectionConfig {
        DetectionConfig {
            min_prominence: self.detection_prominence,
            min_width: self.detection_width,
            spacing: self.processing.window.hop(),
            span: self
                .detection_one_per_span
                .then_some(self.line.catenary.geometry.span_length),
            teeth: None,
        }
    }

    /// The steady-arm detection for a run (or recording section) processed into `windows`
    /// at `speed_kmh`: [`StudySetup::detection`], with the comb's teeth placed from the
    /// leading strip's heave ([`RunWindows::heave_peak`]) less the lag at that speed
    /// when `detection_heave_lag` is set and the run has a span-period heave.
    pub fn detection_at(&self, windows: &RunWindows, speed_kmh: f64) -> DetectionConfig {
        let mut config = self.detection();
        if let (Some(span), Some(lag)) = (config.span, self.heave_lag(speed_kmh)) {
            config.teeth = windows
                .heave_peak(config.spacing, span)
                .map(|peak| peak - lag);
        }
        config
    }
}

/// Checks rows whose first column is a speed: finite, > 0 km/h, increasing.
fn check_speed_rows<const N: usize>(name: &str, rows: &[[f64; N]]) -> Result<(), DatasetError> {
    for (i, r) in rows.iter().enumerate() {
        let field = format!("{name}[{i}].speed_kmh");
        check(&field, r[0], r[0] > 0.0, "finite and > 0 km/h")?;
        if i > 0 {
            check(
                &field,
                r[0],
                r[0] > rows[i - 1][0],
                "above the row before (speeds increasing)",
            )?;
        }
    }
    Ok(())
}

/// The row of `rows` (speeds increasing in the first column) at `speed_kmh`: linear
/// between rows, held beyond them; `None` when empty or at a NaN speed.
fn at_speed<const N: usize>(rows: &[[f64; N]], speed_kmh: f64) -> Option<[f64; N]> {
    let (first, last) = (rows.first()?, rows.last()?);
    if speed_kmh.is_nan() {
        return None;
    }
    if speed_kmh <= first[0] {
        return Some(*first);
    }
    if speed_kmh >= last[0] {
        return Some(*last);
    }
    let k = rows.partition_point(|r| r[0] <= speed_kmh);
    let (a, b) = (&rows[k - 1], &rows[k]);
    let t = (speed_kmh - a[0]) / (b[0] - a[0]);
    Some(std::array::from_fn(|j| a[j] + t * (b[j] - a[j])))
}
