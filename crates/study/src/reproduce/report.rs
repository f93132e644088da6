//! `results.json`, `report.md` and the summary on stdout, every number beside the
//! paper's (Blanco et al. 2022, §5.2, Fig. 20, Table 5, Fig. 22).

use std::path::Path;

use panhead_datasets::Manifest;
use serde_json::{json, Map, Value};

use super::arm_error::{self, ErrorBudget};
use super::arms::{ArmOutcome, Ceiling};
use super::{speed_key, ClassifierOutcome, Profile, SpeedOutcome, Timings};
use crate::error::StudyError;
use crate::output::Out;

/// A regressor's CV RMSE at one speed: `(speed, RMSE mm, CI95 low, high)`; `None` where
/// the paper gives no number.
pub type PaperRmse = (f64, Option<f64>, f64, f64);

/// The classifier at one speed: `(speed, Sc2 baseline, Sc2 AUC-PR, Sc3 baseline, Sc3
/// AUC-PR, faulty arms found with F2 on Sc3 in %)`.
pub type PaperSa = (f64, f64, f64, f64, f64, f64);

/// The paper's results.
pub struct Paper {
    /// Per regressor (`St_amp`, `St_ct`), per speed.
    pub regression: [[PaperRmse; 3]; 2],
    /// Scenario 3 RMSE (mm), over all speeds: `St_amp`, `St_ct`.
    pub sc3_rmse: [f64; 2],
    /// Per speed.
    pub sa: [PaperSa; 3],
}

/// The paper's numbers (its text, Fig. 20, Table 5, §5.2.2).
pub const PAPER: Paper = Paper {
    regression: [
        [
            (100.0, Some(4.5), 3.7, 5.5),
            (200.0, Some(4.9), 4.3, 5.3),
            (300.0, Some(4.6), 3.9, 5.2),
        ],
        [
            (100.0, Some(4.0), 3.1, 5.3),
            (200.0, Some(4.5), 3.7, 5.3),
            (300.0, None, f64::NAN, f64::NAN),
        ],
    ],
    sc3_rmse: [7.2, 5.6],
    sa: [
        (100.0, 0.11, 0.970, 0.04, 0.918, 96.0),
        (200.0, 0.12, 0.952, 0.04, 0.960, 96.0),
        (300.0, 0.11, 0.934, 0.03, 0.872, 88.5),
    ],
};

fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn confusion_json(t: f64, c: &panhead_ml::Confusion) -> Value {
    json!({"threshold": num(t), "tp": c.tp, "fp": c.fp, "fn": c.fn_, "tn": c.tn})
}

/// A classifier's entry of `results.json` at one speed.
fn classifier_json(o: &ClassifierOutcome) -> Value {
    let cv = o.cv.classification.as_ref().expect("classification");
    let sc3 = o.sc3.as_ref().and_then(|s| s.classification.as_ref());
    // Sc3's share of faulty rows, from any of its confusions (they count every row).
    let c = &o.f1.1;
    let baseline = (c.tp + c.fn_) as f64 / (c.tp + c.fn_ + c.fp + c.tn) as f64;
    json!({
        "cv_aucpr": num(cv.aucpr),
        "cv_aucpr_ci95": [num(cv.aucpr_ci95[0]), num(cv.aucpr_ci95[1])],
        "sc3_aucpr": sc3.map_or(Value::Null, |c| num(c.aucpr)),
        "sc3_aucpr_ci95": sc3.map_or(json!([null, null]), |c| json!([num(c.aucpr_ci95[0]), num(c.aucpr_ci95[1])])),
        "baseline": num(baseline),
        "f1": confusion_json(o.f1.0, &o.f1.1),
        "f2": confusion_json(o.f2.0, &o.f2.1),
    })
}

/// `M_y`'s entry of `results.json` at one speed (m). The nominal position is known, so
/// the position's error is the deviation's.
fn arm_json(o: &ArmOutcome, c: &Ceiling) -> Value {
    let cv = o.cv.regression.as_ref().expect("regression");
    let pair = |v: Option<(f64, [f64; 2])>| match v {
        Some((r, ci)) => (num(r), json!([num(ci[0]), num(ci[1])])),
        None => (Value::Null, json!([null, null])),
    };
    let cv_ci = json!([num(cv.rmse_ci95[0]), num(cv.rmse_ci95[1])]);
    let (sc3, sc3_ci) = pair(o.sc3);
    let (physics, physics_ci) = pair(o.physics);
    json!({
        "cv_position_rmse_m": num(cv.rmse),
        "cv_position_rmse_m_ci95": cv_ci,
        "cv_deviation_rmse_m": num(cv.rmse),
        "cv_deviation_rmse_m_ci95": cv_ci,
        "sc3_deviation_rmse_m": sc3,
        "sc3_deviation_rmse_m_ci95": sc3_ci,
        "physics_deviation_rmse_m": physics,
        "physics_deviation_rmse_m_ci95": physics_ci,
        "interval_half_width_m": num(o.interval_half_width_m),
        "interval_coverage": o.interval_coverage.map_or(Value::Null, num),
        "sc3_arms": o.sc3_rows,
        "cv_arms": o.cv.rows,
        "leader": o.cv.leader,
        "sc2_deviation_rmse_m": num(c.sc2_deviation_rmse_m),
        "aucpr_ceiling": num(c.aucpr_at_error),
    })
}

/// `results.json`: `{profile, st_amp, st_ct, sa, sa_paper8, arm_lateral, arm_error,
/// timings_s}`, speeds as string keys.
pub fn results_json(
    profile: &Profile,
    outcomes: &[SpeedOutcome],
    budgets: &[ErrorBudget],
    t: &Timings,
) -> Value {
    let mm = 1000.0;
    let (mut amp, mut ct, mut sa) = (Map::new(), Map::new(), Map::new());
    let (mut paper8, mut lateral) = (Map::new(), Map::new());
    for o in outcomes {
        let key = speed_key(o.speed_kmh);
        for (map, r) in [(&mut amp, &o.st_amp), (&mut ct, &o.st_ct)] {
            let cv = r.cv.regression.as_ref().expect("regression");
            let sc3 = r.sc3.regression.as_ref().expect("regression");
            map.insert(
                key.clone(),
                json!({
                    "cv_rmse_mm": num(mm * cv.rmse),
                    "cv_ci95_mm": [num(mm * cv.rmse_ci95[0]), num(mm * cv.rmse_ci95[1])],
                    "sc3_rmse_mm": num(mm * sc3.rmse),
                    "sc3_ci95_mm": [num(mm * sc3.rmse_ci95[0]), num(mm * sc3.rmse_ci95[1])],
                }),
            );
        }
        sa.insert(key.clone(), classifier_json(&o.sa));
        paper8.insert(key.clone(), classifier_json(&o.sa_paper8));
        lateral.insert(key, arm_json(&o.arm_lateral, &o.ceiling));
    }
    json!({
        "profile": profile.name,
        "st_amp": amp,
        "st_ct": ct,
        "sa": sa,
        "sa_paper8": paper8,
        "arm_lateral": lateral,
        "arm_error": arm_error::json(budgets, num),
        "timings_s": {
            "datasets": t.datasets,
            "models": t.models,
            "figures": t.figures,
            "total": t.total,
        },
    })
}

fn paper_regression(k: usize, speed: f64) -> String {
    PAPER.regression[k]
        .iter()
        .find(|p| p.0 == speed)
        .and_then(|&(_, r, lo, hi)| r.map(|r| format!("{r:.1} [{lo:.1}, {hi:.1}]")))
        .unwrap_or_else(|| "—".into())
}

fn paper_sa(speed: f64) -> Option<PaperSa> {
    PAPER.sa.iter().copied().find(|p| p.0 == speed)
}

/// Share of the faulty arms flagged (%); NaN when there are none.
fn found_share(c: &panhead_ml::Confusion) -> f64 {
    100.0 * c.tp as f64 / (c.tp + c.fn_) as f64
}

/// Share of the healthy arms kept (%); NaN when there are none.
fn healthy_kept(c: &panhead_ml::Confusion) -> f64 {
    100.0 * c.tn as f64 / (c.tn + c.fp) as f64
}

/// A percentage, or `—` when undefined.
fn percent(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.1} %")
    } else {
        "—".into()
    }
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = v.collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// `report.md`.
pub fn markdown(
    profile: &Profile,
    outcomes: &[SpeedOutcome],
    budgets: &[ErrorBudget],
    manifests: &[[Manifest; 3]],
    t: &Timings,
    figures: &[(String, String)],
) -> String {
    let mm = 1000.0;
    let mut s = String::new();
    let push = |s: &mut String, line: String| {
        s.push_str(&line);
        s.push('\n');
    };
    push(
        &mut s,
        format!("# panhead reproduce: profile `{}`\n", profile.name),
    );
    push(
        &mut s,
        format!(
            "Blanco et al. 2022's study regenerated by panhead {}: {} simulations ({} / {} / {} per \
             speed for Scenarios 1 / 2 / 3; the paper's 600 / 500 / 200), {}-fold CV, up to {} \
             regression and {} classification models per search, seed {}.\n",
            env!("CARGO_PKG_VERSION"),
            profile.simulations(),
            profile.runs.sc1,
            profile.runs.sc2,
            profile.runs.sc3,
            profile.folds,
            profile.models.regression,
            profile.models.classification,
            profile.seed
        ),
    );
    let command = if ["smoke", "quick", "paper"].contains(&profile.name.as_str()) {
        format!(
            "cargo run --release -p panhead -- reproduce --profile {}",
            profile.name
        )
    } else {
        "cargo run --release -p panhead -- reproduce --config PROFILE.toml".into()
    };
    push(
        &mut s,
        format!(
            "Made by `{command}`; a rerun of it reuses the datasets and models in this folder.\n"
        ),
    );
    push(
        &mut s,
        format!(
            "Wall time: datasets {:.0} s, models {:.0} s, figures {:.0} s, total {:.0} s (reused work costs nothing).\n",
            t.datasets, t.models, t.figures, t.total
        ),
    );
    if profile.name != "paper" {
        push(&mut s, "Sizes below the paper's give wider intervals and weaker models; only the `paper` profile is comparable number for number.\n".into());
    }

    push(
        &mut s,
        "## Stagger regressors (RMSE, mm, CI95 by percentile bootstrap)\n".into(),
    );
    push(&mut s, "Trained on Scenario 1 with cross-validation; scored on Scenario 3 (one disturbed steady arm per run), which they never saw.\n".into());
    push(&mut s, "| model | speed (km/h) | CV RMSE [CI95] | paper CV | Sc3 RMSE [CI95] | paper Sc3 (all speeds) | leader |".into());
    push(&mut s, "|---|---|---|---|---|---|---|".into());
    for (k, name) in ["St_amp", "St_ct"].iter().enumerate() {
        for o in outcomes {
            let r = if k == 0 { &o.st_amp } else { &o.st_ct };
            let cv = r.cv.regression.as_ref().expect("regression");
            let sc3 = r.sc3.regression.as_ref().expect("regression");
            push(
                &mut s,
                format!(
                    "| M_{name} | {} | {:.2} [{:.2}, {:.2}] | {} | {:.2} [{:.2}, {:.2}] | {:.1} | {} |",
                    speed_key(o.speed_kmh),
                    mm * cv.rmse,
                    mm * cv.rmse_ci95[0],
                    mm * cv.rmse_ci95[1],
                    paper_regression(k, o.speed_kmh),
                    mm * sc3.rmse,
                    mm * sc3.rmse_ci95[0],
                    mm * sc3.rmse_ci95[1],
                    PAPER.sc3_rmse[k],
                    r.cv.leader
                ),
            );
        }
    }
    let amp = mean(
        outcomes
            .iter()
            .map(|o| mm * o.st_amp.cv.regression.as_ref().expect("r").rmse),
    );
    let ct = mean(
        outcomes
            .iter()
            .map(|o| mm * o.st_ct.cv.regression.as_ref().expect("r").rmse),
    );
    push(
        &mut s,
        format!(
            "\nMean CV RMSE over speeds: St_amp {amp:.2} mm (paper 4.7, target ≤ 4.7, aim ≤ 3.5), St_ct {ct:.2} mm (paper about 4.2, target ≤ 4.2, aim ≤ 3.0).\n"
        ),
    );

    push(
        &mut s,
        "## Faulty steady-arm classifier (AUC-PR, Davis–Goadrich as H2O)\n".into(),
    );
    push(&mut s, "Trained on Scenario 2 with stratified cross-validation; scored on Scenario 3. The F1 and F2 thresholds are the ones that maximise each score on the Scenario 2 out-of-fold predictions, applied unchanged to Scenario 3.\n".into());
    push(&mut s, "| speed (km/h) | Sc2 CV AUC-PR [CI95] (baseline) | paper | Sc3 AUC-PR [CI95] (baseline) | paper | leader |".into());
    push(&mut s, "|---|---|---|---|---|---|".into());
    for o in outcomes {
        let cv = o.sa.cv.classification.as_ref().expect("classification");
        let p = paper_sa(o.speed_kmh);
        let sc3 = match o.sa.sc3.as_ref().and_then(|s| s.classification.as_ref()) {
            Some(c) => format!(
                "{:.3} [{:.3}, {:.3}] ({:.3})",
                c.aucpr, c.aucpr_ci95[0], c.aucpr_ci95[1], c.baseline
            ),
            None => o.sa.sc3_note.clone().unwrap_or_default(),
        };
        push(
            &mut s,
            format!(
                "| {} | {:.3} [{:.3}, {:.3}] ({:.3}) | {} | {sc3} | {} | {} |",
                speed_key(o.speed_kmh),
                cv.aucpr,
                cv.aucpr_ci95[0],
                cv.aucpr_ci95[1],
                cv.baseline,
                p.map_or("—".into(), |p| format!("{:.3} ({:.2})", p.2, p.1)),
                p.map_or("—".into(), |p| format!("{:.3} ({:.2})", p.4, p.3)),
                o.sa.cv.leader
            ),
        );
    }
    let auc = mean(
        outcomes
            .iter()
            .map(|o| o.sa.cv.classification.as_ref().expect("c").aucpr),
    );
    let auc8 = mean(
        outcomes
            .iter()
            .map(|o| o.sa_paper8.cv.classification.as_ref().expect("c").aucpr),
    );
    push(
        &mut s,
        format!("\nMean Scenario 2 CV AUC-PR: {auc:.3} (paper 0.952, aim ≥ 0.97); from the paper's eight features alone (`sa_paper8`, no deviation columns): {auc8:.3}.\n"),
    );
    push(&mut s, "### Diagnosis on Scenario 3 (Fig. 22)\n".into());
    push(&mut s, "| speed (km/h) | threshold | TN | FP | FN | TP | faulty found | healthy kept | paper found (F2) |".into());
    push(&mut s, "|---|---|---|---|---|---|---|---|---|".into());
    for o in outcomes {
        for (name, (t, c)) in [("F1", o.sa.f1), ("F2", o.sa.f2)] {
            let paper = match (name, paper_sa(o.speed_kmh)) {
                ("F2", Some(p)) => format!("{:.1} %", p.5),
                ("F1", Some(_)) => "80–90 %".into(),
                _ => "—".into(),
            };
            push(
                &mut s,
                format!(
                    "| {} | {name} {t:.3} | {} | {} | {} | {} | {} | {} | {paper} |",
                    speed_key(o.speed_kmh),
                    c.tn,
                    c.fp,
                    c.fn_,
                    c.tp,
                    percent(found_share(&c)),
                    percent(healthy_kept(&c))
                ),
            );
        }
    }

    push(
        &mut s,
        "\n## Datasets and steady-arm detection (§5.1.3)\n".into(),
    );
    push(&mut s, "Arms are detected one per span (`detection_one_per_span`): *placed* counts the detected arms put on the comb of the spans where `Rt_stag` showed no extremum.\n".into());
    push(&mut s, "| speed (km/h) | scenario | simulations | arms | missed | placed | faulty arms | faulty found | false detections (per run) | observations |".into());
    push(&mut s, "|---|---|---|---|---|---|---|---|---|---|".into());
    for (o, m3) in outcomes.iter().zip(manifests) {
        for (sc, m) in ["sc1", "sc2", "sc3"].iter().zip(m3) {
            let d = m.statistics.unwrap_or_default();
            push(
                &mut s,
                format!(
                    "| {} | {sc} | {} | {} | {} ({:.1} %) | {} | {} | {} | {} ({:.2}) | {} |",
                    speed_key(o.speed_kmh),
                    d.simulations,
                    d.arms,
                    d.arms_missed,
                    100.0 * d.arms_missed as f64 / d.arms.max(1) as f64,
                    d.arms_placed,
                    d.faulty_arms,
                    d.faulty_found,
                    d.false_detections,
                    d.false_detections as f64 / d.simulations.max(1) as f64,
                    d.observations
                ),
            );
        }
    }
    push(&mut s, "\nThe paper: about 7 % of arms missed, about 99 % of faulty arms found, no false detections.\n".into());

    push(
        &mut s,
        "## Each steady arm's lateral deviation (`M_y`)\n".into(),
    );
    push(&mut s, format!("Trained on the detected arms of Scenarios 1 and 2 (Table 4's row of the arm and its neighbours' deviation columns; folds in blocks of consecutive runs), scored on Scenario 3's arms. The interval is split-conformal at {:.0} %: the out-of-fold errors' quantile. Physics: the mean of Table 4's `leading_rt_dev_m` and `trailing_rt_dev_m`, no model (target ≤ 12 mm); `M_y` target ≤ 8 mm, goal 5 mm.\n", 100.0 * super::arms::COVERAGE));
    push(&mut s, "| speed (km/h) | CV RMSE (mm) [CI95] | Sc3 RMSE (mm) [CI95] | physics on Sc3 (mm) [CI95] | interval ± (mm) | Sc3 coverage | arms CV / Sc3 | leader |".into());
    push(&mut s, "|---|---|---|---|---|---|---|---|".into());
    let mm = |v: Option<(f64, [f64; 2])>| {
        v.map_or("—".into(), |(r, ci)| {
            format!("{:.1} [{:.1}, {:.1}]", 1e3 * r, 1e3 * ci[0], 1e3 * ci[1])
        })
    };
    for o in outcomes {
        let a = &o.arm_lateral;
        let cv = a.cv.regression.as_ref().expect("regression");
        push(
            &mut s,
            format!(
                "| {} | {} | {} | {} | {:.1} | {} | {} / {} | {} |",
                speed_key(o.speed_kmh),
                mm(Some((cv.rmse, cv.rmse_ci95))),
                mm(a.sc3),
                mm(a.physics),
                1e3 * a.interval_half_width_m,
                a.interval_coverage
                    .map_or("—".into(), |c| percent(100.0 * c)),
                a.cv.rows,
                a.sc3_rows,
                a.cv.leader
            ),
        );
    }
    push(&mut s, String::new());
    push(&mut s, format!("What `M_y`'s error leaves `M_SA` (Scenario 2 CV): the ceiling is the AUC-PR of an ideal classifier that ranks Scenario 2's arms by their true deviation read with that error (mean of {} seeded draws; figure `aucpr_ceiling`).\n", super::arms::CEILING_DRAWS));
    push(&mut s, "| speed (km/h) | `M_y` error on Sc2 arms (mm) | ceiling AUC-PR at that error | `M_SA` Sc2 CV AUC-PR | paper |".into());
    push(&mut s, "|---|---|---|---|---|".into());
    for o in outcomes {
        let cv = o.sa.cv.classification.as_ref().expect("classification");
        push(
            &mut s,
            format!(
                "| {} | {:.1} | {:.3} | {:.3} | {} |",
                speed_key(o.speed_kmh),
                1e3 * o.ceiling.sc2_deviation_rmse_m,
                o.ceiling.aucpr_at_error,
                cv.aucpr,
                paper_sa(o.speed_kmh).map_or("—".into(), |p| format!("{:.3}", p.2))
            ),
        );
    }
    push(&mut s, String::new());
    push(&mut s, arm_error::markdown(budgets));
    push(&mut s, "## Which features matter\n".into());
    push(&mut s, "Permutation importance on Scenario 3 (the paper leaves this open): the five features whose shuffling hurts each model most, at each speed.\n".into());
    for (k, name) in super::MODELS.iter().enumerate() {
        for o in outcomes {
            let imp = match k {
                0 => &o.st_amp.importance,
                1 => &o.st_ct.importance,
                _ => &o.sa.importance,
            };
            let scale = if k < 2 { 1000.0 } else { 1.0 };
            let unit = if k < 2 { " mm" } else { "" };
            let top: Vec<String> = imp
                .iter()
                .take(5)
                .map(|i| format!("{} ({:+.3}{unit})", i.feature, scale * i.mean))
                .collect();
            push(
                &mut s,
                format!(
                    "- M_{name}, {} km/h: {}",
                    speed_key(o.speed_kmh),
                    if top.is_empty() {
                        "not measured (Scenario 3 holds one class)".into()
                    } else {
                        top.join(", ")
                    }
                ),
            );
        }
    }

    push(&mut s, "\n## Figures\n".into());
    if figures.is_empty() {
        push(
            &mut s,
            "The figures could not be drawn; the error is on stderr and in the exit status.\n"
                .into(),
        );
    }
    for (caption, stem) in figures {
        push(
            &mut s,
            format!("![{caption}](figures/{stem}.svg)\n\n{caption} (PNG: `figures/{stem}.png`)\n"),
        );
    }
    s
}

/// The summary on stdout.
pub fn summary(
    profile: &Profile,
    outcomes: &[SpeedOutcome],
    t: &Timings,
    dir: &Path,
    out: &mut Out,
) -> Result<(), StudyError> {
    let mm = 1000.0;
    out.line(format_args!(
        "panhead reproduce, profile {}: {} simulations, {:.0} s",
        profile.name,
        profile.simulations(),
        t.total
    ))?;
    let speeds: Vec<String> = outcomes
        .iter()
        .map(|o| format!("{:>9}", format!("{} km/h", speed_key(o.speed_kmh))))
        .collect();
    out.line(format_args!("{:<30}{}   paper", "", speeds.join(" ")))?;
    let row = |out: &mut Out, name: &str, v: Vec<f64>, paper: &str| {
        let cells: Vec<String> = v.iter().map(|x| format!("{x:>9.3}")).collect();
        out.line(format_args!("{name:<30}{}   {paper}", cells.join(" ")))
    };
    let rmse = |o: &SpeedOutcome, k: usize, cv: bool| {
        let r = if k == 0 { &o.st_amp } else { &o.st_ct };
        let m = if cv {
            r.cv.regression.as_ref()
        } else {
            r.sc3.regression.as_ref()
        };
        mm * m.expect("regression").rmse
    };
    row(
        out,
        "St_amp RMSE, Sc1 CV (mm)",
        outcomes.iter().map(|o| rmse(o, 0, true)).collect(),
        "4.5 / 4.9 / 4.6",
    )?;
    row(
        out,
        "St_amp RMSE, Sc3 (mm)",
        outcomes.iter().map(|o| rmse(o, 0, false)).collect(),
        "about 7.2",
    )?;
    row(
        out,
        "St_ct RMSE, Sc1 CV (mm)",
        outcomes.iter().map(|o| rmse(o, 1, true)).collect(),
        "4.0 / 4.5 / —",
    )?;
    row(
        out,
        "St_ct RMSE, Sc3 (mm)",
        outcomes.iter().map(|o| rmse(o, 1, false)).collect(),
        "about 5.6",
    )?;
    row(
        out,
        "M_SA AUC-PR, Sc2 CV",
        outcomes
            .iter()
            .map(|o| o.sa.cv.classification.as_ref().expect("c").aucpr)
            .collect(),
        "0.970 / 0.952 / 0.934",
    )?;
    row(
        out,
        "M_SA AUC-PR, Sc3",
        outcomes
            .iter()
            .map(|o| {
                o.sa.sc3
                    .as_ref()
                    .and_then(|s| s.classification.as_ref())
                    .map_or(f64::NAN, |c| c.aucpr)
            })
            .collect(),
        "0.918 / 0.960 / 0.872",
    )?;
    row(
        out,
        "faulty arms found, F2, Sc3 (%)",
        outcomes.iter().map(|o| found_share(&o.sa.f2.1)).collect(),
        "96 / 96 / 88.5",
    )?;
    out.line(format_args!("report: {}", dir.join("report.md").display()))?;
    out.line(format_args!(
        "results: {}",
        dir.join("results.json").display()
    ))
}
