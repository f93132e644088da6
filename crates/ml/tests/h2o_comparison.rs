//! The benchmark of docs/ml.md: the default search on the two tables of the paper's shapes,
//! against H2O AutoML's results on the same files (fixtures/h2o_automl.json, made by
//! fixtures/h2o_automl.py with a 60 s budget and 10 folds).

use panhead_ml::{cross_validate, AutoMlParams, CvReport, Dataset, Task};
use std::path::Path;

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures"))
}

fn h2o(task: &str, key: &str) -> f64 {
    let text = std::fs::read_to_string(fixtures().join("h2o_automl.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v[task][key].as_f64().unwrap()
}

/// The default search on one fixture table.
fn search(file: &str, target: &str, task: Task) -> CvReport {
    let d = Dataset::from_csv(&fixtures().join(file), target, task).unwrap();
    cross_validate(&d, &AutoMlParams::default(), &|_| {}).unwrap()
}

#[test]
fn regression_rmse_no_worse_than_h2o() {
    let r = search("friedman1_600x36.csv", "y", Task::Regression);
    let ours = r.regression.unwrap().rmse;
    let theirs = h2o("regression", "rmse");
    assert!(ours <= theirs, "CV RMSE {ours} vs H2O {theirs}");
}

#[test]
fn classification_aucpr_no_lower_than_h2o() {
    let r = search("imbalanced_6000x8.csv", "label", Task::Classification);
    let ours = r.classification.unwrap().aucpr;
    let theirs = h2o("classification", "aucpr");
    assert!(ours >= theirs, "CV AUC-PR {ours} vs H2O {theirs}");
}
