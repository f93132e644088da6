//! linfa-elasticnet and linfa-logistic on the fixtures `panhead ml cv` is measured on, with
//! the same folds (row i in fold i mod 10), the same standardisation (fitted on the
//! training rows) and the same penalties as panhead-ml's GLM presets; prints CV RMSE,
//! CV AUC-PR and fit times, with and without a constant added to the target.

use std::time::Instant;

use linfa::prelude::*;
use linfa_elasticnet::ElasticNet;
use linfa_logistic::LogisticRegression;
use ndarray::{Array1, Array2, Axis};

/// Reads a CSV; a text target is 0 for `healthy`, 1 otherwise.
fn read(path: &str, target: &str) -> (Array2<f64>, Array1<f64>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let t = names.iter().position(|n| n == target).unwrap();
    let (mut x, mut y, mut rows) = (Vec::new(), Vec::new(), 0);
    for rec in r.records() {
        let rec = rec.unwrap();
        for (j, v) in rec.iter().enumerate() {
            let v: f64 = v
                .parse()
                .unwrap_or(if v == "healthy" { 0.0 } else { 1.0 });
            if j == t {
                y.push(v);
            } else {
                x.push(v);
            }
        }
        rows += 1;
    }
    let cols = names.len() - 1;
    (Array2::from_shape_vec((rows, cols), x).unwrap(), Array1::from(y))
}

fn standardise(train: &Array2<f64>, test: &Array2<f64>) -> (Array2<f64>, Array2<f64>) {
    let mean = train.mean_axis(Axis(0)).unwrap();
    let std = train.std_axis(Axis(0), 0.0).mapv(|s| if s > 0.0 { s } else { 1.0 });
    ((train - &mean) / &std, (test - &mean) / &std)
}

fn split(n: usize, k: usize, f: usize) -> (Vec<usize>, Vec<usize>) {
    (0..n).partition(|i| i % k != f)
}

/// Average precision of scores against 0/1 labels (the area under the PR curve as a step
/// function, ties in score taken together).
fn aucpr(scores: &[f64], labels: &[f64]) -> f64 {
    let mut idx: Vec<usize> = (0..scores.len()).collect();
    idx.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    let positives = labels.iter().filter(|&&l| l == 1.0).count() as f64;
    let (mut tp, mut fp, mut ap, mut last_recall) = (0.0, 0.0, 0.0, 0.0);
    let mut i = 0;
    while i < idx.len() {
        let s = scores[idx[i]];
        while i < idx.len() && scores[idx[i]] == s {
            if labels[idx[i]] == 1.0 {
                tp += 1.0;
            } else {
                fp += 1.0;
            }
            i += 1;
        }
        let recall = tp / positives;
        ap += (recall - last_recall) * tp / (tp + fp);
        last_recall = recall;
    }
    ap
}

fn main() {
    let (x, y) = read("crates/ml/tests/fixtures/friedman1_600x36.csv", "y");
    for (alpha, l1) in [(0.001, 0.5), (0.01, 0.25), (0.1, 0.5)] {
        for offset in [0.0, 1000.0] {
            let t0 = Instant::now();
            let mut sq = 0.0;
            for f in 0..10 {
                let (tr, te) = split(x.nrows(), 10, f);
                let (xa, xb) = standardise(&x.select(Axis(0), &tr), &x.select(Axis(0), &te));
                let ya = y.select(Axis(0), &tr).mapv(|v| v + offset);
                let yb = y.select(Axis(0), &te).mapv(|v| v + offset);
                let model = ElasticNet::params()
                    .penalty(alpha)
                    .l1_ratio(l1)
                    .max_iterations(2000)
                    .fit(&Dataset::new(xa, ya))
                    .unwrap();
                let p = model.predict(&xb);
                sq += (&p - &yb).mapv(|d| d * d).sum();
            }
            println!(
                "linfa-elasticnet alpha {alpha} l1_ratio {l1} offset {offset}: CV RMSE {:.4} ({:.3} s)",
                (sq / x.nrows() as f64).sqrt(),
                t0.elapsed().as_secs_f64()
            );
        }
    }
    let (x, y) = read("crates/ml/tests/fixtures/imbalanced_6000x8.csv", "label");
    for alpha in [1e-4, 1e-2, 1.0] {
        let t0 = Instant::now();
        let mut oof = vec![0.0; x.nrows()];
        for f in 0..10 {
            let (tr, te) = split(x.nrows(), 10, f);
            let (xa, xb) = standardise(&x.select(Axis(0), &tr), &x.select(Axis(0), &te));
            let ya: Array1<bool> = y.select(Axis(0), &tr).mapv(|v| v == 1.0);
            let model = LogisticRegression::default()
                .alpha(alpha)
                .max_iterations(200)
                .fit(&Dataset::new(xa, ya))
                .unwrap();
            let p = model.predict_probabilities(&xb);
            for (k, &i) in te.iter().enumerate() {
                oof[i] = p[k];
            }
        }
        // Which class `predict_probabilities` is for is not documented; both are shown.
        let flipped: Vec<f64> = oof.iter().map(|p| 1.0 - p).collect();
        println!(
            "linfa-logistic alpha {alpha}: CV AUC-PR {:.4} as given, {:.4} as 1 − p ({:.3} s)",
            aucpr(&oof, y.as_slice().unwrap()),
            aucpr(&flipped, y.as_slice().unwrap()),
            t0.elapsed().as_secs_f64()
        );
    }
}
