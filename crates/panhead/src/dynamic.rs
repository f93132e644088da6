//! `panhead validate en50318` and `panhead bench`: the interaction solver's validation
//! and speed.

use std::time::Instant;

use panhead_datasets::en50318::{self, Case};
use panhead_datasets::{Line, LineConfig};
use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, RunSpec, Simulation, SpeedProfile, LANES,
};

use panhead_pantograph::{FlexibleConfig, FlexiblePantograph};
use serde::Serialize;

use crate::error::CliError;
use crate::output::Out;

/// Runs the EN 50318:2018 case and prints the 32 values beside their ranges.
pub fn run_en50318(json: bool, out: &mut Out) -> Result<bool, CliError> {
    let case = Case::default();
    let checks = en50318::run_all(&case)?;
    let passed = checks.iter().filter(|c| c.pass()).count();
    if json {
        out.json(&checks)?;
        return Ok(passed == checks.len());
    }
    out.line(format_args!(
        "EN 50318:2018 dynamic validation (paper Table 7)"
    ))?;
    out.line(format_args!(
        "{} spans, two EN 50318 pantographs {} m apart, section {}–{} m, all quantities filtered 0–20 Hz\n",
        case.catenary.geometry.spans, case.spacing, case.section.0, case.section.1
    ))?;
    out.line(format_args!(
        "{:>6} {:<9} {:<15} {:>9} {:>17}  result",
        "km/h", "pantograph", "quantity", "value", "range"
    ))?;
    for c in &checks {
        out.line(format_args!(
            "{:>6} {:<9} {:<15} {:>9.1} {:>17}  {}",
            c.speed_kmh,
            c.pantograph,
            c.quantity,
            c.value,
            format!("[{}, {}]", c.min, c.max),
            if c.pass() { "pass" } else { "FAIL" }
        ))?;
    }
    out.line(format_args!(
        "\n{passed} of {} values in range",
        checks.len()
    ))?;
    Ok(passed == checks.len())
}

#[derive(Serialize)]
struct Bench {
    /// Batch: wall time per step and run (µs).
    us_per_step: f64,
    /// Batch: simulated seconds of all runs per wall second (one core).
    real_time_factor: f64,
    peak_rss_mb: f64,
    /// One run alone.
    single_us_per_step: f64,
    single_real_time_factor: f64,
    batch_runs: usize,
    steps: usize,
    dofs: usize,
    /// Share of the catenary's rows the dense passes covered, over the single run's steps
    /// (the rows at rest ahead of the wave front are left out).
    rows_in_passes: f64,
}

/// Peak resident memory of this process (MB).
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

/// The paper's simulation: 770 m (14 spans) at 300 km/h, paper mesh and Δt, one
/// flexible-strip pantograph, stagger ±0.2 m. Runs it alone, then a batch of
/// [`LANES`] such runs (speeds 296–304 km/h) sharing the factorization, and prints µs per
/// step, real-time factors and peak memory.
pub fn run_bench(json: bool, out: &mut Out) -> Result<bool, CliError> {
    // The paper's line as the datasets stage builds it (no installation randomness).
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
    let b = Bench {
        us_per_step: 1e6 * batch / total_steps as f64,
        real_time_factor: total_steps as f64 * params.dt / batch,
        peak_rss_mb: peak_rss_mb(),
        single_us_per_step: 1e6 * single / steps as f64,
        single_real_time_factor: steps as f64 * params.dt / single,
        batch_runs: LANES,
        steps,
        dofs: cat.dofs(),
        rows_in_passes: single_out.stats.rows_updated as f64 / (steps * cat.dofs()).max(1) as f64,
    };
    if json {
        out.json(&b)?;
    } else {
        out.line(format_args!(
            "770 m (14 spans, {} DoFs) at 300 km/h, one flexible-strip pantograph, dt = {} ms, {} steps",
            b.dofs,
            1e3 * params.dt,
            steps
        ))?;
        out.line(format_args!(
            "single run: {:.1} µs per step, real-time factor {:.2}",
            b.single_us_per_step, b.single_real_time_factor
        ))?;
        out.line(format_args!(
            "batch of {} runs sharing the factorization: {:.1} µs per step and run, real-time factor {:.2} (one core)",
            b.batch_runs, b.us_per_step, b.real_time_factor
        ))?;
        out.line(format_args!(
            "the passes covered {:.0} % of the rows (the line ahead of the wave front is at rest)",
            100.0 * b.rows_in_passes
        ))?;
        out.line(format_args!("peak memory: {:.0} MB", b.peak_rss_mb))?;
    }
    Ok(true)
}
