//! `panhead`: the command-line program of the panhead workspace, which joins the stage
//! libraries (`panhead-ocl-model`, `-pantograph`, `-interaction-solver`, `-wavelet`,
//! `-features`, `-datasets`, `-ml`, `-study`) into commands; the study itself
//! (`reproduce`, `infer`) is the `panhead-study` library.
//!
//! Where to start:
//! - `panhead reproduce --profile smoke`: the study end to end at smoke size (datasets,
//!   models, figures, `report.md`, `results.json`); `--profile quick` and `paper` are
//!   larger (docs/reproduce.md).
//! - `panhead validate static | en50318 | stagger | strip-mass | robustness`: the
//!   catenary's Table 6, EN 50318:2018's 32 ranges, the paper's stagger trends, the
//!   strip-mass estimate, the study under a monitoring train's sensors; exit 1 when a check
//!   fails.
//! - `panhead simulate`: one run of the paper's line, its signals, SAWP, `Rt_stag`, arms
//!   and Table 3 row; `panhead pantograph`: the flexible strip's properties.
//! - `panhead dataset generate | merge | info | bench`: the paper's datasets, sharded and
//!   resumable (docs/datasets.md, docs/slurm.md).
//! - `panhead ml cv | train | predict | score`: the automated model search (docs/ml.md).
//! - `panhead infer`: a recording diagnosed with `reproduce`'s models (docs/recordings.md).
//! - `panhead sawp`, `panhead bench`: one signal's wavelet power; the solver's speed.
//!
//! Every command checks its input at the boundary and names the field and its allowed
//! range; `--json` outputs and file columns named in the docs are stable. `panhead
//! COMMAND --help` lists each command's flags and `--json` keys.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod data;
mod ml;
mod pantograph;
mod sawp;
mod validate;

// The study (`reproduce`, `infer`) and its error, output and signal helpers live in the
// `panhead-study` library; the commands here use them under their old names.
mod error {
    pub use panhead_study::error::{read_text, StudyError as CliError};
}
use panhead_study::{infer, output, reproduce, signal_io};

pub use error::CliError;

/// Stagger monitoring of overhead contact lines from pantograph accelerations.
#[derive(Debug, Parser)]
#[command(name = "panhead", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Validate the models against EN 50318 and the paper.
    Validate {
        #[command(subcommand)]
        what: validate::Validation,
    },
    /// Speed of the interaction solver on the paper's simulation (770 m at 300 km/h): one
    /// run alone, then a batch of 8 runs sharing the factorization.
    Bench {
        /// Print JSON: `us_per_step` and `real_time_factor` (the batch's, per step and run,
        /// one core), `single_us_per_step` and `single_real_time_factor` (one run),
        /// `peak_rss_mb`, `batch_runs`, `steps`, `dofs`, `rows_in_passes` (share of rows the
        /// single run's passes covered).
        #[arg(long)]
        json: bool,
    },
    /// Scale-averaged wavelet power (Morlet, Torrence & Compo) of one signal.
    Sawp {
        /// Input signal: one number per line (a CSV column), or a `.npy` float64 vector.
        #[arg(long)]
        input: PathBuf,
        /// Sampling step (s).
        #[arg(long, allow_hyphen_values = true)]
        dt: f64,
        /// Lowest frequency of the band (Hz).
        #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
        fmin: f64,
        /// Highest frequency of the band (Hz).
        #[arg(long, default_value_t = 50.0, allow_hyphen_values = true)]
        fmax: f64,
        /// Scale spacing in octaves, as a number or a fraction like 1/12.
        #[arg(long, default_value = "1/12", value_parser = sawp::parse_fraction)]
        dj: f64,
        /// Output CSV: one SAWP value per input sample.
        #[arg(long)]
        out: PathBuf,
    },
    /// Automated model search: stagger regressors and the faulty steady-arm classifier.
    Ml {
        #[command(subcommand)]
        what: ml::MlCommand,
    },
    /// One simulation of the paper's line (14 spans) with the flexible-strip pantograph:
    /// signals, windowed SAWP and Rt_stag, detected steady arms and Table 3 features.
    Simulate(data::SimulateArgs),
    /// The paper's datasets (Table 2): generate, merge shards, summarise.
    Dataset {
        #[command(subcommand)]
        what: data::DatasetCommand,
    },
    /// The paper's study end to end: the datasets of Table 2, the stagger regressors and
    /// the faulty steady-arm classifier (CV and Scenario 3), figures, `report.md` and
    /// `results.json` (`{profile, st_amp, st_ct, sa, timings_s}`; see docs/reproduce.md).
    /// Progress on stderr; a rerun reuses finished datasets and models.
    Reproduce(reproduce::ReproduceOptions),
    /// A recording diagnosed with the models of `panhead reproduce`: per section the
    /// estimated stagger amplitude and centre with the models' CV uncertainty, per
    /// detected steady arm the probability that it is faulty and the F1/F2 decisions
    /// (see docs/recordings.md).
    Infer(infer::InferOptions),
    /// The flexible-strip pantograph: strip mass, inertia and natural frequencies.
    Pantograph {
        /// Pantograph configuration (TOML); defaults to the paper's model.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Print one JSON object instead of text: `{strip_mass_kg, strip_inertia_kgm2,
        /// strip_modes_hz, system_modes_hz}`.
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut out = output::Out::stdout();
    let result = match cli.command {
        Command::Validate { what } => validate::run(what, &mut out),
        Command::Bench { json } => validate::run_bench(json, &mut out),
        Command::Ml { what } => ml::run(what, &mut out),
        Command::Simulate(args) => data::run_simulate(args, &mut out),
        Command::Dataset { what } => data::run_dataset(what, &mut out),
        Command::Reproduce(args) => reproduce::run(args, &mut out),
        Command::Infer(args) => infer::run(args, &mut out),
        Command::Pantograph { config, json } => pantograph::run(config.as_deref(), json, &mut out),
        Command::Sawp {
            input,
            dt,
            fmin,
            fmax,
            dj,
            out,
        } => sawp::run(
            &input,
            dt,
            panhead_wavelet::ScaleBand { fmin, fmax, dj },
            &out,
        ),
    };
    let result = result.and_then(|ok| out.flush().map(|()| ok));
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        // A reader that closed the pipe (`| head`) wanted no more: not an error.
        Err(CliError::Stdout(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            output::note(format_args!("error: {e}"));
            ExitCode::from(2)
        }
    }
}
