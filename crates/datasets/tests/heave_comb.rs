//! `setup.detection_heave_lag`: steady-arm detection's comb of one arm per span placed
//! from the run's own heave, so a run of little stagger finds its arms where they stand.

use panhead_datasets::supports::{fit_heave_lag, DEFAULT_HEAVE_LAG};
use panhead_datasets::{simulate, Scenario, StudySetup};

/// Sc1's installation randomness with a stagger of a few millimetres: `Rt_stag`'s
/// extrema are noise, not arms.
fn weak_stagger(extra: &str) -> Scenario {
    Scenario::from_toml_str(&format!(
        "name = \"weak\"\n[stagger]\nrule = \"independent\"\namplitude = [0.0, 0.006]\n\
         centre = [-0.01, 0.01]\n{extra}"
    ))
    .unwrap()
}

#[test]
fn the_lag_is_interpolated_in_speed_and_checked() {
    let mut setup = StudySetup::default();
    assert_eq!(
        setup.heave_lag(300.0),
        Some(DEFAULT_HEAVE_LAG.iter().find(|r| r[0] == 300.0).unwrap()[1])
    );
    setup.detection_heave_lag = Some(vec![[100.0, 28.0], [300.0, 24.0]]);
    setup.validate().unwrap();
    assert_eq!(setup.heave_lag(50.0), Some(28.0));
    assert_eq!(setup.heave_lag(400.0), Some(24.0));
    assert!((setup.heave_lag(150.0).unwrap() - 27.0).abs() < 1e-12);
    assert_eq!(setup.heave_lag(f64::NAN), None);
    // An empty list is the comb fitted to the extrema.
    setup.detection_heave_lag = Some(vec![]);
    setup.validate().unwrap();
    assert_eq!(setup.heave_lag(300.0), None);
    for (rows, field) in [
        (vec![[100.0, 55.0]], "detection_heave_lag[0].lag_m"),
        (vec![[100.0, -1.0]], "detection_heave_lag[0].lag_m"),
        (vec![[100.0, f64::NAN]], "detection_heave_lag[0].lag_m"),
        (vec![[0.0, 20.0]], "detection_heave_lag[0].speed_kmh"),
        (
            vec![[200.0, 20.0], [100.0, 20.0]],
            "detection_heave_lag[1].speed_kmh",
        ),
    ] {
        setup.detection_heave_lag = Some(rows);
        let e = setup.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
    // Manifests written before the setting read as the comb fitted to the extrema.
    let mut json = serde_json::to_value(StudySetup::default()).unwrap();
    json.as_object_mut().unwrap().remove("detection_heave_lag");
    StudySetup::legacy_json(&mut json);
    let old: StudySetup = serde_json::from_value(json).unwrap();
    assert_eq!(old.detection_heave_lag, None);
}

#[test]
fn the_default_lag_is_the_nominal_lines() {
    // The default table is this measurement at each of its speeds; a change to the line,
    // the pantograph or the solver that moves the heave shows here (one speed: a run at
    // 100 km/h costs three at 300).
    let speeds = [300.0];
    let rows = fit_heave_lag(&StudySetup::default(), &speeds, 2, &|_, _| {}).unwrap();
    for [v, lag] in rows {
        let want = DEFAULT_HEAVE_LAG.iter().find(|r| r[0] == v).unwrap()[1];
        assert!(
            (lag - want).abs() < 0.05,
            "{v} km/h: {lag} m against {want} m"
        );
    }
}

#[test]
fn a_weak_stagger_finds_every_arm_and_nothing_else() {
    // Rt_stag's extrema are noise here; the comb from the heave still puts one
    // detection within a quarter span of every arm and none elsewhere.
    let scenario = weak_stagger("");
    let counts = scenario.setup.counts().unwrap();
    for (index, speed) in [(0, 300.0), (1, 300.0), (2, 200.0)] {
        let draw = scenario.draw(5, speed, index, counts).unwrap();
        assert!(draw.conditions.st_amp < 0.006);
        let r = simulate(&scenario.setup, &draw, scenario.faulty_threshold, false).unwrap();
        assert!(
            r.detected.iter().all(|d| d.matched_arm.is_some()),
            "{speed} km/h"
        );
        assert_eq!(r.table4.len(), r.arms.len(), "{speed} km/h, run {index}");
    }
    // The fitted comb, on the same signals, needs three extrema past the thresholds.
    let fitted = weak_stagger("[setup]\ndetection_heave_lag = []\n");
    let draw = fitted.draw(5, 300.0, 0, counts).unwrap();
    let r = simulate(&fitted.setup, &draw, fitted.faulty_threshold, false).unwrap();
    assert!(
        r.table4.len() < r.arms.len(),
        "{} of {}",
        r.table4.len(),
        r.arms.len()
    );
}
