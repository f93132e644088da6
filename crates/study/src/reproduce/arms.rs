//! `M_y`: the lateral deviation of every detected steady arm from its nominal position,
//! learnt from Table 4's row of the arm and of its two neighbours, with a split-conformal
//! interval (issue #28, item 4). Trained on the arms of Scenarios 1 and 2, scored on
//! Scenario 3's.
//!
//! The target is not in `table4.csv` (a column there would leak into `M_SA`): it is each
//! arm's `deviation_m` in the run records. The nominal position is known, so the error of
//! the lateral position equals the error of the deviation.

use std::path::Path;

use panhead_datasets::{records, table4_feature_names};
use panhead_ml::{
    rmse, rmse_ci95, AutoMlParams, CvReport, Dataset, Features, FoldAssignment, Task,
};
use serde::{Deserialize, Serialize};

use crate::error::StudyError;

/// The coverage the interval is calibrated for.
pub const COVERAGE: f64 = 0.9;

/// Columns of Table 4's rows that the neighbours contribute: the two strips' deviations.
const NEIGHBOUR_COLUMNS: [&str; 2] = ["leading_rt_dev_m", "trailing_rt_dev_m"];

/// What was measured of `M_y` at one speed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ArmOutcome {
    /// The search on the arms of Scenarios 1 and 2 (folds in blocks of consecutive runs).
    pub cv: CvReport,
    /// Half-width (m) of the interval: the conformal quantile of the out-of-fold errors.
    pub interval_half_width_m: f64,
    /// Scenario 3's arms; the scores below are `None` without any.
    pub sc3_rows: usize,
    /// RMSE (m) of the deviation on Scenario 3 and its CI95.
    pub sc3: Option<(f64, [f64; 2])>,
    /// RMSE (m) on Scenario 3 of the physics columns alone (the mean of Table 4's
    /// `leading_rt_dev_m` and `trailing_rt_dev_m`) and its CI95.
    pub physics: Option<(f64, [f64; 2])>,
    /// Share of Scenario 3's arms whose true deviation lies inside the interval.
    pub interval_coverage: Option<f64>,
    /// Rows of each training folder, in order (their out-of-fold predictions follow one
    /// another in `cv.leader_oof`).
    pub folder_rows: Vec<usize>,
    /// The saved model's deviation (m) at each of Scenario 3's arms, in `table4.csv`'s
    /// order.
    pub sc3_predictions: Vec<f64>,
}

impl ArmOutcome {
    /// `M_y`'s out-of-fold deviation (m) at Scenario 2's arms: `cv.leader_oof` runs over
    /// Scenario 1's arms, then Scenario 2's.
    pub fn sc2_oof(&self) -> &[f64] {
        let sc1 = self.folder_rows.first().copied().unwrap_or(0);
        self.cv.leader_oof.get(sc1..).unwrap_or(&[])
    }
}

/// The column `M_SA` reads `M_y`'s deviation from (m): out of fold on Scenario 2, the
/// saved model's on Scenario 3 and on recordings.
pub const DEVIATION_FEATURE: &str = "my_deviation_m";

/// The column of `M_y`'s deviation's size (m): an arm is faulty when its |deviation|
/// passes a threshold, which a tree can read from one split on this column but only from
/// two on the signed one (on the quick profile it lifts `M_SA`'s Sc2 CV, docs/reproduce.md).
pub const ABS_DEVIATION_FEATURE: &str = "my_abs_deviation_m";

/// The columns `M_SA` reads from `M_y` ([`DEVIATION_FEATURE`], [`ABS_DEVIATION_FEATURE`]),
/// in that order; [`deviation_columns`] gives their values.
pub const DEVIATION_FEATURES: [&str; 2] = [DEVIATION_FEATURE, ABS_DEVIATION_FEATURE];

/// [`DEVIATION_FEATURES`]' values for `M_y`'s deviation `d` (m).
pub fn deviation_columns(d: f64) -> [f64; 2] {
    [d, d.abs()]
}

/// `M_y`'s feature names: Table 4's columns, the run's speed, and each neighbour's
/// deviation columns with a flag for whether it was detected.
pub fn feature_names() -> Vec<String> {
    let mut names = table4_feature_names();
    names.push("speed_kmh".into());
    for side in ["prev", "next"] {
        names.extend(NEIGHBOUR_COLUMNS.iter().map(|c| format!("{side}_{c}")));
        names.push(format!("{side}_found"));
    }
    names
}

/// The arms of a set of runs as `M_y`'s rows: features, true deviation (m), label and the
/// physics estimate (m), runs in index order and arms along the line (the order of
/// `table4.csv` and of `M_y`'s out-of-fold predictions).
pub(crate) struct ArmRows {
    pub values: Vec<f64>,
    pub deviation: Vec<f64>,
    /// 1 for a faulty arm, else 0.
    pub faulty: Vec<f64>,
    pub physics: Vec<f64>,
    /// Rows of each folder.
    pub folder_rows: Vec<usize>,
}

pub(crate) fn arm_rows(dirs: &[&Path], span: f64) -> Result<ArmRows, StudyError> {
    let mut rows = ArmRows {
        values: Vec::new(),
        deviation: Vec::new(),
        faulty: Vec::new(),
        physics: Vec::new(),
        folder_rows: Vec::new(),
    };
    let width = table4_feature_names().len();
    for dir in dirs {
        let before = rows.deviation.len();
        for r in records(dir)?.values() {
            let mut arms = Vec::with_capacity(r.table4.len());
            for t in &r.table4 {
                let truth = r.arms.get(t.arm).ok_or_else(|| {
                    StudyError::Usage(format!(
                        "run {}: a Table 4 row names arm {} of {}",
                        r.conditions.index,
                        t.arm,
                        r.arms.len()
                    ))
                })?;
                if t.features.len() != width {
                    return Err(StudyError::Usage(format!(
                        "run {}: a Table 4 row of {} features, {width} expected (a dataset \
                         made before the deviation columns)",
                        r.conditions.index,
                        t.features.len()
                    )));
                }
                arms.push((truth.x_m, t.features.as_slice()));
                rows.deviation.push(truth.deviation_m);
                rows.faulty.push(f64::from(u8::from(t.faulty)));
            }
            let (values, physics) = features(&arms, r.conditions.speed_kmh, span);
            rows.values.extend(values);
            rows.physics.extend(physics);
        }
        rows.folder_rows.push(rows.deviation.len() - before);
    }
    Ok(rows)
}

/// `M_y`'s rows ([`feature_names`]) of one run's or section's arms, given by position
/// (m) with their Table 4 rows ([`table4_feature_names`]), at `speed_kmh`, on a line of
/// `span` (m): a neighbour is the arm before or after within 1.5 spans. Also returns
/// each arm's physics estimate (m), the mean of the two strips' deviation columns.
pub(crate) fn features(arms: &[(f64, &[f64])], speed_kmh: f64, span: f64) -> (Vec<f64>, Vec<f64>) {
    let names = table4_feature_names();
    let column = |name: &str| {
        names
            .iter()
            .position(|n| n == name)
            .expect("a Table 4 column")
    };
    let columns: Vec<usize> = NEIGHBOUR_COLUMNS.iter().map(|c| column(c)).collect();
    let mut values = Vec::with_capacity(arms.len() * (names.len() + 7));
    let mut physics = Vec::with_capacity(arms.len());
    for (i, &(x, row)) in arms.iter().enumerate() {
        values.extend(row);
        values.push(speed_kmh);
        let near = |j: Option<usize>| {
            j.and_then(|j| arms.get(j))
                .filter(|(xj, _)| (xj - x).abs() <= 1.5 * span)
        };
        for side in [i.checked_sub(1), Some(i + 1)] {
            match near(side) {
                Some((_, n)) => {
                    values.extend(columns.iter().map(|&c| n[c]));
                    values.push(1.0);
                }
                None => values.extend([0.0, 0.0, 0.0]),
            }
        }
        physics.push((row[columns[0]] + row[columns[1]]) / 2.0);
    }
    (values, physics)
}

/// The conformal quantile of `errors` for `coverage`: the ⌈(n+1)·coverage⌉-th smallest
/// absolute error (the largest when that rank exceeds `n`).
pub fn conformal_quantile(errors: &[f64], coverage: f64) -> f64 {
    let mut e: Vec<f64> = errors.iter().map(|v| v.abs()).collect();
    e.sort_by(f64::total_cmp);
    let n = e.len();
    if n == 0 {
        return f64::INFINITY;
    }
    let rank = ((n as f64 + 1.0) * coverage).ceil() as usize;
    e[rank.clamp(1, n) - 1]
}

/// The AUC-PR within reach of a classifier that reads each arm's deviation with an error
/// of σ (m): the mean over `draws` seeded draws of the AUC-PR of the score `|d + e|`,
/// `e ~ N(0, σ²)`, against the arms' labels (`faulty`, 0/1). An ideal classifier knows the
/// threshold and the deviation's distribution; ranking by `|d + e|` is what it can do.
pub fn aucpr_ceiling(
    deviation: &[f64],
    faulty: &[f64],
    sigma: f64,
    draws: usize,
    seed: u64,
) -> f64 {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let draws = draws.max(1);
    let mut total = 0.0;
    for _ in 0..draws {
        let score: Vec<f64> = deviation
            .iter()
            .map(|d| {
                let e: f64 = StandardNormal.sample(&mut rng);
                (d + sigma * e).abs()
            })
            .collect();
        total += panhead_ml::BinaryCurve::new(faulty, &score).aucpr();
    }
    total / draws as f64
}

/// How `M_SA`'s signal limits it at one speed: `M_y`'s error on Scenario 2's arms and the
/// AUC-PR an ideal classifier reaches with that error ([`aucpr_ceiling`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Ceiling {
    /// `M_y`'s rms deviation error (m) on Scenario 2's arms, out of fold.
    pub sc2_deviation_rmse_m: f64,
    /// The ceiling at that error.
    pub aucpr_at_error: f64,
    /// `(σ m, ceiling)` at σ = 0, 2, …, 30 mm.
    pub curve: Vec<(f64, f64)>,
}

/// Draws per point of [`Ceiling`].
pub const CEILING_DRAWS: usize = 20;

/// [`Ceiling`] of the Scenario 2 folder `sc2` given `M_y`'s out-of-fold predictions on
/// its arms (in [`arm_rows`]' order).
pub fn ceiling(sc2: &Path, span: f64, oof: &[f64], seed: u64) -> Result<Ceiling, StudyError> {
    let rows = arm_rows(&[sc2], span)?;
    if oof.len() != rows.deviation.len() {
        return Err(StudyError::Usage(format!(
            "{}: {} arms against {} out-of-fold predictions of M_y",
            sc2.display(),
            rows.deviation.len(),
            oof.len()
        )));
    }
    let error = rmse(&rows.deviation, oof);
    let at = |sigma: f64| aucpr_ceiling(&rows.deviation, &rows.faulty, sigma, CEILING_DRAWS, seed);
    Ok(Ceiling {
        sc2_deviation_rmse_m: error,
        aucpr_at_error: at(error),
        curve: (0..=15)
            .map(|k| 2e-3 * k as f64)
            .map(|s| (s, at(s)))
            .collect(),
    })
}

/// Trains `M_y` on the arms of `train` (Scenario 1 and 2 folders), saves it to
/// `model_path` and scores it on the arms of `held` (Scenario 3).
pub fn train(
    train: &[&Path],
    held: &Path,
    span: f64,
    params: &AutoMlParams,
    resamples: usize,
    model_path: &Path,
) -> Result<ArmOutcome, StudyError> {
    let names = feature_names();
    let rows = arm_rows(train, span)?;
    let folder_rows = rows.folder_rows;
    let data = Dataset::new(
        Features::new(names.clone(), rows.values)?,
        rows.deviation,
        "deviation_m",
        Task::Regression,
    )?;
    let mut params = params.clone();
    // The arms of a run share its draws: keep a run's arms in one fold.
    params.fold_assignment = Some(FoldAssignment::Contiguous);
    let (cv, model) = panhead_ml::train(&data, &params, &|_| {})?;
    model.save(model_path)?;
    let oof_errors: Vec<f64> = data
        .y
        .iter()
        .zip(&cv.leader_oof)
        .map(|(y, p)| y - p)
        .collect();
    let q = conformal_quantile(&oof_errors, COVERAGE);
    let held = arm_rows(&[held], span)?;
    let n = held.deviation.len();
    let (sc3, physics) = if n == 0 {
        (Vec::new(), Vec::new())
    } else {
        let x = Features::new(names, held.values)?;
        (model.predict(&x)?, held.physics)
    };
    let covered = held
        .deviation
        .iter()
        .zip(&sc3)
        .filter(|(y, p)| (*y - *p).abs() <= q)
        .count();
    let metric = |p: &[f64]| {
        (n > 0).then(|| {
            (
                rmse(&held.deviation, p),
                rmse_ci95(&held.deviation, p, resamples, params.seed),
            )
        })
    };
    Ok(ArmOutcome {
        cv,
        interval_half_width_m: q,
        sc3_rows: n,
        sc3: metric(&sc3),
        physics: metric(&physics),
        interval_coverage: (n > 0).then(|| covered as f64 / n as f64),
        folder_rows,
        sc3_predictions: sc3,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_conformal_quantile_is_the_rank_of_split_conformal_prediction() {
        // n = 9, coverage 0.9: rank ⌈10·0.9⌉ = 9, the largest; n = 19: rank 18.
        let e: Vec<f64> = (1..=9).map(|v| -(v as f64)).collect();
        assert_eq!(conformal_quantile(&e, 0.9), 9.0);
        let e: Vec<f64> = (1..=19).map(f64::from).collect();
        assert_eq!(conformal_quantile(&e, 0.9), 18.0);
        assert_eq!(conformal_quantile(&[], 0.9), f64::INFINITY);
    }

    /// Exact reading: AUC-PR 1; reading lost in noise: the positives' share (a random
    /// ranking's AUC-PR); in between it falls with σ.
    #[test]
    fn the_ceiling_runs_from_one_to_the_baseline() {
        let n = 4000;
        // Deviations spread over ±0.1 m; faulty above 0.05 m, a quarter of the arms.
        let d: Vec<f64> = (0..n)
            .map(|i| -0.1 + 0.2 * i as f64 / (n - 1) as f64)
            .collect();
        let y: Vec<f64> = d
            .iter()
            .map(|v| f64::from(u8::from(v.abs() > 0.075)))
            .collect();
        let share = y.iter().sum::<f64>() / n as f64;
        assert!((aucpr_ceiling(&d, &y, 0.0, 3, 1) - 1.0).abs() < 1e-12);
        let lost = aucpr_ceiling(&d, &y, 1e3, 20, 1);
        assert!((lost - share).abs() < 0.02, "{lost} against {share}");
        let c: Vec<f64> = [0.005, 0.01, 0.02, 0.04]
            .iter()
            .map(|&s| aucpr_ceiling(&d, &y, s, 10, 2))
            .collect();
        assert!(c.windows(2).all(|w| w[1] < w[0]) && c[0] < 1.0, "{c:?}");
    }

    #[test]
    fn the_names_follow_table_4() {
        let names = feature_names();
        assert_eq!(names.len(), table4_feature_names().len() + 7);
        assert_eq!(names.last().unwrap(), "next_found");
    }
}
