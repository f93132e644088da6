//! Measures of one run (the correlation, the relative extrema, detection) and the speed sweep.

use panhead_features::{detect_steady_arms, match_arms, DetectionConfig};
use panhead_ocl_model::{StaggerConfig, StaggerGeometry};

use super::checks::{StaggerValidation, TraceMeasures};
use crate::error::DatasetError;
use crate::line::Line;
use crate::process::{Processor, RunWindows};
use crate::runner::{run_cases, RunCase};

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
pub(super) fn linear_r2(x: &[f64], y: &[f64]) -> f64 {
    correlation(x, y).powi(2)
}

/// Runs `cases` (each with its nominal stagger) on `line` and measures their traces.
pub(super) fn run_measured(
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

pub(super) fn check_speeds(field: &str, speeds: &[f64]) -> Result<(), DatasetError> {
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
