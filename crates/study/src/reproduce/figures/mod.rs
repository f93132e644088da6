//! The study's figures (paper Figs. 8, 11, 17, 18, 20, 21, 22, the permutation importance
//! and the per-arm deviation and AUC-PR ceiling) as [`Figure`] data, and the extra
//! simulations they need.

use std::path::Path;

use panhead_datasets::{
    dispersion, simulate, speed_sweep, DispersionCase, DispersionConfig, RunConfig,
    StaggerValidation,
};
use serde::{Deserialize, Serialize};

use super::plot::{self, Mark, Panel, Series};
use super::{read_json, write_json, Profile, Progress, SpeedOutcome};
use crate::error::StudyError;

mod models;
mod signal;
use models::{arm_figures, fig20, fig21, fig22, importance};
use signal::{fig08, fig11, fig17, fig18};

/// Fig. 8's run: windowed SAWP and `Rt_stag` along the line.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Fig08 {
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// Window centres (m).
    pub x: Vec<f64>,
    /// Leading strip's window SAWP, right and left sensor ((m/s²)²).
    pub sawp: [Vec<f64>; 2],
    /// `Rt_stag` of the leading and trailing strip.
    pub rt: [Vec<f64>; 2],
    /// The contact wire's lateral position (m).
    pub lateral: Vec<f64>,
}

/// Fig. 18's sweep: the mean relative maxima of `Rt_stag` (leading, trailing) per speed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Fig18 {
    /// `(speed km/h, [leading, trailing])`.
    pub points: Vec<(f64, [f64; 2])>,
}

/// The figures' own simulations.
pub struct Extra {
    /// Fig. 8.
    pub fig08: Fig08,
    /// Fig. 18.
    pub fig18: Fig18,
    /// Fig. 17: the dispersion study's cases.
    pub fig17: Vec<DispersionCase>,
}

/// Runs (or reads back from `cache/`) the simulations of Figs. 8 and 18.
pub fn simulations(
    dir: &Path,
    profile: &Profile,
    threads: usize,
    progress: &Progress,
) -> Result<Extra, StudyError> {
    let cache = dir.join("cache");
    std::fs::create_dir_all(&cache).map_err(|source| StudyError::Io {
        path: cache.clone(),
        source,
    })?;
    let p8 = cache.join("fig08.json");
    let fig08 = match read_json::<Fig08>(&p8)? {
        Some(f) => f,
        None => {
            progress.stage("figures: Fig. 8's run (0.2 m centred stagger, 300 km/h)");
            let mut run = RunConfig::default();
            run.setup = profile.setup.clone();
            let r = simulate(&run.setup, &run.draw()?, run.faulty_threshold, false)?;
            let w = &r.windows;
            let f = Fig08 {
                speed_kmh: run.speed_kmh,
                x: w.centre.clone(),
                sawp: [
                    w.strips[0].windows.sawp_right.clone(),
                    w.strips[0].windows.sawp_left.clone(),
                ],
                rt: [w.strips[0].rt.clone(), w.strips[1].rt.clone()],
                lateral: w.centre.iter().map(|&x| r.stagger.lateral_at(x)).collect(),
            };
            write_json(&p8, &f)?;
            f
        }
    };
    let p18 = cache.join("fig18.json");
    let fig18 = match read_json::<Fig18>(&p18)? {
        Some(f) => f,
        None => {
            let speeds = &profile.sweep_speeds_kmh;
            progress.stage(&format!(
                "figures: Fig. 18's sweep ({} speeds)",
                speeds.len()
            ));
            let config = StaggerValidation {
                sweep_speeds: speeds.clone(),
                ..StaggerValidation::with_setup(&profile.setup)
            };
            let m = speed_sweep(&config, threads, &|_, _| {})?;
            let f = Fig18 {
                points: speeds
                    .iter()
                    .zip(&m)
                    .map(|(&v, m)| (v, m.mean_max))
                    .collect(),
            };
            write_json(&p18, &f)?;
            f
        }
    };
    let p17 = cache.join("fig17.json");
    let fig17 = match read_json::<Vec<DispersionCase>>(&p17)? {
        Some(f) => f,
        None => {
            progress.stage(&format!(
                "figures: Fig. 17's dispersion ({} simulations)",
                profile.fig17_simulations()
            ));
            let config = DispersionConfig {
                speeds: profile.speeds_kmh.clone(),
                runs: profile.fig17_runs,
                seed: profile.seed,
                ..DispersionConfig::default()
            };
            let f = dispersion(&profile.setup, &config, threads, &|_, _| {})?;
            write_json(&p17, &f)?;
            f
        }
    };
    Ok(Extra {
        fig08,
        fig18,
        fig17,
    })
}

/// Draws every figure into `dir/figures`; returns `(caption, stem)` per figure.
pub fn draw_all(
    dir: &Path,
    profile: &Profile,
    outcomes: &[SpeedOutcome],
    extra: &Extra,
) -> Result<Vec<(String, String)>, StudyError> {
    let out = dir.join("figures");
    std::fs::create_dir_all(&out).map_err(|source| StudyError::Io {
        path: out.clone(),
        source,
    })?;
    let mut figures = vec![
        (
            "Fig. 8: windowed SAWP of the leading strip's sensors, Rt_stag of both strips and the wire's lateral position along the line (one run, 0.2 m centred stagger).".to_string(),
            fig08(&extra.fig08),
        ),
        (
            "Fig. 11: Rt_stag extremes (mean relative maxima and minima, leading strip) against St_amp, Scenario 1 runs.".to_string(),
            fig11(dir, profile)?,
        ),
        (
            "Fig. 17: Rt_stag of the leading strip under the installation's randomness (0.2 m centred stagger, constant speed): mean ± 2σ across the runs with the vertical randomness alone (masts, droppers, wear) and with the arms' lateral scatter added.".to_string(),
            fig17(&extra.fig17),
        ),
        (
            "Fig. 18: mean relative maximum of Rt_stag against speed (0.2 m centred stagger), beside the paper's values.".to_string(),
            fig18(&extra.fig18),
        ),
        (
            "Fig. 20: RMSE with CI95 per speed, Scenario 1 CV and Scenario 3, beside the paper's.".to_string(),
            fig20(outcomes),
        ),
        (
            "Fig. 21: PR curves of M_SA, Scenario 2 CV and Scenario 3, with their baselines.".to_string(),
            fig21(outcomes),
        ),
        (
            "Fig. 22: confusion matrices of M_SA on Scenario 3 at the F1- and F2-optimal thresholds of the Scenario 2 CV.".to_string(),
            fig22(outcomes),
        ),
    ];
    let [deviation, ceiling] = arm_figures(dir, profile, outcomes)?;
    figures.push((
        "M_y: each steady arm's estimated against true deviation from nominal, out of fold on the arms of Scenarios 1 and 2, beside Table 4's physics columns alone (at most 800 arms drawn per series).".to_string(),
        deviation,
    ));
    figures.push((
        "AUC-PR of M_SA (Scenario 2 CV) against M_y's error on the same arms, beside the AUC-PR an ideal classifier reaches reading each arm's deviation with that error (each speed's Scenario 2 arms, 20 draws per point) and the paper's mean.".to_string(),
        ceiling,
    ));
    for (k, model) in super::MODELS.iter().enumerate() {
        figures.push((
            format!("Permutation importance of M_{model} on Scenario 3 (ten most important features; {} shuffles each).", profile.importance_repeats),
            importance(outcomes, k, model),
        ));
    }
    let mut drawn = Vec::new();
    for (caption, figure) in figures {
        plot::write(&figure, &out)?;
        drawn.push((caption, figure.name));
    }
    Ok(drawn)
}

pub(super) fn xy(title: &str, x: &str, y: &str, series: Vec<Series>) -> Panel {
    Panel::Xy {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        series,
    }
}

pub(super) fn series(label: &str, points: Vec<(f64, f64)>, mark: Mark) -> Series {
    Series {
        label: label.into(),
        points,
        mark,
    }
}

pub(super) fn zip(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}

/// Every `k`-th point, `k` the smallest stride that leaves at most `max`.
pub(super) fn thin(points: Vec<(f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    let stride = points.len().div_ceil(max.max(1)).max(1);
    points.into_iter().step_by(stride).collect()
}
