//! # panhead-ml
//!
//! Rust-native automated model search, the job H2O AutoML did in the paper (Blanco et al.
//! 2022, Section 5.2): regressors of the stagger amplitude and centre from the Table 3
//! features, and the faulty steady-arm classifier from the Table 4 features.
//!
//! ## What a search does
//! 1. One fold assignment ([`FoldAssignment`]: modulo as H2O does, random, or stratified)
//!    is shared by every model.
//! 2. Candidates ([`search`]): presets of six families — a regularised linear model (GLM),
//!    the same on a fixed additive basis of each feature (GAM),
//!    random forest (DRF), extremely randomised trees (XRT), gradient boosting (GBM) and
//!    k nearest neighbours (KNN) — then a seeded random search over a documented grid.
//! 3. Every candidate is cross-validated, in parallel over models and folds; its
//!    out-of-fold predictions give its metric.
//! 4. Two stacked ensembles (all models, best of family) combine the out-of-fold
//!    predictions with a non-negative linear metalearner ([`MetaLearner`]; logit inputs for
//!    classification), scored by cross-validating the metalearner on the same folds.
//! 5. The leaderboard ranks everything; [`train`] refits the leader on all rows.
//! 6. A saved model is scored on held-out rows by [`score()`] (the same metrics), and its
//!    features ranked by [`permutation_importance`].
//!
//! ## Conventions
//! - Regression is ranked by RMSE (lower is better), with a seeded percentile-bootstrap
//!   CI95. Classification is ranked by AUC-PR as H2O computes it
//!   ([`BinaryCurve::aucpr`]); class 1 is the positive class (`faulty`), models give its
//!   probability, and a row is positive when its probability is at or above a threshold.
//! - Every random draw comes from [`AutoMlParams::seed`]; each (model, fold) fit is seeded
//!   on its own, so results do not depend on the number of threads. Only the `seconds`
//!   column of the leaderboard varies between runs.
//!
//! ## Example
//! ```
//! use panhead_ml::{cross_validate, AutoMlParams, Dataset, Features, Task};
//!
//! // y = 3 x0 − 2 x1 on a small grid.
//! let mut values = Vec::new();
//! let mut y = Vec::new();
//! for i in 0..40 {
//!     let (a, b) = ((i % 7) as f64, (i / 7) as f64);
//!     values.extend([a, b]);
//!     y.push(3.0 * a - 2.0 * b);
//! }
//! let x = Features::new(vec!["x0".into(), "x1".into()], values)?;
//! let data = Dataset::new(x, y, "y", Task::Regression)?;
//! let mut params = AutoMlParams::default();
//! (params.folds, params.max_models) = (5, 3);
//! let report = cross_validate(&data, &params, &|_| {})?;
//! assert!(report.regression.unwrap().rmse < 0.1); // the GLM recovers the plane
//! # Ok::<(), panhead_ml::MlError>(())
//! ```
#![warn(missing_docs)]

pub mod automl;
pub mod data;
pub mod error;
pub mod folds;
pub mod importance;
pub mod metrics;
pub mod models;
pub mod predictor;
pub mod report;
pub mod score;
pub mod search;
pub mod stack;

pub use automl::{
    cross_validate, train, AutoMlParams, ClassificationMetrics, CvReport, LeaderboardEntry,
    Progress, RegressionMetrics, BLOW_UP,
};
pub use data::{Dataset, Features, Task};
pub use error::{MlError, Result};
pub use folds::{assign_folds, FoldAssignment};
pub use importance::{permutation_importance, Importance};
pub use metrics::{aucpr_ci95, baseline, rmse, rmse_ci95, BinaryCurve, Confusion, ThresholdChoice};
pub use models::{Fitted, GbmParams, ModelSpec, Node, Rule, Tree, TreeParams};
pub use predictor::{Predictor, TrainedModel};
pub use report::{predictions_csv, ScoreTable};
pub use score::{score, ScoreReport};
pub use stack::MetaLearner;
