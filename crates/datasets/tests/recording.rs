//! Recordings: a simulated run written as a recording and processed in the distance
//! domain gives the simulation's own features; a variable-speed run's match the
//! constant-speed run's within the stated tolerances; the readers agree.

use std::path::PathBuf;

use panhead_datasets::diagnosis::{recording_sections, SectionLayout};
use panhead_datasets::output::signals_table;
use panhead_datasets::recording::{sidecar_path, RecordingMeta};
use panhead_datasets::summary::run_summary;
use panhead_datasets::{
    mass_scaled_columns, simulate, table3_names, table3_names_of, Line, Recording,
    RecordingColumns, RunConfig, SimulationResult, STRIP_MASS_COLUMN,
};
use panhead_interaction_solver::SpeedProfile;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("panhead-rec-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// A 5-span line (4 spans evaluated), the paper's pantograph and randomness.
fn config(speed: Option<SpeedProfile>) -> RunConfig {
    let mut c = RunConfig::default();
    // Not 200 km/h: there the samples fall exactly on the window edges (1.25 m is 90
    // steps), where rounding alone moves a sample from one window to the next.
    c.speed_kmh = 197.0;
    c.st_amp = 0.2;
    c.st_ct = 0.03;
    c.seed = 11;
    c.speed_profile = speed;
    c.setup.line.catenary.geometry.spans = 5;
    c
}

fn run(c: &RunConfig) -> SimulationResult {
    simulate(&c.setup, &c.draw().unwrap(), c.faulty_threshold, true).unwrap()
}

fn write_recording(r: &SimulationResult, name: &str) -> PathBuf {
    let path = scratch(name);
    let t = signals_table(r.run.as_ref().unwrap(), &r.stagger).unwrap();
    std::fs::write(&path, t.to_csv()).unwrap();
    path
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

/// The largest [`rel`] over two rows.
fn worst_rel(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| rel(*a, *b))
        .fold(0.0, f64::max)
}

#[test]
fn a_simulated_run_as_a_recording_gives_its_features() {
    let c = config(None);
    let r = run(&c);
    let path = write_recording(&r, "constant.csv");
    let supports = Line::new(&c.setup.line).unwrap().supports().to_vec();
    let layout = SectionLayout::of(&c.setup.line);
    let names = RecordingColumns::default();
    // With the survey the section is the simulation's own: the same features.
    let rec = Recording::read(&path, &names, Some(supports)).unwrap();
    let s = recording_sections(&rec, &c.setup, &layout).unwrap();
    assert_eq!(s.len(), 1);
    let worst = worst_rel(&s[0].table3, &r.table3);
    // 2.3e-13 measured.
    assert!(worst < 1e-9, "{worst}");
    assert_eq!(s[0].arms.len(), r.detected.len());
    // Only the speed, integrated from the first position: the same positions, the same
    // features.
    let only_speed = scratch("speed.csv");
    let mut text = String::from(
        "t_s,speed_kmh,acc_leading_right,acc_leading_left,acc_trailing_right,acc_trailing_left\n",
    );
    let run = r.run.as_ref().unwrap();
    for i in 0..rec.len() {
        text.push_str(&format!("{},197", rec.t_s[i]));
        for a in &rec.acc {
            text.push_str(&format!(",{}", a[i]));
        }
        text.push('\n');
    }
    std::fs::write(&only_speed, text).unwrap();
    let meta = RecordingMeta {
        x0_m: rec.x_m[0],
        supports_m: rec.supports_m.clone(),
        ..RecordingMeta::default()
    };
    std::fs::write(
        sidecar_path(&only_speed),
        serde_json::to_string(&meta).unwrap(),
    )
    .unwrap();
    let integrated = Recording::read(&only_speed, &names, None).unwrap();
    let worst_x = integrated
        .x_m
        .iter()
        .zip(&rec.x_m)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst_x < 1e-9, "{worst_x} m");
    let si = recording_sections(&integrated, &c.setup, &layout).unwrap();
    let worst = worst_rel(&si[0].table3, &r.table3);
    assert!(worst < 1e-6, "{worst}");
    assert!((run.dt - integrated.dt).abs() < 1e-12);
    // Without the survey the section starts from the first sample, one step (1.4 cm)
    // later than the simulation's: 9.9e-4 at most measured, the PSD's wavelengths equal.
    let rec = Recording::read(&path, &names, None).unwrap();
    let s = recording_sections(&rec, &c.setup, &layout).unwrap();
    for (name, (a, b)) in table3_names().iter().zip(s[0].table3.iter().zip(&r.table3)) {
        assert!(rel(*a, *b) < 5e-3, "{name}: {a} vs {b}");
    }
}

#[test]
fn the_strip_mass_column_is_the_runs_estimate_in_the_datasets_and_the_recording() {
    let plain = config(None);
    let mut c = plain.clone();
    c.setup.table3_strip_mass = true;
    let (r0, r) = (run(&plain), run(&c));
    assert_eq!(table3_names_of(&c.setup).len(), 37);
    assert_eq!(table3_names_of(&c.setup)[36], STRIP_MASS_COLUMN);
    assert_eq!(r.table3.len(), 37);
    // The paper's 36 as without the column, then the summary's estimate.
    assert_eq!(r.table3[..36], r0.table3[..]);
    let summary = run_summary(&c.setup, &c.draw().unwrap(), &r).unwrap();
    assert_eq!(r.table3[36], summary.strip_mass.unwrap().factor);
    assert_eq!(summary.features[STRIP_MASS_COLUMN], r.table3[36]);
    assert!((r.table3[36] - 1.0).abs() < 0.05, "{}", r.table3[36]);
    // A recording of the run gives its sections the same column.
    let path = write_recording(&r, "mass.csv");
    let supports = Line::new(&c.setup.line).unwrap().supports().to_vec();
    let rec = Recording::read(&path, &RecordingColumns::default(), Some(supports)).unwrap();
    let s = recording_sections(&rec, &c.setup, &SectionLayout::of(&c.setup.line)).unwrap();
    assert_eq!(s[0].table3.len(), 37);
    let worst = worst_rel(&s[0].table3, &r.table3);
    assert!(worst < 1e-9, "{worst}");
    // Too short to weigh the strips: with the column on, the recording is refused.
    let short = Recording {
        acc: rec.acc.clone().map(|a| a[..a.len() / 3].to_vec()),
        t_s: rec.t_s[..rec.len() / 3].to_vec(),
        x_m: rec.x_m[..rec.len() / 3].to_vec(),
        ..rec.clone()
    };
    let mut one_span = c.setup.clone();
    one_span.line.catenary.geometry.spans = 2;
    let e = recording_sections(&short, &one_span, &SectionLayout::of(&one_span.line))
        .unwrap_err()
        .to_string();
    assert!(e.contains("table3_strip_mass"), "{e}");
    one_span.table3_strip_mass = false;
    assert!(recording_sections(&short, &one_span, &SectionLayout::of(&one_span.line)).is_ok());
}

#[test]
fn mass_exponents_scale_the_levels_by_the_runs_estimate() {
    let plain = config(None);
    let mut c = plain.clone();
    c.setup.table3_strip_mass = true;
    // Rows at 100 and 300 km/h: the run's 197 km/h reads 0.485 of the way between them.
    let (lo, hi): (Vec<f64>, Vec<f64>) = (0..20)
        .map(|k| (-0.5 + 0.05 * k as f64, 0.3 - 0.02 * k as f64))
        .unzip();
    let row = |speed: f64, p: &[f64]| -> [f64; 21] {
        std::array::from_fn(|j| if j == 0 { speed } else { p[j - 1] })
    };
    c.setup.table3_mass_exponents = Some(vec![row(100.0, &lo), row(300.0, &hi)]);
    let (r0, r) = (run(&plain), run(&c));
    let mu = r.table3[36];
    let t = (197.0 - 100.0) / 200.0;
    let names = table3_names();
    let scaled = mass_scaled_columns();
    assert_eq!(scaled.len(), 20);
    for (i, name) in names.iter().enumerate() {
        let expected = match scaled.iter().position(|n| n == name) {
            Some(k) => r0.table3[i] * mu.powf(-(lo[k] + t * (hi[k] - lo[k]))),
            None => r0.table3[i],
        };
        assert!(
            rel(r.table3[i], expected) < 1e-12,
            "{name}: {} vs {expected}",
            r.table3[i]
        );
    }
    // The estimate is not 1, so the levels did move.
    assert!((mu - 1.0).abs() > 1e-4, "{mu}");
    // A recording of the run scales its section the same way.
    let path = write_recording(&r, "mass_exponents.csv");
    let supports = Line::new(&c.setup.line).unwrap().supports().to_vec();
    let rec = Recording::read(&path, &RecordingColumns::default(), Some(supports)).unwrap();
    let s = recording_sections(&rec, &c.setup, &SectionLayout::of(&c.setup.line)).unwrap();
    let worst = worst_rel(&s[0].table3, &r.table3);
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn variable_speed_features_match_constant_speed() {
    let base = run(&config(None));
    let ramp = SpeedProfile::over_position(vec![[0.0, 177.0], [275.0, 217.0]]);
    let varying = run(&config(Some(ramp)));
    // Rt_stag window by window: correlation 0.991 measured.
    let (ra, rb) = (&varying.windows.strips[0].rt, &base.windows.strips[0].rt);
    assert_eq!(ra.len(), rb.len());
    let n = ra.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let cov: f64 = ra.iter().zip(rb).map(|(a, b)| (a - ma) * (b - mb)).sum();
    let va: f64 = ra.iter().map(|a| (a - ma).powi(2)).sum();
    let vb: f64 = rb.iter().map(|b| (b - mb).powi(2)).sum();
    let corr = cov / (va * vb).sqrt();
    assert!(corr > 0.98, "{corr}");
    assert_eq!(varying.detected.len(), base.detected.len());
    // The means and spreads of Rt_stag within 5 % (2.8 % at most measured), the SAWP
    // means, absolute powers that follow the speed, within 12.5 % (10.9 % at most, the
    // trailing strip's right sensor; the speed is ±10 % about the constant run's; with
    // the paper's 5–50 Hz band all were within 7.5 %). The features of extrema and the
    // PSD's peaks move more (two PSD peaks of nearly equal height swap ranks), so they
    // are not compared.
    for (name, (a, b)) in table3_names()
        .iter()
        .zip(varying.table3.iter().zip(&base.table3))
    {
        let stable =
            name.contains("sawp_mean") || name.ends_with("rt_mean") || name.ends_with("rt_std");
        if stable {
            let tolerance = if name.contains("sawp") { 0.125 } else { 0.05 };
            assert!(rel(*a, *b) < tolerance, "{name}: {a} vs {b}");
        }
    }
}

#[test]
fn csv_parquet_and_npy_read_alike() {
    let c = config(None);
    let r = run(&c);
    let t = signals_table(r.run.as_ref().unwrap(), &r.stagger).unwrap();
    let names = RecordingColumns::default();
    let csv = scratch("alike.csv");
    std::fs::write(&csv, t.to_csv()).unwrap();
    let pq = scratch("alike.parquet");
    std::fs::write(&pq, t.to_parquet().unwrap()).unwrap();
    let a = Recording::read(&csv, &names, None).unwrap();
    let b = Recording::read(&pq, &names, None).unwrap();
    assert_eq!(a, b);
    // A 2-D float32 `.npy` with its sidecar naming the columns, renamed columns too.
    let cols = ["time", "x_m", "a", "b", "c", "d"];
    let mut arr = ndarray::Array2::<f32>::zeros((a.len(), cols.len()));
    for i in 0..a.len() {
        arr[[i, 0]] = a.t_s[i] as f32;
        arr[[i, 1]] = a.x_m[i] as f32;
        for k in 0..4 {
            arr[[i, 2 + k]] = a.acc[k][i] as f32;
        }
    }
    let npy = scratch("alike.npy");
    ndarray_npy::write_npy(&npy, &arr).unwrap();
    let meta = RecordingMeta {
        columns: cols.iter().map(|s| s.to_string()).collect(),
        ..RecordingMeta::default()
    };
    std::fs::write(sidecar_path(&npy), serde_json::to_string(&meta).unwrap()).unwrap();
    let mut renamed = RecordingColumns::default();
    for (key, name) in [
        ("t_s", "time"),
        ("acc_leading_right", "a"),
        ("acc_leading_left", "b"),
        ("acc_trailing_right", "c"),
        ("acc_trailing_left", "d"),
    ] {
        renamed.rename(key, name).unwrap();
    }
    let n = Recording::read(&npy, &renamed, None).unwrap();
    assert_eq!(n.len(), a.len());
    let close = |u: &[f64], v: &[f64], tol: f64| {
        u.iter()
            .zip(v)
            .all(|(x, y)| (x - y).abs() <= tol * x.abs().max(1.0))
    };
    assert!(close(&n.x_m, &a.x_m, 1e-6));
    for k in 0..4 {
        assert!(close(&n.acc[k], &a.acc[k], 1e-6));
    }
    // Float32 times of a few seconds jitter the 0.25 ms steps by up to 0.2 %, inside the
    // sampling tolerance.
    assert!((n.dt - a.dt).abs() < 2e-3 * a.dt);
}
