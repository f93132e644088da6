//! `panhead simulate` and `panhead dataset generate | merge | info`: one simulation of the
//! paper's line to files, and the paper's datasets (scenarios of Table 2).

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use panhead_datasets::output::{signals_table, windows_table};
use panhead_datasets::summary::run_summary;
use panhead_datasets::{
    generate, info, merge, simulate, write_atomic, DatasetSpec, GenerateOptions, Manifest,
    RunConfig, Scenario, Shard,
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

pub(crate) use panhead_study::options::threads;

/// `--lanes`: one of the solver's lane widths.
pub(crate) fn lanes(n: Option<usize>) -> Result<Option<usize>, CliError> {
    match n {
        Some(w) if !panhead_interaction_solver::LANE_WIDTHS.contains(&w) => {
            Err(CliError::Usage(format!(
                "--lanes {w}: must be one of {:?}",
                panhead_interaction_solver::LANE_WIDTHS
            )))
        }
        _ => Ok(n),
    }
}

/// Creates `dir` (and checks it is a folder we can write) before any long work.
fn prepare_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Io {
        path: dir.to_path_buf(),
        source,
    })
}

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
    if let Some(v) = args.speed {
        config.speed_kmh = v;
    }
    if let Some(v) = args.st_amp {
        config.st_amp = v;
    }
    if let Some(v) = args.st_ct {
        config.st_ct = v;
    }
    if let Some(v) = args.seed {
        config.seed = v;
    }
    let draw = config.draw()?;
    let r = simulate(&config.setup, &draw, config.faulty_threshold, true)?;
    prepare_dir(&args.out)?;
    let run = r.run.as_ref().expect("kept");
    signals_table(run, &r.stagger)?.write(&args.out, "signals")?;
    windows_table(&r.windows)?.write(&args.out, "windows")?;
    let summary = run_summary(&config.setup, &draw, &r)?;
    // Through a `Value`, whose maps sort their keys: the file as it always was.
    let mut text = serde_json::to_vec_pretty(&serde_json::to_value(&summary)?)?;
    text.push(b'\n');
    write_atomic(&args.out.join("summary.json"), &text)?;
    let matched = r
        .detected
        .iter()
        .filter(|d| d.matched_arm.is_some())
        .count();
    out.line(format_args!(
        "{} km/h, St_amp {} m, St_ct {} m, seed {}: {} steps; {} of {} steady arms detected, {} false",
        draw.conditions.speed_kmh,
        draw.conditions.st_amp,
        draw.conditions.st_ct,
        draw.conditions.seed,
        run.stats.steps,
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

fn load_scenario(name: &str) -> Result<Scenario, CliError> {
    if let Some(s) = Scenario::preset(name) {
        return Ok(s);
    }
    let path = Path::new(name);
    if !path.exists() {
        return Err(CliError::Usage(format!(
            "--scenario {name:?}: neither sc1, sc2, sc3 nor an existing TOML file"
        )));
    }
    Scenario::from_toml_str(&read_text(path)?).map_err(|e| CliError::Input {
        path: path.to_path_buf(),
        line: 0,
        message: e.to_string(),
    })
}

fn shard(arg: Option<&str>) -> Result<Option<Shard>, CliError> {
    if let Some(s) = arg {
        return Ok(Some(Shard::parse(s)?));
    }
    match (
        std::env::var("SLURM_ARRAY_TASK_ID"),
        std::env::var("SLURM_ARRAY_TASK_COUNT"),
    ) {
        (Ok(i), Ok(n)) => Ok(Some(Shard::parse(&format!("{i}/{n}"))?)),
        _ => Ok(None),
    }
}

/// Runs a `panhead dataset` subcommand.
pub fn run_dataset(cmd: DatasetCommand, out: &mut Out) -> Result<bool, CliError> {
    match cmd {
        DatasetCommand::Generate(a) => {
            let spec = DatasetSpec {
                scenario: load_scenario(&a.scenario)?,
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
            let bar = std::io::stderr().is_terminal().then(|| {
                let b = ProgressBar::new(0);
                b.set_style(
                    ProgressStyle::with_template(
                        "{elapsed:>4} [{bar:30}] {pos}/{len} runs  {per_sec}  ETA {eta}",
                    )
                    .expect("valid template")
                    .progress_chars("=> "),
                );
                b
            });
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
            print_info(out, &m, None)?;
            Ok(true)
        }
        DatasetCommand::Merge { out: dir, dirs } => {
            let shards: Vec<(&str, &Path)> = dirs.iter().map(|d| ("shard", d.as_path())).collect();
            crate::output::check_output("--out", &dir, &shards)?;
            let m = merge(&dir, &dirs)?;
            print_info(out, &m, None)?;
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
            // The study's lane width: that of a dataset of the paper's size.
            let dofs = panhead_datasets::StudyLine::new(&scenario.setup)?
                .line()
                .catenary()
                .dofs();
            let lane_width = match lanes(l)? {
                Some(w) => w,
                None => panhead_datasets::batch::lane_width(dofs, 1300, threads),
            };
            let runs = runs.unwrap_or((threads * lane_width) as u64);
            if runs == 0 || runs > 1000 {
                return Err(CliError::Usage(format!("--runs {runs}: must be 1 to 1000")));
            }
            let b = panhead_datasets::bench(
                &scenario,
                &[100.0, 200.0, 300.0],
                runs,
                threads,
                Some(lane_width),
            )?;
            // The paper's study: 600 Sc1 + 500 Sc2 + 200 Sc3 simulations at each speed.
            let minutes: f64 = b.iter().map(|s| 1300.0 / s.runs_per_minute).sum();
            let key = |s: &panhead_datasets::SpeedBench| format!("{}", s.speed_kmh);
            let rpm: serde_json::Map<String, serde_json::Value> = b
                .iter()
                .map(|s| (key(s), json!(s.runs_per_minute)))
                .collect();
            let share: serde_json::Map<String, serde_json::Value> = b
                .iter()
                .map(|s| (key(s), json!(s.processing_share)))
                .collect();
            let rss = panhead_datasets::solver_bench::peak_rss_mb();
            if json {
                out.json(&json!({
                    "runs_per_minute": rpm,
                    "projected_study_minutes": minutes,
                    "peak_rss_mb": rss,
                    "processing_share": share,
                    "threads": threads,
                    "lane_width": lane_width,
                    "runs_per_speed": runs,
                }))?;
            } else {
                for s in &b {
                    out.line(format_args!(
                        "{:>4} km/h: {:.2} simulations per minute on {threads} threads of {lane_width} lanes ({} runs); SAWP, features and detection {:.1} % of the work",
                        s.speed_kmh,
                        s.runs_per_minute,
                        s.runs,
                        100.0 * s.processing_share
                    ))?;
                }
                out.line(format_args!(
                    "the paper's study (3,900 simulations, 1,300 per speed): about {minutes:.0} minutes; peak memory {rss:.0} MB"
                ))?;
            }
            Ok(true)
        }
        DatasetCommand::Info { dir, json } => {
            let found = info(&dir)?;
            let ignored: Vec<String> = found
                .strays
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            if json {
                out.json(&json!({
                    "manifest": found.manifest,
                    "done": found.done,
                    "complete": found.complete(),
                    "ignored": ignored,
                }))?;
            } else {
                print_info(out, &found.manifest, Some((found.done, found.complete())))?;
                if !ignored.is_empty() {
                    out.line(format_args!(
                        "ignored {} files in runs/ that are not records: {}",
                        ignored.len(),
                        ignored.join(", ")
                    ))?;
                }
            }
            Ok(true)
        }
    }
}

fn print_info(out: &mut Out, m: &Manifest, done: Option<(u64, bool)>) -> Result<(), CliError> {
    let s = &m.spec;
    let shard = m.shard.map_or("all".to_string(), |s| {
        format!("shard {}/{}", s.index, s.count)
    });
    out.line(format_args!(
        "scenario {} at {} km/h, {} simulations ({shard}), seed {}, panhead {}",
        s.scenario.name, s.speed_kmh, s.count, s.seed, m.panhead_version
    ))?;
    if let Some((d, complete)) = done {
        out.line(format_args!(
            "{d} simulations done{}",
            if complete {
                ", complete"
            } else {
                ", not complete: rerun generate to resume"
            }
        ))?;
    }
    if let Some(st) = &m.statistics {
        let pct = |a: u64, b: u64| {
            if b == 0 {
                0.0
            } else {
                100.0 * a as f64 / b as f64
            }
        };
        let mut rows = BTreeMap::new();
        rows.insert("1 simulations", st.simulations.to_string());
        rows.insert(
            "2 steady arms missed",
            format!(
                "{} of {} ({:.1} %; paper about 7 %)",
                st.arms_missed,
                st.arms,
                pct(st.arms_missed, st.arms)
            ),
        );
        rows.insert(
            "3 faulty arms found",
            format!(
                "{} of {} ({:.1} %; paper about 99 %)",
                st.faulty_found,
                st.faulty_arms,
                pct(st.faulty_found, st.faulty_arms)
            ),
        );
        rows.insert(
            "4 false detections",
            format!("{} (paper: none)", st.false_detections),
        );
        rows.insert(
            "5 Table 4 observations",
            format!(
                "{}, of them faulty {} ({:.1} %; paper about 11 % in Sc2, 4 % in Sc3)",
                st.observations,
                st.faulty_observations,
                pct(st.faulty_observations, st.observations)
            ),
        );
        for (k, v) in rows {
            out.line(format_args!("{:<24}{v}", &k[2..]))?;
        }
    }
    Ok(())
}
