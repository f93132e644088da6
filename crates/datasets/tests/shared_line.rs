//! Every run of a dataset on the nominal line, its installation as loads and slack
//! thresholds (`StructureVariant`), against the line assembled and solved with the
//! installation (`simulate_installed`, the per-run path of earlier versions): the same
//! arms, detections and Table 3 and Table 4 rows, for every scenario at the paper's three
//! speeds.

use panhead_datasets::{simulate, simulate_installed, Scenario};

/// Largest relative difference of two rows, each value against the larger of the two
/// and a floor of 1e-6 (a deviation from nominal that is zero in one and 7e-18 m in the
/// other is the rounding of a difference, not a disagreement).
fn rel(a: &[f64], b: &[f64]) -> f64 {
    rel_scaled(a, b, &vec![1e-6; a.len()])
}

/// [`rel`] with a floor per value.
fn rel_scaled(a: &[f64], b: &[f64], floor: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .zip(floor)
        .map(|((x, y), f)| (x - y).abs() / x.abs().max(y.abs()).max(*f))
        .fold(0.0, f64::max)
}

/// Floors of a Table 4 row. `Rt_stag` (the first two columns) is a log-ratio of order 1:
/// an arm where it nears zero (−3.7e-4 at one, differing by 7.8e-14) compares on a 1e-3
/// scale. A strip's deviation (the last two columns) is a lateral position less the
/// arm's nominal one (column 8), so it compares on the scale of that position.
fn table4_floor(row: &[f64]) -> Vec<f64> {
    let n = row.len();
    (0..n)
        .map(|j| match j {
            0 | 1 => 1e-3,
            _ if j + 2 >= n => row[n - 3].abs().max(1e-6),
            _ => 1e-6,
        })
        .collect()
}

#[test]
fn the_shared_line_gives_the_installed_lines_rows() {
    let mut worst: f64 = 0.0;
    for name in ["sc1", "sc2", "sc3"] {
        let mut scenario = Scenario::preset(name).unwrap();
        // Six spans (five steady arms) keep the test short; the draws are the scenario's.
        scenario.setup.line.catenary.geometry.spans = 6;
        let counts = scenario.setup.counts().unwrap();
        for speed in [100.0, 200.0, 300.0] {
            let draw = scenario.draw(11, speed, 3, counts).unwrap();
            let shared =
                simulate(&scenario.setup, &draw, scenario.faulty_threshold, false).unwrap();
            let alone =
                simulate_installed(&scenario.setup, &draw, scenario.faulty_threshold, false)
                    .unwrap();
            assert_eq!(shared.arms, alone.arms, "{name} {speed}");
            assert_eq!(shared.detected, alone.detected, "{name} {speed}");
            let d3 = rel(&shared.table3, &alone.table3);
            assert_eq!(shared.table4.len(), alone.table4.len(), "{name} {speed}");
            let mut d4: f64 = 0.0;
            for (a, b) in shared.table4.iter().zip(&alone.table4) {
                assert_eq!((a.0, a.2), (b.0, b.2), "{name} {speed}");
                d4 = d4.max(rel_scaled(&a.1, &b.1, &table4_floor(&a.1)));
            }
            println!("{name} {speed} km/h: Table 3 {d3:.1e}, Table 4 {d4:.1e}");
            worst = worst.max(d3).max(d4);
        }
    }
    assert!(worst < 1e-9, "largest relative difference {worst:e}");
}
