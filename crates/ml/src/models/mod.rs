//! Model families: their hyper-parameters ([`ModelSpec`]) and fitted forms ([`Fitted`]).
//!
//! Every family fits on a row-major matrix and predicts one value per row: the target for
//! regression, the probability of class 1 for classification. Families without a native
//! probability (forests, extra trees, k-NN) are regressors on the 0/1 target, whose mean
//! over a leaf or a neighbourhood is a class-1 frequency.

mod additive;
mod gbm;
pub(crate) mod glmnet;
mod linear;
mod neighbours;
mod tree;
mod trees;

pub use additive::{AdditiveFit, SQUARE_CLIP};
pub use gbm::GbmFit;
pub use linear::{LinearFit, INNER_FOLDS, PATH_LENGTH};
pub use neighbours::KnnFit;
pub use tree::{Node, Rule, Tree};
pub use trees::TreesFit;

use crate::data::Task;
use crate::error::{MlError, Result};
use serde::{Deserialize, Serialize};

/// One model family with its hyper-parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "family", rename_all = "snake_case", deny_unknown_fields)]
pub enum ModelSpec {
    /// Regularised linear model on standardised features: elastic net (smartcore) for
    /// regression, L2-penalised logistic regression (smartcore) for classification.
    Glm {
        /// Penalty strength (> 0 for elastic net; ≥ 0 for logistic).
        alpha: f64,
        /// L1 share of the elastic-net penalty, 0–1 (regression only; 0 for logistic).
        l1_ratio: f64,
    },
    /// Regularised linear model whose penalty is chosen on a regularisation path by
    /// inner cross-validation (glmnet's coordinate descent; H2O's GLM with `lambda_search`):
    /// elastic net for regression, penalised logistic regression for classification.
    GlmPath {
        /// L1 share of the elastic-net penalty, 0–1 (0 is a ridge, 1 the lasso).
        l1_ratio: f64,
    },
    /// An additive model on a fixed basis of each standardised feature `z`: `z`, `tanh z`
    /// and `min(|z|, 3)²`, fitted as [`ModelSpec::GlmPath`] on the expanded columns
    /// ([`AdditiveFit`]). It bends each feature's effect (a saturating and a symmetric
    /// term) where a straight line cannot, and stays bounded off the training range.
    GamPath {
        /// L1 share of the elastic-net penalty, 0–1.
        l1_ratio: f64,
    },
    /// Random forest of CART trees on bootstrap samples (smartcore).
    RandomForest(TreeParams),
    /// Extremely randomised trees: random split points, whole sample (smartcore).
    ExtraTrees(TreeParams),
    /// Gradient-boosted trees, XGBoost's algorithm (forust): squared loss or log loss.
    Gbm(GbmParams),
    /// k nearest neighbours on standardised features, Euclidean distance (smartcore).
    Knn {
        /// Neighbours (≥ 1).
        k: usize,
        /// Weight neighbours by inverse distance instead of uniformly.
        distance_weighted: bool,
    },
}

/// Hyper-parameters of the two tree ensembles.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TreeParams {
    /// Number of trees (≥ 1).
    pub trees: usize,
    /// Share of the features tried at each split, (0, 1]; at least one feature.
    pub feature_fraction: f64,
    /// Minimum rows in a leaf (≥ 1).
    pub min_samples_leaf: usize,
    /// Maximum depth (1–64).
    pub max_depth: u16,
}

/// Hyper-parameters of gradient boosting.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GbmParams {
    /// Boosting rounds (≥ 1).
    pub rounds: usize,
    /// Learning rate, (0, 1].
    pub learning_rate: f64,
    /// Maximum tree depth (1–16).
    pub max_depth: usize,
    /// Row subsample per round, (0, 1].
    pub subsample: f64,
    /// Column subsample per tree, (0, 1].
    pub colsample: f64,
    /// L2 penalty on leaf weights (≥ 0).
    pub l2: f64,
    /// Minimum hessian sum in a leaf (≥ 0).
    pub min_leaf_weight: f64,
}

impl ModelSpec {
    /// The family's name, as in leaderboards (`GLM`, `DRF`, `XRT`, `GBM`, `KNN`, after H2O).
    pub fn family(&self) -> &'static str {
        match self {
            ModelSpec::Glm { .. } | ModelSpec::GlmPath { .. } => "GLM",
            ModelSpec::GamPath { .. } => "GAM",
            ModelSpec::RandomForest(_) => "DRF",
            ModelSpec::ExtraTrees(_) => "XRT",
            ModelSpec::Gbm(_) => "GBM",
            ModelSpec::Knn { .. } => "KNN",
        }
    }

    /// Checks every hyper-parameter against its documented range.
    pub fn check(&self, task: Task) -> Result<()> {
        use crate::error::check_range as range;
        match *self {
            ModelSpec::Glm { alpha, l1_ratio } => {
                range("glm.alpha", alpha, 0.0, 1e6)?;
                let max_l1 = if task == Task::Classification {
                    0.0
                } else {
                    1.0
                };
                range("glm.l1_ratio", l1_ratio, 0.0, max_l1)
            }
            ModelSpec::GlmPath { l1_ratio } => range("glm.l1_ratio", l1_ratio, 0.0, 1.0),
            ModelSpec::GamPath { l1_ratio } => range("gam.l1_ratio", l1_ratio, 0.0, 1.0),
            ModelSpec::RandomForest(p) | ModelSpec::ExtraTrees(p) => {
                range("trees", p.trees as f64, 1.0, 5000.0)?;
                range("feature_fraction", p.feature_fraction, 1e-9, 1.0)?;
                range("min_samples_leaf", p.min_samples_leaf as f64, 1.0, 1e6)?;
                range("max_depth", f64::from(p.max_depth), 1.0, 64.0)
            }
            ModelSpec::Gbm(p) => {
                range("gbm.rounds", p.rounds as f64, 1.0, 10000.0)?;
                range("gbm.learning_rate", p.learning_rate, 1e-6, 1.0)?;
                range("gbm.max_depth", p.max_depth as f64, 1.0, 16.0)?;
                range("gbm.subsample", p.subsample, 1e-3, 1.0)?;
                range("gbm.colsample", p.colsample, 1e-3, 1.0)?;
                range("gbm.l2", p.l2, 0.0, 1e6)?;
                range("gbm.min_leaf_weight", p.min_leaf_weight, 0.0, 1e6)
            }
            ModelSpec::Knn { k, .. } => range("knn.k", k as f64, 1.0, 1e6),
        }
    }

    /// Fits on `x` (row-major, `cols` columns) and `y`; `seed` drives every random choice.
    pub fn fit(&self, task: Task, x: &[f64], cols: usize, y: &[f64], seed: u64) -> Result<Fitted> {
        self.check(task)?;
        let fail = |message: String| MlError::Fit {
            model: self.family().into(),
            message,
        };
        Ok(match self {
            ModelSpec::Glm { alpha, l1_ratio } => {
                Fitted::Linear(LinearFit::fit(task, x, cols, y, *alpha, *l1_ratio).map_err(fail)?)
            }
            ModelSpec::GlmPath { l1_ratio } => {
                Fitted::Linear(LinearFit::fit_path(task, x, cols, y, *l1_ratio).map_err(fail)?)
            }
            ModelSpec::GamPath { l1_ratio } => {
                Fitted::Additive(AdditiveFit::fit_path(task, x, cols, y, *l1_ratio).map_err(fail)?)
            }
            ModelSpec::RandomForest(p) => {
                Fitted::Trees(TreesFit::fit(task, false, x, cols, y, p, seed).map_err(fail)?)
            }
            ModelSpec::ExtraTrees(p) => {
                Fitted::Trees(TreesFit::fit(task, true, x, cols, y, p, seed).map_err(fail)?)
            }
            ModelSpec::Gbm(p) => Fitted::Gbm(Box::new(
                GbmFit::fit(task, x, cols, y, p, seed).map_err(fail)?,
            )),
            ModelSpec::Knn {
                k,
                distance_weighted,
            } => Fitted::Knn(KnnFit::fit(x, cols, y, *k, *distance_weighted).map_err(fail)?),
        })
    }
}

/// A fitted model of any family.
#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "family", rename_all = "snake_case")]
pub enum Fitted {
    /// Linear or logistic.
    Linear(LinearFit),
    /// Linear or logistic on an expanded basis of each feature.
    Additive(AdditiveFit),
    /// Random forest or extra trees.
    Trees(TreesFit),
    /// Gradient boosting.
    Gbm(Box<GbmFit>),
    /// k nearest neighbours.
    Knn(KnnFit),
}

impl Fitted {
    /// Checks the model's parameters against `features` inputs, as a saved file must
    /// hold: per-feature parameters (weights, scaling, stored rows) of that length, trees
    /// whose splits name those features and whose children point within the tree.
    pub fn check(&self, features: usize) -> std::result::Result<(), String> {
        let lengths = |what: &str, ls: &[usize]| {
            match ls.iter().find(|&&k| k != features) {
            Some(k) => Err(format!(
                "a {what} model has {k} per-feature parameters but the file names {features} features"
            )),
            None => Ok(()),
        }
        };
        let trees = |what: &str, ts: &[Tree]| {
            if ts.is_empty() {
                return Err(format!("a {what} model has no trees"));
            }
            ts.iter().enumerate().try_for_each(|(i, t)| {
                t.check(features)
                    .map_err(|e| format!("{what} tree {i}: {e}"))
            })
        };
        match self {
            Fitted::Linear(m) => lengths(
                "linear",
                &[m.weights.len(), m.scaling.mean.len(), m.scaling.scale.len()],
            ),
            Fitted::Additive(m) => {
                lengths("additive", &[m.scaling.mean.len(), m.scaling.scale.len()])?;
                let basis = additive::BASIS * features;
                let inner = &m.linear;
                match [inner.weights.len(), inner.scaling.mean.len(), inner.scaling.scale.len()]
                    .into_iter()
                    .find(|&k| k != basis)
                {
                    Some(k) => Err(format!(
                        "an additive model has {k} basis parameters but {features} features need {basis}"
                    )),
                    None => Ok(()),
                }
            }
            Fitted::Knn(m) => {
                lengths("k-NN", &[m.scaling.mean.len(), m.scaling.scale.len()])?;
                m.check_rows(features)
            }
            Fitted::Trees(m) => trees("tree-ensemble", &m.trees),
            Fitted::Gbm(m) => trees("boosting", &m.trees),
        }
    }

    /// One prediction per row of `x` (row-major, `cols` columns): the target for regression,
    /// the probability of class 1 for classification.
    pub fn predict(&self, x: &[f64], cols: usize) -> Result<Vec<f64>> {
        let out = match self {
            Fitted::Linear(m) => Ok(m.predict(x, cols)),
            Fitted::Additive(m) => Ok(m.predict(x, cols)),
            Fitted::Trees(m) => m.predict(x, cols),
            Fitted::Gbm(m) => Ok(m.predict(x, cols)),
            Fitted::Knn(m) => m.predict(x, cols),
        };
        out.map_err(|message| MlError::Fit {
            model: "predict".into(),
            message,
        })
    }
}

/// Column means and standard deviations of a training matrix (1 where a column is
/// constant), applied to new rows so that distances and penalties see unit scales.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Standardizer {
    /// Column means.
    pub mean: Vec<f64>,
    /// Column standard deviations.
    pub scale: Vec<f64>,
}

impl Standardizer {
    /// Learns the scaling of `x`.
    pub fn fit(x: &[f64], cols: usize) -> Self {
        let n = (x.len() / cols) as f64;
        let mut mean = vec![0.0; cols];
        for row in x.chunks_exact(cols) {
            for (m, v) in mean.iter_mut().zip(row) {
                *m += v / n;
            }
        }
        let mut scale = vec![0.0; cols];
        for row in x.chunks_exact(cols) {
            for j in 0..cols {
                scale[j] += (row[j] - mean[j]).powi(2) / n;
            }
        }
        for s in &mut scale {
            *s = if *s > 0.0 { s.sqrt() } else { 1.0 };
        }
        Standardizer { mean, scale }
    }

    /// The scaled copy of `x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let cols = self.mean.len();
        let mut out = x.to_vec();
        for row in out.chunks_exact_mut(cols) {
            for j in 0..cols {
                row[j] = (row[j] - self.mean[j]) / self.scale[j];
            }
        }
        out
    }
}

/// smartcore's dense matrix from row-major values.
pub(crate) fn dense(
    x: &[f64],
    cols: usize,
) -> std::result::Result<smartcore::linalg::basic::matrix::DenseMatrix<f64>, String> {
    smartcore::linalg::basic::matrix::DenseMatrix::new(x.len() / cols, cols, x.to_vec(), false)
        .map_err(|e| e.to_string())
}

/// Random rows for the own-form tests: `rows × cols` values in [−1, 1) and a target that
/// depends on them, non-linearly, plus noise.
#[cfg(test)]
pub(crate) fn test_rows(rows: usize, cols: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let x: Vec<f64> = (0..rows * cols)
        .map(|_| rng.gen_range(-1.0f64..1.0))
        .collect();
    let y = x
        .chunks_exact(cols)
        .map(|r| {
            100.0 + 3.0 * r[0] - 2.0 * r[1] * r[1]
                + (4.0 * r[2]).sin()
                + 0.1 * rng.gen_range(-1.0..1.0)
        })
        .collect();
    (x, y)
}
