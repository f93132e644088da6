//! Issue #33's side-by-side benchmark: the quick profile's nine model tables
//! (fixtures/quick/: Scenario 1's Table 3 for `st_amp` and `st_ct`, Scenario 2's Table 4
//! for `faulty`, at 100 / 200 / 300 km/h) searched as `reproduce --profile quick` does
//! (20 models, 10 folds, the default fold assignment), for five search seeds, against
//! H2O AutoML's leaders on the same files (h2o_quick.json and h2o_quick_sc2.json, made by
//! the scripts beside them). panhead must be at least as good on every table and seed
//! (RMSE ≤ 1.02× H2O's), and its leader's metric must move by at most 10 % over the seeds.
//! The classifiers are compared on held-out runs instead (see that test for why).

use panhead_ml::{cross_validate, score, train, AutoMlParams, Dataset, Task};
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

/// The classifier on runs neither search saw. H2O's cross-validated AUC-PR cannot be the
/// reference: its early-stopped GBMs stop each fold's model on that fold's own holdout, which
/// lifts their CV figure by about 0.03 at 300 km/h (h2o_quick_sc2_holdout.py), while every
/// fold here is honest. So both are trained on the quick profile's Sc2 Table 4 and scored on
/// 50 other Sc2 runs (seed 7001): panhead's leader, for each of the five search seeds, must
/// reach the mean of H2O's three seeds less 0.01, and move by at most 10 % over the seeds.
#[test]
fn arm_classifier_at_least_as_good_as_h2o_on_held_out_runs() {
    let text = std::fs::read_to_string(quick().join("h2o_quick_sc2_holdout.json")).unwrap();
    let h2o: serde_json::Value = serde_json::from_str(&text).unwrap();
    let ignore = ["run".to_string(), "x_m".to_string()];
    let mut failures = Vec::new();
    for speed in [100, 200, 300] {
        let table = format!("sc2_{speed}_table4.csv");
        let runs: Vec<f64> = h2o["results"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["table"] == table.as_str())
            .map(|r| r["holdout_aucpr"].as_f64().unwrap())
            .collect();
        assert!(!runs.is_empty(), "no H2O result for {table}");
        let theirs = runs.iter().sum::<f64>() / runs.len() as f64;
        let load = |file: &str| {
            Dataset::from_csv_ignoring(&quick().join(file), "faulty", Task::Classification, &ignore)
                .unwrap()
        };
        let (data, held_out) = (
            load(&table),
            load(&format!("sc2_{speed}_holdout_table4.csv")),
        );
        let ours: Vec<f64> = SEEDS
            .iter()
            .map(|&seed| {
                let mut p = AutoMlParams::default();
                (p.folds, p.max_models, p.seed) = (10, 20, seed);
                let (_, model) = train(&data, &p, &|_| {}).unwrap();
                let s = score(&model, &held_out, 200, seed).unwrap();
                s.classification.unwrap().aucpr
            })
            .collect();
        eprintln!("{table} held out: H2O {runs:.4?} (mean {theirs:.4}), panhead {ours:.4?}");
        if ours.iter().any(|&a| a < theirs - 0.01) || spread(&ours) > 0.10 {
            failures.push(format!("{table}: {ours:?} against {theirs}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
