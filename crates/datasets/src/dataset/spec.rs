//! What a dataset is: its spec, shard, manifest, schema and per-run record.

use serde::{Deserialize, Serialize};

use crate::error::DatasetError;
use crate::scenario::{Conditions, Scenario};
use crate::simulation::{table3_names_of, table4_feature_names, ArmTruth, Detection, StudySetup};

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

    pub(super) fn holds(&self, i: u64) -> bool {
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
    pub(super) fn add(&mut self, r: &RunRecord) {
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
    pub(super) fn new(setup: &StudySetup) -> Self {
        let strs = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let mut table3 = vec!["run".to_string()];
        table3.extend(table3_names_of(setup));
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
