//! The models a reproduce folder saved for one speed, loaded and checked, and the rows
//! of a recording put to them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use panhead_ml::{Features, Task, TrainedModel};

use crate::error::{read_text, StudyError};
use crate::reproduce::arms::ArmOutcome;
use crate::reproduce::profile::Profile;
use crate::reproduce::{ClassifierOutcome, RegressionOutcome};

/// The models of one trained speed with what their CVs measured.
pub(super) struct SpeedModels {
    pub(super) st_amp: (TrainedModel, f64),
    pub(super) st_ct: (TrainedModel, f64),
    pub(super) sa: TrainedModel,
    pub(super) f1: f64,
    pub(super) f2: f64,
    /// `M_y` with its interval's half-width (m), when the folder has it.
    pub(super) my: Option<(TrainedModel, f64)>,
}

pub(super) fn input(path: &Path, message: impl Into<String>) -> StudyError {
    StudyError::Input {
        path: path.to_path_buf(),
        line: 0,
        message: message.into(),
    }
}

pub(super) fn read_json<T: serde::de::DeserializeOwned>(
    path: &Path,
    what: &str,
) -> Result<T, StudyError> {
    let text = read_text(path)?;
    serde_json::from_str(&text).map_err(|e| input(path, format!("not {what}: {e}")))
}

pub(super) fn load_speed(models: &Path, speed: f64) -> Result<SpeedModels, StudyError> {
    let key = format!("{speed}");
    let model = |name: &str| -> Result<TrainedModel, StudyError> {
        let path = models.join(format!("{name}_{key}.model.json"));
        // The file's name says what it must predict; the model says what it does.
        let (target, task) = match name {
            "sa" => ("faulty", Task::Classification),
            "my" => ("deviation_m", Task::Regression),
            _ => (name, Task::Regression),
        };
        if !path.exists() {
            return Err(input(
                &path,
                format!(
                    "missing: the models at {key} km/h are not all there (rerun panhead reproduce)"
                ),
            ));
        }
        let m = TrainedModel::load(&path)?;
        if m.target != target || m.task != task {
            return Err(input(
                &path,
                format!(
                    "holds a {:?} model of target {:?}, where {name} must be a {task:?} model of {target:?}",
                    m.task, m.target
                ),
            ));
        }
        Ok(m)
    };
    let outcome = |name: &str| models.join(format!("{name}_{key}.outcome.json"));
    let rmse = |name: &str| -> Result<f64, StudyError> {
        let o: RegressionOutcome = read_json(&outcome(name), "a reproduce regression outcome")?;
        o.cv.regression
            .map(|m| m.rmse)
            .ok_or_else(|| input(&outcome(name), "its CV holds no regression metrics"))
    };
    let sa: ClassifierOutcome = read_json(&outcome("sa"), "a reproduce classifier outcome")?;
    // `M_y` came later: a folder without it still diagnoses, without the deviations.
    let my = if models.join(format!("my_{key}.model.json")).exists() {
        let o: ArmOutcome = read_json(&outcome("my"), "a reproduce M_y outcome")?;
        Some((model("my")?, o.interval_half_width_m))
    } else {
        None
    };
    Ok(SpeedModels {
        my,
        st_amp: (model("st_amp")?, rmse("st_amp")?),
        st_ct: (model("st_ct")?, rmse("st_ct")?),
        sa: model("sa")?,
        f1: sa.f1.0,
        f2: sa.f2.0,
    })
}

/// Rows of named values as the model's features, in its order.
pub(super) fn features_for(
    model: &TrainedModel,
    names: &[String],
    rows: &[Vec<f64>],
    path: &Path,
) -> Result<Features, StudyError> {
    let index: BTreeMap<&str, usize> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    let cols = model
        .features
        .iter()
        .map(|f| {
            index.get(f.as_str()).copied().ok_or_else(|| {
                input(
                    path,
                    format!(
                        "model {} needs feature {f:?}, which recordings do not give (they give {})",
                        model.target,
                        names.join(", ")
                    ),
                )
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let values = rows
        .iter()
        .flat_map(|r| cols.iter().map(move |&c| r[c]))
        .collect();
    Ok(Features::new(model.features.clone(), values)?)
}

pub(super) fn predict_one(
    model: &TrainedModel,
    names: &[String],
    row: &[f64],
    path: &Path,
) -> Result<f64, StudyError> {
    let x = features_for(model, names, &[row.to_vec()], path)?;
    Ok(model.predict(&x)?[0])
}

/// The models folder: `DIR/models` of a reproduce folder.
pub(super) fn models_dir(dir: &Path) -> Result<(Profile, PathBuf), StudyError> {
    let profile_path = dir.join("profile.json");
    if !profile_path.exists() {
        return Err(input(
            dir,
            "no profile.json: --models must be a folder made by panhead reproduce",
        ));
    }
    let profile = Profile::from_json(&read_text(&profile_path)?)
        .map_err(|e| input(&profile_path, format!("not a reproduce profile: {e}")))?;
    Ok((profile, dir.join("models")))
}
