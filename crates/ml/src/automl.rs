//! The automated search: cross-validate every candidate on one fold assignment, stack them,
//! rank them, and refit the leader on all rows.

use crate::data::{Dataset, Task};
use crate::error::{MlError, Result};
use crate::folds::{assign_folds, split, FoldAssignment};
use crate::metrics::{aucpr_ci95, baseline, rmse, rmse_ci95, BinaryCurve, ThresholdChoice};
use crate::models::{Fitted, ModelSpec};
use crate::predictor::{Predictor, TrainedModel};
use crate::search::candidates;
use crate::stack::MetaLearner;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Settings of a search. Checked once by [`AutoMlParams::check`] before any work. New
/// settings may be added: start from [`Default`] and set the fields you change.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct AutoMlParams {
    /// Number of folds (2 or more; at most the number of rows).
    pub folds: usize,
    /// Fold assignment; `None` picks `Modulo` for regression and `Stratified` for
    /// classification.
    pub fold_assignment: Option<FoldAssignment>,
    /// Seed of every random draw (folds, random search, models, bootstrap).
    pub seed: u64,
    /// Number of base models (1 or more): the presets first, then random-search draws.
    pub max_models: usize,
    /// Whether to build the two stacked ensembles (all models, best of family).
    pub stacked_ensembles: bool,
    /// Bootstrap resamples for the RMSE CI95 (100 or more).
    pub bootstrap_resamples: usize,
}

impl Default for AutoMlParams {
    fn default() -> Self {
        AutoMlParams {
            folds: 10,
            fold_assignment: None,
            seed: 42,
            max_models: 20,
            stacked_ensembles: true,
            bootstrap_resamples: 2000,
        }
    }
}

impl AutoMlParams {
    /// Checks the settings against the data: folds, models, stratification.
    pub fn check(&self, data: &Dataset) -> Result<FoldAssignment> {
        crate::error::check_range("folds", self.folds as f64, 2.0, 1e6)?;
        crate::error::check_range("max_models", self.max_models as f64, 1.0, 1e4)?;
        crate::error::check_range(
            "bootstrap_resamples",
            self.bootstrap_resamples as f64,
            100.0,
            1e7,
        )?;
        let scheme = self.fold_assignment.unwrap_or(match data.task {
            Task::Regression => FoldAssignment::Modulo,
            Task::Classification => FoldAssignment::Stratified,
        });
        if scheme == FoldAssignment::Stratified && data.task == Task::Regression {
            return Err(MlError::InvalidParameter {
                field: "fold_assignment".into(),
                value: "stratified".into(),
                allowed: "`modulo`, `random` or `contiguous` for regression".into(),
            });
        }
        let rows = data.y.len();
        let min_class = match data.task {
            Task::Regression => rows,
            Task::Classification => {
                let pos = data.y.iter().filter(|&&v| v == 1.0).count();
                pos.min(rows - pos)
            }
        };
        // Every fold needs a row (regression), and for classification a row of each class
        // whatever the scheme: a fold without positives makes its AUC-PR meaningless.
        let needed = match data.task {
            Task::Regression => rows,
            Task::Classification => min_class,
        };
        if needed < self.folds {
            return Err(MlError::TooFewRows {
                rows,
                folds: self.folds,
                min_class,
            });
        }
        Ok(scheme)
    }
}

/// A progress report, sent after each fitted fold.
#[derive(Clone, Copy, Debug)]
pub struct Progress<'a> {
    /// Fits done so far.
    pub done: usize,
    /// Fits in the whole search.
    pub total: usize,
    /// The model whose fold just finished.
    pub model: &'a str,
}

/// One row of the leaderboard.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LeaderboardEntry {
    /// Model name, e.g. `GBM_1` or `StackedEnsemble_AllModels`.
    pub model: String,
    /// The CV metric (RMSE for regression, AUC-PR for classification).
    pub metric: f64,
    /// Wall seconds spent fitting its folds (summed over folds; for an ensemble, its
    /// metalearner only).
    pub seconds: f64,
    /// Hyper-parameters of a base model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub params: Option<ModelSpec>,
    /// Metalearner weights of an ensemble, by base model name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<(String, f64)>>,
}

/// Cross-validated regression metrics of the leader.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegressionMetrics {
    /// RMSE of the out-of-fold predictions.
    pub rmse: f64,
    /// Percentile-bootstrap CI95 of the RMSE, `[2.5 %, 97.5 %]`.
    pub rmse_ci95: [f64; 2],
}

impl RegressionMetrics {
    /// The metrics of predictions `p` of `y`; the CI from `resamples` bootstrap draws
    /// seeded with `seed`.
    pub fn of(y: &[f64], p: &[f64], resamples: usize, seed: u64) -> Self {
        RegressionMetrics {
            rmse: rmse(y, p),
            rmse_ci95: rmse_ci95(y, p, resamples, seed),
        }
    }
}

/// Classification metrics of one set of scores: the leader's out-of-fold predictions in a
/// [`CvReport`], a saved model's on held-out rows in a [`crate::ScoreReport`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClassificationMetrics {
    /// Area under the PR curve, H2O's (Davis–Goadrich) interpolation.
    pub aucpr: f64,
    /// Percentile-bootstrap CI95 of the AUC-PR, `[2.5 %, 97.5 %]`.
    pub aucpr_ci95: [f64; 2],
    /// Share of positive rows, the PR curve's floor.
    pub baseline: f64,
    /// Average precision (scikit-learn's step sum).
    pub average_precision: f64,
    /// Area under the ROC curve.
    pub auc: f64,
    /// Threshold maximising F1, with its confusion matrix.
    pub f1: ThresholdChoice,
    /// Threshold maximising F2, with its confusion matrix.
    pub f2: ThresholdChoice,
    /// The PR curve: `[precision, recall, threshold]` from the highest threshold down.
    pub pr_curve: Vec<[f64; 3]>,
}

impl ClassificationMetrics {
    /// The metrics of scores `p` (probabilities of class 1) of labels `y`; the CI from
    /// `resamples` bootstrap draws seeded with `seed`.
    pub fn of(y: &[f64], p: &[f64], resamples: usize, seed: u64) -> Self {
        let curve = BinaryCurve::new(y, p);
        ClassificationMetrics {
            aucpr: curve.aucpr(),
            aucpr_ci95: aucpr_ci95(y, p, resamples, seed),
            baseline: baseline(y),
            average_precision: curve.average_precision(),
            auc: curve.roc_auc(),
            f1: curve.best_f(1.0),
            f2: curve.best_f(2.0),
            pr_curve: curve.pr_curve(),
        }
    }
}

/// Outcome of [`cross_validate`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CvReport {
    /// The task.
    pub task: Task,
    /// Name of the ranking metric: `rmse` or `aucpr`.
    pub metric: String,
    /// Folds used.
    pub folds: usize,
    /// Fold assignment used.
    pub fold_assignment: FoldAssignment,
    /// Seed used.
    pub seed: u64,
    /// Rows.
    pub rows: usize,
    /// The leader's name (first row of the leaderboard).
    pub leader: String,
    /// Every model, best first.
    pub leaderboard: Vec<LeaderboardEntry>,
    /// The leader's metrics, for regression.
    pub regression: Option<RegressionMetrics>,
    /// The leader's metrics, for classification.
    pub classification: Option<ClassificationMetrics>,
    /// Models that failed to fit, with the reason; the search goes on without them.
    pub failed: Vec<(String, String)>,
    /// The leader's out-of-fold predictions, one per row.
    pub leader_oof: Vec<f64>,
}

/// A cross-validated candidate.
struct Scored {
    name: String,
    /// Index of a base model in the candidate list.
    candidate: Option<usize>,
    /// Base models of an ensemble: candidate indices, with the metalearner.
    ensemble: Option<(Vec<usize>, MetaLearner)>,
    oof: Vec<f64>,
    metric: f64,
    seconds: f64,
}

fn metric(task: Task, y: &[f64], p: &[f64]) -> f64 {
    match task {
        Task::Regression => rmse(y, p),
        Task::Classification => BinaryCurve::new(y, p).aucpr(),
    }
}

/// `a` ranks before `b`.
fn better(task: Task, a: f64, b: f64) -> bool {
    match task {
        Task::Regression => a < b,
        Task::Classification => a > b,
    }
}

/// Cross-validates every candidate and the stacked ensembles; no refit.
pub fn cross_validate(
    data: &Dataset,
    params: &AutoMlParams,
    progress: &(dyn Fn(Progress<'_>) + Sync),
) -> Result<CvReport> {
    Ok(search(data, params, progress)?.0)
}

/// Cross-validates, then refits the leader (for an ensemble: its base models with non-zero
/// weight and its metalearner) on all rows.
pub fn train(
    data: &Dataset,
    params: &AutoMlParams,
    progress: &(dyn Fn(Progress<'_>) + Sync),
) -> Result<(CvReport, TrainedModel)> {
    let (report, scored, specs) = search(data, params, progress)?;
    let leader = scored
        .iter()
        .find(|s| s.name == report.leader)
        .expect("the leader is one of the scored models");
    let cols = data.x.cols();
    let fit_all = |i: usize| -> Result<Fitted> {
        specs[i].fit(
            data.task,
            &data.x.values,
            cols,
            &data.y,
            model_seed(params.seed, i),
        )
    };
    let predictor = match &leader.ensemble {
        None => Predictor::Single(fit_all(
            leader.candidate.expect("a base leader is a candidate"),
        )?),
        Some((members, meta)) => {
            // Drop zero-weight members: they do not change the prediction.
            let keep: Vec<usize> = (0..members.len())
                .filter(|&j| meta.weights[j] > 0.0)
                .collect();
            let bases = keep
                .par_iter()
                .map(|&j| fit_all(members[j]))
                .collect::<Result<Vec<_>>>()?;
            let meta = MetaLearner {
                weights: keep.iter().map(|&j| meta.weights[j]).collect(),
                intercept: meta.intercept,
                logistic: meta.logistic,
            };
            Predictor::Stacked { bases, meta }
        }
    };
    let threshold = report.classification.as_ref().map(|c| c.f1.threshold);
    let model = TrainedModel::new(data, &report.leader, threshold, predictor);
    Ok((report, model))
}

/// A regressor whose out-of-fold RMSE exceeds this many standard deviations of the target
/// is left out of the leaderboard and the ensembles (reported under `failed`).
pub const BLOW_UP: f64 = 3.0;

fn model_seed(seed: u64, index: usize) -> u64 {
    seed.wrapping_mul(0x9e37_79b9_7f4a_7c15)
        .wrapping_add(index as u64 + 1)
}

type Searched = (CvReport, Vec<Scored>, Vec<ModelSpec>);

fn search(
    data: &Dataset,
    params: &AutoMlParams,
    progress: &(dyn Fn(Progress<'_>) + Sync),
) -> Result<Searched> {
    let scheme = params.check(data)?;
    let task = data.task;
    let (n, cols, k) = (data.y.len(), data.x.cols(), params.folds);
    let folds = assign_folds(&data.y, k, scheme, params.seed);
    let parts: Vec<(Vec<usize>, Vec<usize>)> = (0..k).map(|f| split(&folds, f)).collect();
    let specs = candidates(task, cols, params.max_models, params.seed);
    let mut names = Vec::with_capacity(specs.len());
    let mut counters = std::collections::HashMap::new();
    for s in &specs {
        let c = counters.entry(s.family()).or_insert(0);
        *c += 1;
        names.push(format!("{}_{}", s.family(), c));
    }

    // Every (model, fold) fit is independent and seeded, so the results do not depend on
    // the thread count; rayon's ordered collect keeps them in job order.
    let jobs: Vec<(usize, usize)> = (0..specs.len())
        .flat_map(|m| (0..k).map(move |f| (m, f)))
        .collect();
    let done = AtomicUsize::new(0);
    let results: Vec<Result<(Vec<f64>, f64)>> = jobs
        .par_iter()
        .map(|&(m, f)| {
            let (train, hold) = &parts[f];
            let tr = data.select(train);
            let ho = data.x.select(hold);
            let start = Instant::now();
            let seed = model_seed(params.seed, m);
            let out = specs[m]
                .fit(task, &tr.x.values, cols, &tr.y, seed)
                .and_then(|fit| fit.predict(&ho.values, cols));
            let seconds = start.elapsed().as_secs_f64();
            progress(Progress {
                done: done.fetch_add(1, Ordering::Relaxed) + 1,
                total: jobs.len(),
                model: &names[m],
            });
            out.map(|p| (p, seconds))
        })
        .collect();

    let mean = data.y.iter().sum::<f64>() / n as f64;
    let target_sd = (data.y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    let mut scored = Vec::new();
    let mut failed = Vec::new();
    for (m, chunk) in results.chunks(k).enumerate() {
        let mut oof = vec![0.0; n];
        let mut seconds = 0.0;
        let mut error = None;
        for (f, r) in chunk.iter().enumerate() {
            match r {
                Ok((p, s)) if p.iter().all(|v| v.is_finite()) => {
                    for (&i, &v) in parts[f].1.iter().zip(p) {
                        oof[i] = v;
                    }
                    seconds += s;
                }
                Ok(_) => error = Some("non-finite predictions".to_string()),
                Err(e) => error = Some(e.to_string()),
            }
        }
        let score = metric(task, &data.y, &oof);
        // A regressor off by more than 3 standard deviations of the target has blown up
        // (it extrapolates wildly in some fold): a bug of its fit, not a candidate to rank
        // or to stack.
        if task == Task::Regression
            && error.is_none()
            && target_sd > 0.0
            && score > BLOW_UP * target_sd
        {
            error = Some(format!(
                "out-of-fold RMSE {score:.4e} is above {BLOW_UP} times the target's standard deviation ({target_sd:.4e}): left out"
            ));
        }
        if let Some(e) = error {
            failed.push((names[m].clone(), e));
            continue;
        }
        scored.push(Scored {
            name: names[m].clone(),
            candidate: Some(m),
            ensemble: None,
            metric: score,
            oof,
            seconds,
        });
    }
    if scored.is_empty() {
        return Err(MlError::Fit {
            model: "every candidate".into(),
            message: failed
                .iter()
                .map(|(m, e)| format!("{m}: {e}"))
                .collect::<Vec<_>>()
                .join("; "),
        });
    }

    if params.stacked_ensembles && scored.len() >= 2 {
        let all: Vec<usize> = (0..scored.len()).collect();
        let mut best_of_family: Vec<usize> = Vec::new();
        let family = |s: &Scored| s.candidate.map(|c| specs[c].family());
        for (i, s) in scored.iter().enumerate() {
            match best_of_family
                .iter()
                .position(|&j| family(&scored[j]) == family(s))
            {
                Some(p) if better(task, s.metric, scored[best_of_family[p]].metric) => {
                    best_of_family[p] = i
                }
                Some(_) => {}
                None => best_of_family.push(i),
            }
        }
        best_of_family.sort_unstable();
        for (label, members) in [("AllModels", all), ("BestOfFamily", best_of_family)] {
            if members.len() >= 2 {
                let e = stack(data, &parts, &scored, &members);
                scored.push(Scored {
                    name: format!("StackedEnsemble_{label}"),
                    ..e
                });
            }
        }
    }

    // Rank; a stable sort keeps candidate order between equal metrics.
    let mut order: Vec<usize> = (0..scored.len()).collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (scored[a].metric, scored[b].metric);
        match task {
            Task::Regression => x.total_cmp(&y),
            Task::Classification => y.total_cmp(&x),
        }
    });
    let leaderboard: Vec<LeaderboardEntry> = order
        .iter()
        .map(|&i| {
            let s = &scored[i];
            LeaderboardEntry {
                model: s.name.clone(),
                metric: s.metric,
                seconds: s.seconds,
                params: s.candidate.map(|c| specs[c].clone()),
                weights: s.ensemble.as_ref().map(|(members, meta)| {
                    members
                        .iter()
                        .zip(&meta.weights)
                        .map(|(&j, &w)| (names[j].clone(), w))
                        .collect()
                }),
            }
        })
        .collect();
    let lead = &scored[order[0]];
    let (regression, classification) = match task {
        Task::Regression => (
            Some(RegressionMetrics::of(
                &data.y,
                &lead.oof,
                params.bootstrap_resamples,
                params.seed,
            )),
            None,
        ),
        Task::Classification => (
            None,
            Some(ClassificationMetrics::of(
                &data.y,
                &lead.oof,
                params.bootstrap_resamples,
                params.seed,
            )),
        ),
    };
    let report = CvReport {
        task,
        metric: match task {
            Task::Regression => "rmse".into(),
            Task::Classification => "aucpr".into(),
        },
        folds: k,
        fold_assignment: scheme,
        seed: params.seed,
        rows: n,
        leader: lead.name.clone(),
        leaderboard,
        regression,
        classification,
        failed,
        leader_oof: lead.oof.clone(),
    };
    Ok((report, scored, specs))
}

/// Cross-validates a stacked ensemble of `members` (indices into `scored`): for each fold,
/// the metalearner is fitted on the other folds' out-of-fold predictions and predicts the
/// held-out fold (H2O's way of scoring an ensemble). The returned metalearner is fitted on
/// every row.
fn stack(
    data: &Dataset,
    parts: &[(Vec<usize>, Vec<usize>)],
    scored: &[Scored],
    members: &[usize],
) -> Scored {
    let task = data.task;
    let logistic = task == Task::Classification;
    let m = members.len();
    let n = data.y.len();
    let level_one: Vec<f64> = (0..n)
        .flat_map(|i| members.iter().map(move |&j| scored[j].oof[i]))
        .collect();
    let start = Instant::now();
    let rows = |idx: &[usize]| -> Vec<f64> {
        idx.iter()
            .flat_map(|&i| level_one[i * m..(i + 1) * m].iter().copied())
            .collect()
    };
    let mut oof = vec![0.0; n];
    for (train, hold) in parts {
        let y: Vec<f64> = train.iter().map(|&i| data.y[i]).collect();
        let meta = MetaLearner::fit(&rows(train), m, &y, logistic);
        for (&i, p) in hold.iter().zip(meta.predict(&rows(hold))) {
            oof[i] = p;
        }
    }
    let meta = MetaLearner::fit(&level_one, m, &data.y, logistic);
    Scored {
        name: String::new(),
        candidate: None,
        ensemble: Some((
            members
                .iter()
                .map(|&j| scored[j].candidate.expect("members are base models"))
                .collect(),
            meta,
        )),
        metric: metric(task, &data.y, &oof),
        oof,
        seconds: start.elapsed().as_secs_f64(),
    }
}
