//! The published paper-profile study (`docs/results/paper`, 3,900 simulations, the
//! datasets, searches and Figs. 8 and 18 made at commit 9bed163, Fig. 17 at 7b13ca8, the
//! report after it; the defaults of 2026-12-24: the 10.0–35.3 Hz band, the saturating
//! reading of Table 4, one arm per span from the heave) still verifies with this build:
//! every file against its checksum, and a few simulations run again from their manifests
//! match the stored Table 3 and Table 4 rows. This is what keeps a stored folder readable
//! as it was made when defaults change (`StudySetup::legacy_json`).

use std::path::Path;
use std::process::Command;

#[test]
fn the_published_paper_study_verifies() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/results/paper");
    let out = Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args(["reproduce", "--verify"])
        .arg(&dir)
        .args(["--sample", "3", "--seed", "7", "--threads", "2", "--json"])
        .output()
        .expect("run panhead");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["files"].as_array().unwrap().len(), 90, "{stderr}");
    assert!(v["files"]
        .as_array()
        .unwrap()
        .iter()
        .all(|f| f["status"] == "ok"));
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    for r in runs {
        assert_eq!(r["max_rel_diff"].as_f64(), Some(0.0), "{r}");
    }
    assert_eq!(v["pass"], true);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}
