//! `panhead validate en50318` and `panhead bench`: the interaction solver's validation
//! and speed.

use panhead_datasets::en50318::{self, Case};
use panhead_datasets::solver_bench::solver_bench;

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

/// Runs [`solver_bench`] and prints µs per step, real-time factors and peak memory.
pub fn run_bench(json: bool, out: &mut Out) -> Result<bool, CliError> {
    let b = solver_bench()?;
    if json {
        out.json(&b)?;
    } else {
        out.line(format_args!(
            "770 m (14 spans, {} DoFs) at 300 km/h, one flexible-strip pantograph, dt = {} ms, {} steps",
            b.dofs,
            1e3 * b.dt,
            b.steps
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
