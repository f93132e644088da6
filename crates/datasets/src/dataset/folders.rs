//! Finished folders: merging shards, and what a folder holds.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use super::generation::{check_manifest, finish, to_json};
use super::record_files::{
    check_records_belong, read_manifest, read_records, read_runs, record_path,
};
use super::spec::{DatasetSpec, Manifest, Schema};
use crate::error::DatasetError;
use crate::files::{io, write_atomic};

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
    let schema = Schema::new(&spec.scenario.setup);
    let mut manifest = Manifest {
        panhead_version: version,
        spec,
        shard: None,
        schema,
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
