//! What `panhead dataset generate | merge | info` print of a dataset: what it is, how far
//! it is, and its detection statistics beside the paper's.

use std::fmt;

use super::folders::FolderInfo;
use super::spec::{DetectionStats, Manifest};

/// The dataset's line: scenario, speed, count, shard, seed and version; its statistics
/// when complete.
impl fmt::Display for Manifest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_manifest(f, self, None)
    }
}

/// The manifest's lines with, after the first, how many simulations are done; then the
/// files of `runs/` that were ignored, if any.
impl fmt::Display for FolderInfo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_manifest(f, &self.manifest, Some((self.done, self.complete())))?;
        if !self.strays.is_empty() {
            let names: Vec<String> = self
                .strays
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            write!(
                f,
                "\nignored {} files in runs/ that are not records: {}",
                names.len(),
                names.join(", ")
            )?;
        }
        Ok(())
    }
}

fn write_manifest(
    f: &mut fmt::Formatter<'_>,
    m: &Manifest,
    done: Option<(u64, bool)>,
) -> fmt::Result {
    let s = &m.spec;
    let shard = m.shard.map_or("all".to_string(), |s| {
        format!("shard {}/{}", s.index, s.count)
    });
    write!(
        f,
        "scenario {} at {} km/h, {} simulations ({shard}), seed {}, panhead {}",
        s.scenario.name, s.speed_kmh, s.count, s.seed, m.panhead_version
    )?;
    if let Some((d, complete)) = done {
        let state = if complete {
            ", complete"
        } else {
            ", not complete: rerun generate to resume"
        };
        write!(f, "\n{d} simulations done{state}")?;
    }
    if let Some(st) = &m.statistics {
        for (name, value) in statistics_rows(st) {
            write!(f, "\n{name:<24}{value}")?;
        }
    }
    Ok(())
}

/// The statistics beside the paper's (§5.1.3, Table 2).
fn statistics_rows(st: &DetectionStats) -> [(&'static str, String); 5] {
    let pct = |a: u64, b: u64| {
        if b == 0 {
            0.0
        } else {
            100.0 * a as f64 / b as f64
        }
    };
    [
        ("simulations", st.simulations.to_string()),
        (
            "steady arms missed",
            format!(
                "{} of {} ({:.1} %; paper about 7 %)",
                st.arms_missed,
                st.arms,
                pct(st.arms_missed, st.arms)
            ),
        ),
        (
            "faulty arms found",
            format!(
                "{} of {} ({:.1} %; paper about 99 %)",
                st.faulty_found,
                st.faulty_arms,
                pct(st.faulty_found, st.faulty_arms)
            ),
        ),
        (
            "false detections",
            format!("{} (paper: none)", st.false_detections),
        ),
        (
            "Table 4 observations",
            format!(
                "{}, of them faulty {} ({:.1} %; paper about 11 % in Sc2, 4 % in Sc3)",
                st.observations,
                st.faulty_observations,
                pct(st.faulty_observations, st.observations)
            ),
        ),
    ]
}
