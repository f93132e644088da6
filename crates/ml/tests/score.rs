//! Scoring a saved model on held-out rows, and permutation importance.

mod common;

use panhead_ml::{
    permutation_importance, rmse, score, train, AutoMlParams, BinaryCurve, Dataset, MlError,
};

fn small() -> AutoMlParams {
    let mut p = AutoMlParams::default();
    p.folds = 4;
    p.max_models = 6;
    p
}

fn halves(d: &Dataset) -> (Dataset, Dataset) {
    let n = d.y.len();
    let a: Vec<usize> = (0..n / 2).collect();
    let b: Vec<usize> = (n / 2..n).collect();
    (d.select(&a), d.select(&b))
}

#[test]
fn score_gives_the_cv_metrics_on_held_out_rows() {
    let (fit, held) = halves(&common::friedman(400, 2, 0.5, 4));
    let (_, model) = train(&fit, &small(), &|_| {}).unwrap();
    let s = score(&model, &held, 500, 1).unwrap();
    let r = s.regression.unwrap();
    let p = model.predict(&held.x).unwrap();
    assert_eq!(r.rmse, rmse(&held.y, &p));
    assert!(r.rmse_ci95[0] < r.rmse && r.rmse < r.rmse_ci95[1]);
    assert_eq!(s.rows, 200);

    let (fit, held) = halves(&common::blobs(800, 0.2, 6));
    let (_, model) = train(&fit, &small(), &|_| {}).unwrap();
    let s = score(&model, &held, 500, 1).unwrap();
    let c = s.classification.unwrap();
    let p = model.predict(&held.x).unwrap();
    assert_eq!(c.aucpr, BinaryCurve::new(&held.y, &p).aucpr());
    assert!(
        c.aucpr > c.baseline,
        "better than calling every row positive"
    );
    let (t, m) = s.at_model_threshold.unwrap();
    assert_eq!(Some(t), model.threshold);
    assert_eq!(m.tp + m.fp + m.tn + m.fn_, 400);
    assert_eq!(m.tp + m.fn_, held.y.iter().filter(|&&v| v == 1.0).count());
}

#[test]
fn score_refuses_another_task_or_target() {
    let (fit, held) = halves(&common::friedman(200, 0, 0.5, 4));
    let (_, model) = train(&fit, &small(), &|_| {}).unwrap();
    let mut other = held.clone();
    other.target = "st_ct".into();
    assert!(matches!(
        score(&model, &other, 500, 1),
        Err(MlError::InvalidParameter { .. })
    ));
}

/// One row resampled is that row again: no interval, so no score.
#[test]
fn score_refuses_a_single_row() {
    let (fit, held) = halves(&common::friedman(200, 0, 0.5, 4));
    let (_, model) = train(&fit, &small(), &|_| {}).unwrap();
    let one = held.select(&[0]);
    let e = score(&model, &one, 500, 1).unwrap_err();
    assert!(e.to_string().contains("at least 2 rows"), "{e}");
    assert!(score(&model, &held.select(&[0, 1]), 500, 1).is_ok());
}

#[test]
fn permutation_importance_ranks_informative_features_above_noise() {
    // Friedman #1: f0–f4 carry the target, f5 and f6 are noise.
    let (fit, held) = halves(&common::friedman(600, 2, 0.3, 8));
    let (_, model) = train(&fit, &small(), &|_| {}).unwrap();
    let imp = permutation_importance(&model, &held, 3, 2).unwrap();
    assert_eq!(imp.len(), 7);
    let rank = |f: &str| imp.iter().position(|i| i.feature == f).unwrap();
    for informative in ["f0", "f1", "f3"] {
        for noise in ["f5", "f6"] {
            assert!(rank(informative) < rank(noise), "{imp:?}");
        }
    }
    let noise = &imp[rank("f5")];
    assert!(noise.mean.abs() < 0.1 * imp[0].mean, "{imp:?}");
    assert_eq!(
        imp,
        permutation_importance(&model, &held, 3, 2).unwrap(),
        "seeded"
    );
    assert!(permutation_importance(&model, &held, 0, 2).is_err());
}
