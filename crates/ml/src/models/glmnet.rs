//! Elastic-net paths by coordinate descent (Friedman, Hastie and Tibshirani 2010, the
//! glmnet algorithm), for squared loss and for the logistic log loss.
//!
//! On standardised features `z` (each column mean 0 and mean square 1, or all zero when
//! the column was constant) the penalised objective at strength `λ` and L1 share `α` is
//!
//! ```text
//! (1/2n)·Σ wᵢ·(uᵢ − b − zᵢ·β)²  +  λ·(α·‖β‖₁ + (1 − α)/2·‖β‖²)
//! ```
//!
//! with `wᵢ = 1` and `u = y` for squared loss (scikit-learn's `ElasticNet(alpha = λ,
//! l1_ratio = α)`), and for the logistic loss the same quadratic formed around the current
//! fit at every outer (Newton) step, so that the minimum is that of
//! `(1/n)·Σ logloss + λ·P(β)` (scikit-learn's `LogisticRegression(C = 1/(n·λ), l1_ratio =
//! α)`). The intercept `b` is not penalised. The path runs from `λ_max` (the smallest `λ`
//! with every `β = 0`) down, each fit starting from the last (warm starts), and stops early
//! where the training fit explains 99.9 % of the deviance, as glmnet does: below that the
//! fits only chase noise (and, for separable classes, diverge).

use crate::stack::{linear, log_loss, sigmoid};

/// Convergence threshold of a coordinate descent, relative to the null deviance: a sweep
/// ends the fit when no coefficient moved the objective by more than this share (glmnet's
/// `thresh`, whose default is 1e-7; a hundred times tighter here).
pub(crate) const THRESH: f64 = 1e-9;

/// The logistic fit's Newton (IRLS) steps at one `λ` end when a step lowers the penalised
/// mean log loss by less than this share of it (glmnet's `epsnr`, on the deviance; its
/// `0.1 +` offset becomes `0.05/n` on the mean) ...
pub(crate) const IRLS_TOL: f64 = 1e-6;
/// ... or after this many steps (glmnet's `mxitnr`). Tighter rules cost the search minutes
/// on weak, collinear bases (the additive model's on Table 4's eight features: tens of
/// steps per `λ`, many at the old cap of 100, each a Gram matrix of every row) for changes
/// in the loss below a millionth (docs/ml.md).
pub(crate) const IRLS_MAX: usize = 25;

/// Strengths on a path: `count` values log-spaced from `λ_max` down to `λ_max·ratio`.
pub(crate) fn lambdas(lambda_max: f64, count: usize, ratio: f64) -> Vec<f64> {
    let top = lambda_max.max(1e-300);
    (0..count)
        .map(|k| top * ratio.powf(k as f64 / (count - 1).max(1) as f64))
        .collect()
}

/// One fit of the path: the intercept and the coefficients on the standardised features.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PathFit {
    pub lambda: f64,
    pub intercept: f64,
    pub beta: Vec<f64>,
}

/// The largest useful `λ`: below it some coefficient leaves zero. A ridge (`α = 0`) takes
/// glmnet's `α = 0.001` here, since its `λ_max` is infinite.
pub(crate) fn lambda_max(z: &[f64], p: usize, y: &[f64], l1_ratio: f64) -> f64 {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let mut top: f64 = 0.0;
    for j in 0..p {
        let g: f64 = z
            .chunks_exact(p)
            .zip(y)
            .map(|(row, &v)| row[j] * (v - mean))
            .sum::<f64>()
            / n;
        top = top.max(g.abs());
    }
    top / l1_ratio.max(1e-3)
}

fn soft(x: f64, t: f64) -> f64 {
    if x > t {
        x - t
    } else if x < -t {
        x + t
    } else {
        0.0
    }
}

/// Below this many features a fit updates gradients through the weighted Gram matrix
/// (glmnet's "covariance" updates: each coordinate step costs O(p) instead of O(n)), at or
/// above it through the residual ("naive" updates, no p × p matrix); glmnet's own rule.
const COVARIANCE_LIMIT: usize = 500;

/// The weighted Gram matrix of `[1, z]` divided by `n`, `(p + 1)²` row-major (index 0 the
/// intercept's column of ones), or `None` where the naive updates are used.
fn gram(z: &[f64], p: usize, w: &[f64]) -> Option<Vec<f64>> {
    if p >= COVARIANCE_LIMIT {
        return None;
    }
    let q = p + 1;
    let mut g = vec![0.0; q * q];
    let mut a = vec![1.0; q];
    for (row, &wi) in z.chunks_exact(p).zip(w) {
        a[1..].copy_from_slice(row);
        for i in 0..q {
            let s = wi * a[i];
            for (gij, aj) in g[i * q + i..(i + 1) * q].iter_mut().zip(&a[i..]) {
                *gij += s * aj;
            }
        }
    }
    let n = w.len() as f64;
    for i in 0..q {
        for j in i..q {
            g[i * q + j] /= n;
            g[j * q + i] = g[i * q + j];
        }
    }
    Some(g)
}

/// Cyclic coordinate descent on the weighted quadratic around `(b, β)`, in place, to a
/// change below `tol` (in the objective's units); the working residual `r = u − b − z·β`
/// is kept current. `gram` is [`gram`]'s matrix for these weights, if any.
#[allow(clippy::too_many_arguments)]
fn descend(
    z: &[f64],
    p: usize,
    w: &[f64],
    gram: Option<&[f64]>,
    r: &mut [f64],
    b: &mut f64,
    beta: &mut [f64],
    lambda: f64,
    l1_ratio: f64,
    tol: f64,
) {
    let (l1, l2) = (lambda * l1_ratio, lambda * (1.0 - l1_ratio));
    let n = w.len() as f64;
    let Some(g) = gram else {
        return descend_naive(z, p, w, r, b, beta, l1, l2, tol);
    };
    let q = p + 1;
    // grad[k] = (1/n)·Σ wᵢ·aᵢₖ·rᵢ with a = [1, z], kept current through the Gram matrix.
    let mut grad = vec![0.0; q];
    for ((row, &ri), &wi) in z.chunks_exact(p).zip(r.iter()).zip(w) {
        grad[0] += wi * ri;
        for (gk, zk) in grad[1..].iter_mut().zip(row) {
            *gk += wi * ri * zk;
        }
    }
    grad.iter_mut().for_each(|v| *v /= n);
    let (b0, beta0) = (*b, beta.to_vec());
    let moved = |grad: &mut [f64], k: usize, d: f64| {
        for (gi, gik) in grad.iter_mut().zip(&g[k * q..(k + 1) * q]) {
            *gi -= gik * d;
        }
    };
    for _ in 0..100_000 {
        let mut change: f64 = 0.0;
        // The intercept: the weighted mean of the residual.
        let db = grad[0] / g[0];
        if db != 0.0 {
            *b += db;
            moved(&mut grad, 0, db);
            change = change.max(g[0] * db * db);
        }
        for j in 0..p {
            let v = g[(j + 1) * q + j + 1];
            if v == 0.0 {
                continue;
            }
            let new = soft(grad[j + 1] + v * beta[j], l1) / (v + l2);
            let d = new - beta[j];
            if d != 0.0 {
                moved(&mut grad, j + 1, d);
                beta[j] = new;
                change = change.max(v * d * d);
            }
        }
        if change < tol {
            break;
        }
    }
    let db = *b - b0;
    let dbeta: Vec<f64> = beta.iter().zip(&beta0).map(|(a, c)| a - c).collect();
    for (ri, row) in r.iter_mut().zip(z.chunks_exact(p)) {
        *ri -= db + row.iter().zip(&dbeta).map(|(a, c)| a * c).sum::<f64>();
    }
}

/// [`descend`] through the residual: each coordinate step reads and updates all `n` rows.
#[allow(clippy::too_many_arguments)]
fn descend_naive(
    z: &[f64],
    p: usize,
    w: &[f64],
    r: &mut [f64],
    b: &mut f64,
    beta: &mut [f64],
    l1: f64,
    l2: f64,
    tol: f64,
) {
    let n = w.len() as f64;
    let wsum: f64 = w.iter().sum();
    // Weighted mean squares of the columns (the curvature of each coordinate).
    let v: Vec<f64> = (0..p)
        .map(|j| {
            z.chunks_exact(p)
                .zip(w)
                .map(|(row, &wi)| wi * row[j] * row[j])
                .sum::<f64>()
                / n
        })
        .collect();
    for _ in 0..100_000 {
        let mut change: f64 = 0.0;
        let db = r.iter().zip(w).map(|(ri, wi)| ri * wi).sum::<f64>() / wsum;
        if db != 0.0 {
            *b += db;
            r.iter_mut().for_each(|ri| *ri -= db);
            change = change.max(wsum / n * db * db);
        }
        for j in 0..p {
            if v[j] == 0.0 {
                continue;
            }
            let g = z
                .chunks_exact(p)
                .zip(r.iter())
                .zip(w)
                .map(|((row, ri), wi)| wi * row[j] * ri)
                .sum::<f64>()
                / n;
            let new = soft(g + v[j] * beta[j], l1) / (v[j] + l2);
            let d = new - beta[j];
            if d != 0.0 {
                for (ri, row) in r.iter_mut().zip(z.chunks_exact(p)) {
                    *ri -= d * row[j];
                }
                beta[j] = new;
                change = change.max(v[j] * d * d);
            }
        }
        if change < tol {
            return;
        }
    }
}

/// Squared-loss path: one fit per `λ` of `lambdas` (decreasing), stopping early as the
/// module says.
pub(crate) fn gaussian_path(
    z: &[f64],
    p: usize,
    y: &[f64],
    l1_ratio: f64,
    lambdas: &[f64],
    thresh: f64,
) -> Vec<PathFit> {
    let n = y.len();
    let mean = y.iter().sum::<f64>() / n as f64;
    let null: f64 = y.iter().map(|v| (v - mean).powi(2)).sum::<f64>();
    let tol = thresh * (null / n as f64).max(1e-300);
    let w = vec![1.0; n];
    let moments = gram(z, p, &w);
    let (mut b, mut beta) = (mean, vec![0.0; p]);
    let mut r: Vec<f64> = y.iter().map(|v| v - mean).collect();
    let mut out = Vec::with_capacity(lambdas.len());
    for &lambda in lambdas {
        descend(
            z,
            p,
            &w,
            moments.as_deref(),
            &mut r,
            &mut b,
            &mut beta,
            lambda,
            l1_ratio,
            tol,
        );
        out.push(PathFit {
            lambda,
            intercept: b,
            beta: beta.clone(),
        });
        let rss: f64 = r.iter().map(|v| v * v).sum();
        if null > 0.0 && 1.0 - rss / null > 0.999 {
            break;
        }
    }
    out
}

/// Mean log loss of `(b, β)` on `(z, y)` with labels 0/1.
pub(crate) fn mean_log_loss(z: &[f64], p: usize, y: &[f64], b: f64, beta: &[f64]) -> f64 {
    log_loss(z, p, y, beta, b) / y.len() as f64
}

/// Logistic path (labels 0/1): for each `λ`, Newton steps whose quadratic is solved by
/// [`descend`] to `thresh`, halving a step that does not lower the penalised loss, until a
/// step gains less than `irls_tol` of the loss or [`IRLS_MAX`] steps.
pub(crate) fn logistic_path(
    z: &[f64],
    p: usize,
    y: &[f64],
    l1_ratio: f64,
    lambdas: &[f64],
    thresh: f64,
    irls_tol: f64,
) -> Vec<PathFit> {
    let n = y.len();
    let share = (y.iter().sum::<f64>() / n as f64).clamp(1e-6, 1.0 - 1e-6);
    let (mut b, mut beta) = ((share / (1.0 - share)).ln(), vec![0.0; p]);
    let null = mean_log_loss(z, p, y, b, &beta);
    let penalised = |b: f64, beta: &[f64], lambda: f64| {
        let l1: f64 = beta.iter().map(|v| v.abs()).sum();
        let l2: f64 = beta.iter().map(|v| v * v).sum();
        mean_log_loss(z, p, y, b, beta) + lambda * (l1_ratio * l1 + (1.0 - l1_ratio) / 2.0 * l2)
    };
    let mut out = Vec::with_capacity(lambdas.len());
    for &lambda in lambdas {
        let mut loss = penalised(b, &beta, lambda);
        for _ in 0..IRLS_MAX {
            let mut w = Vec::with_capacity(n);
            let mut r = Vec::with_capacity(n);
            for (e, &t) in linear(z, p, &beta, b).into_iter().zip(y) {
                let q = sigmoid(e);
                let wi = (q * (1.0 - q)).max(1e-5);
                w.push(wi);
                // Working response minus the current fit.
                r.push((t - q) / wi);
            }
            let (mut nb, mut nbeta) = (b, beta.clone());
            let moments = gram(z, p, &w);
            descend(
                z,
                p,
                &w,
                moments.as_deref(),
                &mut r,
                &mut nb,
                &mut nbeta,
                lambda,
                l1_ratio,
                thresh * null,
            );
            let mut step = 1.0;
            let mut accepted = None;
            while step > 1e-8 {
                let tb = b + step * (nb - b);
                let tbeta: Vec<f64> = beta
                    .iter()
                    .zip(&nbeta)
                    .map(|(a, c)| a + step * (c - a))
                    .collect();
                let tl = penalised(tb, &tbeta, lambda);
                if tl <= loss {
                    accepted = Some((tb, tbeta, tl));
                    break;
                }
                step *= 0.5;
            }
            let Some((tb, tbeta, tl)) = accepted else {
                break;
            };
            let gain = loss - tl;
            (b, beta, loss) = (tb, tbeta, tl);
            if gain <= irls_tol * (0.05 / n as f64 + loss) {
                break;
            }
        }
        out.push(PathFit {
            lambda,
            intercept: b,
            beta: beta.clone(),
        });
        if null > 0.0 && 1.0 - mean_log_loss(z, p, y, b, &beta) / null > 0.999 {
            break;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest coefficient difference from scikit-learn of the fits as the search makes
    /// them ([`THRESH`], [`IRLS_TOL`]).
    const IN_USE: f64 = 1e-3;

    /// scikit-learn's solutions (tests/fixtures/make_glmnet_fixtures.py) at penalties
    /// reached along a path from `λ_max` (warm starts) and in one fit from zero, converged
    /// tightly and as in use.
    #[test]
    fn paths_match_scikit_learn() {
        let text = include_str!("../../tests/fixtures/glmnet.json");
        let f: serde_json::Value = serde_json::from_str(text).unwrap();
        let p = f["cols"].as_u64().unwrap() as usize;
        let floats = |v: &serde_json::Value| -> Vec<f64> {
            v.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        };
        let z = floats(&f["z"]);
        let mut worst: f64 = 0.0;
        for c in f["cases"].as_array().unwrap() {
            let logistic = c["task"] == "classification";
            let y = floats(if logistic {
                &f["y_classification"]
            } else {
                &f["y_regression"]
            });
            let (a, lam) = (
                c["l1_ratio"].as_f64().unwrap(),
                c["lambda"].as_f64().unwrap(),
            );
            let want_beta = floats(&c["beta"]);
            let want_b = c["intercept"].as_f64().unwrap();
            let top = lambda_max(&z, p, &y, a);
            let along = lambdas(top, 40, lam / top);
            // Converged far tighter than in use, to compare the minima themselves; then as
            // in use (glmnet's Newton rule: one fit from zero needs its steps).
            let runs = [(1e-16, 1e-14, 2e-6), (THRESH, IRLS_TOL, IN_USE)];
            for ((thresh, irls_tol, bound), grid) in runs
                .into_iter()
                .flat_map(|r| [(r, along.clone()), (r, vec![lam])])
            {
                let fits = if logistic {
                    logistic_path(&z, p, &y, a, &grid, thresh, irls_tol)
                } else {
                    gaussian_path(&z, p, &y, a, &grid, thresh)
                };
                let last = fits.last().unwrap();
                assert!(
                    (last.lambda - lam).abs() <= 1e-12 * lam,
                    "{c}: stopped early"
                );
                let mut diff = (last.intercept - want_b).abs();
                for (got, want) in last.beta.iter().zip(&want_beta) {
                    diff = diff.max((got - want).abs());
                }
                if bound < 1e-5 {
                    worst = worst.max(diff);
                }
                assert!(diff < bound, "{c}: differs by {diff:e}: {:?}", last.beta);
            }
        }
        eprintln!("largest difference from scikit-learn: {worst:e}");
    }

    /// At `λ_max` every coefficient is zero and just below it one leaves zero.
    #[test]
    fn lambda_max_is_where_the_first_coefficient_enters() {
        let (n, p) = (30, 5);
        let z: Vec<f64> = (0..n * p)
            .map(|k| (k * 7919 % 101) as f64 / 50.0 - 1.0)
            .collect();
        let y: Vec<f64> = z.chunks_exact(p).map(|r| 2.0 * r[1] - r[3] + 5.0).collect();
        let top = lambda_max(&z, p, &y, 1.0);
        let fits = gaussian_path(&z, p, &y, 1.0, &[top, top * 0.99], THRESH);
        assert!(fits[0].beta.iter().all(|&b| b == 0.0), "{:?}", fits[0].beta);
        assert!(fits[1].beta.iter().filter(|&&b| b != 0.0).count() >= 1);
    }

    /// The covariance updates and the naive ones reach the same minimum, and both leave the
    /// residual current, on a weighted problem with a constant and two collinear columns.
    #[test]
    fn covariance_and_naive_updates_agree() {
        let (n, p) = (60, 6);
        let mut z: Vec<f64> = (0..n * p)
            .map(|k| (k * 7919 % 103) as f64 / 51.0 - 1.0)
            .collect();
        for row in z.chunks_exact_mut(p) {
            row[4] = row[0] + row[1];
            row[5] = 0.0;
        }
        let u: Vec<f64> = z.chunks_exact(p).map(|r| 1.5 * r[0] - r[2] + 0.3).collect();
        let w: Vec<f64> = (0..n).map(|i| 0.1 + (i % 7) as f64 / 7.0).collect();
        let solve = |gram: Option<&[f64]>| {
            let (mut b, mut beta) = (0.0, vec![0.0; p]);
            let mut r = u.clone();
            descend(&z, p, &w, gram, &mut r, &mut b, &mut beta, 0.01, 0.7, 1e-20);
            (b, beta, r)
        };
        let g = gram(&z, p, &w).unwrap();
        let (b1, beta1, r1) = solve(Some(&g));
        let (b2, beta2, r2) = solve(None);
        assert!((b1 - b2).abs() < 1e-9, "{b1} {b2}");
        for (a, c) in beta1.iter().zip(&beta2) {
            assert!((a - c).abs() < 1e-9, "{beta1:?} {beta2:?}");
        }
        for (i, (row, ri)) in z.chunks_exact(p).zip(&r1).enumerate() {
            let fit: f64 = b1 + row.iter().zip(&beta1).map(|(a, c)| a * c).sum::<f64>();
            assert!((u[i] - fit - ri).abs() < 1e-12 && (ri - r2[i]).abs() < 1e-9);
        }
        assert_eq!(beta1[5], 0.0);
        assert!(gram(&vec![0.0; COVARIANCE_LIMIT], COVARIANCE_LIMIT, &[1.0]).is_none());
    }
}
