//! `panhead simulate` and `panhead dataset generate | merge | info` as a user runs them,
//! with real processes: file contracts, identical bytes for one or two threads, for a
//! killed and resumed generation, and for shards merged; bad input is a clear error.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const TABLES: [&str; 4] = ["manifest.json", "runs.csv", "table3.csv", "table4.csv"];

fn panhead(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args(args)
        .output()
        .expect("run panhead")
}

fn fixture(name: &str) -> String {
    format!("{}/../../tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("panhead-dataset-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn generate(out: &Path, extra: &[&str]) -> Output {
    let scenario = fixture("tiny_scenario.toml");
    let mut args = vec![
        "dataset",
        "generate",
        "--scenario",
        &scenario,
        "--speed",
        "300",
        "--count",
        "6",
        "--seed",
        "7",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    panhead(&args)
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn same_tables(a: &Path, b: &Path) {
    for f in TABLES {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn simulate_writes_the_documented_files() {
    let out = scratch("simulate");
    let o = panhead(&[
        "simulate",
        "--config",
        &fixture("tiny_run.toml"),
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let signals = std::fs::read_to_string(out.join("signals.csv")).unwrap();
    assert_eq!(
        signals.lines().next().unwrap(),
        "t_s,x_m,lateral_m,force_leading_n,force_trailing_n,acc_leading_right,acc_leading_left,acc_trailing_right,acc_trailing_left"
    );
    let windows = std::fs::read_to_string(out.join("windows.csv")).unwrap();
    assert_eq!(
        windows.lines().next().unwrap(),
        "x_m,sawp_leading_right,sawp_leading_left,sawp_trailing_right,sawp_trailing_left,rt_leading,rt_trailing"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for k in [
        "speed_kmh",
        "st_amp_m",
        "st_ct_m",
        "seed",
        "steady_arms",
        "detected",
        "features",
        "strip_mass",
    ] {
        assert!(s.get(k).is_some(), "summary lacks {k}");
    }
    // The model's own strips, weighed from their first bending mode (3 s of signal).
    let factor = s["strip_mass"]["factor"].as_f64().unwrap();
    assert!((factor - 1.0).abs() < 0.05, "strip mass factor {factor}");
    assert!(s.get("strip_mass_error").is_none());
    assert_eq!(s["speed_kmh"], 250.0);
    assert_eq!(s["features"].as_object().unwrap().len(), 36);
    // Support 2 was pushed 8 cm: faulty, and deviating by the offset plus its randomness.
    let arms = s["steady_arms"].as_array().unwrap();
    let arm2 = arms.iter().find(|a| a["x_m"] == 110.0).unwrap();
    assert_eq!(arm2["faulty"], true);
    assert!((arm2["deviation_m"].as_f64().unwrap() - 0.08).abs() < 0.06);
    // Bad input: nothing written.
    let bad = scratch("simulate-bad");
    let o = panhead(&["simulate", "--speed", "-5", "--out", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("speed_kmh"));
    assert!(!bad.exists());
}

#[test]
fn threads_resume_and_shards_give_identical_bytes() {
    let one = scratch("one");
    ok(&generate(&one, &["--threads", "1"]));
    let two = scratch("two");
    ok(&generate(&two, &["--threads", "2"]));
    same_tables(&one, &two);
    // Lane widths: every run is the run alone, whatever runs beside it in its batch.
    for lanes in ["1", "2", "16"] {
        let l = scratch(&format!("lanes{lanes}"));
        ok(&generate(&l, &["--threads", "2", "--lanes", lanes]));
        same_tables(&one, &l);
    }

    // Shards, merged.
    let (s0, s1, merged) = (scratch("s0"), scratch("s1"), scratch("merged"));
    ok(&generate(&s0, &["--shard", "0/2"]));
    ok(&generate(&s1, &["--shard", "1/2"]));
    // A shard's tables are not what a merge reads (its records are): one cut short
    // changes nothing.
    let pq = s1.join("table3.parquet");
    let bytes = std::fs::read(&pq).unwrap();
    std::fs::write(&pq, &bytes[..bytes.len() / 2]).unwrap();
    ok(&panhead(&[
        "dataset",
        "merge",
        merged.to_str().unwrap(),
        s0.to_str().unwrap(),
        s1.to_str().unwrap(),
    ]));
    same_tables(&one, &merged);
    // The same through SLURM's array variables.
    let slurm = scratch("slurm");
    let scenario = fixture("tiny_scenario.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args([
            "dataset",
            "generate",
            "--scenario",
            &scenario,
            "--speed",
            "300",
            "--count",
            "6",
            "--seed",
            "7",
            "--out",
        ])
        .arg(&slurm)
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "2")
        .output()
        .unwrap();
    ok(&o);
    assert_eq!(
        std::fs::read(slurm.join("table3.csv")).unwrap(),
        std::fs::read(s1.join("table3.csv")).unwrap()
    );

    // Killed after its first simulations, then resumed.
    let killed = scratch("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args([
            "dataset",
            "generate",
            "--scenario",
            &scenario,
            "--speed",
            "300",
            "--count",
            "6",
            "--seed",
            "7",
            "--threads",
            "1",
            "--lanes",
            "1",
            "--out",
        ])
        .arg(&killed)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let records = |d: &Path| {
        std::fs::read_dir(d.join("runs")).map_or(0, |e| {
            e.filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .ends_with(".json")
            })
            .count()
        })
    };
    while records(&killed) < 2 && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let kept = records(&killed);
    assert!(
        (2..6).contains(&kept),
        "{kept} simulations finished before the kill"
    );
    assert!(!killed.join("table3.csv").exists());
    let o = panhead(&["dataset", "info", killed.to_str().unwrap(), "--json"]);
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["manifest"]["complete"], false);
    assert_eq!(v["done"], kept as u64);
    ok(&generate(&killed, &["--threads", "2"]));
    same_tables(&one, &killed);

    // A corrupt record is named on resume, and nothing finished is lost.
    let rec = killed.join("runs").join("0000003.json");
    std::fs::write(&rec, "{ not json").unwrap();
    let o = generate(&killed, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("0000003.json"));
    assert_eq!(records(&killed), 6);
}

#[test]
fn bad_dataset_input_is_a_clear_error() {
    let out = scratch("bad");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--speed", "300", "--count", "0"], "count = 0"),
        (
            vec!["--speed", "300", "--count", "6", "--shard", "3/2"],
            "shard \"3/2\"",
        ),
        (
            vec!["--speed", "300", "--count", "6", "--lanes", "3"],
            "--lanes 3",
        ),
        (
            vec!["--speed", "300", "--count", "6", "--threads", "0"],
            "--threads must be",
        ),
        (vec!["--speed", "-1", "--count", "6"], "speed_kmh = -1"),
    ];
    for (extra, needle) in cases {
        let scenario = fixture("tiny_scenario.toml");
        let mut args = vec![
            "dataset",
            "generate",
            "--scenario",
            &scenario,
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra.iter());
        let o = panhead(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{extra:?}: {err}"
        );
        assert!(!out.exists(), "{extra:?} wrote {}", out.display());
    }
    let dir = scratch("bad-files");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text, needle) in [
        (
            "unknown.toml",
            "name = \"x\"\nspeed_std = 2.5\n",
            "speed_std",
        ),
        (
            "negative.toml",
            "name = \"x\"\n[installation]\nmast_height_std = -0.02\n",
            "mast_height_std",
        ),
        ("name.toml", "name = \"a b\"\n", "scenario name"),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let o = panhead(&[
            "dataset",
            "generate",
            "--scenario",
            path.to_str().unwrap(),
            "--speed",
            "300",
            "--count",
            "2",
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(needle) && err.contains(name), "{name}: {err}");
    }
    let o = panhead(&[
        "dataset",
        "generate",
        "--scenario",
        "sc9",
        "--speed",
        "300",
        "--count",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    // A folder holding another dataset.
    let other = scratch("other");
    ok(&generate(&other, &["--shard", "0/3"]));
    let o = generate(&other, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("holds another dataset"), "{err}");
    // Merging an incomplete set of shards.
    let o = panhead(&[
        "dataset",
        "merge",
        scratch("m").to_str().unwrap(),
        other.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("merge every shard"), "{err}");
}

/// pandas (with pyarrow) reads every Parquet table as the same values as its CSV twin.
#[test]
fn parquet_tables_read_in_pandas_as_their_csv() {
    use std::io::Write;
    let probe = Command::new("python3")
        .args(["-c", "import pandas, pyarrow"])
        .output();
    if !probe.map(|o| o.status.success()).unwrap_or(false) {
        let _ = writeln!(
            std::io::stderr(),
            "parquet test skipped: python3 with pandas and pyarrow not found (.ci/run installs them)"
        );
        return;
    }
    let dir = scratch("parquet");
    ok(&generate(&dir, &[]));
    let sim = scratch("parquet-sim");
    ok(&panhead(&[
        "simulate",
        "--config",
        &fixture("tiny_run.toml"),
        "--out",
        sim.to_str().unwrap(),
    ]));
    let script = r#"
import sys, pandas as pd
for stem in sys.argv[1:]:
    a = pd.read_parquet(stem + ".parquet")
    # Every CSV cell as text, parsed by Python's exact float().
    b = pd.read_csv(stem + ".csv", dtype=str, keep_default_na=False)
    assert list(a.columns) == list(b.columns), (stem, list(a.columns), list(b.columns))
    assert len(a) == len(b) > 0, stem
    for c in a.columns:
        if pd.api.types.is_numeric_dtype(a[c]):
            assert (a[c].astype("float64") == b[c].map(float)).all(), (stem, c)
        else:
            assert (a[c].astype(str) == b[c]).all(), (stem, c)
print("ok")
"#;
    let stems: Vec<String> = ["runs", "table3", "table4"]
        .iter()
        .map(|s| dir.join(s).to_string_lossy().into_owned())
        .chain(
            ["signals", "windows"]
                .iter()
                .map(|s| sim.join(s).to_string_lossy().into_owned()),
        )
        .collect();
    let o = Command::new("python3")
        .arg("-c")
        .arg(script)
        .args(&stems)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Only files named and shaped as records count: strays in `runs/` are ignored and
/// reported, a record of another dataset is refused by `generate` (even where the folder
/// has no manifest) and by `merge` (in its OUT).
#[test]
fn strays_and_foreign_records_are_not_counted_as_work() {
    let a = scratch("strays-a");
    ok(&generate(&a, &[]));
    for stray in ["notes.json", "12.json", "0000001.json.bak"] {
        std::fs::write(a.join("runs").join(stray), "{}").unwrap();
    }
    let o = panhead(&["dataset", "info", a.to_str().unwrap(), "--json"]);
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["done"], 6, "{v}");
    assert_eq!(v["complete"], true, "{v}");
    assert_eq!(v["ignored"].as_array().map(Vec::len), Some(3), "{v}");
    // One run of another seed, its record laid in a folder without a manifest.
    let b = scratch("strays-b");
    let scenario = fixture("tiny_scenario.toml");
    ok(&panhead(&[
        "dataset",
        "generate",
        "--scenario",
        &scenario,
        "--speed",
        "300",
        "--count",
        "1",
        "--seed",
        "8",
        "--out",
        b.to_str().unwrap(),
    ]));
    let foreign = std::fs::read(b.join("runs/0000000.json")).unwrap();
    let f = scratch("strays-foreign");
    std::fs::create_dir_all(f.join("runs")).unwrap();
    std::fs::write(f.join("runs/0000000.json"), &foreign).unwrap();
    let o = generate(&f, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("0000000.json") && err.contains("belongs to another dataset"),
        "{err}"
    );
    assert!(!f.join("table3.csv").exists());
    // A merge into a folder that already holds that record.
    let m = scratch("strays-merge");
    std::fs::create_dir_all(m.join("runs")).unwrap();
    std::fs::write(m.join("runs/0000000.json"), &foreign).unwrap();
    let o = panhead(&["dataset", "merge", m.to_str().unwrap(), a.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("is not the merged shards' record"), "{err}");
    // A merge whose output is one of its shards.
    let o = panhead(&[
        "dataset",
        "merge",
        a.join("sub").to_str().unwrap(),
        a.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("lies inside the input shard"), "{err}");
}
