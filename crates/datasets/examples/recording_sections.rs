//! A recording through the signal stage: read (CSV here; Parquet and `.npy` alike), its
//! rate checked against the SAWP band, cut into the line's sections, each section's SAWP,
//! windows, `Rt_stag` and steady arms, printed.
//!
//! `cargo run --release -p panhead-datasets --example recording_sections [FILE]`
//! (default `docs/examples/recording.csv`, run from the repository root)

use std::path::PathBuf;

use panhead_datasets::{
    recording_sections, Recording, RecordingColumns, SectionLayout, StudySetup,
};

fn main() -> Result<(), panhead_datasets::DatasetError> {
    let path = std::env::args().nth(1).map_or_else(
        || PathBuf::from("docs/examples/recording.csv"),
        PathBuf::from,
    );
    let setup = StudySetup::default();
    let rec = Recording::read(&path, &RecordingColumns::default(), None)?;
    rec.check_rate(&path, setup.processing.band.fmax)?;
    println!(
        "{}: {} samples at {:.0} Hz",
        path.display(),
        rec.len(),
        1.0 / rec.dt
    );
    for s in recording_sections(&rec, &setup, &SectionLayout::of(&setup.line))? {
        let rt = &s.windows.strips[0].rt;
        let (lo, hi) = rt
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        println!(
            "section {:.1}–{:.1} m at {:.1} km/h: {} windows, leading Rt_stag {lo:.2} to {hi:.2}",
            s.range.0,
            s.range.1,
            s.mean_speed_kmh,
            rt.len()
        );
        for arm in &s.arms {
            println!(
                "  steady arm at {:.1} m ({:?}, prominence {:.2})",
                arm.position, arm.kind, arm.prominence
            );
        }
    }
    Ok(())
}
