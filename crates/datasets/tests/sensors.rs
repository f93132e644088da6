//! Runs recorded through a sensor model (`[sensors]`): a right/left gain error is the
//! constant `Rt_stag` offset `2·log10(g_right/g_left)` it must be (SAWP is quadratic in the
//! signal), a realistic recorder keeps the window grid and is deterministic, and the
//! model's fields are checked when the scenario is read.

use panhead_datasets::process::SENSOR_STREAM;
use panhead_datasets::{
    simulate, DatasetError, GainReference, Scenario, SimulationResult, DEFAULT_WIRE_SHARE,
};
use panhead_sensor::SensorModel;

fn short_sc1() -> Scenario {
    let mut s = Scenario::preset("sc1").unwrap();
    s.setup.line.catenary.geometry.spans = 6;
    s
}

fn run(s: &Scenario) -> SimulationResult {
    run_at(s, 300.0)
}

/// `s` recorded by sensors with right/left gain errors of up to ±10 %.
fn with_gain_error(s: &Scenario) -> Scenario {
    let mut gained = s.clone();
    gained.sensors = SensorModel {
        gain_error: 0.1,
        ..SensorModel::default()
    };
    gained
}

/// Each strip's true `Rt_stag` offset `2·log10(g_right/g_left)` in `gained`'s run of [`run`].
fn true_offsets(gained: &Scenario) -> [f64; 2] {
    let seed = gained
        .draw(5, 300.0, 2, gained.setup.counts().unwrap())
        .unwrap()
        .conditions
        .seed;
    let g = |id| gained.sensors.draw(seed, id).0.gain;
    [0u64, 1].map(|s| {
        let (gr, gl) = (g(SENSOR_STREAM + 2 * s), g(SENSOR_STREAM + 2 * s + 1));
        assert!(gr != gl);
        2.0 * (gr / gl).log10()
    })
}

fn run_at(s: &Scenario, speed_kmh: f64) -> SimulationResult {
    let draw = s.draw(5, speed_kmh, 2, s.setup.counts().unwrap()).unwrap();
    simulate(&s.setup, &draw, s.faulty_threshold, false).unwrap()
}

#[test]
fn a_gain_error_is_a_constant_rt_offset() {
    let clean = short_sc1();
    let gained = with_gain_error(&clean);
    let (a, b) = (run(&clean), run(&gained));
    assert_eq!(a.windows.centre, b.windows.centre);
    for (s, offset) in true_offsets(&gained).into_iter().enumerate() {
        for (x, y) in a.windows.strips[s].rt.iter().zip(&b.windows.strips[s].rt) {
            assert!(
                (y - x - offset).abs() < 1e-9,
                "strip {s}: {} vs {offset}",
                y - x
            );
        }
    }
}

#[test]
fn the_gain_reference_reads_the_gain_error_and_divides_it_out() {
    let mut clean = short_sc1();
    clean.setup.processing.gain_reference = Some(GainReference::default());
    let gained = with_gain_error(&clean);
    let (a, b) = (run(&clean), run(&gained));
    let mut plain = clean.clone();
    plain.setup.processing.gain_reference = None;
    let p = run(&plain);
    for (s, offset) in true_offsets(&gained).into_iter().enumerate() {
        let (ca, cb) = (
            a.windows.strips[s].gain_offset.unwrap(),
            b.windows.strips[s].gain_offset.unwrap(),
        );
        // The reference band reads the gain error exactly ...
        assert!((cb - ca - offset).abs() < 1e-9, "{cb} {ca}");
        // ... so the calibrated Rt_stag does not see it, and it is the plain one less
        // the run's own offset.
        for ((x, y), z) in a.windows.strips[s]
            .rt
            .iter()
            .zip(&b.windows.strips[s].rt)
            .zip(&p.windows.strips[s].rt)
        {
            assert!((y - x).abs() < 1e-9, "strip {s}: {x} vs {y}");
            assert!((z - ca - x).abs() < 1e-9, "strip {s}: {z} - {ca} vs {x}");
        }
        assert!(p.windows.strips[s].gain_offset.is_none());
    }
    // Table 3's Rt_stag levels (mean, std, max, min of each strip) with it.
    for k in [4, 5, 8, 9, 22, 23, 26, 27] {
        let (x, y) = (a.table3[k], b.table3[k]);
        assert!(
            (x - y).abs() <= 1e-9 * x.abs().max(1.0),
            "feature {k}: {x} vs {y}"
        );
    }
}

#[test]
fn the_gain_reference_hardly_sees_the_wire_where_the_sawp_band_does() {
    // The nominal line at two stagger centres (no randomness): the reference band's mean
    // Rt_stag moves by a small fraction of the SAWP band's.
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let at = |centre: f64| {
        let s = Scenario::from_toml_str(&format!(
            "name = \"nominal\"\nspeed_std_kmh = 0.0\n\
             [stagger]\nrule = \"independent\"\namplitude = [0.2, 0.2]\n\
             centre = [{centre}, {centre}]\n\
             [installation]\nmast_height_std = 0.0\ndropper_length_std = 0.0\n\
             steady_arm_lateral_std_ratio = 0.0\n\
             [installation.wear]\nmax_depth = 0.0\nrms_depth = 0.0\n\
             [setup.line.catenary.geometry]\nspans = 6\n\
             [setup.processing.gain_reference]\n"
        ))
        .unwrap();
        let r = run_at(&s, 200.0);
        (0..2)
            .map(|k| {
                let st = &r.windows.strips[k];
                let c = st.gain_offset.unwrap();
                (c, mean(&st.rt) + c)
            })
            .collect::<Vec<_>>()
    };
    let (left, right) = (at(-0.1), at(0.1));
    for k in 0..2 {
        let (dc, drt) = (right[k].0 - left[k].0, right[k].1 - left[k].1);
        assert!(drt > 0.5, "strip {k}: the SAWP band moves by {drt}");
        eprintln!("strip {k}: the reference moves by {dc:.4}, the SAWP band by {drt:.4}");
        assert!(dc.abs() < 0.25 * drt, "strip {k}: {dc} against {drt}");
        // The share of the calibrated mean that the offset reads of the wire, against the
        // default fitted on Scenario 1's runs (the strip-mass estimate's correction).
        let rho = dc / (drt - dc);
        let default = DEFAULT_WIRE_SHARE[1][1 + k];
        eprintln!("strip {k}: share {rho:.4}, default {default:.4}");
        assert!(
            (rho - default).abs() < 0.03,
            "strip {k}: {rho} against {default}"
        );
    }
}

#[test]
fn a_realistic_recorder_keeps_the_grid_and_its_draws() {
    let clean = short_sc1();
    let mut real = clean.clone();
    real.sensors = SensorModel {
        noise_rms: 0.1,
        sampling_hz: Some(2000.0),
        range_m_s2: Some(500.0),
        bits: Some(16),
        ..SensorModel::default()
    };
    let (a, b) = (run(&clean), run(&real));
    assert_eq!(a.windows.centre, b.windows.centre);
    // The band (10–35 Hz) lies far below the recorder's filter (800 Hz): what changes
    // Rt_stag is the noise, whose power spreads over 1 kHz, against the strip's signal.
    let worst = a.windows.strips[0]
        .rt
        .iter()
        .zip(&b.windows.strips[0].rt)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    println!("largest |ΔRt_stag| on the leading strip: {worst:.2e}");
    assert!(worst > 0.0 && worst < 0.05, "{worst}");
    let again = run(&real);
    assert_eq!(b.table3, again.table3);
    assert_eq!(b.windows.strips[1].rt, again.windows.strips[1].rt);
}

#[test]
fn sensors_are_checked_with_the_scenario() {
    let ok = Scenario::from_toml_str(
        "name = \"real\"\n[sensors]\nnoise_rms = 0.1\nsampling_hz = 2000\nrange_m_s2 = 500\nbits = 16\n",
    )
    .unwrap();
    assert_eq!(ok.sensors.sampling_hz, Some(2000.0));
    // Ideal sensors stay out of a scenario's serialised form (manifests keep their bytes).
    assert!(!serde_json::to_string(&Scenario::default())
        .unwrap()
        .contains("sensors"));
    assert!(serde_json::to_string(&ok).unwrap().contains("sensors"));
    for (text, field) in [
        ("[sensors]\nnoise_rms = -1", "sensors.noise_rms"),
        // The simulation samples at 4 kHz (integration.dt = 0.25 ms).
        ("[sensors]\nsampling_hz = 5000", "sensors.sampling_hz"),
        ("[sensors]\nrange_m_s2 = 500\nbits = 40", "sensors.bits"),
        ("[sensors]\ngain_error = 1", "sensors.gain_error"),
    ] {
        match Scenario::from_toml_str(text) {
            Err(DatasetError::Sensor(panhead_sensor::SensorError::InvalidParameter {
                field: f,
                ..
            })) => assert_eq!(f, field, "{text}"),
            other => panic!("{text}: {other:?}"),
        }
    }
}

#[test]
fn a_recording_recorded_by_the_sensors_gives_the_datasets_rows() {
    use panhead_datasets::output::signals_table;
    use panhead_datasets::{recording_sections, Line, Recording, RecordingColumns, RunConfig};
    use panhead_datasets::{simulate, SectionLayout};
    let mut base = RunConfig::default();
    // Not a speed whose samples fall on the window edges (see tests/recording.rs).
    base.speed_kmh = 197.0;
    base.seed = 11;
    base.setup.line.catenary.geometry.spans = 5;
    let sensors = SensorModel {
        noise_rms: 0.1,
        gain_error: 0.05,
        sampling_hz: Some(2000.0),
        ..SensorModel::default()
    };
    // Without and with the gain reference: the infer path windows one whole-recording
    // SAWP per section, the datasets one per run.
    for reference in [None, Some(GainReference::default())] {
        let mut c = base.clone();
        c.setup.processing.gain_reference = reference;
        let clean = simulate(&c.setup, &c.draw().unwrap(), c.faulty_threshold, true).unwrap();
        let mut with = c.clone();
        with.sensors = sensors;
        let recorded = simulate(
            &with.setup,
            &with.draw().unwrap(),
            c.faulty_threshold,
            false,
        )
        .unwrap();
        let path = std::env::temp_dir().join(format!("panhead-sensors-{}.csv", std::process::id()));
        let table = signals_table(clean.run.as_ref().unwrap(), &clean.stagger).unwrap();
        std::fs::write(&path, table.to_csv()).unwrap();
        let supports = Line::new(&c.setup.line).unwrap().supports().to_vec();
        let rec = Recording::read(&path, &RecordingColumns::default(), Some(supports)).unwrap();
        std::fs::remove_file(&path).unwrap();
        let degraded = rec.recorded_by(&sensors, c.seed).unwrap();
        assert!((degraded.dt - 5e-4).abs() < 1e-12);
        let s = recording_sections(&degraded, &c.setup, &SectionLayout::of(&c.setup.line)).unwrap();
        let worst = s[0]
            .table3
            .iter()
            .zip(&recorded.table3)
            .map(|(a, b)| (a - b).abs() / a.abs().max(b.abs()).max(1e-300))
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{worst}");
        // And the ideal model leaves a recording as it is.
        let same = rec.recorded_by(&SensorModel::default(), 1).unwrap();
        assert!(same.acc == rec.acc && same.x_m == rec.x_m && same.t_s == rec.t_s);
    }
}

#[test]
fn an_asymmetric_strip_shifts_rt_stag_towards_its_lighter_side() {
    // The right half of the graphite heavier: the right sensor moves less, its SAWP falls
    // and `Rt_stag = log10(SAWP_right/SAWP_left)` falls on average along the run. The draw
    // is on a stream of its own, so the rest of the run is the same.
    let clean = short_sc1();
    let mut worn = clean.clone();
    worn.strip_asymmetry_scatter = 0.6;
    let counts = clean.setup.counts().unwrap();
    let (k, a) = (0..20u64)
        .map(|k| {
            (
                k,
                worn.draw(5, 300.0, k, counts)
                    .unwrap()
                    .conditions
                    .strip_asymmetry,
            )
        })
        .find(|(_, a)| *a > 0.3)
        .expect("a draw with the right half heavier");
    let draw = |s: &Scenario| s.draw(5, 300.0, k, counts).unwrap();
    let (d0, d1) = (draw(&clean), draw(&worn));
    assert_eq!(d0.installation, d1.installation);
    assert_eq!(d0.conditions.st_amp, d1.conditions.st_amp);
    assert_eq!(d0.conditions.strip_asymmetry, 0.0);
    assert_eq!(d1.conditions.strip_asymmetry, a);
    let (r0, r1) = (
        simulate(&clean.setup, &d0, clean.faulty_threshold, false).unwrap(),
        simulate(&worn.setup, &d1, worn.faulty_threshold, false).unwrap(),
    );
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    for s in 0..2 {
        let shift = mean(&r1.windows.strips[s].rt) - mean(&r0.windows.strips[s].rt);
        assert!(
            shift < -0.02,
            "strip {s}: asymmetry {a:.2} moved Rt_stag by {shift:+.3}"
        );
    }
    let bad = Scenario::from_toml_str("strip_asymmetry_scatter = 1.0\n").unwrap_err();
    assert!(bad.to_string().contains("strip_asymmetry_scatter"), "{bad}");
}
