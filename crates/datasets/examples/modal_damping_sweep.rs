//! The sweep behind the flexible pantograph's modal damping: for each damping ratio of the
//! strips' flexible modes, every check of `panhead validate stagger` on otherwise default
//! settings, printed as one table row per ratio: how many pass, and the checks the ratio
//! moves (the lowest Fig. 8 correlation, the §5.1.3 arm errors at the lowest speed, the
//! Fig. 11 smallest extreme, the Fig. 13/15 smallest growth per graphite step).
//!
//! `cargo run --release -p panhead-datasets --example modal_damping_sweep [-- ZETA ...]`

use panhead_datasets::{validate_stagger, StaggerValidation, TrendCheck};

/// The value of the check of `figure` whose quantity contains `quantity` (the first one at
/// `speed`, where given).
fn value(checks: &[TrendCheck], figure: &str, quantity: &str, speed: Option<f64>) -> f64 {
    checks
        .iter()
        .find(|c| {
            c.figure == figure
                && c.quantity.contains(quantity)
                && (speed.is_none() || speed == Some(c.speed_kmh))
        })
        .map_or(f64::NAN, |c| c.value)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let ratios: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let ratios = if ratios.is_empty() {
        vec![0.0, 0.01, 0.02, 0.03, 0.05, 0.07, 0.10]
    } else {
        ratios
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!(
        "| modal damping | checks passed | lowest Fig. 8 r | arm errors, {} km/h | smallest extreme at St_amp 0.05 m, leading / trailing | smallest growth per graphite step, leading / trailing |",
        StaggerValidation::default().sweep_speeds[0]
    );
    println!("|---|---|---|---|---|---|");
    for &zeta in &ratios {
        let mut config = StaggerValidation::default();
        config.setup.pantograph.modal_damping = zeta;
        let low = config.sweep_speeds[0];
        let report = validate_stagger(&config, threads, &|d, t| eprint!("\r{d}/{t} runs"))?;
        eprintln!();
        let c = &report.checks;
        let passed = c.iter().filter(|c| c.pass).count();
        let lowest_r = c
            .iter()
            .filter(|c| c.figure == "8")
            .map(|c| c.value)
            .fold(f64::INFINITY, f64::min);
        println!(
            "| {:.0} % | {passed} / {} | {lowest_r:.3} | {} | {:.3} / {:.3} | {:.3} / {:.3} |",
            100.0 * zeta,
            c.len(),
            value(c, "5.1.3", "steady arms", Some(low)),
            value(
                c,
                "11",
                "smallest |extreme| for St_amp ≥ 0.05 m (leading)",
                None
            ),
            value(
                c,
                "11",
                "smallest |extreme| for St_amp ≥ 0.05 m (trailing)",
                None
            ),
            value(c, "13/15", "graphite step (leading)", None),
            value(c, "13/15", "graphite step (trailing)", None),
        );
    }
    Ok(())
}
