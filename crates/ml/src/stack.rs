//! Stacked ensembles: a non-negative linear metalearner on the base models' out-of-fold
//! predictions (H2O's default metalearner is a non-negative GLM).
//!
//! Regression: least squares with weights ≥ 0 and a free intercept. Classification: logistic
//! regression on the logits of the base probabilities, weights ≥ 0, by iteratively
//! re-weighted least squares whose inner problem is the same non-negative quadratic.

use serde::{Deserialize, Serialize};

/// A fitted metalearner: `η = b + Σ wⱼ gⱼ(pⱼ)` with `g` the identity (regression) or the
/// logit (classification), whose output goes through the logistic function.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetaLearner {
    /// One non-negative weight per base model.
    pub weights: Vec<f64>,
    /// Intercept.
    pub intercept: f64,
    /// Whether inputs are logits and the output a probability.
    pub logistic: bool,
}

/// Probabilities are clipped to this distance from 0 and 1 before the logit.
const CLIP: f64 = 1e-6;

fn logit(p: f64) -> f64 {
    let p = p.clamp(CLIP, 1.0 - CLIP);
    (p / (1.0 - p)).ln()
}

pub(crate) fn sigmoid(eta: f64) -> f64 {
    1.0 / (1.0 + (-eta).exp())
}

impl MetaLearner {
    /// Fits on `preds` (row-major, one column per base model) against `y`.
    pub fn fit(preds: &[f64], models: usize, y: &[f64], logistic: bool) -> Self {
        let inputs = transform(preds, logistic);
        if !logistic {
            let w = vec![1.0; y.len()];
            let (weights, intercept) = weighted_nnls(&inputs, models, y, &w);
            return MetaLearner {
                weights,
                intercept,
                logistic,
            };
        }
        // IRLS with step halving: every accepted step lowers the log loss.
        let mut weights = vec![0.0; models];
        let mean = y.iter().sum::<f64>() / y.len() as f64;
        let mut intercept = logit(mean);
        let mut loss = log_loss(&inputs, models, y, &weights, intercept);
        for _ in 0..50 {
            let eta = linear(&inputs, models, &weights, intercept);
            let mut w = Vec::with_capacity(y.len());
            let mut z = Vec::with_capacity(y.len());
            for (&e, &t) in eta.iter().zip(y) {
                let p = sigmoid(e);
                let v = (p * (1.0 - p)).max(1e-10);
                w.push(v);
                z.push(e + (t - p) / v);
            }
            let (cand_w, cand_b) = weighted_nnls(&inputs, models, &z, &w);
            let mut step = 1.0;
            let mut improved = false;
            while step > 1e-6 {
                let tw: Vec<f64> = weights
                    .iter()
                    .zip(&cand_w)
                    .map(|(a, b)| a + step * (b - a))
                    .collect();
                let tb = intercept + step * (cand_b - intercept);
                let tl = log_loss(&inputs, models, y, &tw, tb);
                if tl < loss - 1e-12 * loss.abs() {
                    improved = loss - tl > 1e-10 * loss.abs();
                    weights = tw;
                    intercept = tb;
                    loss = tl;
                    break;
                }
                step *= 0.5;
            }
            if !improved {
                break;
            }
        }
        MetaLearner {
            weights,
            intercept,
            logistic,
        }
    }

    /// Combines base predictions (row-major, one column per base model).
    pub fn predict(&self, preds: &[f64]) -> Vec<f64> {
        let m = self.weights.len();
        let eta = linear(
            &transform(preds, self.logistic),
            m,
            &self.weights,
            self.intercept,
        );
        if self.logistic {
            eta.into_iter().map(sigmoid).collect()
        } else {
            eta
        }
    }
}

fn transform(preds: &[f64], logistic: bool) -> Vec<f64> {
    if logistic {
        preds.iter().map(|&p| logit(p)).collect()
    } else {
        preds.to_vec()
    }
}

/// `b + xᵢ·w` for each row of `x` (row-major, `m` columns).
pub(crate) fn linear(x: &[f64], m: usize, w: &[f64], b: f64) -> Vec<f64> {
    x.chunks_exact(m)
        .map(|row| b + row.iter().zip(w).map(|(a, c)| a * c).sum::<f64>())
        .collect()
}

/// The summed log loss of the linear predictor `b + xᵢ·w` against labels 0/1.
pub(crate) fn log_loss(x: &[f64], m: usize, y: &[f64], w: &[f64], b: f64) -> f64 {
    linear(x, m, w, b)
        .iter()
        .zip(y)
        .map(|(&e, &t)| {
            // log(1 + e^η) − t η, written to avoid overflow.
            let softplus = if e > 0.0 {
                e + (-e).exp().ln_1p()
            } else {
                e.exp().ln_1p()
            };
            softplus - t * e
        })
        .sum()
}

/// Minimises `Σ vᵢ (zᵢ − b − xᵢ·w)²` over `w ≥ 0` and a free `b`: centre by the weighted
/// means (which removes `b`), then cyclic coordinate descent on the normal equations, each
/// coordinate projected onto `w ≥ 0`. The problem is convex, so this converges to the
/// minimum.
pub fn weighted_nnls(x: &[f64], m: usize, z: &[f64], v: &[f64]) -> (Vec<f64>, f64) {
    let vs: f64 = v.iter().sum();
    let mut xm = vec![0.0; m];
    let mut zm = 0.0;
    for ((row, &zi), &vi) in x.chunks_exact(m).zip(z).zip(v) {
        for j in 0..m {
            xm[j] += vi * row[j] / vs;
        }
        zm += vi * zi / vs;
    }
    let mut g = vec![0.0; m * m];
    let mut c = vec![0.0; m];
    for ((row, &zi), &vi) in x.chunks_exact(m).zip(z).zip(v) {
        for j in 0..m {
            let dj = row[j] - xm[j];
            c[j] += vi * dj * (zi - zm);
            for k in 0..m {
                g[j * m + k] += vi * dj * (row[k] - xm[k]);
            }
        }
    }
    // A tiny ridge keeps collinear base models (near-identical predictions) well posed.
    let trace: f64 = (0..m).map(|j| g[j * m + j]).sum::<f64>() / m as f64;
    for j in 0..m {
        g[j * m + j] += 1e-10 * trace.max(1e-300);
    }
    let mut w = vec![0.0; m];
    for _ in 0..10_000 {
        let mut change: f64 = 0.0;
        for j in 0..m {
            let gw: f64 = (0..m).map(|k| g[j * m + k] * w[k]).sum();
            let new = (w[j] + (c[j] - gw) / g[j * m + j]).max(0.0);
            change = change.max((new - w[j]).abs() * (1.0 + w[j].abs()).recip());
            w[j] = new;
        }
        if change < 1e-13 {
            break;
        }
    }
    let b = zm - w.iter().zip(&xm).map(|(a, c)| a * c).sum::<f64>();
    (w, b)
}
