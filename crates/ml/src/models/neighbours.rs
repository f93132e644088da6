//! k nearest neighbours on standardised features, from smartcore.

use super::{dense, Standardizer};
use serde::{Deserialize, Serialize};
use smartcore::linalg::basic::matrix::DenseMatrix;
use smartcore::metrics::distance::euclidian::Euclidian;
use smartcore::neighbors::knn_regressor::{KNNRegressor, KNNRegressorParameters};
use smartcore::neighbors::KNNWeightFunction;

type Knn = KNNRegressor<f64, f64, DenseMatrix<f64>, Vec<f64>, Euclidian<f64>>;

/// A fitted k-NN model: the scaling and smartcore's search structure over the training rows.
#[derive(Debug, Serialize, Deserialize)]
pub struct KnnFit {
    /// Feature scaling learnt on the training rows.
    pub scaling: Standardizer,
    /// smartcore's regressor.
    pub model: Knn,
}

impl KnnFit {
    pub(crate) fn fit(
        x: &[f64],
        cols: usize,
        y: &[f64],
        k: usize,
        distance_weighted: bool,
    ) -> Result<Self, String> {
        let scaling = Standardizer::fit(x, cols);
        let z = dense(&scaling.apply(x), cols)?;
        let weight = if distance_weighted {
            KNNWeightFunction::Distance
        } else {
            KNNWeightFunction::Uniform
        };
        let k = k.min(y.len());
        let params = KNNRegressorParameters::default()
            .with_k(k)
            .with_weight(weight);
        let model = Knn::fit(&z, &y.to_vec(), params).map_err(|e| e.to_string())?;
        Ok(KnnFit { scaling, model })
    }

    pub(crate) fn predict(&self, x: &[f64], cols: usize) -> Result<Vec<f64>, String> {
        let z = dense(&self.scaling.apply(x), cols)?;
        self.model.predict(&z).map_err(|e| e.to_string())
    }
}
