//! `panhead ml cv | train | predict | score`.

use crate::error::CliError;
use crate::output::Out;
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use panhead_ml::{
    AutoMlParams, ClassificationMetrics, CvReport, Dataset, Features, FoldAssignment, Progress,
    Task, TrainedModel,
};
use serde_json::{json, Value};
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
            print_report(&report, args.json, out)?;
        }
        MlCommand::Train { search, save } => {
            // The destination is checked before the search, not after it.
            crate::output::check_output("--save", &save, &[("--data", search.data.as_path())])?;
            let (data, params) = load(&search)?;
            let (report, model) = with_progress(|p| panhead_ml::train(&data, &params, p))?;
            model.save(&save)?;
            print_report(&report, search.json, out)?;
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
    let s = panhead_ml::score(
        &model,
        &data,
        AutoMlParams::default().bootstrap_resamples,
        seed,
    )?;
    if as_json {
        let mut obj = json!({"task": s.task, "target": s.target, "rows": s.rows});
        if let Some(m) = &s.regression {
            obj["rmse"] = json!(m.rmse);
            obj["rmse_ci95"] = json!(m.rmse_ci95);
        }
        if let Some(m) = &s.classification {
            classification_json(&mut obj, m);
        }
        if let Some((t, c)) = &s.at_model_threshold {
            obj["threshold"] = json!(t);
            obj["confusion"] = json!(c);
        }
        return out.json(&obj);
    }
    out.line(format_args!(
        "{} rows scored with {} (target {})",
        s.rows, model.leader, s.target
    ))?;
    if let Some(m) = &s.regression {
        out.line(format_args!(
            "RMSE {:.5}, CI95 [{:.5}, {:.5}]",
            m.rmse, m.rmse_ci95[0], m.rmse_ci95[1]
        ))?;
    }
    if let Some(m) = &s.classification {
        print_classification("", m, out)?;
    }
    if let Some((t, c)) = &s.at_model_threshold {
        out.line(format_args!(
            "at the model's threshold {t:.4}: TN {} FP {} FN {} TP {}",
            c.tn, c.fp, c.fn_, c.tp
        ))?;
    }
    Ok(())
}

fn classification_json(obj: &mut Value, m: &ClassificationMetrics) {
    obj["aucpr"] = json!(m.aucpr);
    obj["aucpr_ci95"] = json!(m.aucpr_ci95);
    obj["baseline"] = json!(m.baseline);
    obj["average_precision"] = json!(m.average_precision);
    obj["auc"] = json!(m.auc);
    obj["f1"] = json!(m.f1.score);
    obj["f2"] = json!(m.f2.score);
    obj["f1_threshold"] = json!(m.f1.threshold);
    obj["f2_threshold"] = json!(m.f2.threshold);
    obj["confusion_f1"] = json!(m.f1.confusion);
    obj["confusion_f2"] = json!(m.f2.confusion);
}

fn print_classification(
    prefix: &str,
    m: &ClassificationMetrics,
    out: &mut Out,
) -> Result<(), CliError> {
    out.line(format_args!(
        "{prefix}AUC-PR {:.5}, CI95 [{:.5}, {:.5}], baseline {:.4}, average precision {:.5}, ROC AUC {:.5}",
        m.aucpr, m.aucpr_ci95[0], m.aucpr_ci95[1], m.baseline, m.average_precision, m.auc
    ))?;
    for (name, t) in [("F1", &m.f1), ("F2", &m.f2)] {
        let c = t.confusion;
        out.line(format_args!(
            "max {name} {:.4} at threshold {:.4}: TN {} FP {} FN {} TP {}",
            t.score, t.threshold, c.tn, c.fp, c.fn_, c.tp
        ))?;
    }
    Ok(())
}

fn print_report(r: &CvReport, as_json: bool, out: &mut Out) -> Result<(), CliError> {
    if as_json {
        let board: Vec<Value> = r
            .leaderboard
            .iter()
            .map(|e| json!({"model": e.model, "metric": e.metric, "seconds": e.seconds}))
            .collect();
        let mut obj = json!({
            "task": r.task,
            "metric": r.metric,
            "folds": r.folds,
            "fold_assignment": r.fold_assignment,
            "seed": r.seed,
            "rows": r.rows,
            "leader": r.leader,
            "leaderboard": board,
            "failed": r.failed,
        });
        if let Some(m) = &r.regression {
            obj["rmse"] = json!(m.rmse);
            obj["rmse_ci95"] = json!(m.rmse_ci95);
        }
        if let Some(m) = &r.classification {
            classification_json(&mut obj, m);
        }
        out.json(&obj)?;
        return Ok(());
    }
    out.line(format_args!(
        "{} rows, {} folds ({:?}), seed {}; ranked by CV {}",
        r.rows, r.folds, r.fold_assignment, r.seed, r.metric
    ))?;
    out.line(format_args!(
        "{:<28} {:>10} {:>9}  settings",
        "model", r.metric, "seconds"
    ))?;
    for e in &r.leaderboard {
        let settings = match (&e.params, &e.weights) {
            (Some(p), _) => serde_json::to_string(p)?,
            (None, Some(w)) => w
                .iter()
                .filter(|(_, v)| *v > 0.0)
                .map(|(m, v)| format!("{m}:{v:.3}"))
                .collect::<Vec<_>>()
                .join(" "),
            (None, None) => String::new(),
        };
        out.line(format_args!(
            "{:<28} {:>10.5} {:>9.2}  {settings}",
            e.model, e.metric, e.seconds
        ))?;
    }
    for (m, why) in &r.failed {
        out.line(format_args!("failed: {m}: {why}"))?;
    }
    out.line(format_args!("leader: {}", r.leader))?;
    if let Some(m) = &r.regression {
        out.line(format_args!(
            "CV RMSE {:.5}, CI95 [{:.5}, {:.5}]",
            m.rmse, m.rmse_ci95[0], m.rmse_ci95[1]
        ))?;
    }
    if let Some(m) = &r.classification {
        print_classification("CV ", m, out)?;
    }
    Ok(())
}

fn predict(model: &Path, data: &Path, out: &Path) -> Result<(), CliError> {
    crate::output::check_output("--out", out, &[("--model", model), ("--data", data)])?;
    let model = TrainedModel::load(model)?;
    let x = Features::from_csv_columns(data, &model.features)?;
    let p = model.predict(&x)?;
    let mut text = String::new();
    match (model.task, model.threshold) {
        (Task::Classification, Some(t)) => {
            text.push_str("probability,label\n");
            for v in &p {
                text.push_str(&format!("{v},{}\n", u8::from(*v >= t)));
            }
        }
        _ => {
            text.push_str("prediction\n");
            for v in &p {
                text.push_str(&format!("{v}\n"));
            }
        }
    }
    crate::output::write_file(out, text.as_bytes())
}
