//! A diagnosis as tables (the CSVs of `--out`) and as text (what `panhead infer` prints).

use std::fmt::{self, Write as _};
use std::path::{Path, PathBuf};

use panhead_datasets::table::{Column, Table};
use panhead_features::Extremum;

use super::{ArmEstimate, Diagnosis, SectionEstimate};

/// The sections' and the arms' tables.
pub(super) fn tables(d: &Diagnosis) -> (Table, Table) {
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

/// One line per section, the strip masses, one line per steady arm with its decision.
impl fmt::Display for Diagnosis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = self;
        let mut s = String::new();
        writeln!(
            s,
            "{}: {} samples at {:.0} Hz, {} sections",
            d.recording.display(),
            d.samples,
            d.sampling_hz,
            d.sections.len()
        )?;
        for (i, e) in d.sections.iter().enumerate() {
            writeln!(
            s,
                "section {i}: {:.1}–{:.1} m at {:.1} km/h (models of {} km/h): St_amp {:.1} ± {:.1} mm, St_ct {:.1} ± {:.1} mm (±1.96 CV RMSE), {} steady arms",
                e.from_m,
                e.to_m,
                e.mean_speed_kmh,
                e.model_speed_kmh,
                1e3 * e.st_amp_m,
                1.96e3 * e.st_amp_cv_rmse_m,
                1e3 * e.st_ct_m,
                1.96e3 * e.st_ct_cv_rmse_m,
                e.arms
            )?;
        }
        match (&d.strip_mass, &d.strip_mass_error) {
            (Some(m), _) => writeln!(
            s,
                "strip mass from the first bending mode: leading {:.2} kg ({:.1} Hz), trailing {:.2} kg ({:.1} Hz); {:.0} % of the model's {:.2} kg",
                m.leading.mass_kg,
                m.leading.peak_hz,
                m.trailing.mass_kg,
                m.trailing.peak_hz,
                100.0 * m.factor,
                m.nominal_kg
            )?,
            (None, Some(e)) => writeln!(s, "strip mass: not estimated ({e})")?,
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
                (Some(y), Some(dev), Some([lo, hi])) => format!(
                    ", y {:.1} mm, deviation {:.1} mm [{:.1}, {:.1}]",
                    1e3 * y,
                    1e3 * dev,
                    1e3 * lo,
                    1e3 * hi
                ),
                _ => String::new(),
            };
            writeln!(
                s,
                "  arm at {:.1} m ({}{support}){lateral}: p_faulty {:.3} — {flag}",
                a.x_m,
                match a.kind {
                    Extremum::Peak => "peak",
                    Extremum::Notch => "notch",
                },
                a.p_faulty
            )?;
        }
        f.write_str(s.trim_end_matches('\n'))
    }
}
