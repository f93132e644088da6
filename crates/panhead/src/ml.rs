//! `panhead ml cv | train | predict | score`.

use crate::error::CliError;
use crate::output::Out;
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use panhead_ml::{
    predictions_csv, AutoMlParams, Dataset, Features, FoldAssignment, Progress, ScoreTable, Task,
    TrainedModel,
};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The `ml` subcommands.
#[derive(Debug, Subcommand)]
pub enum MlCommand {
    /// Cross-validate every candidate and print the leaderboard and the leader's CV metrics.
    Cv(SearchArgs),
    /// Cross-validate, refit the leader on all rows and save it.
    Train {
        #[command(flatten)]
        search: SearchArgs,
        /// File to save the trained model to (JSON).
        #[arg(long)]
        save: PathBuf,
    },
    /// Score a saved model on labelled held-out rows: the metrics `ml cv` gives (RMSE with
    /// CI95; or AUC-PR with CI95, baseline, F1/F2-optimal thresholds) and, for a
    /// classifier, the confusion matrix at the model's own threshold.
    Score {
        /// A model saved by `panhead ml train`.
        #[arg(long)]
        model: PathBuf,
        /// CSV holding the model's feature columns (by name, any order; other columns are
        /// left out) and its target column.
        #[arg(long)]
        data: PathBuf,
        /// Seed of the bootstrap CIs.
        #[arg(long, default_value_t = 42)]
        seed: u64,
        /// Print one JSON object: `{task, target, rows, rmse, rmse_ci95}` (regression) or
        /// `{task, target, rows, aucpr, aucpr_ci95, baseline, average_precision, auc, f1,
        /// f2, f1_threshold, f2_threshold, confusion_f1, confusion_f2, threshold,
        /// confusion}` (classification; `threshold` and `confusion` are the model's own).
        #[arg(long)]
        json: bool,
    },
    /// Predict with a saved model; writes one row per input row.
    Predict {
        /// A model saved by `panhead ml train`.
        #[arg(long)]
        model: PathBuf,
        /// CSV holding the model's feature columns (by name, any order; other columns are
        /// left out).
        #[arg(long)]
        data: PathBuf,
        /// Output CSV: `prediction` (regression) or `probability,label` (classification).
        #[arg(long)]
        out: PathBuf,
    },
}

/// Settings shared by `cv` and `train`.
#[derive(Debug, Args)]
pub struct SearchArgs {
    /// Training table (CSV with a header).
    #[arg(long)]
    data: PathBuf,
    /// Target column.
    #[arg(long)]
    target: String,
    /// Columns that are not features, comma separated (e.g. `run,st_ct` for a dataset's
    /// table3.csv when learning `st_amp`).
    #[arg(long, value_delimiter = ',')]
    ignore: Vec<String>,
    /// `regression` or `classification` (target 0/1 or healthy/faulty).
    #[arg(long)]
    task: Task,
    /// Number of folds.
    #[arg(long, default_value_t = 10)]
    folds: usize,
    /// Seed of every random draw.
    #[arg(long, default_value_t = 42)]
    seed: u64,
    /// Number of base models (presets first, then random search).
    #[arg(long, default_value_t = 20)]
    max_models: usize,
    /// `modulo`, `random`, `stratified` or `contiguous` (blocks in row order,
    /// scikit-learn's unshuffled `KFold`); default modulo (regression), stratified
    /// (classification).
    #[arg(long)]
    fold_assignment: Option<FoldAssignment>,
    /// Print one JSON object instead of the table: `{task, metric, folds, fold_assignment,
    /// seed, rows, leader, leaderboard: [{model, metric, seconds}], failed}` plus `rmse,
    /// rmse_ci95` (regression) or `aucpr, aucpr_ci95, baseline, average_precision, auc, f1,
    /// f2, f1_threshold, f2_threshold, confusion_f1, confusion_f2` (classification;
    /// confusions as `{tn, fp, fn, tp}`).
    #[arg(long)]
    json: bool,
}

/// Runs an `ml` subcommand.
pub fn run(cmd: MlCommand, out: &mut Out) -> Result<bool, CliError> {
    match cmd {
        MlCommand::Cv(args) => {
            let (data, params) = load(&args)?;
            let report = with_progress(|p| panhead_ml::cross_validate(&data, &params, p))?;
            out.report(args.json, &report.to_json(), &report)?;
        }
        MlCommand::Train { search, save } => {
            // The destination is checked before the search, not after it.
            crate::output::check_output("--save", &save, &[("--data", search.data.as_path())])?;
            let (data, params) = load(&search)?;
            let (report, model) = with_progress(|p| panhead_ml::train(&data, &params, p))?;
            model.save(&save)?;
            out.report(search.json, &report.to_json(), &report)?;
            if !search.json {
                out.line(format_args!("saved {} to {}", model.leader, save.display()))?;
            }
        }
        MlCommand::Score {
            model,
            data,
            seed,
            json,
        } => score(&model, &data, seed, json, out)?,
        MlCommand::Predict {
            model,
            data,
            out: path,
        } => predict(&model, &data, &path)?,
    }
    Ok(true)
}

fn load(args: &SearchArgs) -> Result<(Dataset, AutoMlParams), CliError> {
    let data = Dataset::from_csv_ignoring(&args.data, &args.target, args.task, &args.ignore)?;
    let mut params = AutoMlParams::default();
    params.folds = args.folds;
    params.fold_assignment = args.fold_assignment;
    params.seed = args.seed;
    params.max_models = args.max_models;
    Ok((data, params))
}

/// Runs `f` with a progress bar on stderr (hidden when stderr is not a terminal).
fn with_progress<T>(
    f: impl FnOnce(&(dyn Fn(Progress<'_>) + Sync)) -> panhead_ml::Result<T>,
) -> Result<T, CliError> {
    let bar = Mutex::new(None::<ProgressBar>);
    let report = |p: Progress<'_>| {
        let mut guard = bar.lock().unwrap_or_else(|e| e.into_inner());
        let b = guard.get_or_insert_with(|| {
            let b = ProgressBar::new(p.total as u64);
            b.set_style(
                ProgressStyle::with_template("{elapsed:>4} [{bar:30}] {pos}/{len} fits  {msg}")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            b
        });
        b.set_position(p.done as u64);
        b.set_message(p.model.to_string());
    };
    let out = f(&report);
    if let Some(b) = bar.into_inner().unwrap_or_else(|e| e.into_inner()) {
        b.finish_and_clear();
    }
    Ok(out?)
}

fn score(
    model: &Path,
    data: &Path,
    seed: u64,
    as_json: bool,
    out: &mut Out,
) -> Result<(), CliError> {
    let model = TrainedModel::load(model)?;
    let data = Dataset::from_csv_columns(data, &model.features, &model.target, model.task)?;
    let resamples = AutoMlParams::default().bootstrap_resamples;
    let report = panhead_ml::score(&model, &data, resamples, seed)?;
    let table = ScoreTable {
        report: &report,
        model: &model.leader,
    };
    out.report(as_json, &report.to_json(), &table)
}

fn predict(model: &Path, data: &Path, out: &Path) -> Result<(), CliError> {
    crate::output::check_output("--out", out, &[("--model", model), ("--data", data)])?;
    let model = TrainedModel::load(model)?;
    let x = Features::from_csv_columns(data, &model.features)?;
    let p = model.predict(&x)?;
    crate::output::write_file(out, predictions_csv(&model, &p).as_bytes())
}
