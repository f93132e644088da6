//! The batched generation path timed, nothing written.

use serde::Serialize;

use crate::batch::BatchOptions;
use crate::error::DatasetError;
use crate::scenario::Scenario;

/// What [`bench()`] measures at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedBench {
    /// Nominal speed (km/h).
    pub speed_kmh: f64,
    /// Simulations run.
    pub runs: u64,
    /// Finished simulations per wall-clock minute, all threads together.
    pub runs_per_minute: f64,
    /// Share of the threads' wall time spent on SAWP, windows, features and detection.
    pub processing_share: f64,
    /// Runs advancing together on each thread.
    pub lanes: usize,
    /// Threads.
    pub threads: usize,
}

/// Runs `runs` simulations of `scenario` at each speed through the batched path of
/// [`generate`](super::generate) (`lanes` as there) on `threads` threads and returns the throughput;
/// nothing is written.
pub fn bench(
    scenario: &Scenario,
    speeds: &[f64],
    runs: u64,
    threads: usize,
    lanes: Option<usize>,
) -> Result<Vec<SpeedBench>, DatasetError> {
    let counts = scenario.setup.counts()?;
    let mut out = Vec::with_capacity(speeds.len());
    for &speed in speeds {
        let stats = crate::batch::simulate_all(
            &scenario.setup,
            scenario.faulty_threshold,
            runs as usize,
            &|k| scenario.draw(0, speed, k as u64, counts),
            &BatchOptions {
                threads,
                lanes,
                keep_run: false,
            },
            &|_, _, _| Ok(()),
        )?;
        out.push(SpeedBench {
            speed_kmh: speed,
            runs,
            runs_per_minute: 60.0 * runs as f64 / stats.wall_seconds,
            processing_share: stats.processing_seconds
                / (stats.wall_seconds * stats.threads as f64),
            lanes: stats.lanes,
            threads: stats.threads,
        });
    }
    Ok(out)
}
