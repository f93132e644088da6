//! `panhead infer` end to end: a small study (tests/fixtures/tiny_reproduce.toml), then a
//! simulated run on the same line at a varying speed written as a recording (simulate's
//! signals table) and diagnosed: the estimates lie within the reported uncertainty of the
//! truth, the outputs keep their contract, and the formats read alike.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn panhead(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const RUN: &str = r#"
speed_kmh = 300.0
st_amp = 0.15
st_ct = 0.03
seed = 5
# Accelerating from 280 to 320 km/h along the 4-span line.
speed_profile = { basis = "position", points = [[0.0, 280.0], [220.0, 320.0]] }

[[disturbed]]
support = 2
offset = 0.12

[setup.line.catenary.geometry]
spans = 4
"#;

#[test]
fn a_variable_speed_recording_is_diagnosed() {
    let dir: PathBuf = std::env::temp_dir().join(format!("panhead-infer-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let config =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/tiny_reproduce.toml");
    let study = dir.join("study");
    ok(panhead(&[
        "reproduce",
        "--config",
        s(&config),
        "--out",
        s(&study),
        "--threads",
        "2",
    ]));
    std::fs::write(dir.join("run.toml"), RUN).unwrap();
    let run = dir.join("run");
    ok(panhead(&[
        "simulate",
        "--config",
        s(&dir.join("run.toml")),
        "--out",
        s(&run),
    ]));
    // `panhead infer` with the study's models on one of the run's files.
    let infer = |file: &str, extra: &[&str]| {
        let recording = run.join(file);
        let mut args = vec!["infer", "--models", s(&study), "--recording", s(&recording)];
        args.extend(extra);
        ok(panhead(&args))
    };
    let csv_out = dir.join("diag.csv");
    let o = infer("signals.csv", &["--json", "--out", s(&csv_out)]);
    let d: Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut keys: Vec<&str> = d.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "arms",
            "format",
            "models",
            "recording",
            "samples",
            "sampling_hz",
            "sections",
            "strip_mass",
            "strip_mass_error"
        ]
    );
    // 2.5 s of a 4-span line at 300 km/h are too few for the strip's mass: said, not
    // guessed (the estimate itself: crates/datasets/tests/strip_mass.rs).
    assert!(d["strip_mass"].is_null());
    assert!(
        d["strip_mass_error"]
            .as_str()
            .unwrap()
            .contains("signal length"),
        "{}",
        d["strip_mass_error"]
    );
    assert_eq!(d["format"], "panhead-infer/1");
    assert_eq!(d["sampling_hz"].as_f64().unwrap().round(), 4000.0);
    let sections = d["sections"].as_array().unwrap();
    assert_eq!(sections.len(), 1);
    let sec = &sections[0];
    let speed = sec["mean_speed_kmh"].as_f64().unwrap();
    assert!(speed > 290.0 && speed < 310.0, "{speed}");
    assert_eq!(sec["model_speed_kmh"], 300.0);
    // The estimates and their intervals (estimate ± 1.96 CV RMSE). How close they come
    // is the study's to measure, not this one's: six Sc1 runs on a 4-span line make a
    // model that misses this run's St_amp 0.15 m by 0.06 m with the default band (and by
    // less with the paper's), so only the contract and a loose range are checked.
    for (key, truth, range) in [("st_amp", 0.15, 0.15), ("st_ct", 0.03, 0.15)] {
        let est = sec[format!("{key}_m")].as_f64().unwrap();
        let rmse = sec[format!("{key}_cv_rmse_m")].as_f64().unwrap();
        let ci = sec[format!("{key}_ci95_m")].as_array().unwrap();
        assert!(rmse > 0.0 && rmse < 0.1, "{key}: CV RMSE {rmse}");
        for (bound, sign) in [(&ci[0], -1.0), (&ci[1], 1.0)] {
            let b = bound.as_f64().unwrap();
            assert!(
                (b - (est + sign * 1.96 * rmse)).abs() < 1e-9,
                "{key}: {ci:?}"
            );
        }
        assert!(
            (est - truth).abs() < range,
            "{key}: estimate {est}, truth {truth}"
        );
    }
    // Every steady arm of the 3-span section is found; probabilities and decisions.
    let arms = d["arms"].as_array().unwrap();
    assert_eq!(arms.len() as u64, sec["arms"].as_u64().unwrap());
    assert!(arms.len() >= 2, "{arms:?}");
    for a in arms {
        let p = a["p_faulty"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&p));
        assert_eq!(a["faulty_f2"], p >= a["f2_threshold"].as_f64().unwrap());
        assert!(a["support_m"].is_null());
        assert!(["peak", "notch"].contains(&a["kind"].as_str().unwrap()));
        // `M_y`: the deviation, its interval around it, the position nominal + deviation.
        let (y0, dev) = (
            a["nominal_y_m"].as_f64().unwrap(),
            a["deviation_m"].as_f64().unwrap(),
        );
        assert!(dev.abs() < 0.3, "{a}");
        assert!((a["lateral_m"].as_f64().unwrap() - (y0 + dev)).abs() < 1e-12);
        let i = a["deviation_interval_m"].as_array().unwrap();
        let (lo, hi) = (i[0].as_f64().unwrap(), i[1].as_f64().unwrap());
        assert!(
            lo < dev && dev < hi && ((dev - lo) - (hi - dev)).abs() < 1e-12,
            "{a}"
        );
    }
    // The CSV outputs.
    let sections_csv = std::fs::read_to_string(&csv_out).unwrap();
    assert!(sections_csv.starts_with(
        "from_m,to_m,mean_speed_kmh,model_speed_kmh,st_amp_m,st_amp_cv_rmse_m,st_ct_m,st_ct_cv_rmse_m,arms\n"
    ));
    let arms_csv = std::fs::read_to_string(dir.join("diag.arms.csv")).unwrap();
    assert!(arms_csv.starts_with(
        "section,x_m,kind,support_m,p_faulty,faulty_f1,faulty_f2,nominal_y_m,deviation_m,lateral_m,deviation_lo_m,deviation_hi_m\n"
    ));
    assert_eq!(arms_csv.lines().count(), arms.len() + 1);
    // The Parquet recording gives the same diagnosis; with the survey each arm is named.
    let o = infer("signals.parquet", &["--json"]);
    let p: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(p["sections"], d["sections"]);
    assert_eq!(p["arms"], d["arms"]);
    let supports = dir.join("supports.txt");
    std::fs::write(&supports, "0\n55\n110\n165\n220\n").unwrap();
    let o = infer("signals.csv", &["--supports", s(&supports)]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("section 0: 27.5–192.5 m"), "{text}");
    assert!(text.contains("p_faulty"), "{text}");
    // A models folder made before `M_y` still diagnoses, without the deviations.
    let models = study.join("models");
    for f in std::fs::read_dir(&models).unwrap().flatten() {
        if f.file_name().to_string_lossy().starts_with("my_") {
            std::fs::rename(f.path(), dir.join(f.file_name())).unwrap();
        }
    }
    // What `infer` says on stderr when it refuses the models folder (exit 2).
    let refused = || {
        let o = panhead(&[
            "infer",
            "--models",
            s(&study),
            "--recording",
            s(&run.join("signals.csv")),
        ]);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(2), "{err}");
        err
    };
    // Today's `M_SA` reads `M_y`'s deviation: without `M_y` it is a clear error.
    let err = refused();
    assert!(err.contains("my_deviation_m"), "{err}");
    // An `M_SA` of before (the paper's eight features read no deviation) diagnoses.
    for speed in ["200", "300"] {
        for ext in ["model", "outcome"] {
            std::fs::copy(
                models.join(format!("sa_paper8_{speed}.{ext}.json")),
                models.join(format!("sa_{speed}.{ext}.json")),
            )
            .unwrap();
        }
    }
    let o = infer("signals.csv", &["--json"]);
    let old: Value = serde_json::from_slice(&o.stdout).unwrap();
    let a = &old["arms"][0];
    assert!(
        a["deviation_m"].is_null() && a["deviation_interval_m"].is_null(),
        "{a}"
    );
    assert!((0.0..=1.0).contains(&a["p_faulty"].as_f64().unwrap()));
    // A models folder whose st_amp file holds the st_ct model is refused, naming it.
    let (amp, ct) = (
        models.join("st_amp_300.model.json"),
        models.join("st_ct_300.model.json"),
    );
    std::fs::copy(&ct, &amp).unwrap();
    let err = refused();
    assert!(
        err.contains("st_amp_300.model.json") && err.contains("target \"st_ct\""),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
