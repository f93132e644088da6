//! A saved model on labelled held-out rows: the metrics `cross_validate` gives its leader,
//! and the confusion matrix at the model's own threshold.

use crate::automl::{ClassificationMetrics, RegressionMetrics};
use crate::data::{Dataset, Task};
use crate::error::{MlError, Result};
use crate::metrics::{BinaryCurve, Confusion};
use crate::predictor::TrainedModel;
use serde::{Deserialize, Serialize};

/// What [`score`] measures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScoreReport {
    /// The task.
    pub task: Task,
    /// The target column.
    pub target: String,
    /// Rows scored.
    pub rows: usize,
    /// Regression: RMSE and its bootstrap CI95.
    pub regression: Option<RegressionMetrics>,
    /// Classification: AUC-PR with its CI95, baseline, the thresholds that maximise F1
    /// and F2 on these rows, the PR curve.
    pub classification: Option<ClassificationMetrics>,
    /// Classification: the model's saved threshold (its CV F1 threshold) and the
    /// confusion matrix it gives here.
    pub at_model_threshold: Option<(f64, Confusion)>,
    /// One prediction per row (the target, or the probability of class 1).
    pub predictions: Vec<f64>,
}

/// Scores `model` on `data`; the CIs from `resamples` bootstrap draws seeded with `seed`.
/// The data's task and target must be the model's, and its features the model's (by
/// name, in order: [`crate::Features::from_csv_columns`] reads them so).
pub fn score(
    model: &TrainedModel,
    data: &Dataset,
    resamples: usize,
    seed: u64,
) -> Result<ScoreReport> {
    crate::error::check_range("bootstrap_resamples", resamples as f64, 100.0, 1e7)?;
    if data.task != model.task || data.target != model.target {
        return Err(MlError::InvalidParameter {
            field: "data".into(),
            value: format!("{:?} target `{}`", data.task, data.target),
            allowed: format!("the model's: {:?} target `{}`", model.task, model.target),
        });
    }
    // One row resampled is that row again: its "interval" would be a point.
    if data.y.len() < 2 {
        return Err(MlError::InvalidParameter {
            field: "data".into(),
            value: format!("{} row", data.y.len()),
            allowed: "at least 2 rows (a bootstrap CI95 needs more than one)".into(),
        });
    }
    let p = model.predict(&data.x)?;
    let (regression, classification, at) = match data.task {
        Task::Regression => (
            Some(RegressionMetrics::of(&data.y, &p, resamples, seed)),
            None,
            None,
        ),
        Task::Classification => {
            let at = model
                .threshold
                .map(|t| (t, BinaryCurve::confusion(&data.y, &p, t)));
            (
                None,
                Some(ClassificationMetrics::of(&data.y, &p, resamples, seed)),
                at,
            )
        }
    };
    Ok(ScoreReport {
        task: data.task,
        target: data.target.clone(),
        rows: data.y.len(),
        regression,
        classification,
        at_model_threshold: at,
        predictions: p,
    })
}
