//! Every file reader of the crate against lying and random input: a clear error, never a
//! panic. Recordings (CSV, Parquet, `.npy` with its sidecar) and scenario files (TOML),
//! valid files truncated at random, with random bytes changed, and random bytes alone.

use std::path::{Path, PathBuf};

use panhead_datasets::recording::{read_columns, sidecar_path, RecordingMeta, ACC_COLUMNS};
use panhead_datasets::scenario::Scenario;
use panhead_datasets::table::{Column, Table};
use proptest::prelude::*;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("panhead-readers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const ROWS: usize = 300;

fn wanted() -> Vec<&'static str> {
    let mut w = vec!["t_s", "x_m"];
    w.extend(ACC_COLUMNS);
    w
}

/// A valid recording table of `ROWS` samples at 1 kHz.
fn table() -> Table {
    let mut t = Table::new();
    t.push(
        "t_s",
        Column::F64((0..ROWS).map(|i| i as f64 * 1e-3).collect()),
    );
    t.push(
        "x_m",
        Column::F64((0..ROWS).map(|i| i as f64 * 0.08).collect()),
    );
    for (k, name) in ACC_COLUMNS.iter().enumerate() {
        let v = (0..ROWS)
            .map(|i| ((i * (k + 1)) as f64 * 0.1).sin())
            .collect();
        t.push(*name, Column::F64(v));
    }
    t
}

fn npy_bytes() -> Vec<u8> {
    let path = scratch("valid.npy");
    let arr = ndarray::Array2::<f64>::from_shape_fn((ROWS, 6), |(i, j)| (i * j) as f64);
    ndarray_npy::write_npy(&path, &arr).unwrap();
    std::fs::read(path).unwrap()
}

fn npy_meta() -> RecordingMeta {
    RecordingMeta {
        columns: wanted().iter().map(|s| s.to_string()).collect(),
        ..RecordingMeta::default()
    }
}

/// Reads `bytes` as a recording file named `name`: Ok or Err, never a panic (the test
/// harness would report one as a failure).
fn read_recording(name: &str, bytes: &[u8], meta: &RecordingMeta) -> Result<(), String> {
    let path = scratch(name);
    std::fs::write(&path, bytes).unwrap();
    read_columns(&path, &wanted(), meta)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// The bytes of `valid` cut at `cut`, with each `(at, byte)` written over.
fn damaged(valid: &[u8], cut: usize, edits: &[(usize, u8)]) -> Vec<u8> {
    let mut b = valid[..cut.min(valid.len())].to_vec();
    for &(at, byte) in edits {
        if !b.is_empty() {
            let i = at % b.len();
            b[i] = byte;
        }
    }
    b
}

#[test]
fn valid_files_read() {
    let t = table();
    for (name, bytes) in [
        ("ok.csv", t.to_csv().into_bytes()),
        ("ok.parquet", t.to_parquet().unwrap()),
    ] {
        let path = scratch(name);
        std::fs::write(&path, bytes).unwrap();
        let c = read_columns(&path, &wanted(), &RecordingMeta::default()).unwrap();
        assert_eq!(c.names, wanted(), "{name}");
        assert!(c.values.iter().all(|v| v.len() == ROWS), "{name}");
    }
    let path = scratch("ok.npy");
    std::fs::write(&path, npy_bytes()).unwrap();
    let c = read_columns(&path, &wanted(), &npy_meta()).unwrap();
    assert_eq!(c.values[5][7], 35.0);
}

/// A file written by another implementation (pyarrow, `tests/fixtures/make_parquet_fixtures.py`):
/// two row groups, nullable columns of four numeric types; nulls read as NaN.
#[test]
fn nullable_parquet_of_another_writer() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nullable.parquet");
    let c = read_columns(
        &path,
        &["t_s", "x_m", "acc_leading_right", "acc_leading_left"],
        &RecordingMeta::default(),
    )
    .unwrap();
    let nan = f64::NAN;
    let expect: [&[f64]; 4] = [
        &[0.0, 0.001, 0.002, 0.003, 0.004, 0.005],
        &[1.5, nan, 2.5, 3.0, 3.5, 4.0],
        &[1.0, 2.0, nan, 4.0, 5.0, 6.0],
        &[-1.0, -2.0, -3.0, nan, -5.0, -6.0],
    ];
    for (got, want) in c.values.iter().zip(expect) {
        let same = got
            .iter()
            .zip(want)
            .all(|(a, b)| a == b || (a.is_nan() && b.is_nan()));
        assert!(same && got.len() == want.len(), "{got:?} against {want:?}");
    }
    // A text column is named, not read as numbers.
    let e = read_columns(&path, &["t_s", "note"], &RecordingMeta::default()).unwrap_err();
    assert!(e.to_string().contains("note"), "{e}");
}

/// A footer that claims more rows than the pages hold (this panicked inside the parquet
/// crate's record reader): every count of `ROWS` in the footer made `ROWS + 10`.
#[test]
fn a_footer_that_claims_more_rows_is_an_error() {
    let valid = table().to_parquet().unwrap();
    let footer_len =
        u32::from_le_bytes(valid[valid.len() - 8..valid.len() - 4].try_into().unwrap());
    let footer = valid.len() - 8 - footer_len as usize;
    let varint = |v: u64| {
        let (mut z, mut out) = (v << 1, Vec::new());
        while z >= 0x80 {
            out.push((z as u8) | 0x80);
            z >>= 7;
        }
        out.push(z as u8);
        out
    };
    let (from, to) = (varint(ROWS as u64), varint(ROWS as u64 + 10));
    assert_eq!(from.len(), to.len());
    let mut lying = valid.clone();
    let mut patched = 0;
    let mut i = footer;
    while i + from.len() <= valid.len() - 8 {
        if lying[i..i + from.len()] == from[..] {
            lying[i..i + from.len()].copy_from_slice(&to);
            patched += 1;
            i += from.len();
        } else {
            i += 1;
        }
    }
    assert!(patched >= 2, "the footer's row counts were not found");
    let e = read_recording("lying.parquet", &lying, &RecordingMeta::default()).unwrap_err();
    assert!(
        e.contains("lying.parquet") && e.contains("the footer claims 310 rows, the pages hold 300"),
        "{e}"
    );
}

#[test]
fn a_column_named_twice_is_an_error() {
    let mut csv = String::from("t_s,x_m,x_m");
    for a in ACC_COLUMNS {
        csv += &format!(",{a}");
    }
    csv += "\n0,0,1,0,0,0,0\n0.001,0.1,2,0,0,0,0\n";
    let e = read_recording("twice.csv", csv.as_bytes(), &RecordingMeta::default()).unwrap_err();
    assert!(e.contains("\"x_m\" appears more than once"), "{e}");
    let mut meta = npy_meta();
    meta.columns[0] = "x_m".into();
    let e = read_recording("twice.npy", &npy_bytes(), &meta).unwrap_err();
    assert!(e.contains("appears more than once"), "{e}");
}

fn scenario_text() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/tiny_scenario.toml"),
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn damaged_parquet_is_an_error_or_data(cut in 0usize..20_000, edits in prop::collection::vec((any::<usize>(), any::<u8>()), 0..6)) {
        let valid = table().to_parquet().unwrap();
        let _ = read_recording("fuzz.parquet", &damaged(&valid, cut, &edits), &RecordingMeta::default());
        // Damage near the footer, where the counts and offsets are.
        let tail: Vec<(usize, u8)> = edits.iter().map(|&(a, b)| (valid.len() - 1 - a % 200, b)).collect();
        let _ = read_recording("fuzz.parquet", &damaged(&valid, valid.len(), &tail), &RecordingMeta::default());
    }

    #[test]
    fn damaged_npy_is_an_error_or_data(cut in 0usize..16_000, edits in prop::collection::vec((any::<usize>(), any::<u8>()), 0..6)) {
        let valid = npy_bytes();
        let _ = read_recording("fuzz.npy", &damaged(&valid, cut, &edits), &npy_meta());
        let head: Vec<(usize, u8)> = edits.iter().map(|&(a, b)| (a % 128, b)).collect();
        let _ = read_recording("fuzz.npy", &damaged(&valid, valid.len(), &head), &npy_meta());
        let _ = std::fs::remove_file(sidecar_path(&scratch("fuzz.npy")));
    }

    #[test]
    fn damaged_csv_is_an_error_or_data(cut in 0usize..40_000, edits in prop::collection::vec((any::<usize>(), any::<u8>()), 0..6)) {
        let valid = table().to_csv().into_bytes();
        let _ = read_recording("fuzz.csv", &damaged(&valid, cut, &edits), &RecordingMeta::default());
    }

    #[test]
    fn random_bytes_are_an_error(bytes in prop::collection::vec(any::<u8>(), 0..512), magic in 0usize..3) {
        let mut b = [&b""[..], b"PAR1", b"\x93NUMPY"][magic].to_vec();
        b.extend(bytes);
        prop_assert!(read_recording("random.bin", &b, &npy_meta()).is_err() || magic == 0);
    }

    #[test]
    fn damaged_scenario_toml_is_an_error_or_a_scenario(cut in 0usize..4_000, edits in prop::collection::vec((any::<usize>(), 0x20u8..0x7f), 0..6)) {
        let valid = scenario_text().into_bytes();
        let b = damaged(&valid, cut, &edits);
        if let Ok(text) = std::str::from_utf8(&b) {
            if let Ok(spec) = Scenario::from_toml_str(text) {
                // What parses is range-checked, not taken on trust.
                let _ = spec.validate();
            }
        }
    }
}
