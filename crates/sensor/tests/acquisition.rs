//! Each part of the sensor chain against what it must do analytically.

use panhead_sensor::{Acquisition, Butterworth, SensorError, SensorModel};

const TAU: f64 = std::f64::consts::TAU;

fn tone(n: usize, dt: f64, f: f64, amp: f64) -> Vec<f64> {
    (0..n)
        .map(|i| amp * (TAU * f * i as f64 * dt).sin())
        .collect()
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn white_noise_has_its_rms() {
    let m = SensorModel {
        noise_rms: 0.1,
        ..SensorModel::default()
    };
    let acq = Acquisition::new(&m, 1e-4).unwrap();
    let out = acq.record(&vec![0.0; 200_000], 3, 1).unwrap();
    let mean = out.iter().sum::<f64>() / out.len() as f64;
    assert!((rms(&out) - 0.1).abs() < 0.002, "{}", rms(&out));
    assert!(mean.abs() < 0.001, "{mean}");
    // Another sensor of the same run records other noise; the same one the same.
    assert_ne!(out, acq.record(&vec![0.0; 200_000], 3, 2).unwrap());
    assert_eq!(out, acq.record(&vec![0.0; 200_000], 3, 1).unwrap());
}

#[test]
fn gain_bias_and_drift_are_each_sensors_own() {
    let m = SensorModel {
        gain_error: 0.1,
        bias_rms: 0.3,
        drift_rms: 0.05,
        ..SensorModel::default()
    };
    let dt = 1e-3;
    let acq = Acquisition::new(&m, dt).unwrap();
    let (mut gains, mut biases) = (Vec::new(), Vec::new());
    for sensor in 0..2000 {
        let (d, _) = m.draw(11, sensor);
        let out = acq.record(&[2.0; 50], 11, sensor).unwrap();
        for (k, v) in out.iter().enumerate() {
            let want = d.gain * 2.0 + d.bias + d.drift * k as f64 * dt;
            assert!((v - want).abs() < 1e-12);
        }
        assert!((0.9..=1.1).contains(&d.gain));
        gains.push(d.gain);
        biases.push(d.bias);
    }
    // U(0.9, 1.1): mean 1, σ 0.1/√3; N(0, 0.3).
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let sd = |x: &[f64]| {
        let m = mean(x);
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
    };
    assert!((mean(&gains) - 1.0).abs() < 0.004);
    assert!((sd(&gains) - 0.1 / 3f64.sqrt()).abs() < 0.003);
    assert!((sd(&biases) - 0.3).abs() < 0.015);
}

#[test]
fn a_delay_shifts_the_signal_against_the_clock() {
    let m = SensorModel {
        time_offset_s: 0.01,
        ..SensorModel::default()
    };
    let dt = 1e-4;
    let acq = Acquisition::new(&m, dt).unwrap();
    let a = tone(5000, dt, 5.0, 1.0);
    for sensor in 0..5 {
        let tau = m.draw(9, sensor).0.delay_s;
        assert!(tau.abs() <= 0.01);
        let out = acq.record(&a, 9, sensor).unwrap();
        // Away from the held ends, sin(2π·5·(t − τ)) up to linear interpolation
        // (|error| ≤ (ω·dt)²/8).
        for k in 200..4800 {
            let want = (TAU * 5.0 * (k as f64 * dt - tau)).sin();
            assert!((out[k] - want).abs() < 1.3e-6, "{k}");
        }
    }
}

#[test]
fn the_recorder_filters_then_samples_at_its_rate() {
    // 10 kHz to 1 kHz, 4th order at 0.8 of 500 Hz: a 50 Hz tone passes, a 700 Hz tone
    // (which would alias to 300 Hz) is attenuated by the filter's gain there.
    let (dt, fs) = (1e-4, 1000.0);
    let m = SensorModel {
        sampling_hz: Some(fs),
        ..SensorModel::default()
    };
    let acq = Acquisition::new(&m, dt).unwrap();
    assert_eq!(acq.output_dt(), 1e-3);
    let filter = Butterworth::low_pass(4, 400.0, 1e4).unwrap();
    for (f, lo) in [(50.0, 0.99), (700.0, 0.0)] {
        let out = acq.record(&tone(40_000, dt, f, 1.0), 0, 0).unwrap();
        assert_eq!(out.len(), 4000);
        let steady = &out[500..];
        let amp = rms(steady) * 2f64.sqrt();
        let want = filter.gain_at(f, 1e4);
        assert!(want >= lo);
        assert!(
            (amp - want).abs() < 0.01 * want.max(0.01),
            "{f} Hz: {amp} vs {want}"
        );
    }
    // Positions known exactly are read at the ticks.
    let x: Vec<f64> = (0..40_000).map(|i| 80.0 * i as f64 * dt).collect();
    let xs = acq.resample(&x);
    assert_eq!(xs.len(), 4000);
    for (k, v) in xs.iter().enumerate() {
        assert!((v - 80.0 * k as f64 * 1e-3).abs() < 1e-9);
    }
    // A rate that does not divide the source's: 4 kHz to 3 kHz.
    let m = SensorModel {
        sampling_hz: Some(3000.0),
        ..SensorModel::default()
    };
    let acq = Acquisition::new(&m, 0.25e-3).unwrap();
    assert_eq!(acq.output_len(4001), 3001);
}

#[test]
fn clipping_and_quantization_follow_the_adc() {
    let m = SensorModel {
        range_m_s2: Some(10.0),
        bits: Some(8),
        ..SensorModel::default()
    };
    let acq = Acquisition::new(&m, 1e-3).unwrap();
    let a = tone(2000, 1e-3, 3.0, 14.0);
    let out = acq.record(&a, 0, 0).unwrap();
    let step = 20.0 / 256.0;
    for (v, x) in out.iter().zip(&a) {
        let want = x.clamp(-10.0, 10.0);
        assert!(
            (v - want).abs() <= step / 2.0 + 1e-12
                || (*x >= 10.0 - step / 2.0 && *v == 10.0 - step)
        );
        assert!((v / step - (v / step).round()).abs() < 1e-9);
    }
    // A range that half the samples exceed or more is far too small.
    let m = SensorModel {
        range_m_s2: Some(1.0),
        ..SensorModel::default()
    };
    let acq = Acquisition::new(&m, 1e-3).unwrap();
    let mut a = vec![5.0; 50];
    a.extend([0.5; 51]);
    assert!(acq.record(&a, 0, 3).is_ok());
    a[50] = 5.0;
    match acq.record(&a, 0, 3) {
        Err(SensorError::Clipped {
            sensor: 3,
            clipped: 51,
            samples: 101,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_models_name_their_field() {
    for (text, field) in [
        ("noise_rms = -0.1", "sensors.noise_rms"),
        ("bias_rms = nan", "sensors.bias_rms"),
        ("drift_rms = -1", "sensors.drift_rms"),
        ("gain_error = 1.0", "sensors.gain_error"),
        ("gain_error = -0.1", "sensors.gain_error"),
        ("time_offset_s = 2", "sensors.time_offset_s"),
        ("sampling_hz = 0", "sensors.sampling_hz"),
        ("sampling_hz = 5000", "sensors.sampling_hz"),
        (
            "sampling_hz = 1000\nanti_alias_order = 0",
            "sensors.anti_alias_order",
        ),
        ("anti_alias_cutoff = 1.0", "sensors.anti_alias_cutoff"),
        ("range_m_s2 = 0", "sensors.range_m_s2"),
        ("range_m_s2 = 500\nbits = 1", "sensors.bits"),
        ("range_m_s2 = 500\nbits = 33", "sensors.bits"),
        ("bits = 16", "sensors.bits"),
    ] {
        let m: SensorModel = toml::from_str(text).unwrap();
        // The simulation's 4 kHz (0.25 ms).
        match Acquisition::new(&m, 0.25e-3) {
            Err(SensorError::InvalidParameter { field: f, .. }) => assert_eq!(f, field, "{text}"),
            other => panic!("{text}: {other:?}"),
        }
    }
    let acq = Acquisition::new(&SensorModel::default(), 1e-3).unwrap();
    assert!(matches!(
        acq.record(&[1.0], 0, 0),
        Err(SensorError::TooShort(1))
    ));
    assert!(matches!(
        acq.record(&[1.0, f64::NAN], 0, 0),
        Err(SensorError::NonFinite { index: 1, .. })
    ));
    assert!(toml::from_str::<SensorModel>("noise = 1").is_err());
}
