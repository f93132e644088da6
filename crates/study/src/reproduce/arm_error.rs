//! Where the per-arm error lies on the study's own arms: Table 4's physics columns (each
//! strip's `*_rt_dev_m` and their mean) and `M_y`, against each arm's true deviation, by
//! strip and by the arm's nominal distance from the centre (issue #28's noise budget, as far
//! as the study's data can split it; the budget by source, each switched off on the same
//! draws, is in docs/lateral-signal.md).

use std::path::Path;

use panhead_ml::rmse;
use serde_json::{json, Map, Value};

use super::arms::{arm_rows, feature_names};
use super::{dataset_dir, speed_key, SpeedOutcome};
use crate::error::StudyError;

/// The bands of |nominal lateral position| (m) the error is split by, `[low, high)`.
pub const BANDS: [(f64, f64); 3] = [(0.0, 0.1), (0.1, 0.2), (0.2, f64::INFINITY)];

/// Each detected arm of a dataset, in `table4.csv`'s order (runs by index, arms along the
/// line; the order of `M_y`'s rows): nominal position, true deviation, the two strips'
/// physics estimates and their mean (m).
#[derive(Debug, Clone, Default)]
pub struct ArmEstimates {
    pub nominal_y: Vec<f64>,
    pub truth: Vec<f64>,
    pub leading: Vec<f64>,
    pub trailing: Vec<f64>,
    pub physics: Vec<f64>,
}

/// RMSE (m) of each estimate over a set of arms; `None` where the set is empty or the
/// estimate is missing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmErrors {
    pub arms: usize,
    pub leading: Option<f64>,
    pub trailing: Option<f64>,
    /// The mean of the two strips' estimates (what `physics_deviation_rmse_m` scores).
    pub physics: Option<f64>,
    /// `M_y`: out of fold on Scenario 2, the saved model on Scenario 3.
    pub model: Option<f64>,
}

/// One dataset's budget: every arm, then each of [`BANDS`].
#[derive(Debug, Clone)]
pub struct ErrorBudget {
    pub speed_kmh: f64,
    pub scenario: &'static str,
    pub all: ArmErrors,
    pub bands: [ArmErrors; 3],
}

/// The detected arms of the dataset in `dir`, on a line of `span` (m), read as `M_y`'s
/// rows are ([`arm_rows`]).
pub fn arm_estimates(dir: &Path, span: f64) -> Result<ArmEstimates, StudyError> {
    let rows = arm_rows(&[dir], span)?;
    let names = feature_names();
    let column = |name: &str| {
        let c = names
            .iter()
            .position(|n| n == name)
            .expect("an M_y feature");
        rows.values.chunks(names.len()).map(|r| r[c]).collect()
    };
    Ok(ArmEstimates {
        nominal_y: column("nominal_y_m"),
        leading: column("leading_rt_dev_m"),
        trailing: column("trailing_rt_dev_m"),
        truth: rows.deviation,
        physics: rows.physics,
    })
}

/// The errors of the arms that `keep` selects; `model` is `M_y`'s deviation at every arm
/// of `e` (ignored unless it has one per arm).
pub fn errors(e: &ArmEstimates, model: Option<&[f64]>, keep: impl Fn(usize) -> bool) -> ArmErrors {
    let model = model.filter(|m| m.len() == e.truth.len());
    let idx: Vec<usize> = (0..e.truth.len()).filter(|&i| keep(i)).collect();
    let pick = |v: &[f64]| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let truth = pick(&e.truth);
    let score = |p: Vec<f64>| (!idx.is_empty()).then(|| rmse(&truth, &p));
    ArmErrors {
        arms: idx.len(),
        leading: score(pick(&e.leading)),
        trailing: score(pick(&e.trailing)),
        physics: score(pick(&e.physics)),
        model: model.and_then(|m| score(pick(m))),
    }
}

/// The budget of one dataset's arms.
pub fn budget(
    e: &ArmEstimates,
    model: Option<&[f64]>,
    speed_kmh: f64,
    scenario: &'static str,
) -> ErrorBudget {
    let band = |(lo, hi): (f64, f64)| {
        errors(e, model, |i| {
            let a = e.nominal_y[i].abs();
            a >= lo && a < hi
        })
    };
    ErrorBudget {
        speed_kmh,
        scenario,
        all: errors(e, model, |_| true),
        bands: BANDS.map(band),
    }
}

/// Scenarios 2 and 3 at every speed of the study in `dir` (a line of `span`, m), with
/// `M_y`'s predictions from `outcomes`.
pub(super) fn budgets(
    dir: &Path,
    span: f64,
    outcomes: &[SpeedOutcome],
) -> Result<Vec<ErrorBudget>, StudyError> {
    let mut out = Vec::new();
    for o in outcomes {
        let a = &o.arm_lateral;
        for (sc, model) in [("sc2", a.sc2_oof()), ("sc3", &a.sc3_predictions[..])] {
            let e = arm_estimates(&dataset_dir(dir, sc, o.speed_kmh), span)?;
            out.push(budget(&e, Some(model), o.speed_kmh, sc));
        }
    }
    Ok(out)
}

/// `results.json`'s `arm_error`: per speed, per scenario.
pub fn json(budgets: &[ErrorBudget], num: impl Fn(f64) -> Value) -> Value {
    let opt = |v: Option<f64>| v.map_or(Value::Null, &num);
    let fields = |e: &ArmErrors| {
        json!({
            "arms": e.arms,
            "leading_rmse_m": opt(e.leading),
            "trailing_rmse_m": opt(e.trailing),
            "physics_rmse_m": opt(e.physics),
            "model_rmse_m": opt(e.model),
        })
    };
    let mut speeds = Map::new();
    for b in budgets {
        let mut entry = fields(&b.all);
        let bands: Vec<Value> = BANDS
            .iter()
            .zip(&b.bands)
            .map(|(&(lo, hi), e)| {
                let mut v = fields(e);
                v["nominal_y_min_m"] = num(lo);
                v["nominal_y_max_m"] = if hi.is_finite() { num(hi) } else { Value::Null };
                v
            })
            .collect();
        entry["by_nominal_y"] = Value::Array(bands);
        let speed = speeds
            .entry(speed_key(b.speed_kmh))
            .or_insert_with(|| Value::Object(Map::new()));
        speed[b.scenario] = entry;
    }
    Value::Object(speeds)
}

/// The report's table.
pub fn markdown(budgets: &[ErrorBudget]) -> String {
    let mm = |v: Option<f64>| v.map_or("—".into(), |v| format!("{:.1}", 1e3 * v));
    let band_cell = |bands: &[ArmErrors; 3], get: fn(&ArmErrors) -> Option<f64>| {
        bands
            .iter()
            .map(|e| format!("{} ({})", mm(get(e)), e.arms))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let mut s = String::from(
        "### Where the per-arm error lies\n\n\
         The deviation error (RMSE, mm) of each strip's physics column, of their mean (the \
         physics estimate above) and of `M_y` (out of fold on Scenario 2, the saved model on \
         Scenario 3), against each detected arm's true deviation; then the mean's and \
         `M_y`'s by the arm's nominal distance from the centre, |y| < 0.1 / 0.1–0.2 / \
         ≥ 0.2 m (arms). The budget by source, each switched off on the same draws, is in \
         docs/lateral-signal.md.\n\n\
         | speed (km/h) | scenario | arms | leading | trailing | mean of both | `M_y` | mean of both by \\|y\\| | `M_y` by \\|y\\| |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for b in budgets {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            speed_key(b.speed_kmh),
            b.scenario,
            b.all.arms,
            mm(b.all.leading),
            mm(b.all.trailing),
            mm(b.all.physics),
            mm(b.all.model),
            band_cell(&b.bands, |e| e.physics),
            band_cell(&b.bands, |e| e.model),
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arms() -> ArmEstimates {
        // Two arms per band; each strip off by a known amount.
        ArmEstimates {
            nominal_y: vec![0.05, -0.08, 0.15, -0.1, 0.25, -0.3],
            truth: vec![0.0, 0.01, -0.02, 0.0, 0.05, 0.0],
            leading: vec![0.003, 0.013, -0.02, 0.0, 0.09, 0.04],
            trailing: vec![0.003, 0.007, -0.02, 0.0, 0.05, 0.0],
            physics: vec![0.003, 0.010, -0.02, 0.0, 0.07, 0.02],
        }
    }

    #[test]
    fn each_band_scores_its_own_arms() {
        let e = arms();
        let model = [0.001, 0.011, -0.02, 0.0, 0.05, 0.0];
        let b = budget(&e, Some(&model), 300.0, "sc2");
        assert_eq!(b.bands.map(|e| e.arms), [2, 2, 2]);
        let close = |a: Option<f64>, b: f64| assert!((a.unwrap() - b).abs() < 1e-12, "{a:?} {b}");
        // |y| < 0.1: leading off by 3 and 3 mm, trailing by 3 and −3 mm.
        close(b.bands[0].leading, 0.003);
        close(b.bands[0].trailing, 0.003);
        close(b.bands[0].physics, (0.003f64.powi(2) / 2.0).sqrt());
        close(b.bands[0].model, 0.001);
        // |y| in [0.1, 0.2): exact (−0.1 falls in this band, not below it).
        close(b.bands[1].physics, 0.0);
        // |y| ≥ 0.2: leading off by 40 mm twice, trailing exact, mean off by 20 mm twice.
        close(b.bands[2].leading, 0.04);
        close(b.bands[2].physics, 0.02);
        close(b.all.leading, ((2.0 * 9e-6 + 2.0 * 1.6e-3) / 6.0f64).sqrt());
        close(b.all.model, (2.0e-6 / 6.0f64).sqrt());
    }

    #[test]
    fn a_model_of_the_wrong_length_or_no_arms_scores_nothing() {
        let e = arms();
        let b = budget(&e, Some(&[0.0; 5]), 100.0, "sc3");
        assert_eq!(b.all.model, None);
        assert!(b.all.physics.is_some());
        let none = budget(&ArmEstimates::default(), None, 100.0, "sc2");
        assert_eq!(none.all.arms, 0);
        assert_eq!(none.all.physics, None);
        let v = json(&[b, none], |x| json!(x));
        assert_eq!(v["100"]["sc2"]["arms"], 0);
        assert_eq!(v["100"]["sc3"]["arms"], 6);
        assert_eq!(v["100"]["sc3"]["model_rmse_m"], Value::Null);
        assert_eq!(
            v["100"]["sc2"]["by_nominal_y"][2]["nominal_y_max_m"],
            Value::Null
        );
    }
}
