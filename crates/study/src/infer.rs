//! `panhead infer`: the models saved by `panhead reproduce` applied to a recording.
//!
//! The recording is cut into sections as long as the simulations' evaluated section and
//! processed as they were (SAWP in time, windows in distance). Each section takes the
//! models of the trained speed nearest its mean speed (no blending: a model's features,
//! SAWP above all, are only valid at the speed it was trained at). `M_St_amp` and
//! `M_St_ct` estimate the stagger, with their CV RMSE as uncertainty; the detected steady
//! arms' Table 4 rows, built with those estimates, go to `M_SA`, whose probability is
//! compared with the F1 and F2 thresholds of its Scenario 2 CV. Each strip's mass comes
//! from its first bending mode over the whole recording (`strip_mass`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use panhead_datasets::diagnosis::{recording_sections, RecordingSection, SectionLayout};
use panhead_datasets::table::{Column, Table};
use panhead_datasets::{
    estimate_strip_mass, table3_names, table4_feature_names, DatasetError, Recording,
    RecordingColumns, StripMassEstimate,
};
use panhead_features::Extremum;
use panhead_ml::{Features, Task, TrainedModel};
use panhead_pantograph::FlexiblePantograph;
use serde::Serialize;

use crate::error::{read_text, StudyError};
use crate::output::{write_file, Out};
use crate::reproduce::arms::{self, ArmOutcome};
use crate::reproduce::profile::Profile;
use crate::reproduce::{ClassifierOutcome, RegressionOutcome};

/// Format tag of the JSON output.
pub const FORMAT: &str = "panhead-infer/1";

/// Options of `panhead infer` (its flags with the `cli` feature).
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct InferOptions {
    /// A folder made by `panhead reproduce` (its `profile.json` and `models/`).
    #[cfg_attr(feature = "cli", arg(long))]
    pub models: PathBuf,
    /// The recording: CSV (header row), Parquet, or a 2-D `.npy` with a `FILE.json`
    /// sidecar naming its columns. Columns `t_s`, `x_m` or `speed_kmh`,
    /// `acc_leading_right`, `acc_leading_left`, `acc_trailing_right`,
    /// `acc_trailing_left` (see docs/recordings.md).
    #[cfg_attr(feature = "cli", arg(long))]
    pub recording: PathBuf,
    /// Support positions along the line (m), one per line, when the line's survey is
    /// known: sections then start half a span past a support and each arm is named by
    /// its nearest support. Replaces the sidecar's `supports_m`.
    #[cfg_attr(feature = "cli", arg(long))]
    pub supports: Option<PathBuf>,
    /// A column's name in the file, as `KEY=NAME` (e.g. `t_s=time`); repeatable.
    #[cfg_attr(feature = "cli", arg(long = "column", value_name = "KEY=NAME"))]
    pub columns: Vec<String>,
    /// Print JSON: `{format, recording, samples, sampling_hz, models, sections: [{from_m,
    /// to_m, mean_speed_kmh, model_speed_kmh, st_amp_m, st_amp_cv_rmse_m, st_amp_ci95_m,
    /// st_ct_m, st_ct_cv_rmse_m, st_ct_ci95_m, arms}], arms: [{section, x_m, kind,
    /// support_m, p_faulty, f1_threshold, f2_threshold, faulty_f1, faulty_f2}]}`.
    #[cfg_attr(feature = "cli", arg(long))]
    pub json: bool,
    /// Also write the result: JSON when FILE ends in `.json`, else CSV, the sections to
    /// FILE and the arms beside it (`diag.csv` → `diag.arms.csv`).
    #[cfg_attr(feature = "cli", arg(long))]
    pub out: Option<PathBuf>,
}

/// One section's estimates.
#[derive(Debug, Clone, Serialize)]
pub struct SectionEstimate {
    /// Start (m).
    pub from_m: f64,
    /// End (m).
    pub to_m: f64,
    /// Mean speed over it (km/h).
    pub mean_speed_kmh: f64,
    /// Speed of the models used (km/h).
    pub model_speed_kmh: f64,
    /// Estimated stagger amplitude (m).
    pub st_amp_m: f64,
    /// `M_St_amp`'s CV RMSE (m).
    pub st_amp_cv_rmse_m: f64,
    /// Estimate ± 1.96 RMSE (m).
    pub st_amp_ci95_m: [f64; 2],
    /// Estimated stagger centre (m).
    pub st_ct_m: f64,
    /// `M_St_ct`'s CV RMSE (m).
    pub st_ct_cv_rmse_m: f64,
    /// Estimate ± 1.96 RMSE (m).
    pub st_ct_ci95_m: [f64; 2],
    /// Steady arms detected in it.
    pub arms: usize,
}

/// One detected steady arm's diagnosis.
#[derive(Debug, Clone, Serialize)]
pub struct ArmEstimate {
    /// Index of its section.
    pub section: usize,
    /// Position (m).
    pub x_m: f64,
    /// A peak or a notch of `Rt_stag`.
    pub kind: Extremum,
    /// Nearest surveyed support (m), when the supports are known.
    pub support_m: Option<f64>,
    /// `M_SA`'s probability that the arm is faulty.
    pub p_faulty: f64,
    /// The F1-optimal threshold of the Scenario 2 CV.
    pub f1_threshold: f64,
    /// The F2-optimal threshold.
    pub f2_threshold: f64,
    /// `p_faulty ≥ f1_threshold`.
    pub faulty_f1: bool,
    /// `p_faulty ≥ f2_threshold`.
    pub faulty_f2: bool,
    /// Its nominal lateral position (m) under the section's estimated stagger.
    pub nominal_y_m: f64,
    /// `M_y`'s deviation from nominal (m); `None` for models made before `M_y`.
    pub deviation_m: Option<f64>,
    /// The estimated lateral position (m): nominal plus deviation.
    pub lateral_m: Option<f64>,
    /// `M_y`'s 90 % interval of the deviation (m).
    pub deviation_interval_m: Option<[f64; 2]>,
}

/// The whole diagnosis.
#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    /// [`FORMAT`].
    pub format: &'static str,
    /// The recording.
    pub recording: PathBuf,
    /// Its samples.
    pub samples: usize,
    /// Its sampling rate (Hz).
    pub sampling_hz: f64,
    /// The models' folder.
    pub models: PathBuf,
    /// Per section.
    pub sections: Vec<SectionEstimate>,
    /// Per detected steady arm.
    pub arms: Vec<ArmEstimate>,
    /// Each strip's mass from its first bending mode over the whole recording
    /// (`panhead_datasets::strip_mass`); `null` when the recording cannot give it, with
    /// the reason in `strip_mass_error`.
    pub strip_mass: Option<StripMassEstimate>,
    /// Why `strip_mass` is `null`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub strip_mass_error: Option<String>,
}

/// The models of one trained speed with what their CVs measured.
struct SpeedModels {
    st_amp: (TrainedModel, f64),
    st_ct: (TrainedModel, f64),
    sa: TrainedModel,
    f1: f64,
    f2: f64,
    /// `M_y` with its interval's half-width (m), when the folder has it.
    my: Option<(TrainedModel, f64)>,
}

fn input(path: &Path, message: impl Into<String>) -> StudyError {
    StudyError::Input {
        path: path.to_path_buf(),
        line: 0,
        message: message.into(),
    }
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path, what: &str) -> Result<T, StudyError> {
    let text = read_text(path)?;
    serde_json::from_str(&text).map_err(|e| input(path, format!("not {what}: {e}")))
}

fn load_speed(models: &Path, speed: f64) -> Result<SpeedModels, StudyError> {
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
fn features_for(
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

fn predict_one(
    model: &TrainedModel,
    names: &[String],
    row: &[f64],
    path: &Path,
) -> Result<f64, StudyError> {
    let x = features_for(model, names, &[row.to_vec()], path)?;
    Ok(model.predict(&x)?[0])
}

/// The models folder: `DIR/models` of a reproduce folder.
fn models_dir(dir: &Path) -> Result<(Profile, PathBuf), StudyError> {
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

/// Diagnoses a recording with the models of a reproduce folder.
pub fn diagnose(
    models: &Path,
    recording: &Path,
    columns: &RecordingColumns,
    supports: Option<Vec<f64>>,
) -> Result<Diagnosis, StudyError> {
    let (profile, dir) = models_dir(models)?;
    let setup = &profile.setup;
    let rec = Recording::read(recording, columns, supports)?;
    rec.check_rate(recording, setup.processing.band.fmax)?;
    let sections = recording_sections(&rec, setup, &SectionLayout::of(&setup.line))?;
    let mut loaded: BTreeMap<u64, SpeedModels> = BTreeMap::new();
    let (t3, t4) = (table3_names(), table4_feature_names());
    let mut out = Diagnosis {
        format: FORMAT,
        recording: recording.to_path_buf(),
        samples: rec.len(),
        sampling_hz: 1.0 / rec.dt,
        models: models.to_path_buf(),
        sections: Vec::new(),
        arms: Vec::new(),
        strip_mass: None,
        strip_mass_error: None,
    };
    match FlexiblePantograph::new(&setup.pantograph)
        .map_err(DatasetError::from)
        .and_then(|p| {
            let [lr, ll, tr, tl] = &rec.acc;
            estimate_strip_mass(&p, [(lr, ll), (tr, tl)], rec.dt)
        }) {
        Ok(m) => out.strip_mass = Some(m),
        Err(e) => out.strip_mass_error = Some(e.to_string()),
    }
    for (si, section) in sections.iter().enumerate() {
        let speed = nearest(&profile.speeds_kmh, section.mean_speed_kmh)
            .ok_or_else(|| input(models, "the profile names no speeds"))?;
        let m = match loaded.entry(speed.to_bits()) {
            std::collections::btree_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::btree_map::Entry::Vacant(e) => e.insert(load_speed(&dir, speed)?),
        };
        let amp = predict_one(&m.st_amp.0, &t3, &section.table3, recording)?;
        let ct = predict_one(&m.st_ct.0, &t3, &section.table3, recording)?;
        out.arms.extend(arms(
            si,
            section,
            m,
            amp,
            ct,
            &t4,
            &rec.supports_m,
            setup.line.catenary.geometry.span_length,
            recording,
        )?);
        let ci = |v: f64, r: f64| [v - 1.96 * r, v + 1.96 * r];
        out.sections.push(SectionEstimate {
            from_m: section.range.0,
            to_m: section.range.1,
            mean_speed_kmh: section.mean_speed_kmh,
            model_speed_kmh: speed,
            st_amp_m: amp,
            st_amp_cv_rmse_m: m.st_amp.1,
            st_amp_ci95_m: ci(amp, m.st_amp.1),
            st_ct_m: ct,
            st_ct_cv_rmse_m: m.st_ct.1,
            st_ct_ci95_m: ci(ct, m.st_ct.1),
            arms: section.arms.len(),
        });
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn arms(
    si: usize,
    section: &RecordingSection,
    m: &SpeedModels,
    amp: f64,
    ct: f64,
    names: &[String],
    supports: &[f64],
    span: f64,
    path: &Path,
) -> Result<Vec<ArmEstimate>, StudyError> {
    let rows = section.arm_rows(amp, ct)?;
    if rows.is_empty() {
        return Ok(Vec::new());
    }
    let nominal = names
        .iter()
        .position(|n| n == "nominal_y_m")
        .expect("Table 4 names the nominal position");
    let deviation =
        m.my.as_ref()
            .map(|(model, _)| -> Result<Vec<f64>, StudyError> {
                let by_position: Vec<(f64, &[f64])> = section
                    .arms
                    .iter()
                    .zip(&rows)
                    .map(|(a, r)| (a.position, r.as_slice()))
                    .collect();
                let (values, _) = arms::features(&by_position, section.mean_speed_kmh, span);
                let my_names = arms::feature_names();
                let my_rows: Vec<Vec<f64>> =
                    values.chunks(my_names.len()).map(<[f64]>::to_vec).collect();
                Ok(model.predict(&features_for(model, &my_names, &my_rows, path)?)?)
            })
            .transpose()?;
    // `M_SA` reads `M_y`'s deviation as its last column, when it was trained so.
    let p = match &deviation {
        Some(d) => {
            let mut with_names = names.to_vec();
            with_names.push(arms::DEVIATION_FEATURE.into());
            let with_rows: Vec<Vec<f64>> = rows
                .iter()
                .zip(d)
                .map(|(r, d)| r.iter().copied().chain([*d]).collect())
                .collect();
            m.sa.predict(&features_for(&m.sa, &with_names, &with_rows, path)?)?
        }
        None => m.sa.predict(&features_for(&m.sa, names, &rows, path)?)?,
    };
    let half = m.my.as_ref().map(|(_, h)| *h);
    Ok(section
        .arms
        .iter()
        .zip(p)
        .zip(&rows)
        .enumerate()
        .map(|(i, ((a, p), row))| {
            let d = deviation.as_ref().map(|d| d[i]);
            ArmEstimate {
                section: si,
                x_m: a.position,
                kind: a.kind,
                support_m: nearest(supports, a.position),
                p_faulty: p,
                f1_threshold: m.f1,
                f2_threshold: m.f2,
                faulty_f1: p >= m.f1,
                faulty_f2: p >= m.f2,
                nominal_y_m: row[nominal],
                deviation_m: d,
                lateral_m: d.map(|d| row[nominal] + d),
                deviation_interval_m: d.zip(half).map(|(d, h)| [d - h, d + h]),
            }
        })
        .collect())
}

fn nearest(values: &[f64], x: f64) -> Option<f64> {
    values
        .iter()
        .copied()
        .min_by(|a, b| (a - x).abs().total_cmp(&(b - x).abs()))
}

fn tables(d: &Diagnosis) -> (Table, Table) {
    let s = &d.sections;
    let col = |f: &dyn Fn(&SectionEstimate) -> f64| Column::F64(s.iter().map(f).collect());
    let mut sections = Table::new();
    sections
        .push("from_m", col(&|e| e.from_m))
        .push("to_m", col(&|e| e.to_m))
        .push("mean_speed_kmh", col(&|e| e.mean_speed_kmh))
        .push("model_speed_kmh", col(&|e| e.model_speed_kmh))
        .push("st_amp_m", col(&|e| e.st_amp_m))
        .push("st_amp_cv_rmse_m", col(&|e| e.st_amp_cv_rmse_m))
        .push("st_ct_m", col(&|e| e.st_ct_m))
        .push("st_ct_cv_rmse_m", col(&|e| e.st_ct_cv_rmse_m))
        .push(
            "arms",
            Column::I64(s.iter().map(|e| e.arms as i64).collect()),
        );
    let a = &d.arms;
    let acol = |f: &dyn Fn(&ArmEstimate) -> f64| Column::F64(a.iter().map(f).collect());
    let mut arms = Table::new();
    arms.push(
        "section",
        Column::I64(a.iter().map(|e| e.section as i64).collect()),
    )
    .push("x_m", acol(&|e| e.x_m))
    .push(
        "kind",
        Column::Text(
            a.iter()
                .map(|e| match e.kind {
                    Extremum::Peak => "peak".to_string(),
                    Extremum::Notch => "notch".to_string(),
                })
                .collect(),
        ),
    )
    .push("support_m", acol(&|e| e.support_m.unwrap_or(f64::NAN)))
    .push("p_faulty", acol(&|e| e.p_faulty))
    .push(
        "faulty_f1",
        Column::I64(a.iter().map(|e| e.faulty_f1 as i64).collect()),
    )
    .push(
        "faulty_f2",
        Column::I64(a.iter().map(|e| e.faulty_f2 as i64).collect()),
    )
    .push("nominal_y_m", acol(&|e| e.nominal_y_m))
    .push("deviation_m", acol(&|e| e.deviation_m.unwrap_or(f64::NAN)))
    .push("lateral_m", acol(&|e| e.lateral_m.unwrap_or(f64::NAN)))
    .push(
        "deviation_lo_m",
        acol(&|e| e.deviation_interval_m.map_or(f64::NAN, |i| i[0])),
    )
    .push(
        "deviation_hi_m",
        acol(&|e| e.deviation_interval_m.map_or(f64::NAN, |i| i[1])),
    );
    (sections, arms)
}

/// Where the arms' CSV goes beside the sections' `path`.
pub fn arms_path(path: &Path) -> PathBuf {
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!("{stem}.arms{ext}"))
}

/// Runs `panhead infer`.
pub fn run(args: InferOptions, out: &mut Out) -> Result<bool, StudyError> {
    let mut columns = RecordingColumns::default();
    for c in &args.columns {
        let (key, name) = c
            .split_once('=')
            .ok_or_else(|| StudyError::Usage(format!("--column {c:?}: must be KEY=NAME")))?;
        columns.rename(key.trim(), name.trim())?;
    }
    if let Some(o) = &args.out {
        let mut inputs = vec![
            ("--recording", args.recording.as_path()),
            ("--models", args.models.as_path()),
        ];
        if let Some(s) = &args.supports {
            inputs.push(("--supports", s.as_path()));
        }
        let sidecar = panhead_datasets::recording::sidecar_path(&args.recording);
        inputs.push(("--recording's sidecar", sidecar.as_path()));
        crate::output::check_output("--out", o, &inputs)?;
    }
    let supports = args
        .supports
        .as_deref()
        .map(crate::signal_io::read_signal)
        .transpose()?;
    let d = diagnose(&args.models, &args.recording, &columns, supports)?;
    if let Some(path) = &args.out {
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            let text = serde_json::to_string_pretty(&d)?;
            write_file(path, text.as_bytes())?;
        } else {
            let (s, a) = tables(&d);
            write_file(path, s.to_csv().as_bytes())?;
            write_file(&arms_path(path), a.to_csv().as_bytes())?;
        }
    }
    if args.json {
        out.json(&d)?;
        return Ok(true);
    }
    out.line(format_args!(
        "{}: {} samples at {:.0} Hz, {} sections",
        d.recording.display(),
        d.samples,
        d.sampling_hz,
        d.sections.len()
    ))?;
    for (i, s) in d.sections.iter().enumerate() {
        out.line(format_args!(
            "section {i}: {:.1}–{:.1} m at {:.1} km/h (models of {} km/h): St_amp {:.1} ± {:.1} mm, St_ct {:.1} ± {:.1} mm (±1.96 CV RMSE), {} steady arms",
            s.from_m,
            s.to_m,
            s.mean_speed_kmh,
            s.model_speed_kmh,
            1e3 * s.st_amp_m,
            1.96e3 * s.st_amp_cv_rmse_m,
            1e3 * s.st_ct_m,
            1.96e3 * s.st_ct_cv_rmse_m,
            s.arms
        ))?;
    }
    match (&d.strip_mass, &d.strip_mass_error) {
        (Some(m), _) => out.line(format_args!(
            "strip mass from the first bending mode: leading {:.2} kg ({:.1} Hz), trailing {:.2} kg ({:.1} Hz); {:.0} % of the model's {:.2} kg",
            m.leading.mass_kg,
            m.leading.peak_hz,
            m.trailing.mass_kg,
            m.trailing.peak_hz,
            100.0 * m.factor,
            m.nominal_kg
        ))?,
        (None, Some(e)) => out.line(format_args!("strip mass: not estimated ({e})"))?,
        (None, None) => {}
    }
    for a in &d.arms {
        let flag = match (a.faulty_f1, a.faulty_f2) {
            (true, _) => "FAULTY (F1 and F2)",
            (false, true) => "suspect (F2 only)",
            _ => "ok",
        };
        let support = a
            .support_m
            .map_or(String::new(), |s| format!(", support at {s:.1} m"));
        let lateral = match (a.lateral_m, a.deviation_m, a.deviation_interval_m) {
            (Some(y), Some(d), Some([lo, hi])) => format!(
                ", y {:.1} mm, deviation {:.1} mm [{:.1}, {:.1}]",
                1e3 * y,
                1e3 * d,
                1e3 * lo,
                1e3 * hi
            ),
            _ => String::new(),
        };
        out.line(format_args!(
            "  arm at {:.1} m ({}{support}){lateral}: p_faulty {:.3} — {flag}",
            a.x_m,
            match a.kind {
                Extremum::Peak => "peak",
                Extremum::Notch => "notch",
            },
            a.p_faulty
        ))?;
    }
    Ok(true)
}
