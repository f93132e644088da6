//! End-to-end checks of `panhead ml cv | train | predict | score` and their `--json` contract.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("panhead-ml-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn panhead(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args(args)
        .output()
        .unwrap()
}

/// y = 2 a − b + small wiggle; `label` = 1 (faulty) when a + b is large.
fn table(path: &Path, rows: usize) {
    let mut s = String::from("a,b,c,y,label\n");
    for i in 0..rows {
        let a = (i % 13) as f64 / 13.0;
        let b = (i % 7) as f64 / 7.0;
        let c = ((i * 31) % 17) as f64 / 17.0;
        let y = 2.0 * a - b + 0.05 * (7.0 * c).sin();
        let label = if a + b > 1.3 { "faulty" } else { "healthy" };
        s += &format!("{a},{b},{c},{y},{label}\n");
    }
    std::fs::write(path, s).unwrap();
}

/// Writes the table without the column `drop` (3 = y, 4 = label) and returns its path.
fn table_without(d: &Path, rows: usize, drop: usize) -> PathBuf {
    let full = d.join("full.csv");
    table(&full, rows);
    let text: String = std::fs::read_to_string(&full)
        .unwrap()
        .lines()
        .map(|l| {
            let mut cols: Vec<&str> = l.split(',').collect();
            cols.remove(drop);
            cols.join(",") + "\n"
        })
        .collect();
    let path = d.join(format!("without{drop}.csv"));
    std::fs::write(&path, text).unwrap();
    path
}

fn predict(model: &Path, data: &Path, out: &Path) -> Output {
    panhead(&[
        "ml",
        "predict",
        "--model",
        model.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

fn quick(args: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    v.extend(["--folds", "3", "--max-models", "5", "--json"].map(String::from));
    v
}

fn json_of(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn assert_keys(v: &Value, keys: &[&str]) {
    for key in keys {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
}

/// The rows a `{tn, fp, fn, tp}` confusion matrix counts.
fn confusion_total(c: &Value) -> u64 {
    ["tn", "fp", "fn", "tp"]
        .iter()
        .map(|k| c[k].as_u64().unwrap())
        .sum()
}

fn run_json(args: &[&str]) -> Value {
    let args = quick(args);
    json_of(&panhead(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
    ))
}

/// A quick `panhead ml cv --json` on `data` with `target` and `task`.
fn cv(data: &Path, target: &str, task: &str) -> Output {
    let args = quick(&[
        "ml",
        "cv",
        "--data",
        data.to_str().unwrap(),
        "--target",
        target,
        "--task",
        task,
    ]);
    panhead(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

#[test]
fn cv_json_has_the_contract_keys() {
    let d = dir("cv");
    let reg = table_without(&d, 150, 4);
    let v = json_of(&cv(&reg, "y", "regression"));
    assert_keys(&v, &["leader", "leaderboard", "rmse", "rmse_ci95"]);
    let board = v["leaderboard"].as_array().unwrap();
    assert_eq!(board[0]["model"], v["leader"]);
    for e in board {
        assert!(e["model"].is_string() && e["metric"].is_number() && e["seconds"].is_number());
    }
    let ci = v["rmse_ci95"].as_array().unwrap();
    assert!(ci[0].as_f64().unwrap() <= v["rmse"].as_f64().unwrap());

    let cls = table_without(&d, 150, 3);
    let v = json_of(&cv(&cls, "label", "classification"));
    assert_keys(
        &v,
        &[
            "leader",
            "leaderboard",
            "aucpr",
            "average_precision",
            "auc",
            "f1_threshold",
            "f2_threshold",
            "confusion_f1",
            "confusion_f2",
        ],
    );
    assert_eq!(confusion_total(&v["confusion_f1"]), 150);
}

#[test]
fn train_then_predict_round_trips() {
    let d = dir("train");
    let reg = table_without(&d, 120, 4);
    let model = d.join("model.json");
    run_json(&[
        "ml",
        "train",
        "--data",
        reg.to_str().unwrap(),
        "--target",
        "y",
        "--task",
        "regression",
        "--save",
        model.to_str().unwrap(),
    ]);
    let out = d.join("pred.csv");
    let o = predict(&model, &reg, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pred = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = pred.lines().collect();
    assert_eq!(lines[0], "prediction");
    assert_eq!(lines.len(), 121);
    // In-sample predictions of a smooth target are close.
    let truth: Vec<f64> = std::fs::read_to_string(&reg)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.rsplit_once(',').unwrap().1.parse().unwrap())
        .collect();
    let err = lines[1..]
        .iter()
        .zip(&truth)
        .map(|(p, t)| (p.parse::<f64>().unwrap() - t).powi(2))
        .sum::<f64>()
        / truth.len() as f64;
    assert!(err.sqrt() < 0.2, "in-sample rmse {}", err.sqrt());

    // Columns are read by name: another order gives the same predictions...
    let shuffled = d.join("shuffled.csv");
    let text: String = std::fs::read_to_string(&reg)
        .unwrap()
        .lines()
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            format!("{},{},{},{}\n", c[3], c[2], c[0], c[1])
        })
        .collect();
    std::fs::write(&shuffled, text).unwrap();
    let out2 = d.join("pred2.csv");
    let o = predict(&model, &shuffled, &out2);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&out2).unwrap());
    // ...and a missing feature is refused, naming it and the columns found.
    let wrong = d.join("wrong.csv");
    std::fs::write(&wrong, "a,c\n1,2\n").unwrap();
    let o = predict(&model, &wrong, &out);
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(
        msg.contains("no column `b`") && msg.contains("a,c"),
        "{msg}"
    );
}

/// Splits `path` (header + rows) into the first `n` rows and the rest.
fn split_rows(path: &Path, n: usize) -> (PathBuf, PathBuf) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let rows: Vec<&str> = lines.collect();
    let write = |name: &str, rows: &[&str]| {
        let p = path.with_file_name(name);
        std::fs::write(&p, format!("{header}\n{}\n", rows.join("\n"))).unwrap();
        p
    };
    (write("fit.csv", &rows[..n]), write("held.csv", &rows[n..]))
}

#[test]
fn score_measures_a_saved_model_on_held_out_rows() {
    let d = dir("score");
    for (drop, target, task) in [(4, "y", "regression"), (3, "label", "classification")] {
        let (fit, held) = split_rows(&table_without(&d, 240, drop), 160);
        let model = d.join(format!("{task}.json"));
        run_json(&[
            "ml",
            "train",
            "--data",
            fit.to_str().unwrap(),
            "--target",
            target,
            "--task",
            task,
            "--ignore",
            "c",
            "--save",
            model.to_str().unwrap(),
        ]);
        let saved: Value = serde_json::from_slice(&std::fs::read(&model).unwrap()).unwrap();
        assert_eq!(
            saved["features"],
            serde_json::json!(["a", "b"]),
            "c ignored"
        );
        let o = panhead(&[
            "ml",
            "score",
            "--model",
            model.to_str().unwrap(),
            "--data",
            held.to_str().unwrap(),
            "--json",
        ]);
        let v = json_of(&o);
        assert_eq!(v["rows"], 80);
        if task == "regression" {
            assert_keys(&v, &["task", "target", "rows", "rmse", "rmse_ci95"]);
            assert!(v["rmse"].as_f64().unwrap() < 0.2, "{v}");
        } else {
            assert_keys(
                &v,
                &[
                    "aucpr",
                    "aucpr_ci95",
                    "baseline",
                    "average_precision",
                    "auc",
                    "f1",
                    "f2",
                    "f1_threshold",
                    "f2_threshold",
                    "confusion_f1",
                    "confusion_f2",
                    "threshold",
                    "confusion",
                ],
            );
            assert_eq!(confusion_total(&v["confusion"]), 80);
            assert!(v["aucpr"].as_f64().unwrap() > v["baseline"].as_f64().unwrap());
        }
    }
    // A misspelt --ignore column is an error, not silently kept as a feature.
    let reg = table_without(&d, 60, 4);
    let o = panhead(&[
        "ml",
        "cv",
        "--data",
        reg.to_str().unwrap(),
        "--target",
        "y",
        "--task",
        "regression",
        "--ignore",
        "cc",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no column `cc`"));
    // Scoring data without the target column names it.
    let features_only = d.join("features.csv");
    std::fs::write(&features_only, "a,b\n0.1,0.2\n").unwrap();
    let o = panhead(&[
        "ml",
        "score",
        "--model",
        d.join("regression.json").to_str().unwrap(),
        "--data",
        features_only.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("target column `y`"));
    // Columns the model does not read are left out, text included.
    let annotated = d.join("annotated.csv");
    std::fs::write(
        &annotated,
        "note,b,y,a
first,0.2,0.3,0.1
second,0.4,0.1,0.5
",
    )
    .unwrap();
    let o = panhead(&[
        "ml",
        "score",
        "--model",
        d.join("regression.json").to_str().unwrap(),
        "--data",
        annotated.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(json_of(&o)["rows"], 2);
}

#[test]
fn missing_target_is_a_clear_error() {
    let d = dir("bad");
    let data = d.join("t.csv");
    table(&data, 30);
    let o = cv(&data, "nope", "regression");
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(msg.contains("target column `nope`"), "{msg}");
}
