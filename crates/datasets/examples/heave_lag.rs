//! The calibration behind `detection_heave_lag`'s default
//! ([`panhead_datasets::supports::DEFAULT_HEAVE_LAG`]): how far the span-period component
//! of the leading strip's heave acceleration peaks after a support, at each speed, on the
//! default line and pantograph with no randomness. Prints the rows as Rust.
//!
//! `cargo run --release -p panhead-datasets --example heave_lag [-- SPEED ...]`

use panhead_datasets::supports::{default_heave_lag_speeds, fit_heave_lag};
use panhead_datasets::StudySetup;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let speeds: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let speeds = if speeds.is_empty() {
        default_heave_lag_speeds()
    } else {
        speeds
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let rows = fit_heave_lag(&StudySetup::default(), &speeds, threads, &|d, t| {
        eprint!("\r{d}/{t} runs")
    })?;
    eprintln!();
    for [v, lag] in rows {
        println!("    [{v:.1}, {lag:.2}],");
    }
    Ok(())
}
