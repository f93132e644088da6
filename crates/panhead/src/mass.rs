//! `panhead validate strip-mass`: the strip-mass estimate against the simulated mass.

use std::path::Path;

use panhead_datasets::{validate_strip_mass, MassValidation, MASS_RMSE_MAX};

use crate::error::{read_text, CliError};
use crate::output::Out;

/// What the command line sets over the configuration file.
pub struct Overrides {
    pub runs: Option<usize>,
    pub speeds: Option<Vec<f64>>,
    pub scatter: Option<f64>,
    pub seed: Option<u64>,
}

/// Runs the validation and prints it; returns whether every speed passed.
pub fn run(
    config: Option<&Path>,
    overrides: Overrides,
    json: bool,
    out: &mut Out,
) -> Result<bool, CliError> {
    let mut v: MassValidation = match config {
        Some(p) => toml::from_str(&read_text(p)?)
            .map_err(|e| CliError::Usage(format!("{}: {e}", p.display())))?,
        None => MassValidation::default(),
    };
    v.runs = overrides.runs.unwrap_or(v.runs);
    v.speeds = overrides.speeds.unwrap_or(v.speeds);
    v.scatter = overrides.scatter.unwrap_or(v.scatter);
    v.seed = overrides.seed.unwrap_or(v.seed);
    v.setup.validate()?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let progress = crate::output::runs_progress();
    let checks = validate_strip_mass(&v, threads, &progress)?;
    let passed = checks.iter().all(|c| c.pass);
    if json {
        out.json(&checks)?;
        return Ok(passed);
    }
    out.line(format_args!(
        "Strip mass from each strip's first bending mode against the simulated mass \
         (Scenario 1, strips weighed 1 ± {} uniform, seed {}); errors relative to the true mass",
        v.scatter, v.seed
    ))?;
    out.line(format_args!(
        "{:>6} {:>5} {:>9} {:>9} {:>9} {:>18}  result",
        "km/h", "runs", "RMSE", "bias", "worst", "leading/trailing"
    ))?;
    for c in &checks {
        out.line(format_args!(
            "{:>6} {:>5} {:>8.2}% {:>+8.2}% {:>+8.2}% {:>8.2}%/{:>7.2}%  {}",
            c.speed_kmh,
            c.runs,
            100.0 * c.rmse,
            100.0 * c.bias,
            100.0 * c.worst,
            100.0 * c.strip_rmse[0],
            100.0 * c.strip_rmse[1],
            if c.pass { "pass" } else { "FAIL" }
        ))?;
    }
    out.line(format_args!(
        "\n{} (RMSE at most {:.0} %)",
        if passed {
            "all speeds pass"
        } else {
            "SOME SPEEDS FAIL"
        },
        100.0 * MASS_RMSE_MAX
    ))?;
    Ok(passed)
}
