//! `panhead reproduce --verify DIR`: a published study checked without rerunning it. The
//! files are checked against `checksums.json` (which `reproduce` writes last), and a
//! random sample of the simulations is run again and compared with the stored Table 3
//! and Table 4 rows.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use panhead_datasets::batch::{simulate_all, BatchOptions};
use panhead_datasets::{DatasetSpec, Manifest};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::{dataset_dir, Profile, SCENARIOS};
use crate::error::StudyError;
use crate::output::Out;

/// The file that lists every published file's SHA-256.
pub const CHECKSUMS: &str = "checksums.json";

/// Largest relative difference (each value against the larger of the two, with a floor
/// of 1e-6) that counts as the same row: the same binary gives 0.
pub const TOLERANCE: f64 = 1e-9;

/// `checksums.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checksums {
    /// `"sha256"`.
    pub algorithm: String,
    /// Path relative to the folder (with `/`) → lower-case hex digest.
    pub files: BTreeMap<String, String>,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
    move |source| StudyError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn sha256(path: &Path) -> Result<String, StudyError> {
    let bytes = std::fs::read(path).map_err(io(path))?;
    Ok(Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// The published files of a study folder: the profile, results, report and figures,
/// and each dataset's manifest and tables (not the per-run records, models or caches).
fn published(dir: &Path, profile: &Profile) -> Result<Vec<String>, StudyError> {
    let mut files = vec![
        "profile.json".to_string(),
        "results.json".into(),
        "report.md".into(),
    ];
    let figures = dir.join("figures");
    if figures.is_dir() {
        let mut names: Vec<String> = std::fs::read_dir(&figures)
            .map_err(io(&figures))?
            .flatten()
            .filter(|e| e.path().is_file())
            .map(|e| format!("figures/{}", e.file_name().to_string_lossy()))
            .collect();
        names.sort();
        files.extend(names);
    }
    for (sc, _) in scenario_counts(profile) {
        for &speed in &profile.speeds_kmh {
            let d = dataset_dir(Path::new(""), sc, speed);
            for f in [
                "manifest.json",
                "runs.csv",
                "runs.parquet",
                "table3.csv",
                "table3.parquet",
                "table4.csv",
                "table4.parquet",
            ] {
                files.push(format!("{}/{f}", d.display()));
            }
        }
    }
    Ok(files)
}

fn scenario_counts(profile: &Profile) -> impl Iterator<Item = (&'static str, u64)> {
    let r = profile.runs;
    SCENARIOS
        .into_iter()
        .zip([r.sc1, r.sc2, r.sc3])
        .filter(|(_, n)| *n > 0)
}

/// Writes `checksums.json` for a finished study in `dir`.
pub fn write_checksums(dir: &Path, profile: &Profile) -> Result<(), StudyError> {
    let mut files = BTreeMap::new();
    for f in published(dir, profile)? {
        files.insert(f.clone(), sha256(&dir.join(&f))?);
    }
    let c = Checksums {
        algorithm: "sha256".into(),
        files,
    };
    crate::output::write_file(
        &dir.join(CHECKSUMS),
        format!("{}\n", serde_json::to_string_pretty(&c)?).as_bytes(),
    )
}

/// A stored table's rows by run (the `run` column left out).
struct Stored {
    rows: BTreeMap<u64, Vec<Vec<f64>>>,
}

fn read_table(path: &Path) -> Result<Stored, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let bad = |line: usize, message: String| StudyError::Input {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .ok_or_else(|| bad(1, "empty: no header".into()))?
        .split(',')
        .map(str::to_string)
        .collect();
    if names.first().map(String::as_str) != Some("run") {
        return Err(bad(1, "the first column is not `run`".into()));
    }
    let mut rows: BTreeMap<u64, Vec<Vec<f64>>> = BTreeMap::new();
    for (k, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            return Err(bad(
                k + 2,
                format!("{} cells, the header has {}", cells.len(), names.len()),
            ));
        }
        let run: u64 = cells[0]
            .parse()
            .map_err(|_| bad(k + 2, format!("run {:?} is not a run number", cells[0])))?;
        let values = cells[1..]
            .iter()
            .zip(&names[1..])
            .map(|(c, n)| {
                c.parse::<f64>()
                    .map_err(|_| bad(k + 2, format!("`{n}` = {c:?} is not a number")))
            })
            .collect::<Result<Vec<f64>, _>>()?;
        rows.entry(run).or_default().push(values);
    }
    Ok(Stored { rows })
}

/// A dataset of the folder, ready to be sampled.
struct Published {
    name: String,
    spec: DatasetSpec,
    table3: Stored,
    table4: Stored,
}

fn read_dataset(dir: &Path, sc: &str, speed: f64) -> Result<Published, StudyError> {
    let d = dataset_dir(dir, sc, speed);
    let path = d.join("manifest.json");
    let incomplete = |message: String| StudyError::Input {
        path: path.clone(),
        line: 0,
        message,
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(incomplete(
                "missing: the study is incomplete (run `panhead reproduce` to finish it)".into(),
            ))
        }
        Err(source) => return Err(StudyError::Io { path, source }),
    };
    let m = Manifest::from_json(&text)
        .map_err(|e| incomplete(format!("not a dataset manifest: {e}")))?;
    if !m.complete {
        return Err(incomplete(
            "the dataset is incomplete (run `panhead reproduce` to finish it)".into(),
        ));
    }
    Ok(Published {
        name: d
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
        spec: m.spec,
        table3: read_table(&d.join("table3.csv"))?,
        table4: read_table(&d.join("table4.csv"))?,
    })
}

/// One file's check.
#[derive(Debug, Clone, Serialize)]
pub struct FileCheck {
    /// Path in the folder.
    pub file: String,
    /// `ok`, `changed` or `missing`.
    pub status: &'static str,
}

/// One simulation run again.
#[derive(Debug, Clone, Serialize)]
pub struct RunCheck {
    /// The dataset (`sc1_100`, …).
    pub dataset: String,
    /// The run's index.
    pub run: u64,
    /// Largest relative difference over its Table 3 and Table 4 rows (`null` when the
    /// stored rows are missing or of another shape).
    pub max_rel_diff: Option<f64>,
    /// Whether it matches within [`TOLERANCE`].
    pub pass: bool,
}

/// What `--verify` found.
#[derive(Debug, Clone, Serialize)]
pub struct Verification {
    /// The folder.
    pub dir: PathBuf,
    /// Every published file against `checksums.json`.
    pub files: Vec<FileCheck>,
    /// The sampled simulations.
    pub runs: Vec<RunCheck>,
    /// Whether everything matched.
    pub pass: bool,
}

fn rel(a: &[f64], b: &[f64]) -> Option<f64> {
    (a.len() == b.len()).then(|| {
        a.iter()
            .zip(b)
            .map(|(x, y)| {
                if x == y {
                    0.0
                } else {
                    (x - y).abs() / x.abs().max(y.abs()).max(1e-6)
                }
            })
            .fold(0.0, f64::max)
    })
}

/// Checks the study folder `dir`: its files against `checksums.json`, and `sample`
/// simulations drawn with `seed`, spread over every dataset, run again on `threads`.
pub fn verify(
    dir: &Path,
    sample: usize,
    seed: u64,
    threads: usize,
) -> Result<Verification, StudyError> {
    let profile_path = dir.join("profile.json");
    let not_study = |message: &str| StudyError::Input {
        path: profile_path.clone(),
        line: 0,
        message: message.into(),
    };
    let text = std::fs::read_to_string(&profile_path)
        .map_err(|_| not_study("missing or unreadable: not a `panhead reproduce` folder"))?;
    let profile = Profile::from_json(&text)
        .map_err(|e| not_study(&format!("not a reproduce profile: {e}")))?;
    let sums_path = dir.join(CHECKSUMS);
    let sums: Checksums = match std::fs::read_to_string(&sums_path) {
        Ok(t) => serde_json::from_str(&t).map_err(|e| StudyError::Input {
            path: sums_path.clone(),
            line: 0,
            message: format!("not a checksums file: {e}"),
        })?,
        Err(_) => {
            return Err(StudyError::Input {
                path: sums_path,
                line: 0,
                message: "missing: the study is incomplete (`panhead reproduce` writes it last)"
                    .into(),
            })
        }
    };
    if sums.algorithm != "sha256" {
        return Err(StudyError::Input {
            path: sums_path,
            line: 0,
            message: format!("algorithm {:?}: only \"sha256\" is known", sums.algorithm),
        });
    }
    let mut datasets = Vec::new();
    for (sc, _) in scenario_counts(&profile) {
        for &speed in &profile.speeds_kmh {
            datasets.push(read_dataset(dir, sc, speed)?);
        }
    }
    let total: u64 = datasets.iter().map(|d| d.spec.count).sum();
    if sample == 0 || sample as u64 > total {
        return Err(StudyError::Usage(format!(
            "--sample {sample}: must be 1 to the folder's {total} simulations"
        )));
    }
    let mut files = Vec::new();
    for (file, digest) in &sums.files {
        let path = dir.join(file);
        let status = if !path.is_file() {
            "missing"
        } else if &sha256(&path)? == digest {
            "ok"
        } else {
            "changed"
        };
        files.push(FileCheck {
            file: file.clone(),
            status,
        });
    }
    // The sample: every dataset in turn, a run not yet taken from it each time.
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut order: Vec<Vec<u64>> = datasets
        .iter()
        .map(|d| {
            let mut runs: Vec<u64> = (0..d.spec.count).collect();
            runs.shuffle(&mut rng);
            runs
        })
        .collect();
    let mut picked: Vec<Vec<u64>> = vec![Vec::new(); datasets.len()];
    let mut k = 0;
    while picked.iter().map(Vec::len).sum::<usize>() < sample {
        if let Some(run) = order[k % datasets.len()].pop() {
            picked[k % datasets.len()].push(run);
        }
        k += 1;
    }
    let mut runs = Vec::new();
    for (d, picks) in datasets.iter().zip(&picked) {
        if picks.is_empty() {
            continue;
        }
        let scenario = &d.spec.scenario;
        let counts = scenario.setup.counts()?;
        let results = Mutex::new(BTreeMap::new());
        simulate_all(
            &scenario.setup,
            scenario.faulty_threshold,
            picks.len(),
            &|k| scenario.draw(d.spec.seed, d.spec.speed_kmh, picks[k], counts),
            &BatchOptions {
                threads,
                lanes: None,
                keep_run: false,
            },
            &|k, _, r| {
                results.lock().expect("results lock").insert(picks[k], r);
                Ok(())
            },
        )?;
        for (run, r) in results.into_inner().expect("results lock") {
            // Table 3: the run column, 36 features, st_amp, st_ct; Table 4: run, x_m, the
            // features, faulty.
            let t3 = d
                .table3
                .rows
                .get(&run)
                .and_then(|rows| match rows.as_slice() {
                    [row] => rel(&row[..row.len().saturating_sub(2)], &r.table3),
                    _ => None,
                });
            let stored4 = d.table4.rows.get(&run).map_or(&[][..], Vec::as_slice);
            let t4 = (stored4.len() == r.table4.len()).then(|| {
                stored4
                    .iter()
                    .zip(&r.table4)
                    .map(|(row, (_, features, _))| {
                        let n = row.len();
                        (n >= 2).then(|| rel(&row[1..n - 1], features)).flatten()
                    })
                    .try_fold(0.0_f64, |m, d| d.map(|d| m.max(d)))
            });
            let max = match (t3, t4.flatten()) {
                (Some(a), Some(b)) => Some(a.max(b)),
                _ => None,
            };
            runs.push(RunCheck {
                dataset: d.name.clone(),
                run,
                max_rel_diff: max,
                pass: max.is_some_and(|m| m <= TOLERANCE),
            });
        }
    }
    let pass = files.iter().all(|f| f.status == "ok") && runs.iter().all(|r| r.pass);
    Ok(Verification {
        dir: dir.to_path_buf(),
        files,
        runs,
        pass,
    })
}

/// Prints a verification; `true` when everything matched.
pub fn print(v: &Verification, json: bool, out: &mut Out) -> Result<bool, StudyError> {
    if json {
        out.json(v)?;
        return Ok(v.pass);
    }
    let bad: Vec<&FileCheck> = v.files.iter().filter(|f| f.status != "ok").collect();
    out.line(format_args!(
        "{}: {} of {} files match checksums.json",
        v.dir.display(),
        v.files.len() - bad.len(),
        v.files.len()
    ))?;
    for f in bad {
        out.line(format_args!("  {}: {}", f.file, f.status))?;
    }
    out.line(format_args!(
        "{:<10} {:>6}  {:>22}",
        "dataset", "run", "largest relative diff"
    ))?;
    for r in &v.runs {
        let d = r
            .max_rel_diff
            .map_or("rows missing".to_string(), |d| format!("{d:.1e}"));
        let mark = if r.pass { "" } else { "  MISMATCH" };
        out.line(format_args!(
            "{:<10} {:>6}  {:>22}{mark}",
            r.dataset, r.run, d
        ))?;
    }
    out.line(format_args!(
        "{}",
        if v.pass {
            format!(
                "verified: every file and {} simulations run again match (tolerance {TOLERANCE:e})",
                v.runs.len()
            )
        } else {
            "MISMATCH: the folder does not match what this binary makes".to_string()
        }
    ))?;
    Ok(v.pass)
}
