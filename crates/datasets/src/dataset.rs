//! Datasets of one scenario at one nominal speed: reproducible, resumable, shardable.
//!
//! Layout of a dataset folder:
//! - `manifest.json`: what the dataset is ([`Manifest`]): scenario, speed, count, seed,
//!   shard, panhead version, the tables' columns, and when complete the detection
//!   statistics;
//! - `runs/NNNNNNN.json`: one record per finished simulation ([`RunRecord`]), written to a
//!   temporary name and renamed, so a killed generation loses at most the simulations in
//!   flight and resumes with the rest;
//! - `runs.csv`, `table3.csv`, `table4.csv` and the same as `.parquet`: the tables, made
//!   from the records in index order once every simulation of the folder is done (also
//!   written to a temporary name and renamed);
//! - `signals/NNNNNNN.csv` and `.parquet`: the raw signals, only when asked for.
//!
//! Every byte of the tables and of a complete manifest is a function of the records, and
//! each record of (scenario, speed, seed, index) alone: one thread or many, one run or a
//! killed and resumed one, one folder or shards merged, the files are identical.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use serde::{Deserialize, Serialize};

use crate::batch::BatchOptions;
use crate::error::DatasetError;
use crate::files::io;
pub use crate::files::write_atomic;
use crate::scenario::{simulation_seed, Conditions, Scenario, SimulationDraw};
use crate::simulation::{
    table3_names, table4_feature_names, ArmTruth, Detection, SimulationResult, StudySetup,
};
use crate::table::{Column, Table};

/// Which part of a dataset a folder holds: simulations with `index % count == index_of`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 0-based, below `count`.
    pub index: u64,
    /// Number of shards, ≥ 1.
    pub count: u64,
}

impl Shard {
    /// Parses `I/N` (0 ≤ I < N).
    pub fn parse(text: &str) -> Result<Self, DatasetError> {
        let bad = || DatasetError::InvalidShard(text.to_string());
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<u64>().map_err(|_| bad())?,
            n.trim().parse::<u64>().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    fn holds(&self, i: u64) -> bool {
        i % self.count == self.index
    }
}

/// What a dataset is: the same spec regenerates the same bytes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetSpec {
    /// The scenario.
    pub scenario: Scenario,
    /// Nominal speed (km/h).
    pub speed_kmh: f64,
    /// Simulations in the whole dataset.
    pub count: u64,
    /// Dataset seed.
    pub seed: u64,
}

/// Largest dataset one folder may hold (a bound on work before it is spent).
pub const MAX_COUNT: u64 = 1_000_000;

impl DatasetSpec {
    /// Checks the spec.
    pub fn validate(&self) -> Result<(), DatasetError> {
        self.scenario.validate()?;
        let v = self.speed_kmh;
        if !(v > 0.0 && v.is_finite()) {
            return Err(DatasetError::InvalidParameter {
                field: "speed_kmh".into(),
                value: v,
                allowed: "finite and > 0 km/h".into(),
            });
        }
        if self.count == 0 || self.count > MAX_COUNT {
            return Err(DatasetError::InvalidParameter {
                field: "count".into(),
                value: self.count as f64,
                allowed: format!("an integer from 1 to {MAX_COUNT}"),
            });
        }
        Ok(())
    }
}

/// Detection statistics over a dataset (paper §5.1.3, Table 2).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DetectionStats {
    /// Simulations.
    pub simulations: u64,
    /// Steady arms inside the evaluated sections.
    pub arms: u64,
    /// Of them, not detected.
    pub arms_missed: u64,
    /// Of the detected, placed on the comb of the spans rather than found as an extremum
    /// of `Rt_stag` (`detection_one_per_span`); 0 in manifests made before.
    #[serde(default)]
    pub arms_placed: u64,
    /// Faulty arms.
    pub faulty_arms: u64,
    /// Of them, detected.
    pub faulty_found: u64,
    /// Detections matching no arm.
    pub false_detections: u64,
    /// Table 4 rows (one per matched detection).
    pub observations: u64,
    /// Of them, faulty.
    pub faulty_observations: u64,
}

impl DetectionStats {
    fn add(&mut self, r: &RunRecord) {
        self.simulations += 1;
        self.arms += r.arms.len() as u64;
        let found: Vec<usize> = r.detected.iter().filter_map(|d| d.matched_arm).collect();
        self.arms_missed += (r.arms.len() - found.len()) as u64;
        self.arms_placed += r
            .detected
            .iter()
            .filter(|d| d.placed && d.matched_arm.is_some())
            .count() as u64;
        self.faulty_arms += r.arms.iter().filter(|a| a.faulty).count() as u64;
        self.faulty_found += found.iter().filter(|&&i| r.arms[i].faulty).count() as u64;
        self.false_detections += r
            .detected
            .iter()
            .filter(|d| d.matched_arm.is_none())
            .count() as u64;
        self.observations += r.table4.len() as u64;
        self.faulty_observations += r.table4.iter().filter(|t| t.faulty).count() as u64;
    }
}

/// The column names of the three tables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Schema {
    /// `runs.csv`.
    pub runs: Vec<String>,
    /// `table3.csv`.
    pub table3: Vec<String>,
    /// `table4.csv`.
    pub table4: Vec<String>,
}

impl Schema {
    fn new() -> Self {
        let strs = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let mut table3 = vec!["run".to_string()];
        table3.extend(table3_names());
        table3.extend(strs(&["st_amp", "st_ct"]));
        let mut table4 = strs(&["run", "x_m"]);
        table4.extend(table4_feature_names());
        table4.push("faulty".into());
        Self {
            runs: strs(&[
                "run",
                "seed",
                "speed_kmh",
                "st_amp",
                "st_ct",
                "disturbed",
                "faulty_arms",
                "arms",
                "arms_detected",
                "false_detections",
            ]),
            table3,
            table4,
        }
    }
}

/// A dataset folder's manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The panhead version that made it.
    pub panhead_version: String,
    /// What it is.
    pub spec: DatasetSpec,
    /// The part it holds (`None`: all).
    pub shard: Option<Shard>,
    /// The tables' columns.
    pub schema: Schema,
    /// Whether every simulation of the folder is done and the tables written.
    pub complete: bool,
    /// Detection statistics, when complete.
    pub statistics: Option<DetectionStats>,
}

impl Manifest {
    /// Parses a manifest, one written before a setting existed read as it was made
    /// ([`StudySetup::legacy_json`]).
    pub fn from_json(text: &str) -> Result<Self, serde_json::Error> {
        let mut value: serde_json::Value = serde_json::from_str(text)?;
        if let Some(setup) = value.pointer_mut("/spec/scenario/setup") {
            StudySetup::legacy_json(setup);
        }
        serde_json::from_value(value)
    }
}

/// One Table 4 row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table4Row {
    /// The matched arm (index into the record's arms).
    pub arm: usize,
    /// The 8 features.
    pub features: Vec<f64>,
    /// The label.
    pub faulty: bool,
}

/// One finished simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// What it was run under.
    #[serde(flatten)]
    pub conditions: Conditions,
    /// The arms in the evaluated section.
    pub arms: Vec<ArmTruth>,
    /// The detections.
    pub detected: Vec<Detection>,
    /// Table 3's features.
    pub table3: Vec<f64>,
    /// Table 4's rows.
    pub table4: Vec<Table4Row>,
}

fn record_path(dir: &Path, index: u64) -> PathBuf {
    dir.join("runs").join(format!("{index:07}.json"))
}

/// The one record-name rule: the index of a file named as [`record_path`] names records
/// (`0000042.json`: the index in at least seven digits, no other zeros in front); `None`
/// for any other name.
fn record_index(name: &str) -> Option<u64> {
    let digits = name.strip_suffix(".json")?;
    if digits.len() < 7 || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let index: u64 = digits.parse().ok()?;
    (format!("{index:07}") == digits).then_some(index)
}

fn read_manifest(dir: &Path) -> Result<Option<Manifest>, DatasetError> {
    let path = dir.join("manifest.json");
    match fs::read_to_string(&path) {
        Ok(text) => Manifest::from_json(&text)
            .map(Some)
            .map_err(|e| DatasetError::Corrupt {
                path,
                message: e.to_string(),
            }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io(&path)(e)),
    }
}

/// What a folder's `runs/` holds.
struct Runs {
    /// The finished records, by index.
    records: BTreeMap<u64, RunRecord>,
    /// Files whose names are not records' (ignored; `dataset info` reports them).
    strays: Vec<PathBuf>,
}

/// Reads the finished records of a folder, by index; with `clean`, removes temporary
/// files left by a killed generation (they were never finished). A file named as a record
/// that does not parse, or holds another index, is an error naming it; a file named
/// otherwise is no record and is set aside.
fn read_runs(dir: &Path, clean: bool) -> Result<Runs, DatasetError> {
    let runs = dir.join("runs");
    let mut out = Runs {
        records: BTreeMap::new(),
        strays: Vec::new(),
    };
    let entries = match fs::read_dir(&runs) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(out),
        Err(e) => return Err(io(&runs)(e)),
    };
    for entry in entries {
        let path = entry.map_err(io(&runs))?.path();
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if name.ends_with(".tmp") {
            if clean {
                fs::remove_file(&path).map_err(io(&path))?;
            }
            continue;
        }
        let Some(index) = record_index(&name).filter(|_| path.is_file()) else {
            out.strays.push(path);
            continue;
        };
        let text = fs::read_to_string(&path).map_err(io(&path))?;
        let r: RunRecord = serde_json::from_str(&text).map_err(|e| DatasetError::Corrupt {
            path: path.clone(),
            message: format!("{e}; delete it to rerun that simulation"),
        })?;
        if r.conditions.index != index {
            return Err(DatasetError::Corrupt {
                path,
                message: format!("holds simulation {}", r.conditions.index),
            });
        }
        out.records.insert(index, r);
    }
    out.strays.sort();
    Ok(out)
}

fn read_records(dir: &Path) -> Result<BTreeMap<u64, RunRecord>, DatasetError> {
    Ok(read_runs(dir, true)?.records)
}

/// The finished run records of dataset folder `dir` (`runs/*.json`), by index, the folder
/// left as it is: each arm's truth beside its Table 4 row, for models whose target is
/// not in the tables (the arm's deviation).
pub fn records(dir: &Path) -> Result<BTreeMap<u64, RunRecord>, DatasetError> {
    Ok(read_runs(dir, false)?.records)
}

/// Refuses a record that is not the draw `spec` makes for its index (a record of another
/// seed, scenario or speed left in the folder): its seed is the draw's identity.
fn check_records_belong(
    dir: &Path,
    spec: &DatasetSpec,
    records: &BTreeMap<u64, RunRecord>,
) -> Result<(), DatasetError> {
    for (&i, r) in records {
        let seed = simulation_seed(spec.seed, &spec.scenario.name, spec.speed_kmh, i);
        if r.conditions.seed != seed {
            return Err(DatasetError::Corrupt {
                path: record_path(dir, i),
                message: format!(
                    "simulation seed {} is not this dataset's ({seed}: scenario {:?} at {} km/h, seed {}); it belongs to another dataset: move it away",
                    r.conditions.seed, spec.scenario.name, spec.speed_kmh, spec.seed
                ),
            });
        }
    }
    Ok(())
}

/// Options of [`generate`].
#[derive(Debug, Clone, Copy)]
pub struct GenerateOptions {
    /// Worker threads, ≥ 1.
    pub threads: usize,
    /// The part to make (`None`: all).
    pub shard: Option<Shard>,
    /// Also write each simulation's raw signals.
    pub keep_signals: bool,
    /// Runs advancing together on each thread (`None`: chosen for the L2 cache,
    /// [`crate::batch::lane_width`]); results do not depend on it.
    pub lanes: Option<usize>,
}

fn check_manifest(dir: &Path, found: &Manifest, expected: &Manifest) -> Result<(), DatasetError> {
    if found.spec != expected.spec
        || found.shard != expected.shard
        || found.panhead_version != expected.panhead_version
    {
        return Err(DatasetError::OtherDataset {
            dir: dir.to_path_buf(),
            found: format!(
                "scenario {:?} at {} km/h, {} simulations, seed {}, shard {}, panhead {}",
                found.spec.scenario.name,
                found.spec.speed_kmh,
                found.spec.count,
                found.spec.seed,
                shard_text(found.shard),
                found.panhead_version
            ),
            expected: format!(
                "scenario {:?} at {} km/h, {} simulations, seed {}, shard {}, panhead {}",
                expected.spec.scenario.name,
                expected.spec.speed_kmh,
                expected.spec.count,
                expected.spec.seed,
                shard_text(expected.shard),
                expected.panhead_version
            ),
        });
    }
    Ok(())
}

fn shard_text(s: Option<Shard>) -> String {
    s.map_or("all".into(), |s| format!("{}/{}", s.index, s.count))
}

/// Generates (or resumes) the dataset `spec` in `dir`; `progress(done, total)` after each
/// simulation. Returns the complete manifest.
pub fn generate(
    dir: &Path,
    spec: &DatasetSpec,
    options: GenerateOptions,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<Manifest, DatasetError> {
    generate_until(dir, spec, options, progress, &AtomicBool::new(false))
}

/// [`generate`] that ends with [`DatasetError::Stopped`] once `stop` is set (by another
/// thread: a Ctrl-C handler, a notebook's interrupt). The first run to finish after it
/// ends the generation: no new run starts, the runs in flight are dropped, and every
/// record already written stays, so a rerun resumes from them.
pub fn generate_until(
    dir: &Path,
    spec: &DatasetSpec,
    options: GenerateOptions,
    progress: &(dyn Fn(u64, u64) + Sync),
    stop: &AtomicBool,
) -> Result<Manifest, DatasetError> {
    spec.validate()?;
    let counts = spec.scenario.setup.counts()?;
    let mut manifest = Manifest {
        panhead_version: env!("CARGO_PKG_VERSION").into(),
        spec: spec.clone(),
        shard: options.shard,
        schema: Schema::new(),
        complete: false,
        statistics: None,
    };
    fs::create_dir_all(dir.join("runs")).map_err(io(dir))?;
    match read_manifest(dir)? {
        Some(found) => check_manifest(dir, &found, &manifest)?,
        None => write_atomic(&dir.join("manifest.json"), &to_json(&manifest)?)?,
    }
    let done = read_records(dir)?;
    check_records_belong(dir, spec, &done)?;
    let wanted: Vec<u64> = (0..spec.count)
        .filter(|&i| options.shard.map_or(true, |s| s.holds(i)))
        .collect();
    if let Some((&i, _)) = done.iter().find(|(i, _)| !wanted.contains(i)) {
        return Err(DatasetError::Corrupt {
            path: record_path(dir, i),
            message: "is not part of this dataset or shard".into(),
        });
    }
    let pending: Vec<u64> = wanted
        .iter()
        .copied()
        .filter(|i| !done.contains_key(i))
        .collect();
    if options.keep_signals {
        fs::create_dir_all(dir.join("signals")).map_err(io(dir))?;
    }
    let total = wanted.len() as u64;
    let finished = AtomicU64::new(done.len() as u64);
    let scenario = &spec.scenario;
    let consume =
        |_: usize, draw: SimulationDraw, r: SimulationResult| -> Result<(), DatasetError> {
            if stop.load(Ordering::Relaxed) {
                return Err(DatasetError::Stopped);
            }
            let index = draw.conditions.index;
            if let Some(run) = &r.run {
                let table = crate::output::signals_table(run, &r.stagger)?;
                table.write(&dir.join("signals"), &format!("{index:07}"))?;
            }
            let record = RunRecord {
                conditions: draw.conditions,
                arms: r.arms,
                detected: r.detected,
                table3: r.table3,
                table4: r
                    .table4
                    .into_iter()
                    .map(|(arm, features, faulty)| Table4Row {
                        arm,
                        features,
                        faulty,
                    })
                    .collect(),
            };
            write_atomic(&record_path(dir, index), &to_json(&record)?)?;
            progress(finished.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(())
        };
    progress(finished.load(Ordering::Relaxed), total);
    if !pending.is_empty() {
        crate::batch::simulate_all(
            &scenario.setup,
            scenario.faulty_threshold,
            pending.len(),
            &|k| scenario.draw(spec.seed, spec.speed_kmh, pending[k], counts),
            &BatchOptions {
                threads: options.threads,
                lanes: options.lanes,
                keep_run: options.keep_signals,
            },
            &consume,
        )?;
    }
    let records = read_records(dir)?;
    finish(dir, &mut manifest, &records)?;
    Ok(manifest)
}

fn to_json<T: Serialize>(value: &T) -> Result<Vec<u8>, DatasetError> {
    let mut v = serde_json::to_vec_pretty(value).map_err(|e| DatasetError::Parse(e.to_string()))?;
    v.push(b'\n');
    Ok(v)
}

/// The three tables of `records`, in index order, with `schema`'s columns.
fn tables(schema: &Schema, records: &BTreeMap<u64, RunRecord>) -> [Table; 3] {
    let rs: Vec<&RunRecord> = records.values().collect();
    let f64s = |f: &dyn Fn(&RunRecord) -> f64| Column::F64(rs.iter().map(|r| f(r)).collect());
    let counts =
        |f: &dyn Fn(&RunRecord) -> usize| Column::I64(rs.iter().map(|r| f(r) as i64).collect());
    let matched = |r: &RunRecord| {
        r.detected
            .iter()
            .filter(|d| d.matched_arm.is_some())
            .count()
    };
    let mut runs = Table::new();
    runs.push(
        "run",
        Column::U64(rs.iter().map(|r| r.conditions.index).collect()),
    )
    .push(
        "seed",
        Column::U64(rs.iter().map(|r| r.conditions.seed).collect()),
    )
    .push("speed_kmh", f64s(&|r| r.conditions.speed_kmh))
    .push("st_amp", f64s(&|r| r.conditions.st_amp))
    .push("st_ct", f64s(&|r| r.conditions.st_ct))
    .push(
        "disturbed",
        Column::Text(
            rs.iter()
                .map(|r| {
                    let d: Vec<String> = r
                        .conditions
                        .disturbed
                        .iter()
                        .map(|d| format!("{}:{}", d.support, d.offset))
                        .collect();
                    d.join(";")
                })
                .collect(),
        ),
    )
    .push(
        "faulty_arms",
        counts(&|r| r.arms.iter().filter(|a| a.faulty).count()),
    )
    .push("arms", counts(&|r| r.arms.len()))
    .push("arms_detected", counts(&matched))
    .push(
        "false_detections",
        counts(&|r| r.detected.len() - matched(r)),
    );
    let mut t3 = Table::new();
    t3.push(
        "run",
        Column::U64(rs.iter().map(|r| r.conditions.index).collect()),
    );
    for (k, name) in schema.table3[1..schema.table3.len() - 2].iter().enumerate() {
        t3.push(name.clone(), f64s(&|r| r.table3[k]));
    }
    t3.push("st_amp", f64s(&|r| r.conditions.st_amp))
        .push("st_ct", f64s(&|r| r.conditions.st_ct));
    let rows: Vec<(&RunRecord, &Table4Row)> = rs
        .iter()
        .flat_map(|r| r.table4.iter().map(move |t| (*r, t)))
        .collect();
    let mut t4 = Table::new();
    t4.push(
        "run",
        Column::U64(rows.iter().map(|(r, _)| r.conditions.index).collect()),
    )
    .push(
        "x_m",
        Column::F64(rows.iter().map(|(r, t)| r.arms[t.arm].x_m).collect()),
    );
    for (k, name) in schema.table4[2..schema.table4.len() - 1].iter().enumerate() {
        t4.push(
            name.clone(),
            Column::F64(rows.iter().map(|(_, t)| t.features[k]).collect()),
        );
    }
    t4.push(
        "faulty",
        Column::I64(rows.iter().map(|(_, t)| i64::from(t.faulty)).collect()),
    );
    debug_assert!(
        runs.names() == schema.runs && t3.names() == schema.table3 && t4.names() == schema.table4
    );
    [runs, t3, t4]
}

/// Writes the tables from `records` and the complete manifest.
fn finish(
    dir: &Path,
    manifest: &mut Manifest,
    records: &BTreeMap<u64, RunRecord>,
) -> Result<(), DatasetError> {
    let mut stats = DetectionStats::default();
    for r in records.values() {
        stats.add(r);
    }
    for (table, stem) in tables(&manifest.schema, records)
        .iter()
        .zip(["runs", "table3", "table4"])
    {
        table.write(dir, stem)?;
    }
    manifest.complete = true;
    manifest.statistics = Some(stats);
    write_atomic(&dir.join("manifest.json"), &to_json(manifest)?)
}

/// Merges the shards in `dirs` into `out`: they must be complete shards of one dataset
/// that together hold every simulation once. `out` then holds what one unsharded
/// generation would.
pub fn merge(out: &Path, dirs: &[PathBuf]) -> Result<Manifest, DatasetError> {
    let mut spec: Option<DatasetSpec> = None;
    let mut version = String::new();
    let mut records = BTreeMap::new();
    for d in dirs {
        let m = read_manifest(d)?.ok_or_else(|| DatasetError::Corrupt {
            path: d.join("manifest.json"),
            message: "missing: not a dataset folder".into(),
        })?;
        if !m.complete {
            return Err(DatasetError::Corrupt {
                path: d.join("manifest.json"),
                message: "the shard is not complete: finish its generation first".into(),
            });
        }
        match &spec {
            None => {
                spec = Some(m.spec.clone());
                version = m.panhead_version.clone();
            }
            Some(s) if *s != m.spec || version != m.panhead_version => {
                return Err(DatasetError::OtherDataset {
                    dir: d.clone(),
                    found: format!(
                        "scenario {:?} at {} km/h, seed {}",
                        m.spec.scenario.name, m.spec.speed_kmh, m.spec.seed
                    ),
                    expected: format!(
                        "scenario {:?} at {} km/h, seed {}",
                        s.scenario.name, s.speed_kmh, s.seed
                    ),
                });
            }
            Some(_) => {}
        }
        for (i, r) in read_records(d)? {
            if records.insert(i, r).is_some() {
                return Err(DatasetError::Corrupt {
                    path: record_path(d, i),
                    message: "this simulation is in two of the merged folders".into(),
                });
            }
        }
    }
    let spec = spec.ok_or_else(|| DatasetError::InvalidParameter {
        field: "folders".into(),
        value: 0.0,
        allowed: "at least one".into(),
    })?;
    if let Some(missing) = (0..spec.count).find(|i| !records.contains_key(i)) {
        return Err(DatasetError::Incomplete {
            missing,
            count: spec.count,
        });
    }
    let mut manifest = Manifest {
        panhead_version: version,
        spec,
        shard: None,
        schema: Schema::new(),
        complete: false,
        statistics: None,
    };
    fs::create_dir_all(out.join("runs")).map_err(io(out))?;
    if let Some(found) = read_manifest(out)? {
        check_manifest(out, &found, &manifest)?;
    }
    // What OUT already holds must be what the merge writes there.
    for (i, r) in read_records(out)? {
        if records.get(&i) != Some(&r) {
            return Err(DatasetError::Corrupt {
                path: record_path(out, i),
                message: "is not the merged shards' record of this simulation: merge into an empty folder".into(),
            });
        }
    }
    for r in records.values() {
        write_atomic(&record_path(out, r.conditions.index), &to_json(r)?)?;
    }
    finish(out, &mut manifest, &records)?;
    Ok(manifest)
}

/// What [`info`] finds in a dataset folder.
#[derive(Debug, Clone, PartialEq)]
pub struct FolderInfo {
    /// Its manifest.
    pub manifest: Manifest,
    /// Simulations done: records named as records, that parse and are this dataset's.
    pub done: u64,
    /// Files in `runs/` that are not records (ignored).
    pub strays: Vec<PathBuf>,
}

impl FolderInfo {
    /// Whether the folder holds the whole dataset (or shard): its manifest says so and
    /// every simulation's record is there.
    pub fn complete(&self) -> bool {
        let wanted = (0..self.manifest.spec.count)
            .filter(|&i| self.manifest.shard.map_or(true, |s| s.holds(i)))
            .count() as u64;
        self.manifest.complete && self.done == wanted
    }
}

/// A dataset folder's manifest and how many of its simulations are done; reads, never
/// changes, the folder.
pub fn info(dir: &Path) -> Result<FolderInfo, DatasetError> {
    let manifest = read_manifest(dir)?.ok_or_else(|| DatasetError::Corrupt {
        path: dir.join("manifest.json"),
        message: "missing: not a dataset folder".into(),
    })?;
    let runs = read_runs(dir, false)?;
    check_records_belong(dir, &manifest.spec, &runs.records)?;
    Ok(FolderInfo {
        done: runs.records.len() as u64,
        strays: runs.strays,
        manifest,
    })
}

/// What [`bench()`] measures at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedBench {
    /// Nominal speed (km/h).
    pub speed_kmh: f64,
    /// Simulations run.
    pub runs: u64,
    /// Finished simulations per wall-clock minute, all threads together.
    pub runs_per_minute: f64,
    /// Share of the threads' wall time spent on SAWP, windows, features and detection.
    pub processing_share: f64,
    /// Runs advancing together on each thread.
    pub lanes: usize,
    /// Threads.
    pub threads: usize,
}

/// Runs `runs` simulations of `scenario` at each speed through the batched path of
/// [`generate`] (`lanes` as there) on `threads` threads and returns the throughput;
/// nothing is written.
pub fn bench(
    scenario: &Scenario,
    speeds: &[f64],
    runs: u64,
    threads: usize,
    lanes: Option<usize>,
) -> Result<Vec<SpeedBench>, DatasetError> {
    let counts = scenario.setup.counts()?;
    let mut out = Vec::with_capacity(speeds.len());
    for &speed in speeds {
        let stats = crate::batch::simulate_all(
            &scenario.setup,
            scenario.faulty_threshold,
            runs as usize,
            &|k| scenario.draw(0, speed, k as u64, counts),
            &BatchOptions {
                threads,
                lanes,
                keep_run: false,
            },
            &|_, _, _| Ok(()),
        )?;
        out.push(SpeedBench {
            speed_kmh: speed,
            runs,
            runs_per_minute: 60.0 * runs as f64 / stats.wall_seconds,
            processing_share: stats.processing_seconds
                / (stats.wall_seconds * stats.threads as f64),
            lanes: stats.lanes,
            threads: stats.threads,
        });
    }
    Ok(out)
}
