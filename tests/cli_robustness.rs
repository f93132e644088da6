//! `panhead validate robustness` end to end on a tiny base (tests/fixtures/tiny_robustness.toml:
//! a 4-span line at 300 km/h, a few runs): the clean baseline beside a ±20 % gain error,
//! each a real study; the rows against the level studies' own results, the files, and reuse.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sweep(out: &Path) -> Output {
    let config =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/tiny_robustness.toml");
    Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args(["validate", "robustness", "--config"])
        .arg(config)
        .args(["--levels", "gain_20pc", "--threads", "2", "--json", "--out"])
        .arg(out)
        .output()
        .unwrap()
}

fn json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn a_gain_error_beside_the_clean_study() {
    let dir: PathBuf =
        std::env::temp_dir().join(format!("panhead-robustness-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = sweep(&dir);
    let stderr = String::from_utf8_lossy(&o.stderr);
    // No realistic level is asked for, so no target can fail: exit 0.
    assert!(o.status.success(), "{stderr}");
    let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["level"], "clean");
    assert_eq!(rows[1]["level"], "gain_20pc");
    assert_eq!(rows[1]["family"], "gain");
    assert_eq!(rows[1]["value"], 0.2);
    for r in rows {
        assert_eq!(r["speed_kmh"], 300.0);
        assert!(r["pass"].is_null());
        // Each row carries its own study's CV figures, as its results.json has them.
        let level = r["level"].as_str().unwrap();
        let results = json(&dir.join(level).join("results.json"));
        let st_ct = results["st_ct"]["300"]["cv_rmse_mm"].as_f64().unwrap();
        assert!(
            (1e3 * r["st_ct_rmse_m"].as_f64().unwrap() - st_ct).abs() < 1e-9,
            "{level}"
        );
        let clean = &rows[0];
        for (m, ratio) in [
            ("st_amp_rmse_m", "st_amp_ratio"),
            ("st_ct_rmse_m", "st_ct_ratio"),
            ("sa_aucpr", "sa_ratio"),
        ] {
            let want = r[m].as_f64().unwrap() / clean[m].as_f64().unwrap();
            assert!(
                (r[ratio].as_f64().unwrap() - want).abs() < 1e-12,
                "{level} {ratio}"
            );
        }
    }
    // The level's study was recorded under its conditions, the clean one under the paper's.
    let profile = json(&dir.join("gain_20pc/profile.json"));
    assert_eq!(profile["name"], "tinyrob_gain_20pc");
    assert_eq!(profile["conditions"]["sensors"]["gain_error"], 0.2);
    assert!(json(&dir.join("clean/profile.json"))
        .get("conditions")
        .is_none());
    assert_eq!(json(&dir.join("robustness.json")).as_array().unwrap(), rows);
    let md = std::fs::read_to_string(dir.join("robustness.md")).unwrap();
    assert!(md.contains("| gain_20pc | 300 |"), "{md}");
    for ext in ["svg", "png"] {
        assert!(dir.join(format!("figures/robustness_gain.{ext}")).exists());
    }
    // A rerun reuses every level's study and gives the same rows.
    let again = sweep(&dir);
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("st_ct at 300 km/h reused"));
    let rerun: Value = serde_json::from_slice(&again.stdout).unwrap();
    for (a, b) in rerun.as_array().unwrap().iter().zip(rows) {
        for k in ["st_amp_rmse_m", "st_ct_rmse_m", "sa_aucpr"] {
            assert_eq!(a[k], b[k], "{k}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
