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

mod describe;
mod folders;
mod generation;
mod record_files;
mod spec;
mod throughput;

pub use crate::files::write_atomic;
pub use folders::{info, merge, FolderInfo};
pub use generation::{generate, generate_until, GenerateOptions};
pub use record_files::records;
pub use spec::{
    DatasetSpec, DetectionStats, Manifest, RunRecord, Schema, Shard, Table4Row, MAX_COUNT,
};
pub use throughput::{
    bench, study_bench, study_lane_width, SpeedBench, StudyBench, STUDY_RUNS_PER_SPEED,
    STUDY_SPEEDS,
};
