//! The EN 50318:2018 dynamic case (paper Table 7): all 32 values in their ranges.

use panhead_datasets::en50318::{run_all, Case};

#[test]
fn en50318_values_are_in_range() {
    let checks = run_all(&Case::default()).unwrap();
    assert_eq!(checks.len(), 32);
    for c in checks.iter().filter(|c| c.quantity == "mean") {
        let f_sta = 9.7e-4 * c.speed_kmh * c.speed_kmh + 70.0;
        assert!(
            // The working-height calibration puts the mean on f_sta.
            (c.value / f_sta - 1.0).abs() < 0.005,
            "{} {}: {}",
            c.speed_kmh,
            c.pantograph,
            c.value
        );
    }
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| !c.pass())
        .map(|c| {
            format!(
                "{} {} {}: {} not in [{}, {}]",
                c.speed_kmh, c.pantograph, c.quantity, c.value, c.min, c.max
            )
        })
        .collect();
    assert!(failed.is_empty(), "out of range: {failed:?}");
}
