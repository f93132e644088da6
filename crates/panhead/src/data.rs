//! `panhead simulate` and `panhead dataset generate | merge | info`: one simulation of the
//! paper's line to files, and the paper's datasets (scenarios of Table 2).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use panhead_datasets::summary::write_run_folder;
use panhead_datasets::{
    generate, info, merge, simulate, study_bench, study_lane_width, DatasetSpec, GenerateOptions,
    RunConfig, Scenario,
};
use serde_json::json;

use crate::error::{read_text, CliError};
use crate::output::Out;

/// Options of `panhead simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Run configuration (TOML: `speed_kmh`, `st_amp`, `st_ct`, `seed`, `[installation]`,
    /// `[[disturbed]]`, `[setup]`); every key optional, defaults the paper's.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Speed (km/h); overrides the configuration.
    #[arg(long, allow_hyphen_values = true)]
    speed: Option<f64>,
    /// Stagger amplitude St_amp (m); overrides the configuration.
    #[arg(long, allow_hyphen_values = true)]
    st_amp: Option<f64>,
    /// Stagger centre St_ct (m); overrides the configuration.
    #[arg(long, allow_hyphen_values = true)]
    st_ct: Option<f64>,
    /// Seed of the installation randomness; overrides the configuration.
    #[arg(long)]
    seed: Option<u64>,
    /// Output folder: signals.csv/.parquet, windows.csv/.parquet, summary.json.
    #[arg(long)]
    out: PathBuf,
}

/// `panhead dataset ...`.
#[derive(Debug, Subcommand)]
pub enum DatasetCommand {
    /// Generate (or resume) one dataset: a scenario at one nominal speed.
    Generate(GenerateArgs),
    /// Merge complete shards of one dataset into one folder (the same bytes as one
    /// unsharded generation).
    Merge {
        /// Output folder.
        out: PathBuf,
        /// The shards' folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
    },
    /// Simulations per minute at 100, 200 and 300 km/h with all cores (Scenario 1), and
    /// the paper's whole study (1,300 simulations per speed) projected from them.
    Bench {
        /// Simulations per speed (default: one per lane of every thread, as the study
        /// keeps them busy).
        #[arg(long)]
        runs: Option<u64>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Runs advancing together on each thread: 1, 2, 4, 8 or 16 (default: the
        /// study's choice for the L2 cache).
        #[arg(long)]
        lanes: Option<usize>,
        /// Print `{runs_per_minute: {"100", "200", "300"}, projected_study_minutes,
        /// peak_rss_mb, processing_share: {...}, threads, lane_width, runs_per_speed}` as
        /// JSON.
        #[arg(long)]
        json: bool,
    },
    /// Summarise a dataset folder: what it is, how far it is, its detection statistics.
    Info {
        /// The folder.
        dir: PathBuf,
        /// Print `{manifest, done, complete, ignored}` as JSON (`ignored`: files in `runs/` that are not records).
        #[arg(long)]
        json: bool,
    },
}

/// Options of `panhead dataset generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// `sc1`, `sc2`, `sc3` (paper Table 2) or a scenario file (TOML).
    #[arg(long)]
    scenario: String,
    /// Nominal speed (km/h); each simulation's speed scatters around it.
    #[arg(long, allow_hyphen_values = true)]
    speed: f64,
    /// Simulations in the dataset.
    #[arg(long)]
    count: u64,
    /// Dataset seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output folder (resumed when it holds this dataset).
    #[arg(long)]
    out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Make only shard I of N (simulations with index % N == I); default from
    /// SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT when set.
    #[arg(long)]
    shard: Option<String>,
    /// Also write each simulation's signals (signals/NNNNNNN.csv).
    #[arg(long)]
    keep_signals: bool,
    /// Runs advancing together on each thread: 1, 2, 4, 8 or 16 (default: chosen for the
    /// L2 cache); results do not depend on it.
    #[arg(long)]
    lanes: Option<usize>,
}

use panhead_study::options::{lanes, scenario, shard, threads};

/// Runs `panhead simulate`.
pub fn run_simulate(args: SimulateArgs, out: &mut Out) -> Result<bool, CliError> {
    let mut config = match &args.config {
        Some(p) => RunConfig::from_toml_str(&read_text(p)?).map_err(|e| CliError::Input {
            path: p.clone(),
            line: 0,
            message: e.to_string(),
        })?,
        None => RunConfig::default(),
    };
    config.speed_kmh = args.speed.unwrap_or(config.speed_kmh);
    config.st_amp = args.st_amp.unwrap_or(config.st_amp);
    config.st_ct = args.st_ct.unwrap_or(config.st_ct);
    config.seed = args.seed.unwrap_or(config.seed);
    let draw = config.draw()?;
    let r = simulate(&config.setup, &draw, config.faulty_threshold, true)?;
    prepare_dir(&args.out)?;
    write_run_folder(&args.out, &config.setup, &draw, &r)?;
    let matched = r
        .detected
        .iter()
        .filter(|d| d.matched_arm.is_some())
        .count();
    let c = &draw.conditions;
    out.line(format_args!(
        "{} km/h, St_amp {} m, St_ct {} m, seed {}: {} steps; {} of {} steady arms detected, {} false",
        c.speed_kmh,
        c.st_amp,
        c.st_ct,
        c.seed,
        r.run.as_ref().map_or(0, |run| run.stats.steps),
        matched,
        r.arms.len(),
        r.detected.len() - matched
    ))?;
    out.line(format_args!(
        "wrote signals, windows (.csv and .parquet) and summary.json in {}",
        args.out.display()
    ))?;
    Ok(true)
}

/// Creates `dir` (and checks it is a folder we can write) before any long work.
fn prepare_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Io {
        path: dir.to_path_buf(),
        source,
    })
}

/// A progress bar of runs on stderr, or `None` when stderr is not a terminal.
fn runs_bar() -> Option<ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(0);
        b.set_style(
            ProgressStyle::with_template(
                "{elapsed:>4} [{bar:30}] {pos}/{len} runs  {per_sec}  ETA {eta}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        b
    })
}

/// Runs a `panhead dataset` subcommand.
pub fn run_dataset(cmd: DatasetCommand, out: &mut Out) -> Result<bool, CliError> {
    match cmd {
        DatasetCommand::Generate(a) => {
            let spec = DatasetSpec {
                scenario: scenario(&a.scenario)?,
                speed_kmh: a.speed,
                count: a.count,
                seed: a.seed,
            };
            spec.validate()?;
            let options = GenerateOptions {
                threads: threads(a.threads)?,
                shard: shard(a.shard.as_deref())?,
                keep_signals: a.keep_signals,
                lanes: lanes(a.lanes)?,
            };
            prepare_dir(&a.out)?;
            let bar = runs_bar();
            let progress = |done: u64, total: u64| {
                if let Some(b) = &bar {
                    b.set_length(total);
                    b.set_position(done);
                }
            };
            let m = generate(&a.out, &spec, options, &progress)?;
            if let Some(b) = bar {
                b.finish_and_clear();
            }
            out.show(&m)?;
            Ok(true)
        }
        DatasetCommand::Merge { out: dir, dirs } => {
            let shards: Vec<(&str, &Path)> = dirs.iter().map(|d| ("shard", d.as_path())).collect();
            crate::output::check_output("--out", &dir, &shards)?;
            out.show(&merge(&dir, &dirs)?)?;
            Ok(true)
        }
        DatasetCommand::Bench {
            runs,
            threads: t,
            lanes: l,
            json,
        } => {
            let threads = threads(t)?;
            let scenario = Scenario::preset("sc1").expect("preset");
            let lane_width = match lanes(l)? {
                Some(w) => w,
                None => study_lane_width(&scenario, threads)?,
            };
            let runs = runs.unwrap_or((threads * lane_width) as u64);
            if runs == 0 || runs > 1000 {
                return Err(CliError::Usage(format!("--runs {runs}: must be 1 to 1000")));
            }
            let b = study_bench(&scenario, runs, threads, lane_width)?;
            out.report(json, &b, &b)?;
            Ok(true)
        }
        DatasetCommand::Info { dir, json } => {
            let found = info(&dir)?;
            let data = json!({
                "manifest": found.manifest,
                "done": found.done,
                "complete": found.complete(),
                "ignored": found.strays.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            });
            out.report(json, &data, &found)?;
            Ok(true)
        }
    }
}
