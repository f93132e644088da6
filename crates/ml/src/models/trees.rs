//! Random forest and extremely randomised trees, from smartcore (regression trees; on a 0/1
//! target their leaf means are class-1 frequencies).

use super::{dense, TreeParams};
use serde::{Deserialize, Serialize};
use smartcore::ensemble::extra_trees_regressor::{
    ExtraTreesRegressor, ExtraTreesRegressorParameters,
};
use smartcore::ensemble::random_forest_regressor::{
    RandomForestRegressor, RandomForestRegressorParameters,
};
use smartcore::linalg::basic::matrix::DenseMatrix;

type Forest = RandomForestRegressor<f64, f64, DenseMatrix<f64>, Vec<f64>>;
type Extra = ExtraTreesRegressor<f64, f64, DenseMatrix<f64>, Vec<f64>>;

/// A fitted tree ensemble.
#[derive(Debug, Serialize, Deserialize)]
pub enum TreesFit {
    /// Random forest.
    Forest(Forest),
    /// Extra trees.
    Extra(Extra),
}

impl TreesFit {
    pub(crate) fn fit(
        extra: bool,
        x: &[f64],
        cols: usize,
        y: &[f64],
        p: &TreeParams,
        seed: u64,
    ) -> Result<Self, String> {
        let m = ((p.feature_fraction * cols as f64).round() as usize).clamp(1, cols);
        let xm = dense(x, cols)?;
        let y = y.to_vec();
        let err = |e: smartcore::error::Failed| e.to_string();
        Ok(if extra {
            let params = ExtraTreesRegressorParameters {
                max_depth: Some(p.max_depth),
                min_samples_leaf: p.min_samples_leaf,
                min_samples_split: 2 * p.min_samples_leaf,
                n_trees: p.trees,
                m: Some(m),
                keep_samples: false,
                seed,
            };
            TreesFit::Extra(Extra::fit(&xm, &y, params).map_err(err)?)
        } else {
            let params = RandomForestRegressorParameters {
                max_depth: Some(p.max_depth),
                min_samples_leaf: p.min_samples_leaf,
                min_samples_split: 2 * p.min_samples_leaf,
                n_trees: p.trees,
                m: Some(m),
                keep_samples: false,
                seed,
            };
            TreesFit::Forest(Forest::fit(&xm, &y, params).map_err(err)?)
        })
    }

    pub(crate) fn predict(&self, x: &[f64], cols: usize) -> Result<Vec<f64>, String> {
        let xm = dense(x, cols)?;
        match self {
            TreesFit::Forest(m) => m.predict(&xm),
            TreesFit::Extra(m) => m.predict(&xm),
        }
        .map_err(|e| e.to_string())
    }
}
