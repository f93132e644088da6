//! `panhead reproduce` end to end on a small profile (tests/fixtures/tiny_reproduce.toml:
//! a 4-span line, two speeds, a few runs): the `results.json` contract, the report, the
//! figures, reuse on a rerun, and its refusals.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn panhead(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args(args)
        .output()
        .unwrap()
}

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures")
        .join(name)
        .to_str()
        .unwrap()
        .to_string()
}

fn reproduce(config: &str, out: &Path) -> Output {
    panhead(&[
        "reproduce",
        "--config",
        config,
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
    ])
}

fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
    k.sort();
    k
}

fn results(dir: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("results.json")).unwrap()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_small_study_end_to_end() {
    let dir: PathBuf =
        std::env::temp_dir().join(format!("panhead-reproduce-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let config = fixture("tiny_reproduce.toml");
    let o = reproduce(&config, &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("St_amp RMSE, Sc1 CV (mm)") && stdout.contains("report.md"));
    assert!(stderr(&o).contains("datasets"), "progress on stderr");

    // The contract: exactly these keys, speeds as strings.
    let r = results(&dir);
    assert_eq!(
        keys(&r),
        [
            "arm_error",
            "arm_lateral",
            "profile",
            "sa",
            "sa_paper8",
            "st_amp",
            "st_ct",
            "timings_s"
        ]
    );
    assert_eq!(r["profile"], "tiny");
    for model in ["st_amp", "st_ct"] {
        assert_eq!(keys(&r[model]), ["200", "300"]);
        for speed in ["200", "300"] {
            let m = &r[model][speed];
            assert_eq!(
                keys(m),
                ["cv_ci95_mm", "cv_rmse_mm", "sc3_ci95_mm", "sc3_rmse_mm"]
            );
            let (rmse, ci) = (m["cv_rmse_mm"].as_f64().unwrap(), &m["cv_ci95_mm"]);
            assert!(ci[0].as_f64().unwrap() <= rmse && rmse <= ci[1].as_f64().unwrap());
            // Millimetres: a stagger regressor on a few runs errs by centimetres, not by
            // hundredths of a millimetre or by metres.
            assert!(rmse > 1.0 && rmse < 300.0, "{model} {speed}: {rmse} mm");
        }
    }
    for speed in ["200", "300"] {
        let m = &r["arm_lateral"][speed];
        assert_eq!(
            keys(m),
            [
                "aucpr_ceiling",
                "cv_arms",
                "cv_deviation_rmse_m",
                "cv_deviation_rmse_m_ci95",
                "cv_position_rmse_m",
                "cv_position_rmse_m_ci95",
                "interval_coverage",
                "interval_half_width_m",
                "leader",
                "physics_deviation_rmse_m",
                "physics_deviation_rmse_m_ci95",
                "sc2_deviation_rmse_m",
                "sc3_arms",
                "sc3_deviation_rmse_m",
                "sc3_deviation_rmse_m_ci95",
            ]
        );
        // Metres: an arm's deviation is read to millimetres or centimetres.
        for k in [
            "cv_deviation_rmse_m",
            "sc3_deviation_rmse_m",
            "physics_deviation_rmse_m",
        ] {
            let v = m[k].as_f64().unwrap();
            assert!(v > 1e-4 && v < 0.2, "{speed} {k}: {v}");
            let ci = &m[format!("{k}_ci95")];
            assert!(ci[0].as_f64().unwrap() <= v && v <= ci[1].as_f64().unwrap());
        }
        assert_eq!(m["cv_position_rmse_m"], m["cv_deviation_rmse_m"]);
        let c = m["interval_coverage"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&c) && m["interval_half_width_m"].as_f64().unwrap() > 0.0);
        // The ceiling is an AUC-PR, at an error of the Sc2 arms alone.
        let e = m["sc2_deviation_rmse_m"].as_f64().unwrap();
        let ceiling = m["aucpr_ceiling"].as_f64().unwrap();
        assert!(
            e > 1e-4 && e < 0.2 && (0.0..=1.0).contains(&ceiling),
            "{e} {ceiling}"
        );
        // Where the per-arm error lies: its totals are `arm_lateral`'s, its bands split
        // every arm once.
        let b = &r["arm_error"][speed];
        assert_eq!(keys(b), ["sc2", "sc3"]);
        let fields = [
            "arms",
            "leading_rmse_m",
            "model_rmse_m",
            "physics_rmse_m",
            "trailing_rmse_m",
        ];
        let close = |a: &Value, b: &Value| {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} {b}");
        };
        close(&b["sc3"]["physics_rmse_m"], &m["physics_deviation_rmse_m"]);
        close(&b["sc3"]["model_rmse_m"], &m["sc3_deviation_rmse_m"]);
        close(&b["sc2"]["model_rmse_m"], &m["sc2_deviation_rmse_m"]);
        assert_eq!(b["sc3"]["arms"], m["sc3_arms"]);
        for sc in ["sc2", "sc3"] {
            let mut all = fields.to_vec();
            all.push("by_nominal_y");
            all.sort();
            assert_eq!(keys(&b[sc]), all);
            let bands = b[sc]["by_nominal_y"].as_array().unwrap();
            assert_eq!(bands.len(), 3);
            let n: u64 = bands.iter().map(|x| x["arms"].as_u64().unwrap()).sum();
            assert_eq!(Some(n), b[sc]["arms"].as_u64());
            assert_eq!(bands[0]["nominal_y_min_m"], 0.0);
            assert_eq!(bands[2]["nominal_y_max_m"], Value::Null);
        }
    }
    for speed in ["200", "300"] {
        assert_eq!(keys(&r["sa_paper8"][speed]), keys(&r["sa"][speed]));
        let m = &r["sa"][speed];
        assert_eq!(
            keys(m),
            [
                "baseline",
                "cv_aucpr",
                "cv_aucpr_ci95",
                "f1",
                "f2",
                "sc3_aucpr",
                "sc3_aucpr_ci95"
            ]
        );
        for f in ["f1", "f2"] {
            assert_eq!(keys(&m[f]), ["fn", "fp", "threshold", "tn", "tp"]);
        }
        let a = m["cv_aucpr"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&a));
    }
    assert_eq!(
        keys(&r["timings_s"]),
        ["datasets", "figures", "models", "total"]
    );

    // The report puts the paper's numbers beside ours, and shows every figure.
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for needle in [
        "4.9 [4.3, 5.3]",
        "0.952",
        "| M_St_amp | 200 |",
        "Fig. 22",
        "`M_y`",
        "sa_paper8",
    ] {
        assert!(report.contains(needle), "report lacks {needle}");
    }
    let figures = [
        "fig08",
        "fig11",
        "fig17",
        "fig18",
        "fig20",
        "fig21",
        "fig22",
        "importance_st_amp",
        "importance_st_ct",
        "importance_sa",
        "arm_deviation",
        "aucpr_ceiling",
    ];
    for f in figures {
        assert!(report.contains(&format!("figures/{f}.svg")));
        let svg = std::fs::read_to_string(dir.join("figures").join(format!("{f}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("<text"), "{f}.svg");
        let png = std::fs::read(dir.join("figures").join(format!("{f}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{f}.png");
    }

    // A rerun reuses the datasets and the models and gives the same numbers.
    let o = reproduce(&config, &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("st_amp at 200 km/h reused"),
        "{}",
        stderr(&o)
    );
    let again = results(&dir);
    for model in ["st_amp", "st_ct", "sa", "sa_paper8", "arm_lateral"] {
        assert_eq!(again[model], r[model], "{model}");
    }

    // A figure that cannot be written: exit 2, the numbers kept.
    std::fs::remove_dir_all(dir.join("figures")).unwrap();
    std::fs::write(dir.join("figures"), "in the way").unwrap();
    std::fs::remove_file(dir.join("results.json")).unwrap();
    let o = reproduce(&config, &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("figures"), "{}", stderr(&o));
    assert_eq!(
        results(&dir)["st_amp"],
        r["st_amp"],
        "results written first"
    );
    std::fs::remove_file(dir.join("figures")).unwrap();

    // A missing model is retrained, the same as before (every draw is seeded).
    std::fs::remove_file(dir.join("models/st_ct_300.model.json")).unwrap();
    let o = reproduce(&config, &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(results(&dir)["st_ct"], r["st_ct"]);

    // The folder belongs to its profile: another one is refused before any work.
    let other = dir.join("other.toml");
    std::fs::write(
        &other,
        std::fs::read_to_string(&config)
            .unwrap()
            .replace("folds = 3", "folds = 2"),
    )
    .unwrap();
    let o = reproduce(other.to_str().unwrap(), &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("holds the study of profile \"tiny\""),
        "{}",
        stderr(&o)
    );
    std::fs::remove_file(&other).unwrap();
    verification(&dir);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--verify` on the finished study `dir` (28 simulations): all of it run again matches;
/// an edited row, a missing file and rows that a changed binary would not make are caught;
/// bad folders and flags are refused with exit 2.
fn verification(dir: &Path) {
    let d = dir.to_str().unwrap();
    let verify = |extra: &[&str]| {
        let mut args = vec!["reproduce", "--verify", d, "--threads", "2"];
        args.extend(extra);
        panhead(&args)
    };
    let json = |o: &Output| -> Value { serde_json::from_slice(&o.stdout).unwrap() };
    let o = verify(&["--sample", "28", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(keys(&v), ["dir", "files", "pass", "runs"]);
    assert_eq!(v["runs"].as_array().unwrap().len(), 28);
    for r in v["runs"].as_array().unwrap() {
        assert_eq!(r["max_rel_diff"], 0.0, "{r}");
    }
    assert!(v["files"].as_array().unwrap().len() > 40);
    // The text form, and the default sample of 20 spread over all six datasets.
    let o = verify(&[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("verified") && text.contains("sc3_300"),
        "{text}"
    );

    let t3 = dir.join("datasets/sc1_200/table3.csv");
    let original = std::fs::read_to_string(&t3).unwrap();
    // An edited row: the file no longer matches its checksum, and the run differs.
    let mut lines: Vec<String> = original.lines().map(str::to_string).collect();
    let mut cells: Vec<String> = lines[2].split(',').map(str::to_string).collect();
    let run = cells[0].clone();
    cells[3] = format!("{}", cells[3].parse::<f64>().unwrap() * 1.01 + 1e-3);
    lines[2] = cells.join(",");
    let edited = lines.join("\n") + "\n";
    std::fs::write(&t3, &edited).unwrap();
    let o = verify(&["--sample", "28", "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v = json(&o);
    let status = |v: &Value, file: &str| {
        v["files"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f["file"] == file)
            .map(|f| f["status"].as_str().unwrap().to_string())
    };
    assert_eq!(
        status(&v, "datasets/sc1_200/table3.csv").as_deref(),
        Some("changed")
    );
    let bad: Vec<&Value> = v["runs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["pass"] == false)
        .collect();
    assert_eq!(bad.len(), 1, "{bad:?}");
    assert_eq!(bad[0]["dataset"], "sc1_200");
    assert_eq!(bad[0]["run"].to_string(), run);
    // Rows a changed binary would not make, under a checksum that vouches for them.
    let sums_path = dir.join("checksums.json");
    let sums = std::fs::read_to_string(&sums_path).unwrap();
    let digest = |path: &Path| {
        let o = Command::new("sha256sum").arg(path).output().unwrap();
        String::from_utf8_lossy(&o.stdout)
            .split_whitespace()
            .next()
            .unwrap()
            .to_string()
    };
    std::fs::write(&t3, &original).unwrap();
    let old_digest = digest(&t3);
    std::fs::write(&t3, &edited).unwrap();
    std::fs::write(&sums_path, sums.replace(&old_digest, &digest(&t3))).unwrap();
    let o = verify(&["--sample", "28", "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v = json(&o);
    assert!(v["files"]
        .as_array()
        .unwrap()
        .iter()
        .all(|f| f["status"] == "ok"));
    assert_eq!(v["pass"], false);
    std::fs::write(&t3, &original).unwrap();
    std::fs::write(&sums_path, &sums).unwrap();
    // A missing file.
    let fig = dir.join("figures/fig08.png");
    let png = std::fs::read(&fig).unwrap();
    std::fs::remove_file(&fig).unwrap();
    let o = verify(&["--sample", "3", "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(
        status(&json(&o), "figures/fig08.png").as_deref(),
        Some("missing")
    );
    std::fs::write(&fig, png).unwrap();
    assert_eq!(verify(&["--sample", "3"]).status.code(), Some(0));

    // Bad input: exit 2, the file or flag named, nothing written.
    let refused = |o: Output, needle: &str| {
        assert_eq!(o.status.code(), Some(2), "{needle}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{needle}: {}", stderr(&o));
    };
    refused(verify(&["--sample", "0"]), "--sample 0");
    refused(verify(&["--sample", "29"]), "--sample 29");
    refused(panhead(&["reproduce", "--sample", "3"]), "--verify");
    let empty = dir.join("not-a-study");
    std::fs::create_dir_all(&empty).unwrap();
    refused(
        panhead(&["reproduce", "--verify", empty.to_str().unwrap()]),
        "profile.json",
    );
    std::fs::remove_file(&sums_path).unwrap();
    refused(verify(&[]), "checksums.json");
    std::fs::write(&sums_path, &sums).unwrap();
    let manifest = dir.join("datasets/sc2_300/manifest.json");
    let m = std::fs::read_to_string(&manifest).unwrap();
    std::fs::write(
        &manifest,
        m.replace("\"complete\": true", "\"complete\": false"),
    )
    .unwrap();
    refused(verify(&[]), "incomplete");
    std::fs::write(&manifest, &m).unwrap();
    std::fs::write(&t3, original.replace(&lines[1][..5], "oops,")).unwrap();
    refused(verify(&[]), "table3.csv, line 2");
    std::fs::write(&t3, &original).unwrap();
    assert!(!dir.join("not-a-study/checksums.json").exists());
}
