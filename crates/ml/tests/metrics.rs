//! Metrics against scikit-learn, H2O and NumPy (fixtures/metrics.json, made by
//! fixtures/make_metric_fixtures.py), and the bootstrap CI's coverage.

use panhead_ml::metrics::percentile;
use panhead_ml::{aucpr_ci95, baseline, rmse, rmse_ci95, BinaryCurve};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

fn fixture() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/metrics.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn vec(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn curves_match_sklearn_and_h2o() {
    let fx = fixture();
    for (name, case) in fx["cases"].as_object().unwrap() {
        let (y, s) = (vec(&case["y"]), vec(&case["score"]));
        let c = BinaryCurve::new(&y, &s);
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() < 1e-9, "{name} {what}: {a} vs {b}");
        };
        close(
            c.roc_auc(),
            case["sklearn_auc"].as_f64().unwrap(),
            "sklearn auc",
        );
        close(c.roc_auc(), case["h2o_auc"].as_f64().unwrap(), "h2o auc");
        close(
            c.average_precision(),
            case["sklearn_average_precision"].as_f64().unwrap(),
            "average precision",
        );
        close(c.aucpr(), case["h2o_aucpr"].as_f64().unwrap(), "h2o aucpr");
        // scikit-learn's curve runs from the lowest threshold up; ours from the highest.
        let mut curve = c.pr_curve();
        curve.reverse();
        let (p, r, t) = (
            vec(&case["sklearn_precision"]),
            vec(&case["sklearn_recall"]),
            vec(&case["sklearn_thresholds"]),
        );
        assert_eq!(curve.len(), t.len(), "{name}: curve length");
        for (k, pt) in curve.iter().enumerate() {
            close(pt[0], p[k], "precision");
            close(pt[1], r[k], "recall");
            close(pt[2], t[k], "threshold");
        }
        for (beta, key) in [(1.0, "f1"), (2.0, "f2")] {
            let best = c.best_f(beta);
            close(
                best.score,
                case[format!("h2o_{key}")].as_f64().unwrap(),
                key,
            );
            close(
                best.threshold,
                case[format!("h2o_{key}_threshold")].as_f64().unwrap(),
                "threshold",
            );
            let direct = BinaryCurve::confusion(&y, &s, best.threshold);
            assert_eq!(best.confusion, direct, "{name} {key} confusion");
        }
    }
}

#[test]
fn percentile_matches_numpy() {
    let fx = fixture();
    let mut v = vec(&fx["percentile"]["values"]);
    v.sort_by(f64::total_cmp);
    for (q, e) in vec(&fx["percentile"]["q"])
        .iter()
        .zip(vec(&fx["percentile"]["expected"]))
    {
        assert!((percentile(&v, *q) - e).abs() < 1e-12, "q = {q}");
    }
}

/// Residuals ~ N(0, 1): the CI95 of the RMSE should contain the true RMSE (1) in about
/// 95 % of independent samples; percentile bootstraps run a little under nominal at n = 300.
#[test]
fn bootstrap_ci95_covers_the_true_rmse() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let trials = 200;
    let mut covered = 0;
    for t in 0..trials {
        let y: Vec<f64> = (0..300)
            .map(|_| (0..12).map(|_| rng.gen::<f64>()).sum::<f64>() - 6.0)
            .collect();
        let p = vec![0.0; y.len()];
        let [lo, hi] = rmse_ci95(&y, &p, 1000, t);
        let r = rmse(&y, &p);
        assert!(lo < r && r < hi, "the interval holds the point estimate");
        if lo <= 1.0 && 1.0 <= hi {
            covered += 1;
        }
    }
    let rate = covered as f64 / trials as f64;
    assert!((0.88..=0.99).contains(&rate), "coverage {rate}");
}

#[test]
fn bootstrap_is_seeded() {
    let y: Vec<f64> = (0..50).map(|i| (i as f64).sin()).collect();
    let p = vec![0.1; 50];
    assert_eq!(rmse_ci95(&y, &p, 500, 9), rmse_ci95(&y, &p, 500, 9));
    assert_ne!(rmse_ci95(&y, &p, 500, 9), rmse_ci95(&y, &p, 500, 10));
}

/// Scores of `n` rows: class 1 with probability `rate`, its score shifted by `shift` σ.
fn shifted_scores(n: usize, rate: f64, shift: f64, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
    let mut y = Vec::with_capacity(n);
    let mut s = Vec::with_capacity(n);
    for _ in 0..n {
        let pos = rng.gen::<f64>() < rate;
        let e: f64 = (0..12).map(|_| rng.gen::<f64>()).sum::<f64>() - 6.0;
        y.push(f64::from(u8::from(pos)));
        s.push(e + if pos { shift } else { 0.0 });
    }
    (y, s)
}

#[test]
fn aucpr_ci95_covers_the_population_value() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    // The population's AUC-PR, from a sample large enough that its own error is ≪ the CIs.
    let (y, s) = shifted_scores(400_000, 0.1, 2.0, &mut rng);
    let truth = BinaryCurve::new(&y, &s).aucpr();
    let trials = 100;
    let mut covered = 0;
    for t in 0..trials {
        let (y, s) = shifted_scores(500, 0.1, 2.0, &mut rng);
        let [lo, hi] = aucpr_ci95(&y, &s, 400, t);
        let a = BinaryCurve::new(&y, &s).aucpr();
        assert!(lo <= a && a <= hi, "the interval holds the point estimate");
        if lo <= truth && truth <= hi {
            covered += 1;
        }
    }
    let rate = covered as f64 / trials as f64;
    assert!((0.85..=1.0).contains(&rate), "coverage {rate}");
    assert!((baseline(&y) - 0.1).abs() < 0.002);
}

#[test]
fn aucpr_ci95_is_seeded_and_handles_one_class() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (y, s) = shifted_scores(200, 0.2, 1.0, &mut rng);
    assert_eq!(aucpr_ci95(&y, &s, 300, 1), aucpr_ci95(&y, &s, 300, 1));
    assert_ne!(aucpr_ci95(&y, &s, 300, 1), aucpr_ci95(&y, &s, 300, 2));
    // A single class has nothing to resample: no endless loop, the whole set's value.
    let ones = vec![1.0; 10];
    assert_eq!(aucpr_ci95(&ones, &s[..10], 300, 1), [1.0, 1.0]);
}
