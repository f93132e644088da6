//! A folder's records: where they live, reading them back, checking they belong.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use super::spec::{DatasetSpec, Manifest, RunRecord};
use crate::error::DatasetError;
use crate::files::io;
use crate::scenario::simulation_seed;

pub(super) fn record_path(dir: &Path, index: u64) -> PathBuf {
    dir.join("runs").join(format!("{index:07}.json"))
}

/// The one record-name rule: the index of a file named as [`record_path`] names records
/// (`0000042.json`: the index in at least seven digits, no other zeros in front); `None`
/// for any other name.
pub(super) fn record_index(name: &str) -> Option<u64> {
    let digits = name.strip_suffix(".json")?;
    if digits.len() < 7 || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let index: u64 = digits.parse().ok()?;
    (format!("{index:07}") == digits).then_some(index)
}

pub(super) fn read_manifest(dir: &Path) -> Result<Option<Manifest>, DatasetError> {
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
pub(super) struct Runs {
    /// The finished records, by index.
    pub(super) records: BTreeMap<u64, RunRecord>,
    /// Files whose names are not records' (ignored; `dataset info` reports them).
    pub(super) strays: Vec<PathBuf>,
}

/// Reads the finished records of a folder, by index; with `clean`, removes temporary
/// files left by a killed generation (they were never finished). A file named as a record
/// that does not parse, or holds another index, is an error naming it; a file named
/// otherwise is no record and is set aside.
pub(super) fn read_runs(dir: &Path, clean: bool) -> Result<Runs, DatasetError> {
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

pub(super) fn read_records(dir: &Path) -> Result<BTreeMap<u64, RunRecord>, DatasetError> {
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
pub(super) fn check_records_belong(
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
