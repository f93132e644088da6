//! The strip-mass estimate ([`crate::strip_mass`]) against the simulated mass:
//! Scenario 1's runs (stagger, installation randomness and speed scatter as the paper
//! draws them) with each run's strips weighed `1 + s·U(−1, 1)`, recorded by the chosen
//! sensors, at each speed; `panhead validate strip-mass`. With a gain reference in the
//! processing (`[setup.processing.gain_reference]`) each strip's sensors are balanced by
//! its offset before the spectra.

use panhead_ocl_model::validation::verdict;
use panhead_pantograph::FlexiblePantograph;
use panhead_sensor::SensorModel;
use serde::{Deserialize, Serialize};

use crate::batch::{simulate_ordered, BatchOptions};
use crate::error::{check, DatasetError};
use crate::process::Processor;
use crate::scenario::Scenario;
use crate::simulation::StudySetup;
use crate::strip_mass::recorded_strip_mass;

/// The largest relative RMSE of the run's factor that passes (the 5 %).
pub const MASS_RMSE_MAX: f64 = 0.05;

/// The most runs per speed.
pub const MAX_RUNS: usize = 10_000;

/// The most speeds.
pub const MAX_SPEEDS: usize = 16;

/// What [`validate_strip_mass`] runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MassValidation {
    /// Nominal speeds (km/h).
    pub speeds: Vec<f64>,
    /// Runs per speed, ≥ 2.
    pub runs: usize,
    /// The strips' mass scatter `s` (mass factor `1 + s·U(−1, 1)`), in [0, 0.5).
    pub scatter: f64,
    /// Dataset seed of the runs.
    pub seed: u64,
    /// The strips' accelerometers and recorder.
    pub sensors: SensorModel,
    /// The line, pantograph, integration and processing.
    pub setup: StudySetup,
}

impl Default for MassValidation {
    fn default() -> Self {
        Self {
            speeds: vec![100.0, 200.0, 300.0],
            runs: 12,
            scatter: 0.2,
            seed: 1,
            sensors: SensorModel::default(),
            setup: StudySetup::default(),
        }
    }
}

/// One speed's result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassCheck {
    /// Nominal speed (km/h).
    pub speed_kmh: f64,
    /// Runs.
    pub runs: usize,
    /// Relative RMSE of the run's estimate (the mean of its strips') against the true
    /// factor.
    pub rmse: f64,
    /// Mean relative error.
    pub bias: f64,
    /// Largest relative error, in magnitude.
    pub worst: f64,
    /// Relative RMSE of each strip's own estimate (leading, trailing).
    pub strip_rmse: [f64; 2],
    /// Whether `rmse` ≤ [`MASS_RMSE_MAX`].
    pub pass: bool,
}

/// The table `panhead validate strip-mass` prints: per speed the RMSE, bias and worst
/// error of the estimate, and the verdict.
pub struct MassTable<'a> {
    /// What was run.
    pub config: &'a MassValidation,
    /// Its results ([`validate_strip_mass`]).
    pub checks: &'a [MassCheck],
}

impl std::fmt::Display for MassTable<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "Strip mass from each strip's first bending mode against the simulated mass \
             (Scenario 1, strips weighed 1 ± {} uniform, seed {}); errors relative to the true mass",
            self.config.scatter, self.config.seed
        )?;
        writeln!(
            f,
            "{:>6} {:>5} {:>9} {:>9} {:>9} {:>18}  result",
            "km/h", "runs", "RMSE", "bias", "worst", "leading/trailing"
        )?;
        for c in self.checks {
            writeln!(
                f,
                "{:>6} {:>5} {:>8.2}% {:>+8.2}% {:>+8.2}% {:>8.2}%/{:>7.2}%  {}",
                c.speed_kmh,
                c.runs,
                100.0 * c.rmse,
                100.0 * c.bias,
                100.0 * c.worst,
                100.0 * c.strip_rmse[0],
                100.0 * c.strip_rmse[1],
                verdict(c.pass)
            )?;
        }
        let all = if self.checks.iter().all(|c| c.pass) {
            "all speeds pass"
        } else {
            "SOME SPEEDS FAIL"
        };
        write!(f, "\n{all} (RMSE at most {:.0} %)", 100.0 * MASS_RMSE_MAX)
    }
}

/// One run's truth and estimates (true factor, leading, trailing, mean).
type Row = [f64; 4];

/// Runs the validation: for each speed, `runs` runs of Scenario 1 with the strip mass
/// scattered, each estimated from its recorded accelerations. `progress(done, total)`
/// after every run.
pub fn validate_strip_mass(
    config: &MassValidation,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<MassCheck>, DatasetError> {
    check(
        "runs",
        config.runs as f64,
        (2..=MAX_RUNS).contains(&config.runs),
        &format!("from 2 to {MAX_RUNS} per speed"),
    )?;
    check(
        "speeds",
        config.speeds.len() as f64,
        (1..=MAX_SPEEDS).contains(&config.speeds.len()),
        &format!("from 1 to {MAX_SPEEDS} speeds"),
    )?;
    for &v in &config.speeds {
        check("speed_kmh", v, v > 0.0, "finite and > 0 km/h")?;
    }
    let mut scenario = Scenario::preset("sc1").expect("the sc1 preset");
    scenario.strip_mass_scatter = config.scatter;
    scenario.sensors = config.sensors;
    scenario.setup = config.setup.clone();
    scenario.validate()?;
    let counts = config.setup.counts()?;
    // The strip model and the processing, refused before any run.
    FlexiblePantograph::new(&config.setup.pantograph)?;
    Processor::new(config.setup.processing)?;
    let total = config.speeds.len() * config.runs;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut checks = Vec::with_capacity(config.speeds.len());
    for &speed in &config.speeds {
        let draw = |k: usize| scenario.draw(config.seed, speed, k as u64, counts);
        let rows: Vec<Row> = simulate_ordered(
            &config.setup,
            scenario.faulty_threshold,
            config.runs,
            &draw,
            &BatchOptions {
                threads,
                lanes: None,
                keep_run: true,
            },
            &|_, draw, result| {
                let out = result.run.as_ref().expect("kept run");
                let e = recorded_strip_mass(
                    &config.setup,
                    out,
                    draw.conditions.speed_kmh,
                    (&draw.sensors, draw.conditions.seed),
                    &result.windows,
                )?;
                progress(
                    done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                    total,
                );
                Ok([
                    draw.conditions.strip_mass_factor,
                    e.leading.factor,
                    e.trailing.factor,
                    e.factor,
                ])
            },
        )?;
        checks.push(summarise(speed, &rows));
    }
    Ok(checks)
}

fn summarise(speed_kmh: f64, rows: &[Row]) -> MassCheck {
    let errors = |col: usize| -> Vec<f64> { rows.iter().map(|r| r[col] / r[0] - 1.0).collect() };
    let rms = |e: &[f64]| (e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64).sqrt();
    let mean = errors(3);
    let rmse = rms(&mean);
    MassCheck {
        speed_kmh,
        runs: rows.len(),
        rmse,
        bias: mean.iter().sum::<f64>() / mean.len() as f64,
        worst: mean
            .iter()
            .copied()
            .fold(0.0, |w, v| if v.abs() > w.abs() { v } else { w }),
        strip_rmse: [rms(&errors(1)), rms(&errors(2))],
        pass: rmse <= MASS_RMSE_MAX,
    }
}
