//! The study's figures (paper Figs. 8, 11, 17, 18, 20, 21, 22, the permutation importance
//! and the per-arm deviation and AUC-PR ceiling) as [`Figure`] data, and the extra
//! simulations they need.

use std::path::Path;

use panhead_datasets::{
    dispersion, simulate, speed_sweep, DispersionCase, DispersionConfig, Randomness, RunConfig,
    StaggerValidation,
};
use serde::{Deserialize, Serialize};

use super::plot::{self, Figure, Mark, Panel, Series};
use super::report::PAPER;
use super::{arms, dataset_dir, read_json, speed_key, write_json, Profile, Progress, SpeedOutcome};
use crate::error::StudyError;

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

fn xy(title: &str, x: &str, y: &str, series: Vec<Series>) -> Panel {
    Panel::Xy {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        series,
    }
}

fn series(label: &str, points: Vec<(f64, f64)>, mark: Mark) -> Series {
    Series {
        label: label.into(),
        points,
        mark,
    }
}

fn zip(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}

fn fig08(f: &Fig08) -> Figure {
    Figure {
        name: "fig08".into(),
        grid: (3, 1),
        panel_size: (900, 300),
        panels: vec![
            xy(
                &format!("(a) SAWP, leading strip, {} km/h", f.speed_kmh),
                "x (m)",
                "SAWP ((m/s²)²)",
                vec![
                    series("right sensor", zip(&f.x, &f.sawp[0]), Mark::Line),
                    series("left sensor", zip(&f.x, &f.sawp[1]), Mark::Line),
                ],
            ),
            xy(
                "(b) Rt_stag",
                "x (m)",
                "Rt_stag",
                vec![
                    series("leading", zip(&f.x, &f.rt[0]), Mark::Line),
                    series("trailing", zip(&f.x, &f.rt[1]), Mark::Line),
                ],
            ),
            xy(
                "(c) contact wire lateral position",
                "x (m)",
                "y (m)",
                vec![series("", zip(&f.x, &f.lateral), Mark::Line)],
            ),
        ],
    }
}

fn fig11(dir: &Path, profile: &Profile) -> Result<Figure, StudyError> {
    let cols = [
        "st_amp".to_string(),
        "leading_rt_rel_max_mean".to_string(),
        "leading_rt_rel_min_mean".to_string(),
    ];
    let mut s = Vec::new();
    for &speed in &profile.speeds_kmh {
        let path = dataset_dir(dir, "sc1", speed).join("table3.csv");
        let t = panhead_ml::Features::from_csv_columns(&path, &cols)?;
        let rows: Vec<&[f64]> = (0..t.rows()).map(|i| t.row(i)).collect();
        let v = speed_key(speed);
        s.push(series(
            &format!("maxima, {v} km/h"),
            rows.iter().map(|r| (r[0], r[1])).collect(),
            Mark::Points,
        ));
        s.push(series(
            &format!("minima, {v} km/h"),
            rows.iter().map(|r| (r[0], r[2])).collect(),
            Mark::Points,
        ));
    }
    Ok(Figure {
        name: "fig11".into(),
        grid: (1, 1),
        panel_size: (800, 520),
        panels: vec![xy(
            "Rt_stag extremes against St_amp (Scenario 1)",
            "St_amp (m)",
            "mean relative extremum of Rt_stag",
            s,
        )],
    })
}

/// Every `k`-th point, `k` the smallest stride that leaves at most `max`.
fn thin(points: Vec<(f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    let stride = points.len().div_ceil(max.max(1)).max(1);
    points.into_iter().step_by(stride).collect()
}

/// The per-arm figures (issue #28, item 5): estimated against true deviation per speed,
/// and `M_SA`'s AUC-PR against `M_y`'s error beside the ceiling of an ideal classifier.
fn arm_figures(
    dir: &Path,
    profile: &Profile,
    outcomes: &[SpeedOutcome],
) -> Result<[Figure; 2], StudyError> {
    let mm = 1000.0;
    let span = profile.setup.line.catenary.geometry.span_length;
    let mut panels = Vec::new();
    for o in outcomes {
        let (sc1, sc2) = (
            dataset_dir(dir, "sc1", o.speed_kmh),
            dataset_dir(dir, "sc2", o.speed_kmh),
        );
        let rows = arms::arm_rows(&[&sc1, &sc2], span)?;
        let oof = &o.arm_lateral.cv.leader_oof;
        if oof.len() != rows.deviation.len() {
            return Err(StudyError::Usage(format!(
                "M_y at {} km/h holds {} out-of-fold predictions for {} arms: the datasets \
                 changed after its search (remove models/my_{}.*)",
                speed_key(o.speed_kmh),
                oof.len(),
                rows.deviation.len(),
                speed_key(o.speed_kmh)
            )));
        }
        let true_mm: Vec<f64> = rows.deviation.iter().map(|v| mm * v).collect();
        let est = |v: &[f64]| -> Vec<(f64, f64)> {
            thin(
                zip(&true_mm, &v.iter().map(|e| mm * e).collect::<Vec<_>>()),
                800,
            )
        };
        let (lo, hi) = true_mm
            .iter()
            .fold((0.0f64, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
        panels.push(xy(
            &format!("{} km/h", speed_key(o.speed_kmh)),
            "true deviation (mm)",
            "estimated deviation (mm)",
            vec![
                series(
                    &format!(
                        "Table 4 physics ({:.1} mm rms)",
                        mm * panhead_ml::rmse(&rows.deviation, &rows.physics)
                    ),
                    est(&rows.physics),
                    Mark::Points,
                ),
                series(
                    &format!(
                        "M_y out of fold ({:.1} mm rms)",
                        mm * panhead_ml::rmse(&rows.deviation, oof)
                    ),
                    est(oof),
                    Mark::Points,
                ),
                series("estimate = truth", vec![(lo, lo), (hi, hi)], Mark::Dashed),
            ],
        ));
    }
    let deviation = Figure {
        name: "arm_deviation".into(),
        grid: (1, outcomes.len().max(1)),
        panel_size: (480, 440),
        panels,
    };
    let paper = PAPER.sa.iter().map(|p| p.2).sum::<f64>() / PAPER.sa.len() as f64;
    let top = outcomes
        .iter()
        .flat_map(|o| o.ceiling.curve.last().map(|p| mm * p.0))
        .fold(0.0f64, f64::max);
    let mut series_list = vec![series(
        &format!("paper's M_SA, mean of the speeds ({paper:.3})"),
        vec![(0.0, paper), (top, paper)],
        Mark::Dashed,
    )];
    for o in outcomes {
        let v = speed_key(o.speed_kmh);
        let curve = o.ceiling.curve.iter().map(|&(e, a)| (mm * e, a)).collect();
        series_list.push(series(&format!("ceiling, {v} km/h"), curve, Mark::Line));
        if let Some(c) = &o.sa.cv.classification {
            series_list.push(series(
                &format!("M_SA, {v} km/h"),
                vec![(mm * o.ceiling.sc2_deviation_rmse_m, c.aucpr)],
                Mark::Points,
            ));
        }
    }
    let ceiling = Figure {
        name: "aucpr_ceiling".into(),
        grid: (1, 1),
        panel_size: (760, 500),
        panels: vec![xy(
            "AUC-PR against the per-arm error (Scenario 2)",
            "per-arm deviation error, rms (mm)",
            "AUC-PR",
            series_list,
        )],
    };
    Ok([deviation, ceiling])
}

fn fig17(cases: &[DispersionCase]) -> Figure {
    let band = |c: &DispersionCase, name: &str, sign: f64, mark: Mark| {
        series(
            &format!("{name} {} 2σ", if sign > 0.0 { "+" } else { "−" }),
            c.x_m
                .iter()
                .zip(c.mean.iter().zip(&c.std))
                .map(|(&x, (m, s))| (x, m + sign * 2.0 * s))
                .collect(),
            mark,
        )
    };
    let mut speeds: Vec<f64> = cases.iter().map(|c| c.speed_kmh).collect();
    speeds.dedup();
    let panels = speeds
        .iter()
        .map(|&v| {
            let find = |r: Randomness| cases.iter().find(|c| c.speed_kmh == v && c.randomness == r);
            let mut s = Vec::new();
            if let Some(c) = find(Randomness::Both) {
                s.push(series(
                    "mean, both",
                    c.x_m.iter().copied().zip(c.mean.iter().copied()).collect(),
                    Mark::Line,
                ));
                s.push(band(c, "both", 1.0, Mark::Line));
                s.push(band(c, "both", -1.0, Mark::Line));
            }
            if let Some(c) = find(Randomness::Vertical) {
                s.push(band(c, "vertical only", 1.0, Mark::Dashed));
                s.push(band(c, "vertical only", -1.0, Mark::Dashed));
            }
            let std = |r: Randomness| find(r).map_or(f64::NAN, |c| c.arm_std[0]);
            xy(
                &format!(
                    "{v} km/h: std at the arms {:.3} vertical, {:.3} lateral, {:.3} both",
                    std(Randomness::Vertical),
                    std(Randomness::Lateral),
                    std(Randomness::Both)
                ),
                "x (m)",
                "Rt_stag (leading)",
                s,
            )
        })
        .collect::<Vec<_>>();
    Figure {
        name: "fig17".into(),
        grid: (panels.len().max(1), 1),
        panel_size: (900, 320),
        panels,
    }
}

fn fig18(f: &Fig18) -> Figure {
    let pick = |k: usize| f.points.iter().map(|(v, m)| (*v, m[k])).collect();
    Figure {
        name: "fig18".into(),
        grid: (1, 1),
        panel_size: (800, 480),
        panels: vec![xy(
            "Mean relative maximum of Rt_stag against speed (St_amp 0.2 m)",
            "speed (km/h)",
            "mean relative maximum of Rt_stag",
            vec![
                series("leading", pick(0), Mark::Line),
                series("trailing", pick(1), Mark::Line),
                series(
                    "paper (leading)",
                    vec![(40.0, 1.05), (300.0, 0.8)],
                    Mark::Points,
                ),
            ],
        )],
    }
}

fn fig20(outcomes: &[SpeedOutcome]) -> Figure {
    let mm = 1000.0;
    let panel =
        |name: &str, pick: &dyn Fn(&SpeedOutcome) -> &super::RegressionOutcome, k: usize| {
            let cv = |o: &SpeedOutcome| pick(o).cv.regression.clone().expect("regression");
            let sc3 = |o: &SpeedOutcome| pick(o).sc3.regression.clone().expect("regression");
            let paper: Vec<(f64, f64, [f64; 2])> = PAPER.regression[k]
                .iter()
                .filter_map(|&(v, r, lo, hi)| r.map(|r| (v - 8.0, r, [lo, hi])))
                .collect();
            xy(
                &format!("({}) M_{name}", ["a", "b"][k]),
                "speed (km/h)",
                "RMSE (mm)",
                vec![
                    series(
                        "Scenario 1 CV",
                        outcomes
                            .iter()
                            .map(|o| (o.speed_kmh - 3.0, mm * cv(o).rmse))
                            .collect(),
                        Mark::ErrorBars(
                            outcomes
                                .iter()
                                .map(|o| (mm * cv(o).rmse_ci95[0], mm * cv(o).rmse_ci95[1]))
                                .collect(),
                        ),
                    ),
                    series(
                        "Scenario 3",
                        outcomes
                            .iter()
                            .map(|o| (o.speed_kmh + 3.0, mm * sc3(o).rmse))
                            .collect(),
                        Mark::ErrorBars(
                            outcomes
                                .iter()
                                .map(|o| (mm * sc3(o).rmse_ci95[0], mm * sc3(o).rmse_ci95[1]))
                                .collect(),
                        ),
                    ),
                    series(
                        "paper, Scenario 1 CV",
                        paper.iter().map(|p| (p.0, p.1)).collect(),
                        Mark::ErrorBars(paper.iter().map(|p| (p.2[0], p.2[1])).collect()),
                    ),
                ],
            )
        };
    Figure {
        name: "fig20".into(),
        grid: (1, 2),
        panel_size: (620, 460),
        panels: vec![
            panel("St_amp", &|o| &o.st_amp, 0),
            panel("St_ct", &|o| &o.st_ct, 1),
        ],
    }
}

fn fig21(outcomes: &[SpeedOutcome]) -> Figure {
    let pr = |c: &panhead_ml::ClassificationMetrics| -> Vec<(f64, f64)> {
        std::iter::once((0.0, 1.0))
            .chain(c.pr_curve.iter().map(|p| (p[1], p[0])))
            .collect()
    };
    let panels = outcomes
        .iter()
        .map(|o| {
            let cv = o.sa.cv.classification.as_ref().expect("classification");
            let mut s = vec![
                series(
                    &format!("Scenario 2 CV (AUC-PR {:.3})", cv.aucpr),
                    pr(cv),
                    Mark::Line,
                ),
                series(
                    "Scenario 2 baseline",
                    vec![(0.0, cv.baseline), (1.0, cv.baseline)],
                    Mark::Dashed,
                ),
            ];
            if let Some(c) = o.sa.sc3.as_ref().and_then(|s| s.classification.as_ref()) {
                s.push(series(
                    &format!("Scenario 3 (AUC-PR {:.3})", c.aucpr),
                    pr(c),
                    Mark::Line,
                ));
                s.push(series(
                    "Scenario 3 baseline",
                    vec![(0.0, c.baseline), (1.0, c.baseline)],
                    Mark::Dashed,
                ));
            }
            xy(
                &format!("M_SA, {} km/h", speed_key(o.speed_kmh)),
                "recall",
                "precision",
                s,
            )
        })
        .collect();
    Figure {
        name: "fig21".into(),
        grid: (1, outcomes.len()),
        panel_size: (480, 440),
        panels,
    }
}

fn fig22(outcomes: &[SpeedOutcome]) -> Figure {
    let mut panels = Vec::new();
    for (name, f2) in [("F1", false), ("F2", true)] {
        for o in outcomes {
            let (t, c) = if f2 { o.sa.f2 } else { o.sa.f1 };
            panels.push(Panel::Confusion {
                title: format!("{name} (threshold {t:.3}), {} km/h", speed_key(o.speed_kmh)),
                counts: [[c.tn, c.fp], [c.fn_, c.tp]],
            });
        }
    }
    Figure {
        name: "fig22".into(),
        grid: (2, outcomes.len()),
        panel_size: (420, 300),
        panels,
    }
}

fn importance(outcomes: &[SpeedOutcome], k: usize, model: &str) -> Figure {
    let panels = outcomes
        .iter()
        .map(|o| {
            let imp = match k {
                0 => &o.st_amp.importance,
                1 => &o.st_ct.importance,
                _ => &o.sa.importance,
            };
            let scale = if k < 2 { 1000.0 } else { 1.0 };
            Panel::Bars {
                title: format!("M_{model}, {} km/h", speed_key(o.speed_kmh)),
                x_label: if k < 2 {
                    "RMSE increase (mm)".into()
                } else {
                    "AUC-PR decrease".into()
                },
                bars: imp
                    .iter()
                    .take(10)
                    .map(|i| (i.feature.clone(), scale * i.mean, scale * i.std))
                    .collect(),
            }
        })
        .collect();
    Figure {
        name: format!("importance_{model}"),
        grid: (1, outcomes.len()),
        panel_size: (520, 420),
        panels,
    }
}
