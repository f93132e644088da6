//! The paper's trend figures as checks (`panhead validate stagger`): `Rt_stag` follows
//! the wire's lateral position at every speed (Fig. 8), its extremes grow with the stagger
//! amplitude (Fig. 11), lean to the near side for an offset centre (Figs. 10–11), grow
//! with the strip mass (Figs. 13, 15), barely change with the attachment stiffness
//! (Fig. 14) and fall slowly with speed (Fig. 18b); steady-arm detection finds every arm
//! (§5.1.3).
//!
//! Measures of one run, over the line's section ([`Line::section`]):
//! - the correlation of `Rt_stag` with the wire's lateral position at the window centres;
//! - the mean of the relative maxima (minima): at each steady arm that registers the wire
//!   to the right (left) of the stagger centre, the largest (smallest) `Rt_stag` within a
//!   quarter span, averaged over those arms;
//! - steady-arm detection on the leading strip's `Rt_stag` (prominence 0.15, width 10 m):
//!   a detection matches an arm within a quarter span whose registration side agrees with
//!   its kind (a peak for the right); unmatched arms are missed, unmatched detections false.

use panhead_features::{detect_steady_arms, fit_saturation, match_arms, DetectionConfig};
use panhead_ocl_model::{StaggerConfig, StaggerGeometry};
use panhead_pantograph::FlexibleConfig;
use serde::Serialize;

use crate::dispersion::{dispersion, DispersionCase, DispersionConfig, Randomness};
use crate::error::DatasetError;
use crate::line::Line;
use crate::process::{Processor, RunWindows, STRIPS};
use crate::runner::{run_cases, RunCase};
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
    fn new(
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

/// What one run's `Rt_stag` shows, per strip in [`STRIPS`] order.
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

/// Pearson's correlation of two equally long series.
pub fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// Measures a processed run on `line` with nominal stagger `config` and actual geometry
/// `stagger`.
pub fn measure(
    windows: &RunWindows,
    line: &Line,
    config: &StaggerConfig,
    stagger: &StaggerGeometry,
    detection: &DetectionConfig,
) -> Result<TraceMeasures, DatasetError> {
    let quarter = line.span() / 4.0;
    let (from, to) = (windows.centre[0], windows.centre[windows.centre.len() - 1]);
    // Steady arms inside the section and their side: +1 registers right of the centre.
    let arms: Vec<(f64, f64)> = stagger
        .supports()
        .iter()
        .zip(stagger.nominal())
        .skip(1)
        .take(stagger.supports().len() - 2)
        .filter(|(x, _)| **x > from && **x < to)
        .map(|(&x, &y)| (x, (y - config.centre).signum()))
        .collect();
    let lateral: Vec<f64> = windows
        .centre
        .iter()
        .map(|&x| stagger.lateral_at(x))
        .collect();
    let mut m = TraceMeasures {
        correlation: [0.0; 2],
        mean_max: [0.0; 2],
        mean_min: [0.0; 2],
        mean: [0.0; 2],
        arms: arms.len(),
        missed: 0,
        false_detections: 0,
    };
    for (s, strip) in windows.strips.iter().enumerate() {
        let rt = &strip.rt;
        m.correlation[s] = correlation(rt, &lateral);
        m.mean[s] = rt.iter().sum::<f64>() / rt.len() as f64;
        let (mut maxima, mut minima) = (Vec::new(), Vec::new());
        for &(x, side) in &arms {
            let near = windows
                .centre
                .iter()
                .zip(rt)
                .filter(|(c, _)| (*c - x).abs() <= quarter)
                .map(|(_, v)| *v);
            if side > 0.0 {
                maxima.push(near.fold(f64::NEG_INFINITY, f64::max));
            } else if side < 0.0 {
                minima.push(near.fold(f64::INFINITY, f64::min));
            }
        }
        let avg = |v: &[f64]| {
            if v.is_empty() {
                f64::NAN
            } else {
                v.iter().sum::<f64>() / v.len() as f64
            }
        };
        m.mean_max[s] = avg(&maxima);
        m.mean_min[s] = avg(&minima);
    }
    let found = detect_steady_arms(&windows.strips[0].rt, windows.centre[0], detection)?;
    // The arm on the side the detection's kind shows (the nearest: at most one lies
    // within a quarter span).
    let (arms_x, sides): (Vec<f64>, Vec<f64>) = arms.iter().copied().unzip();
    let hits = match_arms(&found, &arms_x, Some(&sides), quarter);
    m.false_detections = hits.iter().filter(|h| h.is_none()).count();
    m.missed = arms.len() - hits.iter().flatten().count();
    Ok(m)
}

/// Least-squares line through `(x, y)`: its coefficient of determination R².
fn linear_r2(x: &[f64], y: &[f64]) -> f64 {
    correlation(x, y).powi(2)
}

/// Runs `cases` (each with its nominal stagger) on `line` and measures their traces.
fn run_measured(
    config: &StaggerValidation,
    line: &Line,
    cases: &[(RunCase, StaggerConfig)],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<TraceMeasures>, DatasetError> {
    let runs: Vec<RunCase> = cases.iter().map(|(c, _)| c.clone()).collect();
    let detection = DetectionConfig {
        spacing: config.setup.processing.window.hop(),
        ..DetectionConfig::default()
    };
    let section = line.section();
    let consume = |i: usize, out| {
        let mut processor = Processor::new(config.setup.processing)?;
        let w = processor.process(&out, 0, section)?;
        measure(&w, line, &cases[i].1, &runs[i].stagger, &detection)
    };
    run_cases(
        line,
        config.setup.integration,
        &runs,
        threads,
        &consume,
        progress,
    )
}

/// Fig. 18's sweep alone: the measures of a centred 0.2 m stagger at each of `config`'s
/// `sweep_speeds`, in order (no randomness; what `validate stagger` checks Fig. 18b on).
pub fn speed_sweep(
    config: &StaggerValidation,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<TraceMeasures>, DatasetError> {
    check_speeds("sweep_speeds", &config.sweep_speeds)?;
    let line = Line::new(&config.setup.line)?;
    let st = StaggerConfig {
        amplitude: 0.2,
        centre: 0.0,
        first_right: true,
    };
    let stagger = StaggerGeometry::new(&st, line.supports(), &[], &[])?;
    let cases: Vec<(RunCase, StaggerConfig)> = config
        .sweep_speeds
        .iter()
        .map(|&speed_kmh| {
            (
                RunCase {
                    speed_kmh,
                    pantograph: config.setup.pantograph.clone(),
                    stagger: stagger.clone(),
                    wear: None,
                },
                st.clone(),
            )
        })
        .collect();
    run_measured(config, &line, &cases, threads, progress)
}

fn check_speeds(field: &str, speeds: &[f64]) -> Result<(), DatasetError> {
    for &v in speeds {
        if !(v > 0.0 && v.is_finite()) {
            return Err(DatasetError::InvalidParameter {
                field: field.into(),
                value: v,
                allowed: "finite and > 0 km/h".into(),
            });
        }
    }
    Ok(())
}

/// Runs every case of `config` on `threads` threads and returns the checks.
pub fn validate_stagger(
    config: &StaggerValidation,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<StaggerReport, DatasetError> {
    check_speeds("sweep_speeds", &config.sweep_speeds)?;
    check_speeds("trace_speed", &[config.trace_speed])?;
    check_speeds("study_speed", &[config.study_speed])?;
    if let Some(d) = &config.dispersion {
        d.validate()?;
    }
    let line = Line::new(&config.setup.line)?;
    let nominal = |amplitude: f64, centre: f64| StaggerConfig {
        amplitude,
        centre,
        first_right: true,
    };
    let geometry = |c: &StaggerConfig| StaggerGeometry::new(c, line.supports(), &[], &[]);
    let mut cases: Vec<(RunCase, StaggerConfig)> = Vec::new();
    let case = |speed_kmh: f64,
                pantograph: FlexibleConfig,
                st: StaggerConfig|
     -> Result<(RunCase, StaggerConfig), DatasetError> {
        Ok((
            RunCase {
                speed_kmh,
                pantograph,
                stagger: geometry(&st)?,
                wear: None,
            },
            st,
        ))
    };
    let p0 = &config.setup.pantograph;
    let (vt, v) = (config.trace_speed, config.study_speed);
    for &speed in &config.sweep_speeds {
        cases.push(case(speed, p0.clone(), nominal(0.2, 0.0))?);
    }
    let amp0 = cases.len();
    for &a in &config.amplitudes {
        cases.push(case(vt, p0.clone(), nominal(a, 0.0))?);
    }
    let offset = cases.len();
    cases.push(case(vt, p0.clone(), nominal(0.2, -0.1))?);
    let mass0 = cases.len();
    for &h in &config.graphite_heights {
        let mut p = p0.clone();
        p.strip.graphite.height = h;
        cases.push(case(v, p, nominal(0.2, 0.0))?);
    }
    let stiff0 = cases.len();
    for &k in &config.attachment_stiffnesses {
        let mut p = p0.clone();
        p.lumped.k3 = 4.0 * k;
        cases.push(case(v, p, nominal(0.2, 0.0))?);
    }
    let extra = config
        .dispersion
        .as_ref()
        .map_or(0, |d| d.runs * d.speeds.len() * Randomness::ALL.len());
    let total = cases.len() + extra;
    let m = run_measured(config, &line, &cases, threads, &|done, _| {
        progress(done, total)
    })?;
    let mut checks = Vec::new();

    // Fig. 8: Rt_stag follows the lateral position at every speed, both strips.
    for (k, &speed) in config.sweep_speeds.iter().enumerate() {
        for (s, strip) in STRIPS.iter().enumerate() {
            checks.push(TrendCheck::new(
                "8",
                format!("correlation of Rt_stag ({strip}) with the lateral position"),
                speed,
                m[k].correlation[s],
                None,
                0.9,
                1.0,
            ));
        }
    }
    // §5.1.3: every steady arm found, no false one, at every speed (0.2 m stagger).
    for (k, &speed) in config.sweep_speeds.iter().enumerate() {
        let errors = (m[k].missed + m[k].false_detections) as f64;
        checks.push(TrendCheck::new(
            "5.1.3",
            format!("steady arms missed or falsely detected (of {})", m[k].arms),
            speed,
            errors,
            Some(0.0),
            0.0,
            0.0,
        ));
    }
    // Fig. 18b: the mean maximum of the leading strip falls from about 1.05 (40 km/h) to
    // about 0.8 (300 km/h); 15 % either way.
    for (speed, paper) in [(40.0, 1.05), (300.0, 0.8)] {
        if let Some(k) = config.sweep_speeds.iter().position(|&s| s == speed) {
            checks.push(TrendCheck::new(
                "18b",
                "mean of the relative maxima of Rt_stag (leading)".into(),
                speed,
                m[k].mean_max[0],
                Some(paper),
                0.85 * paper,
                1.15 * paper,
            ));
        }
    }
    // Fig. 11: extremes grow near-linearly with St_amp, |max| ≈ |min|, and stay above 0.15
    // from 5 cm on.
    let amps = &config.amplitudes;
    for (s, strip) in STRIPS.iter().enumerate() {
        let maxima: Vec<f64> = (0..amps.len()).map(|j| m[amp0 + j].mean_max[s]).collect();
        let minima: Vec<f64> = (0..amps.len()).map(|j| -m[amp0 + j].mean_min[s]).collect();
        checks.push(TrendCheck::new(
            "11",
            format!("R² of a line through the mean maxima against St_amp ({strip})"),
            vt,
            linear_r2(amps, &maxima),
            None,
            0.95,
            1.0,
        ));
        checks.push(TrendCheck::new(
            "11",
            format!("R² of a line through the mean |minima| against St_amp ({strip})"),
            vt,
            linear_r2(amps, &minima),
            None,
            0.95,
            1.0,
        ));
        let ratio = maxima
            .iter()
            .zip(&minima)
            .filter(|(a, _)| **a > 0.0)
            .map(|(a, b)| (a / b).max(b / a))
            .fold(1.0, f64::max);
        checks.push(TrendCheck::new(
            "11",
            format!("largest ratio of mean max to mean |min| over St_amp ({strip})"),
            vt,
            ratio,
            Some(1.0),
            1.0,
            1.25,
        ));
        let smallest = maxima
            .iter()
            .chain(&minima)
            .zip(amps.iter().chain(amps))
            .filter(|(_, a)| **a >= 0.05)
            .map(|(e, _)| *e)
            .fold(f64::INFINITY, f64::min);
        checks.push(TrendCheck::new(
            "11",
            format!("smallest |extreme| for St_amp ≥ 0.05 m ({strip})"),
            vt,
            smallest,
            Some(0.15),
            0.15,
            f64::INFINITY,
        ));
    }
    // Figs. 10–11, St_ct = −0.1 m: the wire runs mostly left, so Rt_stag's mean is
    // negative and the near (left) side's extremes are the stronger.
    for (s, strip) in STRIPS.iter().enumerate() {
        let o = &m[offset];
        checks.push(TrendCheck::new(
            "10",
            format!("mean of Rt_stag, St_ct = −0.1 m ({strip})"),
            vt,
            o.mean[s],
            None,
            f64::NEG_INFINITY,
            0.0,
        ));
        checks.push(TrendCheck::new(
            "11",
            format!("mean |min| over mean max, St_ct = −0.1 m ({strip})"),
            vt,
            -o.mean_min[s] / o.mean_max[s],
            None,
            1.0,
            f64::INFINITY,
        ));
    }
    // Half of mean max − mean min of strip `s` over `count` runs from `first`.
    let extremes = |first: usize, count: usize, s: usize| -> Vec<f64> {
        (0..count)
            .map(|j| 0.5 * (m[first + j].mean_max[s] - m[first + j].mean_min[s]))
            .collect()
    };
    // Table 4's reading of Rt_stag: the node y₀ of an artanh law through these extremes
    // is the setup's, within 10 %.
    if let Some(y0) = config.setup.deviation_saturation_m {
        for (s, strip) in STRIPS.iter().enumerate() {
            let points: Vec<(f64, f64)> = amps
                .iter()
                .copied()
                .zip(extremes(amp0, amps.len(), s))
                .collect();
            let fitted = fit_saturation(&points).map_or(f64::NAN, |(_, y)| y);
            checks.push(TrendCheck::new(
                "11",
                format!("y₀ of an artanh law through the mean |extremes| ({strip}), m"),
                vt,
                fitted,
                None,
                0.9 * y0[s],
                1.1 * y0[s],
            ));
        }
    }
    // Figs. 13 and 15: heavier strips (more graphite), larger extremes, monotonically.
    for (s, strip) in STRIPS.iter().enumerate() {
        let ext = extremes(mass0, config.graphite_heights.len(), s);
        let step = ext
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        checks.push(TrendCheck::new(
            "13/15",
            format!("smallest growth of the mean |extreme| per graphite step ({strip})"),
            v,
            step,
            None,
            0.0,
            f64::INFINITY,
        ));
    }
    // Fig. 14: attachment stiffness changes the leading strip's extremes little.
    let series = |figure: &str, parameter: &str, values: &[f64], first: usize| TrendSeries {
        figure: figure.into(),
        parameter: parameter.into(),
        values: values.to_vec(),
        leading: extremes(first, values.len(), 0),
        trailing: extremes(first, values.len(), 1),
    };
    let ext = extremes(stiff0, config.attachment_stiffnesses.len(), 0);
    let hi = ext.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = ext.iter().copied().fold(f64::INFINITY, f64::min);
    checks.push(TrendCheck::new(
        "14",
        "relative spread of the mean |extreme| over the stiffness range (leading)".into(),
        v,
        (hi - lo) / (0.5 * (hi + lo)),
        None,
        0.0,
        0.15,
    ));
    let series = vec![
        series("11", "St_amp (m)", &config.amplitudes, amp0),
        series(
            "13/15",
            "graphite height (m)",
            &config.graphite_heights,
            mass0,
        ),
        series(
            "14",
            "attachment stiffness (N/m)",
            &config.attachment_stiffnesses,
            stiff0,
        ),
    ];
    let dispersion = match &config.dispersion {
        Some(d) => {
            let first = cases.len();
            let found = dispersion(&config.setup, d, threads, &|done, _| {
                progress(first + done, total)
            })?;
            checks.extend(dispersion_checks(&found));
            found
        }
        None => Vec::new(),
    };
    Ok(StaggerReport {
        checks,
        series,
        dispersion,
    })
}

/// Fig. 17's checks on the leading strip's dispersion at the arms: the lateral scatter
/// adds at least 30 % at every speed ("significantly increases the overall dispersion"),
/// dominates at 100 km/h, and the total does not grow with speed ("slightly lower
/// scattering as the vehicle speed increases"); and the vertical randomness alone, at the
/// highest speed, scatters no more than the lateral scatter does there and no more than
/// 1.5 times its own figure at the lowest speed (`Rt_stag` must not turn into a map of
/// the droppers at speed).
fn dispersion_checks(cases: &[DispersionCase]) -> Vec<TrendCheck> {
    let at = |r: Randomness, v: f64| {
        cases
            .iter()
            .find(|c| c.randomness == r && c.speed_kmh == v)
            .map(|c| c.arm_std[0])
    };
    let mut speeds: Vec<f64> = cases.iter().map(|c| c.speed_kmh).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let mut checks = Vec::new();
    let check = |quantity: &str, v: f64, value: Option<f64>, min: f64, max: f64| {
        value.map(|value| TrendCheck::new("17", quantity.into(), v, value, None, min, max))
    };
    let ratio = |a: Option<f64>, b: Option<f64>| Some(a? / b?);
    use Randomness::{Both, Lateral, Vertical};
    for &v in &speeds {
        checks.extend(check(
            "Rt_stag std at the arms (leading): with the lateral scatter over without",
            v,
            ratio(at(Both, v), at(Vertical, v)),
            1.3,
            f64::INFINITY,
        ));
    }
    if let (Some(&lo), Some(&hi)) = (speeds.first(), speeds.last()) {
        checks.extend(check(
            "Rt_stag std at the arms (leading): lateral scatter alone over vertical alone",
            lo,
            ratio(at(Lateral, lo), at(Vertical, lo)),
            1.0,
            f64::INFINITY,
        ));
        if hi > lo {
            checks.extend(check(
                &format!("Rt_stag std at the arms (leading), both: {hi} over {lo} km/h"),
                hi,
                ratio(at(Both, hi), at(Both, lo)),
                0.0,
                1.0,
            ));
            checks.extend(check(
                "Rt_stag std at the arms (leading): vertical alone over lateral alone",
                hi,
                ratio(at(Vertical, hi), at(Lateral, hi)),
                0.0,
                1.0,
            ));
            checks.extend(check(
                &format!("Rt_stag std at the arms (leading), vertical alone: {hi} over {lo} km/h"),
                hi,
                ratio(at(Vertical, hi), at(Vertical, lo)),
                0.0,
                1.5,
            ));
        }
    }
    checks
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_speed_is_refused_by_name_before_any_run() {
        for (field, edit) in [
            (
                "sweep_speeds",
                (|c: &mut StaggerValidation| c.sweep_speeds[0] = -1.0) as fn(&mut _),
            ),
            ("trace_speed", |c| c.trace_speed = f64::NAN),
            ("study_speed", |c| c.study_speed = 0.0),
        ] {
            let mut config = StaggerValidation::default();
            edit(&mut config);
            match validate_stagger(&config, 1, &|_, _| {}) {
                Err(DatasetError::InvalidParameter { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: expected a refusal, got {other:?}"),
            }
        }
    }

    fn case(randomness: Randomness, speed_kmh: f64, std: f64) -> DispersionCase {
        DispersionCase {
            randomness,
            speed_kmh,
            runs: 2,
            x_m: vec![0.0],
            mean: vec![0.0],
            std: vec![std],
            arm_std: [std, std],
        }
    }

    #[test]
    fn fig17_checks_read_the_paper_s_statements() {
        use Randomness::{Both, Lateral, Vertical};
        // Passing: lateral dominant at 100, total falls with speed, vertical grows 1.4x.
        let good = [
            case(Vertical, 100.0, 0.03),
            case(Lateral, 100.0, 0.10),
            case(Both, 100.0, 0.11),
            case(Vertical, 300.0, 0.042),
            case(Lateral, 300.0, 0.08),
            case(Both, 300.0, 0.10),
        ];
        let checks = dispersion_checks(&good);
        assert_eq!(checks.len(), 6);
        assert!(
            checks.iter().all(|c| c.pass && c.figure == "17"),
            "{checks:?}"
        );
        let value = |cs: &[TrendCheck], q: &str| {
            cs.iter().find(|c| c.quantity.contains(q)).unwrap().clone()
        };
        assert!((value(&checks, "over vertical alone").value - 0.10 / 0.03).abs() < 1e-12);
        // The model with the paper's 5–50 Hz band (issue #34): each statement fails where
        // it should.
        let bad = [
            case(Vertical, 100.0, 0.031),
            case(Lateral, 100.0, 0.112),
            case(Both, 100.0, 0.111),
            case(Vertical, 300.0, 0.114),
            case(Lateral, 300.0, 0.076),
            case(Both, 300.0, 0.141),
        ];
        let checks = dispersion_checks(&bad);
        let failed: Vec<(&str, f64)> = checks
            .iter()
            .filter(|c| !c.pass)
            .map(|c| (c.quantity.as_str(), c.speed_kmh))
            .collect();
        assert_eq!(failed.len(), 4, "{failed:?}");
        assert!(value(&checks, "both: 300 over 100").value > 1.0);
        assert!(!value(&checks, "vertical alone over lateral").pass);
        assert!(!value(&checks, "vertical alone: 300 over 100").pass);
        let raise_300 = checks
            .iter()
            .find(|c| c.quantity.contains("with the lateral scatter") && c.speed_kmh == 300.0)
            .unwrap();
        assert!(!raise_300.pass && (raise_300.value - 0.141 / 0.114).abs() < 1e-12);
    }

    #[test]
    fn a_bad_dispersion_study_is_refused_before_any_run() {
        let mut config = StaggerValidation::default();
        config.dispersion.as_mut().unwrap().speeds = vec![100.0, f64::INFINITY];
        match validate_stagger(&config, 1, &|_, _| {}) {
            Err(DatasetError::InvalidParameter { field, .. }) => {
                assert_eq!(field, "dispersion.speeds")
            }
            other => panic!("expected a refusal, got {other:?}"),
        }
    }
}
