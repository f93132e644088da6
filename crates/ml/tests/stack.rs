//! The non-negative metalearners against known solutions.

use panhead_ml::stack::weighted_nnls;
use panhead_ml::MetaLearner;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn nnls_recovers_non_negative_weights() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let n = 200;
    let x: Vec<f64> = (0..3 * n).map(|_| rng.gen::<f64>()).collect();
    let z: Vec<f64> = x
        .chunks(3)
        .map(|r| 1.0 + 2.0 * r[0] + 0.5 * r[1] + 0.0 * r[2])
        .collect();
    let (w, b) = weighted_nnls(&x, 3, &z, &vec![1.0; n]);
    for (a, e) in w.iter().zip([2.0, 0.5, 0.0]) {
        assert!((a - e).abs() < 1e-6, "{w:?}");
    }
    assert!((b - 1.0).abs() < 1e-6);
}

/// With a negative true weight the constrained optimum sits on the bound: the KKT
/// conditions (zero gradient on free weights, non-negative gradient on bound ones) hold.
#[test]
fn nnls_meets_kkt_on_the_bound() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let n = 300;
    let x: Vec<f64> = (0..2 * n).map(|_| rng.gen::<f64>()).collect();
    let z: Vec<f64> = x
        .chunks(2)
        .map(|r| 3.0 * r[0] - 1.0 * r[1] + 0.1 * (rng.gen::<f64>() - 0.5))
        .collect();
    let (w, b) = weighted_nnls(&x, 2, &z, &vec![1.0; n]);
    assert_eq!(w[1], 0.0);
    let mut grad = [0.0; 2];
    let mut grad_b = 0.0;
    for (r, &t) in x.chunks(2).zip(&z) {
        let res = b + w[0] * r[0] + w[1] * r[1] - t;
        grad[0] += res * r[0];
        grad[1] += res * r[1];
        grad_b += res;
    }
    assert!(
        grad[0].abs() < 1e-8 && grad_b.abs() < 1e-8,
        "{grad:?} {grad_b}"
    );
    assert!(grad[1] > 0.0);
}

/// Base probabilities q with true log-odds 1.5·logit(q) − 0.5: the logistic metalearner
/// recovers the weight and intercept (maximum likelihood, large n).
#[test]
fn logistic_metalearner_recovers_the_link() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let n = 40_000;
    let mut preds = Vec::with_capacity(2 * n);
    let mut y = Vec::with_capacity(n);
    for _ in 0..n {
        let q: f64 = rng.gen_range(0.02..0.98);
        let noise: f64 = rng.gen_range(0.02..0.98);
        let eta = 1.5 * (q / (1.0 - q)).ln() - 0.5;
        y.push(f64::from(u8::from(
            rng.gen::<f64>() < 1.0 / (1.0 + (-eta).exp()),
        )));
        preds.extend([q, noise]);
    }
    let m = MetaLearner::fit(&preds, 2, &y, true);
    assert!((m.weights[0] - 1.5).abs() < 0.05, "{m:?}");
    assert!(m.weights[1] < 0.05, "{m:?}");
    assert!((m.intercept + 0.5).abs() < 0.1, "{m:?}");
}
