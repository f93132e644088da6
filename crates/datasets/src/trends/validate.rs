//! `validate_stagger`: every figure's runs, measured and checked.

use panhead_features::fit_saturation;
use panhead_ocl_model::{StaggerConfig, StaggerGeometry};
use panhead_pantograph::FlexibleConfig;

use super::checks::{StaggerReport, StaggerValidation, TrendCheck, TrendSeries};
use super::measure::{check_speeds, linear_r2, run_measured};
use crate::dispersion::{dispersion, DispersionCase, Randomness};
use crate::error::DatasetError;
use crate::line::Line;
use crate::process::STRIPS;
use crate::runner::RunCase;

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
pub(super) fn dispersion_checks(cases: &[DispersionCase]) -> Vec<TrendCheck> {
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
