//! The solver's speed on the paper's simulation (`panhead bench`): one run alone, then a
//! batch of [`LANES`] runs sharing the factorization, on the line the datasets build.

use std::time::Instant;

use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, RunSpec, Simulation, SpeedProfile, LANES,
};
use panhead_pantograph::{FlexibleConfig, FlexiblePantograph};
use serde::Serialize;

use crate::error::DatasetError;
use crate::line::{Line, LineConfig};

/// What [`solver_bench`] measures (`panhead bench --json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolverBench {
    /// Batch: wall time per step and run (µs).
    pub us_per_step: f64,
    /// Batch: simulated seconds of all runs per wall second (one core).
    pub real_time_factor: f64,
    /// Peak resident memory of the process (MB; NaN where `/proc` cannot say).
    pub peak_rss_mb: f64,
    /// One run alone: wall time per step (µs).
    pub single_us_per_step: f64,
    /// One run alone: simulated seconds per wall second.
    pub single_real_time_factor: f64,
    /// Runs in the batch.
    pub batch_runs: usize,
    /// Steps of the single run.
    pub steps: usize,
    /// Degrees of freedom of the catenary.
    pub dofs: usize,
    /// Share of the catenary's rows the dense passes covered, over the single run's steps
    /// (the rows at rest ahead of the wave front are left out).
    pub rows_in_passes: f64,
    /// The time step (s); not in `panhead bench --json`, whose fields are a contract.
    #[serde(skip)]
    pub dt: f64,
}

/// The lines `panhead bench` prints.
impl std::fmt::Display for SolverBench {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "770 m (14 spans, {} DoFs) at 300 km/h, one flexible-strip pantograph, dt = {} ms, {} steps",
            self.dofs,
            1e3 * self.dt,
            self.steps
        )?;
        writeln!(
            f,
            "single run: {:.1} µs per step, real-time factor {:.2}",
            self.single_us_per_step, self.single_real_time_factor
        )?;
        writeln!(
            f,
            "batch of {} runs sharing the factorization: {:.1} µs per step and run, real-time factor {:.2} (one core)",
            self.batch_runs, self.us_per_step, self.real_time_factor
        )?;
        writeln!(
            f,
            "the passes covered {:.0} % of the rows (the line ahead of the wave front is at rest)",
            100.0 * self.rows_in_passes
        )?;
        write!(f, "peak memory: {:.0} MB", self.peak_rss_mb)
    }
}

/// Peak resident memory of this process (MB), NaN where `/proc/self/status` cannot say.
pub fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|v| v.parse::<f64>().ok())
            })
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// The paper's simulation: 770 m (14 spans) at 300 km/h, the paper's mesh and Δt, one
/// flexible-strip pantograph, stagger ±0.2 m, no installation randomness. Runs it alone,
/// then a batch of [`LANES`] such runs (296–304 km/h) sharing the factorization.
pub fn solver_bench() -> Result<SolverBench, DatasetError> {
    let line = Line::new(&LineConfig::default())?;
    let cat = line.catenary();
    let length = line.supports()[line.supports().len() - 1];
    let panto = FlexiblePantograph::new(&FlexibleConfig::default())?;
    let params = IntegrationParameters::default();
    let sim = Simulation::new(cat, params)?;
    let start = line.run_start();
    let lateral = |x: f64| 0.2 * (std::f64::consts::PI * x / 55.0).cos();
    let spec = |speed: f64| RunSpec {
        pantographs: vec![PantographRun {
            model: &panto,
            start,
            speed: SpeedProfile::constant(speed),
        }],
        geometry: LineGeometry {
            lateral: &lateral,
            wear: &|_| 0.0,
        },
        duration: (length - 2.0 * start) / (speed / 3.6) * 0.99,
    };
    let one = spec(300.0);
    let t0 = Instant::now();
    let single_out = sim.run(&one.pantographs, &one.geometry, one.duration)?;
    let single = t0.elapsed().as_secs_f64();
    let steps = single_out.stats.steps;
    let specs: Vec<RunSpec> = (0..LANES).map(|k| spec(296.0 + k as f64)).collect();
    let t0 = Instant::now();
    let outs = sim.run_batch(&specs)?;
    let batch = t0.elapsed().as_secs_f64();
    let total_steps: usize = outs.iter().map(|o| o.stats.steps).sum();
    Ok(SolverBench {
        us_per_step: 1e6 * batch / total_steps as f64,
        real_time_factor: total_steps as f64 * params.dt / batch,
        peak_rss_mb: peak_rss_mb(),
        single_us_per_step: 1e6 * single / steps as f64,
        single_real_time_factor: steps as f64 * params.dt / single,
        batch_runs: LANES,
        steps,
        dofs: cat.dofs(),
        rows_in_passes: single_out.stats.rows_updated as f64 / (steps * cat.dofs()).max(1) as f64,
        dt: params.dt,
    })
}
