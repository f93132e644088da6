//! `panhead reproduce`: the paper's study end to end. Datasets of Table 2 (Scenarios 1–3
//! at each speed), the stagger regressors and the steady-arm classifier with their CV and
//! held-out (Scenario 3) scores, figures, `report.md` and `results.json`.
//!
//! Layout of the output folder:
//! - `profile.json`: the profile the folder belongs to (a rerun with another is refused);
//! - `datasets/<sc>_<speed>/`: the datasets (`panhead dataset generate` folders, resumed);
//! - `models/<model>_<speed>.model.json` and `.outcome.json`: each trained model and what
//!   was measured of it, reused by a rerun;
//! - `cache/`: the figures' extra simulations (Figs. 8 and 18);
//! - `figures/*.svg|png`, `results.json`, `report.md`.

mod arm_error;
pub(crate) mod arms;
mod figures;
pub(crate) mod plot;
pub mod profile;
mod report;
mod training;
use training::models;
pub mod verify;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use panhead_datasets::{generate, DatasetSpec, GenerateOptions, Manifest};
use panhead_ml::{Confusion, CvReport, Importance, ScoreReport};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

use crate::error::{read_text, StudyError};
use crate::output::{write_file, Out};
pub use profile::Profile;

/// Options of `panhead reproduce` (its flags with the `cli` feature).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct ReproduceOptions {
    /// `smoke` (a few simulations per speed, minutes), `quick` (a tenth of the paper's) or
    /// `paper` (3,900 simulations, the paper's model budget).
    #[cfg_attr(feature = "cli", arg(long, default_value = "smoke"))]
    pub profile: String,
    /// A profile from a TOML file instead: `name`, `seed`, `speeds_kmh`, `[runs] sc1 sc2
    /// sc3`, `folds`, `[models] regression classification`, `importance_repeats`,
    /// `sweep_speeds_kmh`, `[setup]` (as in a scenario); missing keys take `smoke`'s.
    #[cfg_attr(feature = "cli", arg(long, conflicts_with = "profile"))]
    pub config: Option<PathBuf>,
    /// Output folder (default `reproduce-<profile>`); a rerun reuses what it holds.
    #[cfg_attr(feature = "cli", arg(long))]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[cfg_attr(feature = "cli", arg(long))]
    pub threads: Option<usize>,
    /// Check the finished study folder DIR instead of making one: its files against its
    /// `checksums.json`, and `--sample` of its simulations run again against its rows.
    /// Exit 0 when all match, 1 on a mismatch, 2 when DIR is not a complete study.
    #[cfg_attr(feature = "cli", arg(long, value_name = "DIR"))]
    pub verify: Option<PathBuf>,
    /// With `--verify`: simulations to run again, spread over every dataset (default 20).
    #[cfg_attr(feature = "cli", arg(long, requires = "verify"))]
    pub sample: Option<usize>,
    /// With `--verify`: seed of the sample (default 1).
    #[cfg_attr(feature = "cli", arg(long, requires = "verify"))]
    pub seed: Option<u64>,
    /// With `--verify`: print `{dir, files: [{file, status}], runs: [{dataset, run,
    /// max_rel_diff, pass}], pass}` as JSON.
    #[cfg_attr(feature = "cli", arg(long, requires = "verify"))]
    pub json: bool,
}

impl Default for ReproduceOptions {
    /// The `smoke` profile in `reproduce-smoke`, all cores.
    fn default() -> Self {
        Self {
            profile: "smoke".into(),
            config: None,
            out: None,
            threads: None,
            verify: None,
            sample: None,
            seed: None,
            json: false,
        }
    }
}

/// The scenarios of the study, in order.
pub(crate) const SCENARIOS: [&str; 3] = ["sc1", "sc2", "sc3"];

/// The three models, as the paper names them.
pub const MODELS: [&str; 3] = ["st_amp", "st_ct", "sa"];

/// What was measured of a regressor.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RegressionOutcome {
    /// The search on Scenario 1 (leaderboard, CV metrics, out-of-fold predictions).
    pub cv: CvReport,
    /// The saved model on Scenario 3.
    pub sc3: ScoreReport,
    /// Permutation importance on Scenario 3.
    pub importance: Vec<Importance>,
}

/// What was measured of the classifier.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ClassifierOutcome {
    /// The search on Scenario 2.
    pub cv: CvReport,
    /// The saved model on Scenario 3, when it holds both classes.
    pub sc3: Option<ScoreReport>,
    /// Why Scenario 3 could not be scored, when it could not.
    pub sc3_note: Option<String>,
    /// Confusion on Scenario 3 at the F1-optimal threshold of the Scenario 2 CV.
    pub f1: (f64, Confusion),
    /// Confusion on Scenario 3 at the F2-optimal threshold of the Scenario 2 CV.
    pub f2: (f64, Confusion),
    /// Permutation importance on Scenario 3 (empty when it holds a single class).
    pub importance: Vec<Importance>,
}

/// Everything measured at one speed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SpeedOutcome {
    /// Nominal speed (km/h).
    pub speed_kmh: f64,
    /// `M_St_amp`.
    pub st_amp: RegressionOutcome,
    /// `M_St_ct`.
    pub st_ct: RegressionOutcome,
    /// `M_SA`.
    pub sa: ClassifierOutcome,
    /// `M_SA` from the paper's eight Table 4 features alone (no deviation columns).
    pub sa_paper8: ClassifierOutcome,
    /// `M_y`: every arm's lateral deviation with its interval.
    pub arm_lateral: arms::ArmOutcome,
    /// The AUC-PR that `M_y`'s error on Scenario 2 leaves within reach.
    pub ceiling: arms::Ceiling,
}

/// Wall-clock seconds of each stage (reused work costs nothing).
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Timings {
    /// Dataset generation.
    pub datasets: f64,
    /// Model searches, scoring and importance.
    pub models: f64,
    /// Figure simulations and drawing.
    pub figures: f64,
    /// The whole command.
    pub total: f64,
}

/// Progress lines on stderr: a stage, a count and an ETA, at most every few seconds.
pub struct Progress {
    start: Instant,
    last: Mutex<Option<Instant>>,
    every: f64,
}

impl Progress {
    fn new() -> Self {
        Self {
            start: Instant::now(),
            last: Mutex::new(None),
            every: if std::io::stderr().is_terminal() {
                1.0
            } else {
                10.0
            },
        }
    }

    fn stage(&self, text: &str) {
        crate::output::note(format_args!(
            "[{}] {text}",
            clock(self.start.elapsed().as_secs_f64())
        ));
    }

    /// `done` of `total` items; the ETA from the work left (`work_left`, in the units of
    /// `work_fresh`, what this process did since `since`).
    fn count(
        &self,
        what: &str,
        done: u64,
        total: u64,
        work_fresh: f64,
        work_left: f64,
        since: Instant,
    ) {
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        let now = Instant::now();
        if done < total && last.is_some_and(|t| (now - t).as_secs_f64() < self.every) {
            return;
        }
        *last = Some(now);
        let eta = if work_fresh > 0.0 && done < total {
            let per = (now - since).as_secs_f64() / work_fresh;
            format!(", ETA {}", clock(per * work_left))
        } else {
            String::new()
        };
        crate::output::note(format_args!(
            "[{}] {what}: {done}/{total}{eta}",
            clock(self.start.elapsed().as_secs_f64())
        ));
    }
}

fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

fn speed_key(v: f64) -> String {
    format!("{v}")
}

/// Runs `panhead reproduce`.
pub fn run(args: ReproduceOptions, out: &mut Out) -> Result<bool, StudyError> {
    if let Some(dir) = &args.verify {
        let threads = crate::options::threads(args.threads)?;
        let v = verify::verify(
            dir,
            args.sample.unwrap_or(20),
            args.seed.unwrap_or(1),
            threads,
        )?;
        return verify::print(&v, args.json, out);
    }
    let profile = match &args.config {
        Some(path) => {
            toml::from_str::<Profile>(&read_text(path)?).map_err(|e| StudyError::Input {
                path: path.clone(),
                line: 0,
                message: e.to_string(),
            })?
        }
        None => Profile::named(&args.profile)?,
    };
    let dir = args
        .out
        .unwrap_or_else(|| PathBuf::from(format!("reproduce-{}", profile.name)));
    let study = Study::from_profile(profile, dir)?.threads(args.threads)?;
    let done = study.run()?;
    report::summary(
        &study.profile,
        &done.outcomes,
        &done.timings,
        &study.dir,
        out,
    )?;
    match done.figure_error {
        Some(e) => Err(e),
        None => Ok(true),
    }
}

/// A study: a profile and the folder it lives in (layout above).
///
/// ```no_run
/// use panhead_study::reproduce::{Profile, Study};
///
/// # fn main() -> Result<(), panhead_study::StudyError> {
/// let study = Study::from_profile(Profile::named("smoke")?, "reproduce-smoke")?.threads(Some(2))?;
/// let done = study.run()?;
/// for o in &done.outcomes {
///     let rmse = o.st_amp.cv.regression.as_ref().map_or(f64::NAN, |m| m.rmse);
///     println!("{} km/h: St_amp CV RMSE {:.2} mm ({})", o.speed_kmh, 1e3 * rmse, o.st_amp.cv.leader);
/// }
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone)]
pub struct Study {
    /// What to make.
    pub profile: Profile,
    /// Where: made or resumed (a folder of another profile is refused).
    pub dir: PathBuf,
    /// Worker threads (default: every core).
    pub threads: usize,
}

/// What [`Study::run`] made: each speed's outcomes and each stage's time. The files are
/// in the study's folder.
#[derive(Debug)]
pub struct StudyDone {
    /// Everything measured, per speed in the profile's order.
    pub outcomes: Vec<SpeedOutcome>,
    /// Wall-clock seconds of each stage.
    pub timings: Timings,
    /// A figure that could not be drawn (every number, `results.json` and `report.md`
    /// are written regardless).
    pub figure_error: Option<StudyError>,
}

impl Study {
    /// A checked profile in `dir`, on every core.
    pub fn from_profile(profile: Profile, dir: impl Into<PathBuf>) -> Result<Self, StudyError> {
        profile.validate()?;
        Ok(Self {
            profile,
            dir: dir.into(),
            threads: crate::options::threads(None)?,
        })
    }

    /// The same study on `threads` worker threads (`None`: every core; 0 is refused).
    pub fn threads(mut self, threads: Option<usize>) -> Result<Self, StudyError> {
        self.threads = crate::options::threads(threads)?;
        Ok(self)
    }

    /// Makes (or resumes) every stage: the datasets, the models, the figures,
    /// `results.json`, `report.md` and last `checksums.json`. Progress goes to stderr.
    pub fn run(&self) -> Result<StudyDone, StudyError> {
        let (profile, dir, threads) = (&self.profile, &self.dir, self.threads);
        let t0 = Instant::now();
        claim(dir, profile)?;
        let progress = Progress::new();
        progress.stage(&format!(
            "profile {}: {} simulations in {}, {threads} threads",
            profile.name,
            profile.simulations(),
            dir.display()
        ));
        let mut timings = Timings::default();

        let t = Instant::now();
        let manifests = datasets(dir, profile, threads, &progress)?;
        timings.datasets = t.elapsed().as_secs_f64();

        let t = Instant::now();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| StudyError::Usage(format!("thread pool: {e}")))?;
        let mut outcomes = Vec::new();
        for &speed in &profile.speeds_kmh {
            outcomes.push(pool.install(|| models(dir, profile, speed, &progress))?);
        }
        let span = profile.setup.line.catenary.geometry.span_length;
        let budgets = arm_error::budgets(dir, span, &outcomes)?;
        timings.models = t.elapsed().as_secs_f64();

        // The numbers first: a figure that cannot be drawn loses none of them.
        let t = Instant::now();
        let extra = figures::simulations(dir, profile, threads, &progress)?;
        timings.figures = t.elapsed().as_secs_f64();
        let write_results = |timings: &mut Timings| -> Result<(), StudyError> {
            timings.total = t0.elapsed().as_secs_f64();
            let results = report::results_json(profile, &outcomes, &budgets, timings);
            write_file(
                &dir.join("results.json"),
                format!("{}\n", serde_json::to_string_pretty(&results)?).as_bytes(),
            )
        };
        write_results(&mut timings)?;
        let t = Instant::now();
        progress.stage("figures");
        let drawn = figures::draw_all(dir, profile, &outcomes, &extra);
        timings.figures += t.elapsed().as_secs_f64();
        write_results(&mut timings)?;
        let figures_list = drawn.as_ref().map(|v| v.as_slice()).unwrap_or(&[]);
        let text = report::markdown(
            profile,
            &outcomes,
            &budgets,
            &manifests,
            &timings,
            figures_list,
        );
        write_file(&dir.join("report.md"), text.as_bytes())?;
        // Last, so that a folder with checksums is a finished study (`--verify`).
        verify::write_checksums(dir, profile)?;
        Ok(StudyDone {
            outcomes,
            timings,
            figure_error: drawn.err(),
        })
    }
}

/// Makes `dir` this profile's, or checks that it already is.
fn claim(dir: &Path, profile: &Profile) -> Result<(), StudyError> {
    let path = dir.join("profile.json");
    std::fs::create_dir_all(dir).map_err(|source| StudyError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    match std::fs::read_to_string(&path) {
        Ok(text) => {
            let found = Profile::from_json(&text).map_err(|e| StudyError::Input {
                path: path.clone(),
                line: 0,
                message: format!("not a reproduce profile: {e}"),
            })?;
            if &found != profile {
                return Err(StudyError::Input {
                    path,
                    line: 0,
                    message: format!(
                        "this folder holds the study of profile {:?}, not of the {:?} asked \
                         for (or the same name with other settings); give another --out, or \
                         remove the folder to start again",
                        found.name, profile.name
                    ),
                });
            }
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => write_file(
            &path,
            format!("{}\n", serde_json::to_string_pretty(profile)?).as_bytes(),
        ),
        Err(source) => Err(StudyError::Io { path, source }),
    }
}

/// The dataset folder of scenario `sc` at `speed`.
fn dataset_dir(dir: &Path, sc: &str, speed: f64) -> PathBuf {
    dir.join("datasets")
        .join(format!("{sc}_{}", speed_key(speed)))
}

/// Generates (or resumes) every dataset; per speed the manifests of Scenarios 1–3.
fn datasets(
    dir: &Path,
    profile: &Profile,
    threads: usize,
    progress: &Progress,
) -> Result<Vec<[Manifest; 3]>, StudyError> {
    let total = profile.simulations();
    // A run's cost is about its simulated time, i.e. 1/speed: the ETA weighs runs so.
    let work_total: f64 = profile
        .speeds_kmh
        .iter()
        .map(|v| (profile.runs.sc1 + profile.runs.sc2 + profile.runs.sc3) as f64 / v)
        .sum();
    let since = Instant::now();
    let (mut before, mut work_before, mut fresh_before) = (0, 0.0, 0.0);
    let mut out = Vec::new();
    progress.stage(&format!("datasets: {total} simulations"));
    for &speed in &profile.speeds_kmh {
        let mut three = Vec::new();
        for (sc, count) in
            SCENARIOS
                .into_iter()
                .zip([profile.runs.sc1, profile.runs.sc2, profile.runs.sc3])
        {
            let scenario = profile.scenario(sc);
            let spec = DatasetSpec {
                scenario,
                speed_kmh: speed,
                count,
                seed: profile.seed,
            };
            let first = Mutex::new(None::<u64>);
            let fresh = Mutex::new(0.0f64);
            let label = format!("datasets ({sc} at {} km/h)", speed_key(speed));
            let report = |done: u64, _: u64| {
                let start = *first
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .get_or_insert(done);
                let mut f = fresh.lock().unwrap_or_else(|e| e.into_inner());
                *f = (done - start) as f64 / speed;
                let left = work_total - work_before - done as f64 / speed;
                progress.count(&label, before + done, total, fresh_before + *f, left, since);
            };
            let m = generate(
                &dataset_dir(dir, sc, speed),
                &spec,
                GenerateOptions {
                    threads,
                    shard: None,
                    keep_signals: false,
                    lanes: None,
                },
                &report,
            )?;
            before += count;
            work_before += count as f64 / speed;
            fresh_before += fresh.into_inner().unwrap_or_else(|e| e.into_inner());
            three.push(m);
        }
        out.push(three.try_into().expect("three scenarios"));
    }
    Ok(out)
}

/// Reads `path` as JSON, or `None` when it does not exist.
fn read_json<T: DeserializeOwned>(path: &Path) -> Result<Option<T>, StudyError> {
    match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| StudyError::Input {
                path: path.to_path_buf(),
                line: 0,
                message: format!("{e}; remove it to recompute"),
            }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(StudyError::Io {
            path: path.to_path_buf(),
            source,
        }),
    }
}

fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), StudyError> {
    write_file(path, serde_json::to_string(value)?.as_bytes())
}
