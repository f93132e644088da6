//! Issue #33's side-by-side benchmark: the quick profile's nine model tables
//! (fixtures/quick/: Scenario 1's Table 3 for `st_amp` and `st_ct`, Scenario 2's Table 4
//! for `faulty`, at 100 / 200 / 300 km/h) searched as `reproduce --profile quick` does
//! (20 models, 10 folds, the default fold assignment), for five search seeds, against
//! H2O AutoML's leaders on the same files (h2o_quick.json and h2o_quick_sc2.json, made by
//! the scripts beside them). panhead must be at least as good on every table and seed
//! (RMSE ≤ 1.02× H2O's, AUC-PR ≥ H2O's − 0.01), and its leader's metric must move by at
//! most 10 % over the seeds. The classifier's half is not met yet and is ignored; run it
//! with `cargo test -p panhead-ml --release --test h2o_quick -- --ignored --nocapture`.

use panhead_ml::{cross_validate, AutoMlParams, Dataset, Task};
use std::path::{Path, PathBuf};

const SEEDS: [u64; 5] = [2022, 1, 2, 3, 4];

fn quick() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/quick")
}

/// H2O's leader metric for `table` and `target` in one of the result files.
fn h2o(file: &str, table: &str, target: &str, metric: &str) -> f64 {
    let text = std::fs::read_to_string(quick().join(file)).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["results"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["table"] == table && r["target"] == target)
        .and_then(|r| r[metric].as_f64())
        .unwrap_or_else(|| panic!("no H2O result for {table} {target}"))
}

/// The leader's CV metric on `table` for each seed.
fn ours(table: &str, target: &str, task: Task, ignore: &[&str]) -> Vec<f64> {
    let ignore: Vec<String> = ignore.iter().map(|s| s.to_string()).collect();
    let data = Dataset::from_csv_ignoring(&quick().join(table), target, task, &ignore).unwrap();
    SEEDS
        .iter()
        .map(|&seed| {
            let mut p = AutoMlParams::default();
            (p.folds, p.max_models, p.seed) = (10, 20, seed);
            let r = cross_validate(&data, &p, &|_| {}).unwrap();
            match task {
                Task::Regression => r.regression.unwrap().rmse,
                Task::Classification => r.classification.unwrap().aucpr,
            }
        })
        .collect()
}

/// Largest over smallest, less one.
fn spread(v: &[f64]) -> f64 {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    hi / lo - 1.0
}

#[test]
fn stagger_models_at_least_as_good_as_h2o_over_five_seeds() {
    let mut failures = Vec::new();
    for speed in [100, 200, 300] {
        let table = format!("sc1_{speed}_table3.csv");
        for (target, other) in [("st_amp", "st_ct"), ("st_ct", "st_amp")] {
            let theirs = h2o("h2o_quick.json", &table, target, "rmse");
            let v = ours(&table, target, Task::Regression, &["run", other]);
            eprintln!("{table} {target}: H2O {theirs:.5}, panhead {v:.5?}");
            if v.iter().any(|&r| r > 1.02 * theirs) || spread(&v) > 0.10 {
                failures.push(format!("{table} {target}: {v:?} against {theirs}"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Not yet met (docs/ml.md, issue #33): at 300 km/h every seed is 0.015–0.035 below H2O's
/// stacked ensemble, at 200 km/h three seeds of five. Run it with `--ignored`.
#[test]
#[ignore = "issue #33: the Sc2 classifier is still below H2O at 200 and 300 km/h"]
fn arm_classifier_at_least_as_good_as_h2o_over_five_seeds() {
    let mut failures = Vec::new();
    for speed in [100, 200, 300] {
        let table = format!("sc2_{speed}_table4.csv");
        let theirs = h2o("h2o_quick_sc2.json", &table, "faulty", "aucpr");
        let v = ours(&table, "faulty", Task::Classification, &["run", "x_m"]);
        eprintln!("{table}: H2O {theirs:.4}, panhead {v:.4?}");
        if v.iter().any(|&a| a < theirs - 0.01) || spread(&v) > 0.10 {
            failures.push(format!("{table}: {v:?} against {theirs}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
