//! The robustness study (issue #30, `panhead validate robustness`): one perturbation of a
//! monitoring train's recording at a time, each over a realistic range, every level a
//! whole [`Study`] (datasets recorded under it, models searched and scored on them), and
//! each speed's `St_amp` and `St_ct` CV RMSE and `M_SA` CV AUC-PR set against the same
//! study under the paper's ideal conditions.
//!
//! Layout of the output folder: `<level>/` (a `panhead reproduce` folder each, resumed
//! like one), `robustness.json` (the rows of [`RobustnessRow`]), `robustness.md` and
//! `figures/robustness_<family>.svg|png` (each metric against the family's level, one
//! line per speed, the clean study at the family's unperturbed value).
//!
//! ```no_run
//! use panhead_study::robustness::{levels, RobustnessStudy};
//!
//! # fn main() -> Result<(), panhead_study::StudyError> {
//! let study = RobustnessStudy::new(RobustnessStudy::base_profile(), levels(), "robustness")?;
//! for row in study.threads(Some(2))?.run()? {
//!     println!("{} at {} km/h: St_ct × {:.2}", row.level, row.speed_kmh, row.st_ct_ratio);
//! }
//! # Ok(())
//! # }
//! ```

use std::fmt;
use std::path::{Path, PathBuf};

use panhead_datasets::{RecordingConditions, SpeedVariation, StudySetup};
use serde::Serialize;

use crate::error::StudyError;
use crate::output::write_file;
use crate::reproduce::plot::{self, Figure, Mark, Panel, Series};
use crate::reproduce::profile::{Budget, Runs};
use crate::reproduce::{Profile, SpeedOutcome, Study};

/// The perturbation families, in the order of the tables.
pub const FAMILIES: [&str; 6] = ["noise", "sampling", "gain", "mass", "speed", "realistic"];

/// Issue #30's targets, checked on the `realistic` family: each of `St_amp` and `St_ct`
/// at most this many times its clean RMSE ...
pub const MAX_RMSE_RATIO: f64 = 1.25;
/// ... and `M_SA`'s AUC-PR at least this share of its clean one, at every speed.
pub const MIN_AUCPR_RATIO: f64 = 0.9;

/// One recording condition of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Level {
    /// Its family (one of [`FAMILIES`], or `clean` for the baseline).
    pub family: String,
    /// Its name: the folder and the profile suffix (letters, digits, `_`).
    pub name: String,
    /// Where it sits on its family's axis (the unit in [`axis`]).
    pub value: f64,
    /// What the level's runs are recorded under.
    pub conditions: RecordingConditions,
}

/// The issue's "realistic" monitoring train: 0.1 m/s² noise, ±5 % gain error, a 2 kHz
/// recorder with its anti-alias filter, 16 bits over ±500 m/s², strips weighed 1 ± 0.2.
pub fn realistic() -> RecordingConditions {
    let mut c = RecordingConditions::default();
    c.sensors.noise_rms = 0.1;
    c.sensors.gain_error = 0.05;
    c.sensors.sampling_hz = Some(2000.0);
    c.sensors.range_m_s2 = Some(500.0);
    c.sensors.bits = Some(16);
    c.strip_mass_scatter = 0.2;
    c
}

/// The baseline and every family's levels: noise 0.01 / 0.1 / 1 m/s² rms; recorders of 1
/// and 2 kHz with their anti-alias filters (the simulations' own rate, 4 kHz at the
/// default step, is the clean level); right/left gain errors of ±5 / 10 / 20 %; strip
/// masses ±10 / 20 / 30 %; braking and accelerating by 20 % over the line; and the
/// realistic train ([`realistic`]) at constant speed, braking and accelerating by 20 %,
/// at ±10 % in a sine of 220 m, and braking or accelerating by a change each run draws in
/// ±20 % (`realistic_mixed`).
pub fn levels() -> Vec<Level> {
    let level = |family: &str, name: &str, value: f64, c: RecordingConditions| Level {
        family: family.into(),
        name: name.into(),
        value,
        conditions: c,
    };
    let with = |f: &dyn Fn(&mut RecordingConditions)| {
        let mut c = RecordingConditions::default();
        f(&mut c);
        c
    };
    let mut out = vec![level("clean", "clean", 0.0, RecordingConditions::default())];
    for (name, v) in [("noise_0p01", 0.01), ("noise_0p1", 0.1), ("noise_1", 1.0)] {
        out.push(level("noise", name, v, with(&|c| c.sensors.noise_rms = v)));
    }
    for (name, v) in [("sampling_1k", 1000.0), ("sampling_2k", 2000.0)] {
        out.push(level(
            "sampling",
            name,
            v,
            with(&|c| c.sensors.sampling_hz = Some(v)),
        ));
    }
    for (name, v) in [("gain_5pc", 0.05), ("gain_10pc", 0.1), ("gain_20pc", 0.2)] {
        out.push(level("gain", name, v, with(&|c| c.sensors.gain_error = v)));
    }
    for (name, v) in [("mass_10pc", 0.1), ("mass_20pc", 0.2), ("mass_30pc", 0.3)] {
        out.push(level("mass", name, v, with(&|c| c.strip_mass_scatter = v)));
    }
    for (name, v) in [("braking_20pc", -0.2), ("accelerating_20pc", 0.2)] {
        let ramp = SpeedVariation::Ramp { change: v };
        out.push(level("speed", name, v, with(&|c| c.speed_variation = ramp)));
    }
    out.push(level("realistic", "realistic", 1.0, realistic()));
    let mut braking = realistic();
    braking.speed_variation = SpeedVariation::Ramp { change: -0.2 };
    out.push(level("realistic", "realistic_braking", 2.0, braking));
    let mut accelerating = realistic();
    accelerating.speed_variation = SpeedVariation::Ramp { change: 0.2 };
    out.push(level(
        "realistic",
        "realistic_accelerating",
        3.0,
        accelerating,
    ));
    let mut sine = realistic();
    sine.speed_variation = SpeedVariation::Sine {
        amplitude: 0.1,
        wavelength_m: 220.0,
    };
    out.push(level("realistic", "realistic_sine", 4.0, sine));
    // One model for a train whatever it does: each run brakes or accelerates by its own
    // draw, up to 20 % over the line.
    let mut mixed = realistic();
    mixed.speed_variation = SpeedVariation::DrawnRamp { change_max: 0.2 };
    out.push(level("realistic", "realistic_mixed", 5.0, mixed));
    out
}

/// `--levels`: each item a family (all its levels) or a level's name; the clean baseline
/// always comes first. Unknown names are refused with the list of known ones.
pub fn select(items: &[String]) -> Result<Vec<Level>, StudyError> {
    let all = levels();
    let mut chosen = vec![all[0].clone()];
    for item in items {
        let found: Vec<&Level> = all
            .iter()
            .filter(|l| &l.family == item || &l.name == item)
            .collect();
        if found.is_empty() {
            let names: Vec<&str> = all.iter().map(|l| l.name.as_str()).collect();
            return Err(StudyError::Usage(format!(
                "--levels {item:?}: neither a family ({}) nor a level ({})",
                FAMILIES.join(", "),
                names.join(", ")
            )));
        }
        for l in found {
            if !chosen.contains(l) {
                chosen.push(l.clone());
            }
        }
    }
    Ok(chosen)
}

/// What a family's levels are measured in, for its figure.
pub fn axis(family: &str) -> &'static str {
    match family {
        "noise" => "white noise (m/s² rms)",
        "sampling" => "recorder's sampling rate (Hz)",
        "gain" => "largest right/left gain error",
        "mass" => "strip mass scatter s (1 ± s)",
        "speed" => "relative speed change over the line",
        // Short enough for the panel's width.
        _ => "0 clean, 1 const., 2 brake, 3 accel., 4 sine, 5 drawn",
    }
}

/// Where the clean study sits on `family`'s axis: the simulations' own rate for the
/// recorder, 0 elsewhere.
fn clean_value(family: &str, setup: &StudySetup) -> f64 {
    if family == "sampling" {
        1.0 / setup.integration.dt
    } else {
        0.0
    }
}

/// One level at one speed, beside the clean study at that speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustnessRow {
    /// The level's family (`clean` for the baseline).
    pub family: String,
    /// The level's name (its folder).
    pub level: String,
    /// Its value on the family's axis ([`axis`]).
    pub value: f64,
    /// Nominal speed (km/h).
    pub speed_kmh: f64,
    /// `M_St_amp`'s RMSE, Scenario 1 CV (m).
    pub st_amp_rmse_m: f64,
    /// `M_St_ct`'s RMSE, Scenario 1 CV (m).
    pub st_ct_rmse_m: f64,
    /// `M_SA`'s AUC-PR, Scenario 2 CV.
    pub sa_aucpr: f64,
    /// `st_amp_rmse_m` over the clean study's.
    pub st_amp_ratio: f64,
    /// `st_ct_rmse_m` over the clean study's.
    pub st_ct_ratio: f64,
    /// `sa_aucpr` over the clean study's.
    pub sa_ratio: f64,
    /// For the `realistic` family, whether issue #30's targets hold (both RMSE ratios ≤
    /// [`MAX_RMSE_RATIO`], the AUC-PR ratio ≥ [`MIN_AUCPR_RATIO`]); `null` elsewhere.
    pub pass: Option<bool>,
    /// Wall-clock seconds of the level's study this time (0 when it was all reused).
    pub wall_s: f64,
}

/// A level's three metrics at one speed: `St_amp` and `St_ct` CV RMSE (m), `M_SA` CV
/// AUC-PR.
fn metrics(o: &SpeedOutcome) -> [f64; 3] {
    let rmse = |cv: &panhead_ml::CvReport| cv.regression.as_ref().map_or(f64::NAN, |m| m.rmse);
    let aucpr =
        o.sa.cv
            .classification
            .as_ref()
            .map_or(f64::NAN, |m| m.aucpr);
    [rmse(&o.st_amp.cv), rmse(&o.st_ct.cv), aucpr]
}

/// The rows of one level against the clean study's metrics, speed by speed.
pub fn rows(
    level: &Level,
    outcomes: &[[f64; 3]],
    clean: &[[f64; 3]],
    speeds: &[f64],
    wall_s: f64,
) -> Vec<RobustnessRow> {
    speeds
        .iter()
        .zip(outcomes.iter().zip(clean))
        .map(|(&speed_kmh, (m, c))| {
            let ratios = [m[0] / c[0], m[1] / c[1], m[2] / c[2]];
            let pass = (level.family == "realistic").then(|| {
                ratios[0] <= MAX_RMSE_RATIO
                    && ratios[1] <= MAX_RMSE_RATIO
                    && ratios[2] >= MIN_AUCPR_RATIO
            });
            RobustnessRow {
                family: level.family.clone(),
                level: level.name.clone(),
                value: level.value,
                speed_kmh,
                st_amp_rmse_m: m[0],
                st_ct_rmse_m: m[1],
                sa_aucpr: m[2],
                st_amp_ratio: ratios[0],
                st_ct_ratio: ratios[1],
                sa_ratio: ratios[2],
                pass,
                wall_s,
            }
        })
        .collect()
}

/// The sweep: a base profile (its sizes, setup and searches; the paper's conditions),
/// the levels, the folder.
#[derive(Debug, Clone)]
pub struct RobustnessStudy {
    /// Sizes, setup and search budgets of every level's study.
    pub base: Profile,
    /// The levels, the clean baseline first.
    pub levels: Vec<Level>,
    /// The output folder (layout above).
    pub dir: PathBuf,
    /// Worker threads of each level's study.
    pub threads: usize,
}

impl RobustnessStudy {
    /// The default sizes: the three speeds, 30 / 30 / 10 runs of Scenarios 1–3 per speed,
    /// 5 folds, 10 models per search, the figures' own runs cut to the minimum (about 210
    /// simulations a level at each speed); Table 4's reading fits each run's `Rt_stag`
    /// offset (`deviation_offset`), and each strip's right/left gain ratio is read from its
    /// own signals and divided out (`processing.gain_reference`): the self-calibrations a
    /// gain error needs.
    pub fn base_profile() -> Profile {
        let mut setup = StudySetup::default();
        setup.deviation_offset = true;
        setup.processing.gain_reference = Some(panhead_datasets::GainReference::default());
        Profile {
            setup,
            name: "robustness".into(),
            runs: Runs {
                sc1: 30,
                sc2: 30,
                sc3: 10,
            },
            folds: 5,
            models: Budget {
                regression: 10,
                classification: 10,
                arm_lateral: 10,
            },
            importance_repeats: 1,
            sweep_speeds_kmh: vec![100.0],
            fig17_runs: 2,
            ..Profile::smoke()
        }
    }

    /// A checked sweep: the base under the paper's conditions (the levels set them), the
    /// clean baseline first, every level's profile valid, on every core.
    pub fn new(
        base: Profile,
        levels: Vec<Level>,
        dir: impl Into<PathBuf>,
    ) -> Result<Self, StudyError> {
        if !base.conditions.is_paper() {
            return Err(StudyError::Usage(
                "the robustness base profile's `conditions` must be left out: each level sets \
                 its own"
                    .into(),
            ));
        }
        if levels.first().map(|l| l.family.as_str()) != Some("clean") {
            return Err(StudyError::Usage(
                "the robustness study needs the clean level first".into(),
            ));
        }
        let study = Self {
            base,
            levels,
            dir: dir.into(),
            threads: crate::options::threads(None)?,
        };
        // Every level's profile before any work, so a bad one costs nothing.
        for level in &study.levels {
            study
                .profile(level)
                .validate()
                .map_err(|e| StudyError::Usage(format!("robustness level {}: {e}", level.name)))?;
        }
        Ok(study)
    }

    /// The same sweep on `threads` worker threads (`None`: every core; 0 is refused).
    pub fn threads(mut self, threads: Option<usize>) -> Result<Self, StudyError> {
        self.threads = crate::options::threads(threads)?;
        Ok(self)
    }

    /// The profile of `level`'s study: the base named `<base>_<level>`, its conditions.
    pub fn profile(&self, level: &Level) -> Profile {
        Profile {
            name: format!("{}_{}", self.base.name, level.name),
            conditions: level.conditions,
            ..self.base.clone()
        }
    }

    /// Makes (or resumes) every level's study, then writes `robustness.json`,
    /// `robustness.md` and the figures; the rows, level by level and speed by speed.
    pub fn run(&self) -> Result<Vec<RobustnessRow>, StudyError> {
        let mut measured = Vec::new();
        for level in &self.levels {
            let study = Study::from_profile(self.profile(level), self.dir.join(&level.name))?
                .threads(Some(self.threads))?;
            let done = study.run()?;
            let m: Vec<[f64; 3]> = done.outcomes.iter().map(metrics).collect();
            measured.push((level, m, done.timings.total));
        }
        let clean = measured[0].1.clone();
        let speeds = &self.base.speeds_kmh;
        let all: Vec<RobustnessRow> = measured
            .iter()
            .flat_map(|(level, m, wall)| rows(level, m, &clean, speeds, *wall))
            .collect();
        write_file(
            &self.dir.join("robustness.json"),
            format!("{}\n", serde_json::to_string_pretty(&all)?).as_bytes(),
        )?;
        let table = RobustnessTable {
            base: &self.base,
            rows: &all,
        };
        write_file(
            &self.dir.join("robustness.md"),
            format!("{table}\n").as_bytes(),
        )?;
        self.figures(&all)?;
        Ok(all)
    }

    /// One figure per family among the rows: each metric against the level.
    fn figures(&self, rows: &[RobustnessRow]) -> Result<(), StudyError> {
        let dir = self.dir.join("figures");
        std::fs::create_dir_all(&dir).map_err(|source| StudyError::Io {
            path: dir.clone(),
            source,
        })?;
        for family in FAMILIES {
            if !rows.iter().any(|r| r.family == family) {
                continue;
            }
            write_figure(family, rows, clean_value(family, &self.base.setup), &dir)?;
        }
        Ok(())
    }
}

/// `figures/robustness_<family>`: `St_amp` and `St_ct` RMSE (mm) and `M_SA` AUC-PR
/// against the level, a line per speed.
fn write_figure(
    family: &str,
    rows: &[RobustnessRow],
    clean_x: f64,
    dir: &Path,
) -> Result<(), StudyError> {
    let mut speeds: Vec<f64> = rows.iter().map(|r| r.speed_kmh).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let panel = |title: &str, y: &str, pick: &dyn Fn(&RobustnessRow) -> f64| {
        let series = speeds
            .iter()
            .map(|&s| {
                let mut points: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.speed_kmh == s && (r.family == family || r.family == "clean"))
                    .map(|r| {
                        let x = if r.family == "clean" {
                            clean_x
                        } else {
                            r.value
                        };
                        (x, pick(r))
                    })
                    .collect();
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                Series {
                    label: format!("{s} km/h"),
                    points,
                    mark: Mark::Line,
                }
            })
            .collect();
        Panel::Xy {
            title: title.into(),
            x_label: axis(family).into(),
            y_label: y.into(),
            series,
        }
    };
    let figure = Figure {
        name: format!("robustness_{family}"),
        grid: (1, 3),
        panel_size: (420, 340),
        panels: vec![
            panel("St_amp, Sc1 CV", "RMSE (mm)", &|r| 1e3 * r.st_amp_rmse_m),
            panel("St_ct, Sc1 CV", "RMSE (mm)", &|r| 1e3 * r.st_ct_rmse_m),
            panel("M_SA, Sc2 CV", "AUC-PR", &|r| r.sa_aucpr),
        ],
    };
    plot::write(&figure, dir)?;
    Ok(())
}

/// The sweep's table: a row per level and speed, each metric with its ratio to clean.
pub struct RobustnessTable<'a> {
    /// The base profile (its sizes head the table).
    pub base: &'a Profile,
    /// The rows.
    pub rows: &'a [RobustnessRow],
}

impl fmt::Display for RobustnessTable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let b = self.base;
        writeln!(
            f,
            "Robustness ({}: {} / {} / {} runs of Sc1 / Sc2 / Sc3 per speed, {} folds; CV \
             figures, × the clean study's)",
            b.name, b.runs.sc1, b.runs.sc2, b.runs.sc3, b.folds
        )?;
        writeln!(f)?;
        writeln!(
            f,
            "| level | speed (km/h) | St_amp RMSE (mm) | St_ct RMSE (mm) | M_SA AUC-PR | target |"
        )?;
        writeln!(f, "|---|---|---|---|---|---|")?;
        for r in self.rows {
            let target = match r.pass {
                Some(true) => "met",
                Some(false) => "**not met**",
                None => "",
            };
            writeln!(
                f,
                "| {} | {} | {:.2} (×{:.2}) | {:.2} (×{:.2}) | {:.3} (×{:.2}) | {target} |",
                r.level,
                r.speed_kmh,
                1e3 * r.st_amp_rmse_m,
                r.st_amp_ratio,
                1e3 * r.st_ct_rmse_m,
                r.st_ct_ratio,
                r.sa_aucpr,
                r.sa_ratio,
            )?;
        }
        write!(
            f,
            "\ntarget (realistic levels): St_amp and St_ct RMSE ≤ {MAX_RMSE_RATIO}× clean, \
             M_SA AUC-PR ≥ {MIN_AUCPR_RATIO}× clean, at every speed"
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_are_named_once_and_valid_as_profiles() {
        let all = levels();
        let mut names: Vec<&str> = all.iter().map(|l| l.name.as_str()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), all.len());
        for f in FAMILIES {
            assert!(all.iter().any(|l| l.family == f), "{f}");
        }
        RobustnessStudy::new(RobustnessStudy::base_profile(), all, "unused").unwrap();
    }

    #[test]
    fn selection_keeps_the_baseline_first_and_refuses_unknown_names() {
        let s = select(&["gain".into(), "mass_20pc".into(), "gain_5pc".into()]).unwrap();
        let names: Vec<&str> = s.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(
            names,
            ["clean", "gain_5pc", "gain_10pc", "gain_20pc", "mass_20pc"]
        );
        let e = select(&["gains".into()]).unwrap_err().to_string();
        assert!(
            e.contains("gains") && e.contains("realistic_braking"),
            "{e}"
        );
    }

    #[test]
    fn rows_divide_by_the_clean_study_and_check_only_the_realistic_family() {
        let clean = [[0.004, 0.002, 0.9], [0.005, 0.004, 0.8]];
        let worse = [[0.005, 0.0026, 0.81], [0.005, 0.004, 0.8]];
        let level = &select(&["realistic".into()]).unwrap()[1];
        let r = rows(level, &worse, &clean, &[100.0, 300.0], 1.0);
        assert!((r[0].st_amp_ratio - 1.25).abs() < 1e-12);
        assert!((r[0].st_ct_ratio - 1.3).abs() < 1e-12);
        assert!((r[0].sa_ratio - 0.9).abs() < 1e-12);
        assert_eq!(r[0].pass, Some(false), "St_ct × 1.3 > 1.25");
        assert_eq!(r[1].pass, Some(true));
        let gain = &select(&["gain_5pc".into()]).unwrap()[1];
        assert_eq!(
            rows(gain, &worse, &clean, &[100.0, 300.0], 1.0)[0].pass,
            None
        );
    }

    #[test]
    fn a_base_with_conditions_or_a_level_the_simulation_cannot_record_is_refused() {
        let mut base = RobustnessStudy::base_profile();
        base.conditions.strip_mass_scatter = 0.1;
        let e = RobustnessStudy::new(base, levels(), "unused").unwrap_err();
        assert!(e.to_string().contains("conditions"), "{e}");
        // A 1 ms step records at 1 kHz: the 2 kHz recorder cannot sample it.
        let mut base = RobustnessStudy::base_profile();
        base.setup.integration.dt = 1e-3;
        let e = RobustnessStudy::new(base, levels(), "unused")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("sampling_2k") && e.contains("sampling_hz"),
            "{e}"
        );
        let e = RobustnessStudy::new(RobustnessStudy::base_profile(), levels()[1..].to_vec(), "x")
            .unwrap_err();
        assert!(e.to_string().contains("clean"), "{e}");
    }
}
