//! `generate_until`: a stop request ends a generation with `Stopped`, keeps every record
//! written, and a rerun resumes to the same tables as one uninterrupted generation.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use panhead_datasets::{
    generate, generate_until, DatasetError, DatasetSpec, GenerateOptions, Scenario,
};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("panhead-stop-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn spec() -> DatasetSpec {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/tiny_scenario.toml"),
    )
    .unwrap();
    DatasetSpec {
        scenario: Scenario::from_toml_str(&text).unwrap(),
        speed_kmh: 300.0,
        count: 6,
        seed: 7,
    }
}

fn records(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("runs")).map_or(0, |d| d.count())
}

#[test]
fn a_stopped_generation_keeps_its_records_and_resumes_to_the_same_tables() {
    let options = GenerateOptions {
        threads: 1,
        shard: None,
        keep_signals: false,
        lanes: Some(2),
    };
    let whole = scratch("whole");
    generate(&whole, &spec(), options, &|_, _| {}).unwrap();

    let stopped = scratch("stopped");
    let stop = AtomicBool::new(false);
    // Asked to stop once two runs are written: the next run to finish ends it.
    let r = generate_until(
        &stopped,
        &spec(),
        options,
        &|done, _| {
            if done >= 2 {
                stop.store(true, Ordering::Relaxed);
            }
        },
        &stop,
    );
    assert!(matches!(r, Err(DatasetError::Stopped)), "{r:?}");
    let kept = records(&stopped);
    assert!((2..6).contains(&kept), "{kept} records kept");
    assert!(!stopped.join("table3.csv").exists());

    generate(&stopped, &spec(), options, &|_, _| {}).unwrap();
    for f in ["runs.csv", "table3.csv", "table4.csv"] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(stopped.join(f)).unwrap(),
            "{f}"
        );
    }
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&stopped);
}
