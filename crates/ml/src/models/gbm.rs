//! Gradient-boosted trees from forust (XGBoost's algorithm), run on one thread so that a
//! search parallelises over models and folds instead.

use super::GbmParams;
use crate::data::Task;
use forust_ml::objective::ObjectiveType;
use forust_ml::{GradientBooster, Matrix};
use serde::{Deserialize, Serialize};

/// A fitted booster; for classification its raw output (log-odds) goes through the logistic
/// function.
#[derive(Serialize, Deserialize)]
pub struct GbmFit {
    /// The forust booster.
    pub booster: GradientBooster,
    /// Whether the output is a log-odds.
    pub logistic: bool,
}

impl std::fmt::Debug for GbmFit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GbmFit")
            .field("trees", &self.booster.trees.len())
            .field("logistic", &self.logistic)
            .finish()
    }
}

/// forust reads column-major matrices.
fn column_major(x: &[f64], cols: usize) -> Vec<f64> {
    let rows = x.len() / cols;
    let mut out = vec![0.0; x.len()];
    for (i, row) in x.chunks_exact(cols).enumerate() {
        for (j, &v) in row.iter().enumerate() {
            out[j * rows + i] = v;
        }
    }
    out
}

impl GbmFit {
    pub(crate) fn fit(
        task: Task,
        x: &[f64],
        cols: usize,
        y: &[f64],
        p: &GbmParams,
        seed: u64,
    ) -> Result<Self, String> {
        let logistic = task == Task::Classification;
        let objective = if logistic {
            ObjectiveType::LogLoss
        } else {
            ObjectiveType::SquaredLoss
        };
        let data = column_major(x, cols);
        let matrix = Matrix::new(&data, y.len(), cols);
        let mut booster = GradientBooster::default()
            .set_objective_type(objective)
            .set_iterations(p.rounds)
            .set_learning_rate(p.learning_rate as f32)
            .set_max_depth(p.max_depth)
            .set_subsample(p.subsample as f32)
            .set_colsample_bytree(p.colsample)
            .set_l2(p.l2 as f32)
            .set_min_leaf_weight(p.min_leaf_weight as f32)
            .set_initialize_base_score(true)
            .set_seed(seed)
            .set_parallel(false);
        booster
            .fit_unweighted(&matrix, y, None)
            .map_err(|e| e.to_string())?;
        Ok(GbmFit { booster, logistic })
    }

    pub(crate) fn predict(&self, x: &[f64], cols: usize) -> Vec<f64> {
        let data = column_major(x, cols);
        let matrix = Matrix::new(&data, x.len() / cols, cols);
        let raw = self.booster.predict(&matrix, false);
        if self.logistic {
            raw.into_iter().map(|r| 1.0 / (1.0 + (-r).exp())).collect()
        } else {
            raw
        }
    }
}
