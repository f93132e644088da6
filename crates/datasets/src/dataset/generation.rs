//! Making (or resuming) a folder, and its tables from the records.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use serde::Serialize;

use super::record_files::{check_records_belong, read_manifest, read_records, record_path};
use super::spec::{DatasetSpec, DetectionStats, Manifest, RunRecord, Schema, Shard, Table4Row};
use crate::batch::BatchOptions;
use crate::error::DatasetError;
use crate::files::{io, write_atomic};
use crate::scenario::SimulationDraw;
use crate::simulation::SimulationResult;
use crate::table::{Column, Table};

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

pub(super) fn check_manifest(
    dir: &Path,
    found: &Manifest,
    expected: &Manifest,
) -> Result<(), DatasetError> {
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

pub(super) fn shard_text(s: Option<Shard>) -> String {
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
        schema: Schema::new(&spec.scenario.setup),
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

pub(super) fn to_json<T: Serialize>(value: &T) -> Result<Vec<u8>, DatasetError> {
    let mut v = serde_json::to_vec_pretty(value).map_err(|e| DatasetError::Parse(e.to_string()))?;
    v.push(b'\n');
    Ok(v)
}

/// The three tables of `records`, in index order, with `schema`'s columns.
pub(super) fn tables(schema: &Schema, records: &BTreeMap<u64, RunRecord>) -> [Table; 3] {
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
pub(super) fn finish(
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
