//! The model stage of `panhead reproduce`: each speed's searches (`St_amp`, `St_ct`,
//! `M_y`, `M_SA` and the paper's eight-feature `M_SA`), trained once and read back on a
//! rerun, scored on their CV and on Scenario 3.

use std::path::Path;

use panhead_ml::{
    permutation_importance, score, AutoMlParams, CvReport, Dataset, Features, Task, TrainedModel,
};
use serde::{de::DeserializeOwned, Serialize};

use super::{
    arms, dataset_dir, read_json, speed_key, write_json, ClassifierOutcome, Profile, Progress,
    RegressionOutcome, SpeedOutcome,
};
use crate::error::StudyError;

/// A table of a dataset folder as an ml dataset: `target` learnt, `ignore` left out.
fn table(
    dir: &Path,
    file: &str,
    target: &str,
    task: Task,
    ignore: &[&str],
) -> Result<Dataset, StudyError> {
    let ignore: Vec<String> = ignore.iter().map(|s| s.to_string()).collect();
    Ok(Dataset::from_csv_ignoring(
        &dir.join(file),
        target,
        task,
        &ignore,
    )?)
}

/// The outcome of model `name` at speed `key`, read back when both its model file and its
/// outcome file exist, else made by `make` (which saves the model to the path it is
/// given) and written.
fn cached<T: Serialize + DeserializeOwned>(
    models: &Path,
    name: &str,
    key: &str,
    progress: &Progress,
    make: impl FnOnce(&Path) -> Result<T, StudyError>,
) -> Result<T, StudyError> {
    let outcome_path = models.join(format!("{name}_{key}.outcome.json"));
    let model_path = models.join(format!("{name}_{key}.model.json"));
    if model_path.exists() {
        if let Some(o) = read_json(&outcome_path)? {
            progress.stage(&format!("models: {name} at {key} km/h reused"));
            return Ok(o);
        }
    }
    let o = make(&model_path)?;
    write_json(&outcome_path, &o)?;
    Ok(o)
}

/// Trains (or reuses) the three models at `speed` and measures them.
pub(super) fn models(
    dir: &Path,
    profile: &Profile,
    speed: f64,
    progress: &Progress,
) -> Result<SpeedOutcome, StudyError> {
    let models = dir.join("models");
    std::fs::create_dir_all(&models).map_err(|source| StudyError::Io {
        path: models.clone(),
        source,
    })?;
    let key = speed_key(speed);
    let params = |budget: usize| {
        let mut p = AutoMlParams::default();
        p.folds = profile.folds;
        p.seed = profile.seed;
        p.max_models = budget;
        p
    };
    let resamples = AutoMlParams::default().bootstrap_resamples;
    let (sc1, sc2, sc3) = (
        dataset_dir(dir, "sc1", speed),
        dataset_dir(dir, "sc2", speed),
        dataset_dir(dir, "sc3", speed),
    );
    let mut regression = Vec::new();
    for (target, other) in [("st_amp", "st_ct"), ("st_ct", "st_amp")] {
        let o = cached(&models, target, &key, progress, |model_path| {
            progress.stage(&format!(
                "models: {target} at {key} km/h (Scenario 1, {} folds)",
                profile.folds
            ));
            let ignore = ["run", other];
            let data = table(&sc1, "table3.csv", target, Task::Regression, &ignore)?;
            let (cv, model) =
                panhead_ml::train(&data, &params(profile.models.regression), &|_| {})?;
            model.save(model_path)?;
            let held = table(&sc3, "table3.csv", target, Task::Regression, &ignore)?;
            Ok(RegressionOutcome {
                cv,
                sc3: score(&model, &held, resamples, profile.seed)?,
                importance: permutation_importance(
                    &model,
                    &held,
                    profile.importance_repeats,
                    profile.seed,
                )?,
            })
        })?;
        regression.push(o);
    }
    let arm_lateral = cached(&models, "my", &key, progress, |model_path| {
        progress.stage(&format!(
            "models: my at {key} km/h (arms of Scenarios 1 and 2, {} folds)",
            profile.folds
        ));
        arms::train(
            &[&sc1, &sc2],
            &sc3,
            profile.setup.line.catenary.geometry.span_length,
            &params(profile.models.arm_lateral),
            resamples,
            model_path,
        )
    })?;
    // `M_SA` reads `M_y`'s deviation: out of fold on Scenario 2, the saved model's on
    // Scenario 3.
    let sc2_my = arm_lateral.sc2_oof();
    let mut sa = Vec::new();
    for (name, ignore, my) in [
        (
            "sa",
            &["run", "x_m"][..],
            Some((sc2_my, arm_lateral.sc3_predictions.as_slice())),
        ),
        (
            "sa_paper8",
            &[
                "run",
                "x_m",
                "nominal_y_m",
                "leading_rt_dev_m",
                "trailing_rt_dev_m",
            ],
            None,
        ),
    ] {
        sa.push(cached(&models, name, &key, progress, |model_path| {
            progress.stage(&format!(
                "models: {name} at {key} km/h (Scenario 2, {} folds)",
                profile.folds
            ));
            let mut data = table(&sc2, "table4.csv", "faulty", Task::Classification, ignore)?;
            if let Some((train, _)) = my {
                data.x = with_deviation(&data.x, train, &sc2)?;
            }
            let (cv, model) =
                panhead_ml::train(&data, &params(profile.models.classification), &|_| {})?;
            model.save(model_path)?;
            classifier(&model, cv, &sc3, profile, resamples, my.map(|m| m.1))
        })?);
    }
    let ceiling = arms::ceiling(
        &sc2,
        profile.setup.line.catenary.geometry.span_length,
        sc2_my,
        profile.seed,
    )?;
    let mut regression = regression.into_iter();
    let mut sa = sa.into_iter();
    Ok(SpeedOutcome {
        speed_kmh: speed,
        st_amp: regression.next().expect("st_amp"),
        st_ct: regression.next().expect("st_ct"),
        sa: sa.next().expect("sa"),
        sa_paper8: sa.next().expect("sa_paper8"),
        arm_lateral,
        ceiling,
    })
}

/// `x` with `M_y`'s columns ([`arms::DEVIATION_FEATURES`]) appended from its deviations
/// `values`: one per row of dataset folder `dir`'s Table 4 (the same runs in the same
/// order), or an error naming the folder.
fn with_deviation(x: &Features, values: &[f64], dir: &Path) -> Result<Features, StudyError> {
    if values.len() != x.rows() {
        return Err(StudyError::Usage(format!(
            "{}: {} Table 4 rows but {} of `M_y` ({}); delete the folder's models to retrain",
            dir.display(),
            x.rows(),
            values.len(),
            arms::DEVIATION_FEATURE
        )));
    }
    let mut names = x.names.clone();
    names.extend(arms::DEVIATION_FEATURES.map(String::from));
    let width = arms::DEVIATION_FEATURES.len();
    let mut v = Vec::with_capacity(x.values.len() + width * values.len());
    for (i, &d) in values.iter().enumerate() {
        v.extend_from_slice(x.row(i));
        v.extend(arms::deviation_columns(d));
    }
    Ok(Features::new(names, v)?)
}

/// Scores the classifier on Scenario 3 at the CV thresholds.
fn classifier(
    model: &TrainedModel,
    cv: CvReport,
    sc3: &Path,
    profile: &Profile,
    resamples: usize,
    my: Option<&[f64]>,
) -> Result<ClassifierOutcome, StudyError> {
    let c = cv.classification.as_ref().expect("a classification report");
    let (t1, t2) = (c.f1.threshold, c.f2.threshold);
    // Scenario 3's rows as they are, whatever classes they hold.
    let path = sc3.join("table4.csv");
    let table_features: Vec<String> = model
        .features
        .iter()
        .filter(|f| !arms::DEVIATION_FEATURES.contains(&f.as_str()))
        .cloned()
        .collect();
    let (mut x, labels) = panhead_ml::Features::from_csv_labelled(
        &path,
        &table_features,
        "faulty",
        Task::Classification,
    )?;
    // Appended last, as in training: the model's own column order.
    if let Some(my) = my {
        x = with_deviation(&x, my, sc3)?;
    }
    let p = model.predict(&x)?;
    let f1 = (t1, panhead_ml::BinaryCurve::confusion(&labels, &p, t1));
    let f2 = (t2, panhead_ml::BinaryCurve::confusion(&labels, &p, t2));
    let (scored, note, importance) = match Dataset::new(x, labels, "faulty", Task::Classification) {
        Ok(held) => (
            Some(score(model, &held, resamples, profile.seed)?),
            None,
            permutation_importance(model, &held, profile.importance_repeats, profile.seed)?,
        ),
        Err(e) => (
            None,
            Some(format!("Scenario 3 not scored: {e}")),
            Vec::new(),
        ),
    };
    Ok(ClassifierOutcome {
        cv,
        sc3: scored,
        sc3_note: note,
        f1,
        f2,
        importance,
    })
}
