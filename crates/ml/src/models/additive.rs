//! An additive model on a fixed basis of each feature: every standardised feature `z`
//! becomes `z`, `tanh z` and `min(|z|, SQUARE_CLIP)²`, and a linear model whose penalty is
//! chosen on a regularisation path ([`LinearFit::fit_path`]) is fitted on those columns.
//!
//! Why these three: a straight line in each feature is what a GLM already gives; `tanh z`
//! lets an effect saturate and the square lets a symmetric one (the size of an alternating
//! signal, whatever its sign) enter, while the clip keeps a new row far outside the
//! training range from being extrapolated quadratically.

use super::{LinearFit, Standardizer};
use crate::data::Task;
use serde::{Deserialize, Serialize};

/// Basis columns per feature.
pub(crate) const BASIS: usize = 3;

/// Largest |z| that enters the square term (standard deviations of the training rows).
pub const SQUARE_CLIP: f64 = 3.0;

/// A fitted additive model: the features' scaling, then a linear model on the basis
/// columns (feature `j`'s three at `3j`, `3j + 1`, `3j + 2`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AdditiveFit {
    /// Feature scaling learnt on the training rows, before the basis.
    pub scaling: Standardizer,
    /// The linear (or logistic) model on the basis columns, with their own scaling.
    pub linear: LinearFit,
}

/// The basis columns of standardised rows `z` (`cols` columns): `3·cols` per row.
pub(crate) fn expand(z: &[f64], cols: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(z.len() * BASIS);
    for row in z.chunks_exact(cols) {
        for &v in row {
            let c = v.clamp(-SQUARE_CLIP, SQUARE_CLIP);
            out.extend([v, v.tanh(), c * c]);
        }
    }
    out
}

impl AdditiveFit {
    /// Fits on `x` (row-major, `cols` columns) and `y`: standardises, expands, and fits
    /// the path model with L1 share `l1_ratio` on the basis.
    pub(crate) fn fit_path(
        task: Task,
        x: &[f64],
        cols: usize,
        y: &[f64],
        l1_ratio: f64,
    ) -> Result<Self, String> {
        let scaling = Standardizer::fit(x, cols);
        let basis = expand(&scaling.apply(x), cols);
        let linear = LinearFit::fit_path(task, &basis, cols * BASIS, y, l1_ratio)?;
        Ok(AdditiveFit { scaling, linear })
    }

    pub(crate) fn predict(&self, x: &[f64], cols: usize) -> Vec<f64> {
        let basis = expand(&self.scaling.apply(x), cols);
        self.linear.predict(&basis, cols * BASIS)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_rows;

    fn rmse(a: &[f64], b: &[f64]) -> f64 {
        (a.iter().zip(b).map(|(p, q)| (p - q).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
    }

    #[test]
    fn basis_of_a_row() {
        let b = expand(&[0.5, -4.0], 2);
        assert_eq!(b.len(), 6);
        assert_eq!(b[0], 0.5);
        assert!((b[1] - 0.5f64.tanh()).abs() < 1e-15);
        assert_eq!(b[2], 0.25);
        assert_eq!(b[3], -4.0);
        assert!((b[4] + 4.0f64.tanh()).abs() < 1e-15);
        // The square is clipped at SQUARE_CLIP standard deviations.
        assert_eq!(b[5], SQUARE_CLIP * SQUARE_CLIP);
    }

    #[test]
    fn fits_a_symmetric_effect_that_a_line_cannot() {
        // y = |x0|-like: a square in x0 plus a line in x1; a GLM sees no trend in x0.
        let (x, _) = test_rows(200, 3, 11);
        let y: Vec<f64> = x
            .chunks_exact(3)
            .map(|r| 5.0 + 2.0 * r[0] * r[0] + 0.5 * r[1])
            .collect();
        let (train, test) = (150 * 3, 150);
        let gam = AdditiveFit::fit_path(Task::Regression, &x[..train], 3, &y[..test], 0.5).unwrap();
        let glm = LinearFit::fit_path(Task::Regression, &x[..train], 3, &y[..test], 0.5).unwrap();
        let (xt, yt) = (&x[train..], &y[test..]);
        let e_gam = rmse(&gam.predict(xt, 3), yt);
        let e_glm = rmse(&glm.predict(xt, 3), yt);
        let sd = {
            let m = yt.iter().sum::<f64>() / yt.len() as f64;
            (yt.iter().map(|v| (v - m).powi(2)).sum::<f64>() / yt.len() as f64).sqrt()
        };
        // The square term is in the basis: the fit is close to exact (the path's
        // shrinkage is all that is left), while the line is left with x0's whole effect.
        assert!(e_gam < 0.05 * sd, "additive {e_gam} against sd {sd}");
        assert!(e_glm > 0.5 * sd, "linear {e_glm} against sd {sd}");
    }

    #[test]
    fn equals_the_path_glm_on_the_expanded_columns() {
        let (x, y) = test_rows(80, 4, 3);
        let gam = AdditiveFit::fit_path(Task::Regression, &x, 4, &y, 0.5).unwrap();
        let basis = expand(&Standardizer::fit(&x, 4).apply(&x), 4);
        let glm = LinearFit::fit_path(Task::Regression, &basis, 12, &y, 0.5).unwrap();
        assert_eq!(gam.predict(&x, 4), glm.predict(&basis, 12));
    }

    #[test]
    fn a_far_row_is_not_extrapolated_quadratically() {
        let (x, _) = test_rows(120, 3, 5);
        let y: Vec<f64> = x.chunks_exact(3).map(|r| r[0] * r[0]).collect();
        let gam = AdditiveFit::fit_path(Task::Regression, &x, 3, &y, 0.5).unwrap();
        // x0 = 1e3 is hundreds of standard deviations out: the square term is held at the
        // clip, and only the linear term's (small) weight grows with it.
        let near = gam.predict(&[1.0, 0.0, 0.0], 3)[0];
        let far = gam.predict(&[1e3, 0.0, 0.0], 3)[0];
        assert!(
            far.is_finite() && (far - near).abs() < 100.0,
            "{near} → {far}"
        );
    }
}
