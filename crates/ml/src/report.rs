//! The reports as `panhead ml` prints them: a table for people ([`std::fmt::Display`]) and
//! one JSON object for scripts (`to_json`, whose keys are `--json`'s contract).

use std::fmt;

use serde_json::{json, Value};

use crate::automl::{ClassificationMetrics, CvReport, RegressionMetrics};
use crate::data::Task;
use crate::predictor::TrainedModel;
use crate::score::ScoreReport;

impl CvReport {
    /// `{task, metric, folds, fold_assignment, seed, rows, leader, leaderboard: [{model,
    /// metric, seconds}], failed}` plus `rmse, rmse_ci95` (regression) or the
    /// classification keys of [`ScoreReport::to_json`].
    pub fn to_json(&self) -> Value {
        let board: Vec<Value> = self
            .leaderboard
            .iter()
            .map(|e| json!({"model": e.model, "metric": e.metric, "seconds": e.seconds}))
            .collect();
        let mut obj = json!({
            "task": self.task,
            "metric": self.metric,
            "folds": self.folds,
            "fold_assignment": self.fold_assignment,
            "seed": self.seed,
            "rows": self.rows,
            "leader": self.leader,
            "leaderboard": board,
            "failed": self.failed,
        });
        if let Some(m) = &self.regression {
            obj["rmse"] = json!(m.rmse);
            obj["rmse_ci95"] = json!(m.rmse_ci95);
        }
        if let Some(m) = &self.classification {
            classification_json(&mut obj, m);
        }
        obj
    }
}

/// The leaderboard with each model's settings, the failures, the leader and its metrics.
impl fmt::Display for CvReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} rows, {} folds ({:?}), seed {}; ranked by CV {}",
            self.rows, self.folds, self.fold_assignment, self.seed, self.metric
        )?;
        writeln!(
            f,
            "{:<28} {:>10} {:>9}  settings",
            "model", self.metric, "seconds"
        )?;
        for e in &self.leaderboard {
            let settings = match (&e.params, &e.weights) {
                (Some(p), _) => serde_json::to_string(p).map_err(|_| fmt::Error)?,
                (None, Some(w)) => w
                    .iter()
                    .filter(|(_, v)| *v > 0.0)
                    .map(|(m, v)| format!("{m}:{v:.3}"))
                    .collect::<Vec<_>>()
                    .join(" "),
                (None, None) => String::new(),
            };
            writeln!(
                f,
                "{:<28} {:>10.5} {:>9.2}  {settings}",
                e.model, e.metric, e.seconds
            )?;
        }
        for (m, why) in &self.failed {
            writeln!(f, "failed: {m}: {why}")?;
        }
        write!(f, "leader: {}", self.leader)?;
        if let Some(m) = &self.regression {
            f.write_str("\n")?;
            write_regression(f, "CV ", m)?;
        }
        if let Some(m) = &self.classification {
            f.write_str("\n")?;
            write_classification(f, "CV ", m)?;
        }
        Ok(())
    }
}

impl ScoreReport {
    /// `{task, target, rows, rmse, rmse_ci95}` (regression) or `{task, target, rows,
    /// aucpr, aucpr_ci95, baseline, average_precision, auc, f1, f2, f1_threshold,
    /// f2_threshold, confusion_f1, confusion_f2, threshold, confusion}` (classification;
    /// `threshold` and `confusion` are the model's own; confusions as `{tn, fp, fn, tp}`).
    pub fn to_json(&self) -> Value {
        let mut obj = json!({"task": self.task, "target": self.target, "rows": self.rows});
        if let Some(m) = &self.regression {
            obj["rmse"] = json!(m.rmse);
            obj["rmse_ci95"] = json!(m.rmse_ci95);
        }
        if let Some(m) = &self.classification {
            classification_json(&mut obj, m);
        }
        if let Some((t, c)) = &self.at_model_threshold {
            obj["threshold"] = json!(t);
            obj["confusion"] = json!(c);
        }
        obj
    }
}

/// A [`ScoreReport`] as `panhead ml score` prints it, naming the model scored.
pub struct ScoreTable<'a> {
    /// The report.
    pub report: &'a ScoreReport,
    /// The model's name (its leader).
    pub model: &'a str,
}

impl fmt::Display for ScoreTable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = self.report;
        write!(
            f,
            "{} rows scored with {} (target {})",
            s.rows, self.model, s.target
        )?;
        if let Some(m) = &s.regression {
            f.write_str("\n")?;
            write_regression(f, "", m)?;
        }
        if let Some(m) = &s.classification {
            f.write_str("\n")?;
            write_classification(f, "", m)?;
        }
        if let Some((t, c)) = &s.at_model_threshold {
            write!(
                f,
                "\nat the model's threshold {t:.4}: TN {} FP {} FN {} TP {}",
                c.tn, c.fp, c.fn_, c.tp
            )?;
        }
        Ok(())
    }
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

/// AUC-PR with its CI95, the baseline and ROC AUC, then the F1- and F2-optimal
/// thresholds with their confusion matrices; no newline after the last line.
fn write_regression(
    f: &mut fmt::Formatter<'_>,
    prefix: &str,
    m: &RegressionMetrics,
) -> fmt::Result {
    write!(
        f,
        "{prefix}RMSE {:.5}, CI95 [{:.5}, {:.5}]",
        m.rmse, m.rmse_ci95[0], m.rmse_ci95[1]
    )
}

fn write_classification(
    f: &mut fmt::Formatter<'_>,
    prefix: &str,
    m: &ClassificationMetrics,
) -> fmt::Result {
    write!(
        f,
        "{prefix}AUC-PR {:.5}, CI95 [{:.5}, {:.5}], baseline {:.4}, average precision {:.5}, ROC AUC {:.5}",
        m.aucpr, m.aucpr_ci95[0], m.aucpr_ci95[1], m.baseline, m.average_precision, m.auc
    )?;
    for (name, t) in [("F1", &m.f1), ("F2", &m.f2)] {
        let c = t.confusion;
        write!(
            f,
            "\nmax {name} {:.4} at threshold {:.4}: TN {} FP {} FN {} TP {}",
            t.score, t.threshold, c.tn, c.fp, c.fn_, c.tp
        )?;
    }
    Ok(())
}

/// The CSV `panhead ml predict` writes for `predictions` of `model`: `probability,label`
/// (a classifier with its threshold) or `prediction`, one row per prediction.
pub fn predictions_csv(model: &TrainedModel, predictions: &[f64]) -> String {
    let mut text = String::new();
    match (model.task, model.threshold) {
        (Task::Classification, Some(t)) => {
            text.push_str("probability,label\n");
            for v in predictions {
                text.push_str(&format!("{v},{}\n", u8::from(*v >= t)));
            }
        }
        _ => {
            text.push_str("prediction\n");
            for v in predictions {
                text.push_str(&format!("{v}\n"));
            }
        }
    }
    text
}
