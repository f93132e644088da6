//! `setup.deviation_calibration`: Table 4's physics columns read with one fixed
//! calibration per strip (`y = y₀·tanh(rt/g)`), interpolated in speed; without it the
//! rows are today's.

use panhead_datasets::{simulate, Scenario, StudySetup};

const TINY: &str =
    "name = \"tiny\"\ndisturbed_arms = 1\n[setup.line.catenary.geometry]\nspans = 4\n";

#[test]
fn the_calibration_is_interpolated_in_speed_and_held_at_the_ends() {
    let mut setup = StudySetup::default();
    assert_eq!(setup.deviation_fixed(300.0), None);
    setup.deviation_calibration = Some(vec![
        [100.0, 0.36, 1.70, 0.42, 2.05],
        [300.0, 0.46, 2.30, 0.38, 1.95],
    ]);
    setup.validate().unwrap();
    let at = |v| setup.deviation_fixed(v).unwrap();
    assert_eq!(at(50.0), [[0.36, 1.70], [0.42, 2.05]]);
    assert_eq!(at(400.0), [[0.46, 2.30], [0.38, 1.95]]);
    let mid = at(150.0);
    for (got, want) in [
        (mid[0][0], 0.385),
        (mid[0][1], 1.85),
        (mid[1][0], 0.41),
        (mid[1][1], 2.025),
    ] {
        assert!((got - want).abs() < 1e-12, "{got} against {want}");
    }
    setup.deviation_calibration = Some(vec![]);
    assert!(setup.validate().is_err());
}

#[test]
fn table4_reads_each_arms_rt_through_the_calibration() {
    let plain = Scenario::from_toml_str(TINY).unwrap();
    let text = format!(
        "{TINY}[setup]\ndeviation_calibration = [[200.0, 0.36, 1.5, 0.35, 1.65], [300.0, 0.46, 2.3, 0.37, 1.95]]\n"
    );
    let calibrated = Scenario::from_toml_str(&text).unwrap();
    let counts = plain.setup.counts().unwrap();
    let draw = plain.draw(3, 300.0, 0, counts).unwrap();
    let a = simulate(&plain.setup, &draw, plain.faulty_threshold, false).unwrap();
    let b = simulate(&calibrated.setup, &draw, calibrated.faulty_threshold, false).unwrap();
    assert!(!b.table4.is_empty());
    let [[y0l, gl], [y0t, gt]] = calibrated
        .setup
        .deviation_fixed(draw.conditions.speed_kmh)
        .unwrap();
    for ((arm_a, row_a, _), (arm_b, row_b, _)) in a.table4.iter().zip(&b.table4) {
        assert_eq!(arm_a, arm_b);
        // The paper's eight columns and the nominal position are the same.
        assert_eq!(row_a[..9], row_b[..9]);
        let (rt_l, rt_t, nominal) = (row_b[0], row_b[1], row_b[8]);
        assert!((row_b[9] - (y0l * (rt_l / gl).tanh() - nominal)).abs() < 1e-15);
        assert!((row_b[10] - (y0t * (rt_t / gt).tanh() - nominal)).abs() < 1e-15);
    }
    // Without the setting nothing changes: the setup's file form leaves it out.
    let json = serde_json::to_string(&plain.setup).unwrap();
    assert!(!json.contains("deviation_calibration"));
}
