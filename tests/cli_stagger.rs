//! `panhead validate stagger` as a user runs it: the JSON contract, the Fig. 8 speed
//! sweep as a regression test (the strip accelerations keep the stagger at every speed,
//! 40–300 km/h and every 2.5 km/h from 95 to 105), and the exit code.

use std::collections::BTreeSet;
use std::process::Command;

#[test]
fn validate_stagger_contract_and_speed_sweep() {
    let out = Command::new(env!("CARGO_BIN_EXE_panhead"))
        // Fig. 17 at 4 runs per case keeps the test short; its default is 30.
        .args(["validate", "stagger", "--json", "--dispersion-runs", "4"])
        .output()
        .expect("run panhead");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    let checks: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).expect("json array");
    let keys: BTreeSet<&str> = [
        "figure",
        "quantity",
        "speed_kmh",
        "value",
        "paper",
        "min",
        "max",
        "pass",
    ]
    .into();
    for c in &checks {
        let found: BTreeSet<&str> = c.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        assert_eq!(found, keys, "{c}");
    }
    let all_pass = checks.iter().all(|c| c["pass"] == true);
    assert_eq!(
        out.status.code(),
        Some(if all_pass { 0 } else { 1 }),
        "{stderr}"
    );

    // Fig. 8: correlation ≥ 0.9 for both strips at every speed of the sweep.
    let sweep: Vec<&serde_json::Value> = checks.iter().filter(|c| c["figure"] == "8").collect();
    let speeds: BTreeSet<u64> = sweep
        .iter()
        .map(|c| (c["speed_kmh"].as_f64().unwrap() * 10.0) as u64)
        .collect();
    let expected: BTreeSet<u64> =
        [400, 700, 950, 975, 1000, 1025, 1050, 1500, 2000, 2500, 3000].into();
    assert_eq!(speeds, expected);
    assert_eq!(sweep.len(), 2 * expected.len());
    for c in sweep {
        let r = c["value"].as_f64().unwrap();
        assert!(r >= 0.9 && c["pass"] == true, "{c}");
    }
    // Fig. 18b's two speeds beside the paper's numbers.
    for (speed, paper) in [(40.0, 1.05), (300.0, 0.8)] {
        let c = checks
            .iter()
            .find(|c| c["figure"] == "18b" && c["speed_kmh"] == speed)
            .expect("Fig. 18b check");
        assert_eq!(c["paper"], paper);
    }
    // Fig. 17: the lateral scatter's share at each of the three speeds, its dominance at
    // 100 km/h, and the three speed comparisons (300 against 100 km/h).
    let fig17: Vec<&serde_json::Value> = checks.iter().filter(|c| c["figure"] == "17").collect();
    assert_eq!(fig17.len(), 7, "{fig17:?}");
    let at = |v: f64| fig17.iter().filter(|c| c["speed_kmh"] == v).count();
    assert_eq!((at(100.0), at(200.0), at(300.0)), (2, 1, 4), "{fig17:?}");
    for c in fig17 {
        let v = c["value"].as_f64().unwrap();
        assert!(v.is_finite() && v > 0.0, "{c}");
    }
}
