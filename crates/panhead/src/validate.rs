//! `panhead validate static | en50318 | stagger | strip-mass | robustness` and `panhead bench`: the
//! models against EN 50318 and the paper, and the solver's speed. Each prints its report's
//! table, or its JSON with `--json`; the exit code says whether every check passed.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};

use panhead_datasets::en50318::{self, En50318Table};
use panhead_datasets::{
    validate_stagger, validate_strip_mass, MassTable, MassValidation, StaggerTable,
    StaggerValidation, StudySetup,
};
use panhead_ocl_model::{validation, CatenaryConfig};

use crate::error::{read_text, CliError};
use crate::output::{runs_progress, Out};

/// `panhead validate ...`: each check of the models against the standard and the paper.
#[derive(Debug, Subcommand)]
pub enum Validation {
    /// Dynamic validation (EN 50318:2018, paper Table 7): two pantographs at 275 and 320 km/h.
    En50318 {
        /// Print a JSON array of `{speed_kmh, pantograph, quantity, value, min, max}`.
        #[arg(long)]
        json: bool,
    },
    /// The stagger's trace against the paper's trend figures (Figs. 8, 10, 11, 13–15, 18b
    /// and steady-arm detection, §5.1.3) on the 14-span line with the flexible-strip
    /// pantograph, and Fig. 17's dispersion under the installation's randomness; about ten
    /// minutes on two cores. Exit 0 when every check passes, 1 when one fails.
    Stagger {
        /// Study setup (TOML: `line`, `pantograph`, `integration`, `processing`, as in a
        /// scenario's `[setup]`); defaults to the paper's.
        #[arg(long)]
        setup: Option<PathBuf>,
        /// Simulations per case and speed of Fig. 17 (at least 2; 0 leaves Fig. 17 out).
        #[arg(long, default_value_t = panhead_datasets::DispersionConfig::default().runs)]
        dispersion_runs: usize,
        /// Print a JSON array of `{figure, quantity, speed_kmh, value, paper, min, max,
        /// pass}` (`paper`, `min` or `max` null where the paper gives no number or the
        /// range is open on that side).
        #[arg(long)]
        json: bool,
    },
    /// The strip-mass estimate (each strip's first bending mode, as `infer` reports it)
    /// against the simulated mass: Scenario 1's runs with the strips weighed 1 ± `scatter`
    /// at each speed. Exit 0 when the RMSE is at most 5 % at every speed, 1 otherwise.
    StripMass(StripMassArgs),
    /// Issue #30's robustness study: one perturbation of the recording at a time (sensor
    /// noise, the recorder's rate, right/left gain errors, strip mass, braking and
    /// accelerating, the realistic train), each level a whole `reproduce` study, every
    /// speed's St_amp and St_ct CV RMSE and M_SA CV AUC-PR against the clean study's
    /// (docs/robustness.md). Long: about 210 simulations and five searches per level and
    /// speed. Resumes from OUT. Exit 0 when the realistic levels meet the targets (RMSE ≤
    /// 1.25× clean, AUC-PR ≥ 0.9× clean at every speed), 1 otherwise.
    Robustness(RobustnessArgs),
    /// Static validation of the catenary (paper Table 6): dropper lengths and elasticity.
    Static {
        /// Catenary configuration (TOML); defaults to the EN 50318 simple AC catenary.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Print one JSON object instead of the table: `{droppers: [{index, length_mm,
        /// standard_mm, paper_mm, error_mm, pass}], elasticity: [{position, mm_per_n,
        /// standard_mm_per_n, paper_mm_per_n, error_mm_per_n, pass}]}`, `position` being
        /// `"support"` or the dropper number.
        #[arg(long)]
        json: bool,
    },
}

/// Options of `panhead validate strip-mass`.
#[derive(Debug, Args)]
pub struct StripMassArgs {
    /// Settings (TOML): `speeds`, `runs`, `scatter`, `seed`, `[sensors]` and `[setup]`
    /// as in a scenario; the flags below override it.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Runs per speed, 2 to 10000 [default: 12].
    #[arg(long)]
    pub runs: Option<usize>,
    /// Nominal speeds (km/h), comma-separated [default: 100,200,300].
    #[arg(long, value_delimiter = ',')]
    pub speeds: Option<Vec<f64>>,
    /// Mass scatter `s`: each run's strips weigh `1 + s·U(−1, 1)` times the model's, in
    /// [0, 0.5) [default: 0.2].
    #[arg(long, allow_negative_numbers = true)]
    pub scatter: Option<f64>,
    /// Dataset seed of the runs [default: 1].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Print a JSON array of `{speed_kmh, runs, rmse, bias, worst, strip_rmse, pass}`
    /// (errors relative to the true mass; `strip_rmse` leading, trailing).
    #[arg(long)]
    pub json: bool,
}

/// Options of `panhead validate robustness`.
#[derive(Debug, Args)]
pub struct RobustnessArgs {
    /// Output folder: a `reproduce` folder per level, `robustness.json`, `robustness.md`,
    /// `figures/robustness_<family>.svg|png`; a rerun reuses what it holds.
    #[arg(long)]
    pub out: PathBuf,
    /// Base profile (TOML, as `reproduce --config`, without `[conditions]`): the sizes,
    /// setup and searches of every level [default: 30 / 30 / 10 runs per speed, 5 folds,
    /// 10 models per search].
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Families (`noise`, `sampling`, `gain`, `mass`, `speed`, `realistic`) or level names
    /// (e.g. `gain_20pc`), comma-separated; the clean level always runs [default: all].
    #[arg(long, value_delimiter = ',')]
    pub levels: Option<Vec<String>>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print a JSON array of `{family, level, value, speed_kmh, st_amp_rmse_m,
    /// st_ct_rmse_m, sa_aucpr, st_amp_ratio, st_ct_ratio, sa_ratio, pass, wall_s}`
    /// (`pass` null outside the realistic levels).
    #[arg(long)]
    pub json: bool,
}

/// Runs a `panhead validate` subcommand; `Ok(false)` when a check fails.
pub fn run(what: Validation, out: &mut Out) -> Result<bool, CliError> {
    match what {
        Validation::Static { config, json } => run_static(config.as_deref(), json, out),
        Validation::En50318 { json } => run_en50318(json, out),
        Validation::Stagger {
            setup,
            dispersion_runs,
            json,
        } => run_stagger(setup.as_deref(), dispersion_runs, json, out),
        Validation::StripMass(a) => run_strip_mass(a, out),
        Validation::Robustness(a) => run_robustness(a, out),
    }
}

fn all_cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A TOML file read as `T`, its errors named by the file.
fn read_toml<T: serde::de::DeserializeOwned>(p: &Path) -> Result<T, CliError> {
    toml::from_str(&read_text(p)?).map_err(|e| CliError::Usage(format!("{}: {e}", p.display())))
}

/// `validate static`: the catenary's Table 6.
fn run_static(config: Option<&Path>, json: bool, out: &mut Out) -> Result<bool, CliError> {
    let config = match config {
        Some(p) => CatenaryConfig::from_toml_str(&read_text(p)?)?,
        None => CatenaryConfig::default(),
    };
    let report = validation::static_validation(&config)?;
    out.report(json, &report, &report)?;
    Ok(report.passed())
}

/// `validate en50318`: the 32 values of EN 50318:2018 beside their ranges.
fn run_en50318(json: bool, out: &mut Out) -> Result<bool, CliError> {
    let case = en50318::Case::default();
    let checks = en50318::run_all(&case)?;
    let table = En50318Table {
        case: &case,
        checks: &checks,
    };
    out.report(json, &checks, &table)?;
    Ok(checks.iter().all(|c| c.pass()))
}

/// `validate stagger`: the paper's trend figures as checks.
fn run_stagger(
    setup: Option<&Path>,
    dispersion_runs: usize,
    json: bool,
    out: &mut Out,
) -> Result<bool, CliError> {
    let mut config = match setup {
        Some(p) => {
            let setup: StudySetup = read_toml(p)?;
            setup.validate()?;
            StaggerValidation::with_setup(&setup)
        }
        None => StaggerValidation::default(),
    };
    if dispersion_runs == 0 {
        config.dispersion = None;
    } else if let Some(d) = config.dispersion.as_mut() {
        d.runs = dispersion_runs;
    }
    let report = validate_stagger(&config, all_cores(), &runs_progress())?;
    let table = StaggerTable {
        config: &config,
        report: &report,
    };
    out.report(json, &report.checks, &table)?;
    Ok(report.checks.iter().all(|c| c.pass))
}

/// `validate strip-mass`: the strip-mass estimate against the simulated mass.
fn run_strip_mass(a: StripMassArgs, out: &mut Out) -> Result<bool, CliError> {
    let mut v: MassValidation = match &a.config {
        Some(p) => read_toml(p)?,
        None => MassValidation::default(),
    };
    v.runs = a.runs.unwrap_or(v.runs);
    v.speeds = a.speeds.unwrap_or(v.speeds);
    v.scatter = a.scatter.unwrap_or(v.scatter);
    v.seed = a.seed.unwrap_or(v.seed);
    v.setup.validate()?;
    let checks = validate_strip_mass(&v, all_cores(), &runs_progress())?;
    let table = MassTable {
        config: &v,
        checks: &checks,
    };
    out.report(a.json, &checks, &table)?;
    Ok(checks.iter().all(|c| c.pass))
}

/// `validate robustness`: the sweep of recording conditions, each level a study.
fn run_robustness(a: RobustnessArgs, out: &mut Out) -> Result<bool, CliError> {
    use panhead_study::robustness::{levels, select, RobustnessStudy, RobustnessTable};
    let base = match &a.config {
        Some(p) => read_toml::<panhead_study::reproduce::Profile>(p)?,
        None => RobustnessStudy::base_profile(),
    };
    let chosen = match &a.levels {
        Some(items) => select(items)?,
        None => levels(),
    };
    let study = RobustnessStudy::new(base, chosen, a.out)?.threads(a.threads)?;
    let rows = study.run()?;
    let table = RobustnessTable {
        base: &study.base,
        rows: &rows,
    };
    out.report(a.json, &rows, &table)?;
    Ok(rows.iter().all(|r| r.pass != Some(false)))
}

/// `bench`: µs per step, real-time factors and peak memory of the solver.
pub fn run_bench(json: bool, out: &mut Out) -> Result<bool, CliError> {
    let b = panhead_datasets::solver_bench::solver_bench()?;
    out.report(json, &b, &b)?;
    Ok(true)
}
