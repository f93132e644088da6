//! `panhead infer`: the models saved by `panhead reproduce` applied to a recording.
//!
//! The recording is cut into sections as long as the simulations' evaluated section and
//! processed as they were (SAWP in time, windows in distance). Each section takes the
//! models of the trained speed nearest its mean speed (no blending: a model's features,
//! SAWP above all, are only valid at the speed it was trained at). `M_St_amp` and
//! `M_St_ct` estimate the stagger, with their CV RMSE as uncertainty; the detected steady
//! arms' Table 4 rows, built with those estimates, go to `M_SA`, whose probability is
//! compared with the F1 and F2 thresholds of its Scenario 2 CV. Each strip's mass comes
//! from its first bending mode over the whole recording (`strip_mass`), its sensors
//! balanced first by the sections' mean gain offset when the profile has a gain reference.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use panhead_datasets::diagnosis::{
    recording_sections, recording_strip_mass, RecordingSection, SectionLayout,
};
use panhead_datasets::{
    table3_names_of, table4_feature_names, Recording, RecordingColumns, StripMassEstimate,
};
use panhead_features::Extremum;
use serde::Serialize;

use crate::error::StudyError;
use crate::output::{write_file, Out};
use crate::reproduce::arms;

mod models;
mod text;

use models::{features_for, input, load_speed, models_dir, predict_one, SpeedModels};
pub use text::arms_path;
use text::tables;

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
    let (t3, t4) = (table3_names_of(setup), table4_feature_names());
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
    match recording_strip_mass(&rec, setup, &sections) {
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
    // `M_SA` reads `M_y`'s columns, when it was trained so (a model saved before the
    // absolute column existed names the signed one alone; each picks its own by name).
    let p = match &deviation {
        Some(d) => {
            let mut with_names = names.to_vec();
            with_names.extend(arms::DEVIATION_FEATURES.map(String::from));
            let with_rows: Vec<Vec<f64>> = rows
                .iter()
                .zip(d)
                .map(|(r, d)| {
                    r.iter()
                        .copied()
                        .chain(arms::deviation_columns(*d))
                        .collect()
                })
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
    out.show(&d)?;
    Ok(true)
}
