//! End-to-end checks of `panhead sawp`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("panhead-sawp-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sawp(input: &Path, out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args([
            "sawp",
            "--input",
            input.to_str().unwrap(),
            "--dt",
            "0.00025",
            "--dj",
            "1/12",
        ])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap()
}

fn npy(values: &[f64]) -> Vec<u8> {
    npy_as(values, "<f8", &format!("({},)", values.len()))
}

/// A `.npy` file of `values` with dtype `descr` (`<f8` or `<f4`) and shape `shape`.
fn npy_as(values: &[f64], descr: &str, shape: &str) -> Vec<u8> {
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend_from_slice(&(header.len() as u16).to_le_bytes());
    b.extend_from_slice(header.as_bytes());
    for v in values {
        if descr == "<f4" {
            b.extend_from_slice(&(*v as f32).to_le_bytes());
        } else {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    b
}

#[test]
fn float32_and_one_column_npy_read_as_the_vector() {
    let d = dir("npy-forms");
    let x: Vec<f64> = (0..6000)
        .map(|i| (std::f64::consts::TAU * 12.0 * i as f64 * 0.00025).sin())
        .collect();
    let read = |name: &str, bytes: Vec<u8>| -> Vec<f64> {
        let p = d.join(name);
        std::fs::write(&p, bytes).unwrap();
        let out = d.join(format!("{name}.csv"));
        let o = sawp(&p, &out);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::read_to_string(&out)
            .unwrap()
            .lines()
            .map(|l| l.parse().unwrap())
            .collect()
    };
    let base = read("f8.npy", npy(&x));
    let n = x.len();
    assert_eq!(
        read("col.npy", npy_as(&x, "<f8", &format!("({n}, 1)"))),
        base
    );
    assert_eq!(
        read("row.npy", npy_as(&x, "<f8", &format!("(1, {n})"))),
        base
    );
    let single = read("f4.npy", npy_as(&x, "<f4", &format!("({n},)")));
    let peak = base.iter().copied().fold(0.0, f64::max);
    for (a, b) in single.iter().zip(&base) {
        assert!((a - b).abs() < 1e-5 * peak, "{a} vs {b}");
    }
    // Two columns are not one signal; a header claiming more data than the file holds is
    // refused without allocating it.
    for (name, bytes, needle) in [
        (
            "two.npy",
            npy_as(&x, "<f8", &format!("({}, 2)", n / 2)),
            "one column",
        ),
        (
            "huge.npy",
            npy_as(&x[..4], "<f8", "(99999999999,)"),
            "float64",
        ),
        ("int.npy", npy_as(&x[..4], "<i8", "(4,)"), "float64"),
    ] {
        let p = d.join(name);
        std::fs::write(&p, bytes).unwrap();
        let o = sawp(&p, &d.join("x.csv"));
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{name}: {err}");
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn csv_and_npy_give_the_same_sawp_of_a_sine() {
    let d = dir("ok");
    let x: Vec<f64> = (0..8000)
        .map(|i| (std::f64::consts::TAU * 16.0 * i as f64 * 0.00025).sin())
        .collect();
    let csv = d.join("x.csv");
    std::fs::write(&csv, x.iter().map(|v| format!("{v}\n")).collect::<String>()).unwrap();
    let np = d.join("x.npy");
    std::fs::write(&np, npy(&x)).unwrap();
    // A .npy file under another name is known by its magic bytes.
    let misnamed = d.join("x.bin");
    std::fs::write(&misnamed, npy(&x)).unwrap();
    let (o1, o2, o3) = (d.join("a.csv"), d.join("b.csv"), d.join("c.csv"));
    assert!(sawp(&csv, &o1).status.success());
    assert!(sawp(&np, &o2).status.success());
    assert!(sawp(&misnamed, &o3).status.success());
    let a = std::fs::read_to_string(&o1).unwrap();
    assert_eq!(a, std::fs::read_to_string(&o2).unwrap());
    assert_eq!(a, std::fs::read_to_string(&o3).unwrap());
    let v: Vec<f64> = a.lines().map(|l| l.parse().unwrap()).collect();
    assert_eq!(v.len(), 8000);
    assert!((v[4000] / 0.5 - 0.988).abs() < 0.01, "{}", v[4000]);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_files_name_the_line() {
    let d = dir("bad");
    let out = d.join("o.csv");
    for (name, text, needle) in [
        ("empty.csv", "", "no samples"),
        ("text.csv", "1.0\n2.0\nabc\n", "line 3"),
        ("nan.csv", "1.0\nNaN\n", "line 2"),
    ] {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let o = sawp(&p, &out);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert!(err.contains(needle), "{name}: {err}");
    }
    // Binary that is not .npy: said so, not "stream did not contain valid UTF-8".
    let p = d.join("binary.dat");
    std::fs::write(&p, [0x00u8, 0xff, 0xfe, 0x10]).unwrap();
    let err = String::from_utf8(sawp(&p, &out).stderr).unwrap();
    assert!(
        err.contains("neither text") && err.contains(".npy"),
        "{err}"
    );
    let p = d.join("bad.npy");
    std::fs::write(&p, b"not numpy").unwrap();
    assert!(String::from_utf8(sawp(&p, &out).stderr)
        .unwrap()
        .contains(".npy"));
    std::fs::remove_dir_all(&d).ok();
}
