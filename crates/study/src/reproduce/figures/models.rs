//! The figures of the models: Figs. 20–22 (estimates against truth, precision–recall),
//! the permutation importance, and the per-arm deviation with the AUC-PR ceiling.

use std::path::Path;

use super::super::plot::{Figure, Mark, Panel};
use super::super::report::PAPER;
use super::super::{arms, dataset_dir, speed_key, Profile, RegressionOutcome, SpeedOutcome};
use super::{series, thin, xy, zip};
use crate::error::StudyError;

/// The per-arm figures (issue #28, item 5): estimated against true deviation per speed,
/// and `M_SA`'s AUC-PR against `M_y`'s error beside the ceiling of an ideal classifier.
pub(super) fn arm_figures(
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

pub(super) fn fig20(outcomes: &[SpeedOutcome]) -> Figure {
    let mm = 1000.0;
    let panel = |name: &str, pick: &dyn Fn(&SpeedOutcome) -> &RegressionOutcome, k: usize| {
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

pub(super) fn fig21(outcomes: &[SpeedOutcome]) -> Figure {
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

pub(super) fn fig22(outcomes: &[SpeedOutcome]) -> Figure {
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

pub(super) fn importance(outcomes: &[SpeedOutcome], k: usize, model: &str) -> Figure {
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
