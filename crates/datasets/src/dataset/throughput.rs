//! The batched generation path timed, nothing written.

use std::collections::BTreeMap;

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

/// Simulations per speed in the paper's study: 600 Sc1 + 500 Sc2 + 200 Sc3.
pub const STUDY_RUNS_PER_SPEED: f64 = 1300.0;

/// The speeds of the paper's study (km/h).
pub const STUDY_SPEEDS: [f64; 3] = [100.0, 200.0, 300.0];

/// What [`study_bench`] measures: the throughput at the study's speeds and the study's
/// dataset time projected from it (`panhead dataset bench --json`, whose keys are these
/// fields, kept in sorted order).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyBench {
    /// Runs advancing together on each thread.
    pub lane_width: usize,
    /// Peak resident memory of the process (MB).
    pub peak_rss_mb: f64,
    /// Share of the work spent on SAWP, features and detection, by speed (`"100"`, ...).
    pub processing_share: BTreeMap<String, f64>,
    /// Minutes of the paper's 3,900 simulations at these rates.
    pub projected_study_minutes: f64,
    /// Simulations per minute, by speed.
    pub runs_per_minute: BTreeMap<String, f64>,
    /// Simulations run at each speed.
    pub runs_per_speed: u64,
    /// Worker threads.
    pub threads: usize,
    /// The measurement at each speed.
    #[serde(skip)]
    pub speeds: Vec<SpeedBench>,
}

/// The study's lane width on `threads` threads: that of a dataset of the paper's size on
/// `scenario`'s line.
pub fn study_lane_width(scenario: &Scenario, threads: usize) -> Result<usize, DatasetError> {
    let dofs = crate::StudyLine::new(&scenario.setup)?
        .line()
        .catenary()
        .dofs();
    Ok(crate::batch::lane_width(
        dofs,
        STUDY_RUNS_PER_SPEED as usize,
        threads,
    ))
}

/// [`bench()`] at the study's speeds, and the paper's study projected from it.
pub fn study_bench(
    scenario: &Scenario,
    runs: u64,
    threads: usize,
    lane_width: usize,
) -> Result<StudyBench, DatasetError> {
    let speeds = bench(scenario, &STUDY_SPEEDS, runs, threads, Some(lane_width))?;
    let by_speed = |f: fn(&SpeedBench) -> f64| -> BTreeMap<String, f64> {
        speeds
            .iter()
            .map(|s| (format!("{}", s.speed_kmh), f(s)))
            .collect()
    };
    Ok(StudyBench {
        lane_width,
        peak_rss_mb: crate::solver_bench::peak_rss_mb(),
        processing_share: by_speed(|s| s.processing_share),
        projected_study_minutes: speeds
            .iter()
            .map(|s| STUDY_RUNS_PER_SPEED / s.runs_per_minute)
            .sum(),
        runs_per_minute: by_speed(|s| s.runs_per_minute),
        runs_per_speed: runs,
        threads,
        speeds,
    })
}

/// The lines `panhead dataset bench` prints.
impl std::fmt::Display for StudyBench {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for s in &self.speeds {
            writeln!(
                f,
                "{:>4} km/h: {:.2} simulations per minute on {} threads of {} lanes ({} runs); SAWP, features and detection {:.1} % of the work",
                s.speed_kmh,
                s.runs_per_minute,
                self.threads,
                self.lane_width,
                s.runs,
                100.0 * s.processing_share
            )?;
        }
        write!(
            f,
            "the paper's study (3,900 simulations, 1,300 per speed): about {:.0} minutes; peak memory {:.0} MB",
            self.projected_study_minutes, self.peak_rss_mb
        )
    }
}
