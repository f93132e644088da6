//! Linear models on standardised features: at a fixed penalty, elastic net (regression)
//! and L2 logistic regression (classification) from smartcore; with the penalty chosen on
//! a regularisation path by inner cross-validation, glmnet's coordinate descent
//! ([`super::glmnet`]).

use super::{dense, Standardizer};
use crate::data::Task;
use serde::{Deserialize, Serialize};
use smartcore::linalg::basic::arrays::Array;
use smartcore::linalg::basic::matrix::DenseMatrix;
use smartcore::linear::elastic_net::{ElasticNet, ElasticNetParameters};
use smartcore::linear::logistic_regression::{LogisticRegression, LogisticRegressionParameters};

/// Folds of the inner cross-validation that picks a path's strength.
pub const INNER_FOLDS: usize = 10;
/// Strengths on a path.
pub const PATH_LENGTH: usize = 100;

/// A fitted linear model on standardised features: `η = b + w·z`; the prediction is `η`
/// (regression) or `1 / (1 + e^−η)` (classification).
///
/// smartcore's logistic regression predicts labels only; its coefficients are kept here so
/// that probabilities can be formed (class 1 is smartcore's second sorted class).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LinearFit {
    /// Feature scaling learnt on the training rows.
    pub scaling: Standardizer,
    /// Coefficients on the standardised features.
    pub weights: Vec<f64>,
    /// Intercept.
    pub intercept: f64,
    /// Whether the output goes through the logistic function.
    pub logistic: bool,
}

impl LinearFit {
    pub(crate) fn fit(
        task: Task,
        x: &[f64],
        cols: usize,
        y: &[f64],
        alpha: f64,
        l1_ratio: f64,
    ) -> Result<Self, String> {
        let scaling = Standardizer::fit(x, cols);
        let z = dense(&scaling.apply(x), cols)?;
        let (weights, intercept): (Vec<f64>, f64) = match task {
            Task::Regression => {
                // The features are centred by the standardisation; the target is centred
                // here, so the fit sees only deviations and a constant added to the target
                // moves the intercept alone (smartcore's elastic net does not centre it).
                let mean = y.iter().sum::<f64>() / y.len() as f64;
                let yc: Vec<f64> = y.iter().map(|v| v - mean).collect();
                let params = ElasticNetParameters::default()
                    .with_alpha(alpha)
                    .with_l1_ratio(l1_ratio)
                    .with_normalize(false)
                    .with_max_iter(2000);
                let m = ElasticNet::fit(&z, &yc, params).map_err(|e| e.to_string())?;
                let c = m.coefficients();
                (
                    (0..cols).map(|j| *c.get((j, 0))).collect(),
                    *m.intercept() + mean,
                )
            }
            Task::Classification => {
                let labels: Vec<i32> = y.iter().map(|&v| v as i32).collect();
                let params = LogisticRegressionParameters::default().with_alpha(alpha);
                let m: LogisticRegression<f64, i32, DenseMatrix<f64>, Vec<i32>> =
                    LogisticRegression::fit(&z, &labels, params).map_err(|e| e.to_string())?;
                let c = m.coefficients();
                (
                    (0..cols).map(|j| *c.get((0, j))).collect(),
                    *m.intercept().get((0, 0)),
                )
            }
        };
        if !weights.iter().all(|w: &f64| w.is_finite()) || !intercept.is_finite() {
            return Err("the solver returned non-finite coefficients".into());
        }
        Ok(LinearFit {
            scaling,
            weights,
            intercept,
            logistic: task == Task::Classification,
        })
    }

    /// Fits with the penalty chosen on a path: the strengths from `λ_max` down (100 values
    /// to `λ_max·10⁻⁴`, or `10⁻²` when there are fewer rows than features), each scored by
    /// [`INNER_FOLDS`]-fold cross-validation inside the training rows (modulo folds, each
    /// fold standardised on its own training part), the strength of least mean validation
    /// loss (squared error, or log loss) refitted on all rows.
    pub(crate) fn fit_path(
        task: Task,
        x: &[f64],
        cols: usize,
        y: &[f64],
        l1_ratio: f64,
    ) -> Result<Self, String> {
        use super::glmnet::{gaussian_path, lambda_max, lambdas, logistic_path, mean_log_loss};
        use super::glmnet::{PathFit, IRLS_TOL, THRESH};
        let n = y.len();
        if n < 4 {
            return Err(format!("{n} rows: a regularisation path needs at least 4"));
        }
        let logistic = task == Task::Classification;
        let fits_on = |z: &[f64], y: &[f64], grid: &[f64]| -> Vec<PathFit> {
            if logistic {
                logistic_path(z, cols, y, l1_ratio, grid, THRESH, IRLS_TOL)
            } else {
                gaussian_path(z, cols, y, l1_ratio, grid, THRESH)
            }
        };
        let scaling = Standardizer::fit(x, cols);
        let z = scaling.apply(x);
        let ratio = if n > cols { 1e-4 } else { 1e-2 };
        let grid = lambdas(lambda_max(&z, cols, y, l1_ratio), PATH_LENGTH, ratio);
        // Mean validation loss per strength, over the inner folds.
        let folds = INNER_FOLDS.min(n / 2);
        let mut loss = vec![0.0; grid.len()];
        for f in 0..folds {
            let (mut xt, mut yt, mut xv, mut yv) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for (i, (row, &t)) in x.chunks_exact(cols).zip(y).enumerate() {
                if i % folds == f {
                    xv.extend_from_slice(row);
                    yv.push(t);
                } else {
                    xt.extend_from_slice(row);
                    yt.push(t);
                }
            }
            // Each inner fold standardised on its own training part.
            let sc = Standardizer::fit(&xt, cols);
            let fits = fits_on(&sc.apply(&xt), &yt, &grid);
            let zv = sc.apply(&xv);
            for (k, l) in loss.iter_mut().enumerate() {
                // Past an early stop the fold keeps its last fit.
                let fit = &fits[k.min(fits.len() - 1)];
                *l += if logistic {
                    mean_log_loss(&zv, cols, &yv, fit.intercept, &fit.beta)
                } else {
                    crate::stack::linear(&zv, cols, &fit.beta, fit.intercept)
                        .iter()
                        .zip(&yv)
                        .map(|(e, t)| (t - e).powi(2))
                        .sum::<f64>()
                        / yv.len() as f64
                };
            }
        }
        let best = (0..grid.len())
            .filter(|&k| loss[k].is_finite())
            .min_by(|&a, &b| loss[a].total_cmp(&loss[b]))
            .ok_or("no strength of the path gave a finite validation loss")?;
        let fits = fits_on(&z, y, &grid[..=best]);
        let fit = fits.last().ok_or("an empty path")?;
        if !fit.beta.iter().all(|w| w.is_finite()) || !fit.intercept.is_finite() {
            return Err("the path gave non-finite coefficients".into());
        }
        Ok(LinearFit {
            scaling,
            weights: fit.beta.clone(),
            intercept: fit.intercept,
            logistic,
        })
    }

    pub(crate) fn predict(&self, x: &[f64], cols: usize) -> Vec<f64> {
        let z = self.scaling.apply(x);
        z.chunks_exact(cols)
            .map(|row| {
                let eta = self.intercept
                    + row
                        .iter()
                        .zip(&self.weights)
                        .map(|(a, b)| a * b)
                        .sum::<f64>();
                if self.logistic {
                    1.0 / (1.0 + (-eta).exp())
                } else {
                    eta
                }
            })
            .collect()
    }
}
