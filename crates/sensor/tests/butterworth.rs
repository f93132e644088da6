//! The Butterworth design and filter against `scipy.signal.butter` + `sosfilt`
//! (fixtures/scipy_butter.py made the committed output).

use panhead_sensor::Butterworth;

fn tones(n: usize, fs: f64) -> Vec<f64> {
    let tau = std::f64::consts::TAU;
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (tau * 37.0 * t).sin() + 0.5 * (tau * 1500.0 * t).sin() + 0.2 * (tau * 1900.0 * t).cos()
        })
        .collect()
}

#[test]
fn filtering_matches_scipy() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/scipy_butter.json"
    ))
    .unwrap();
    let fixture: serde_json::Value = serde_json::from_str(&text).unwrap();
    let n = fixture["n"].as_u64().unwrap() as usize;
    let cases = fixture["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 6);
    for case in cases {
        let order = case["order"].as_u64().unwrap() as usize;
        let (fc, fs) = (
            case["cutoff_hz"].as_f64().unwrap(),
            case["sample_hz"].as_f64().unwrap(),
        );
        let want: Vec<f64> = case["output"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let mut got = tones(n, fs);
        Butterworth::low_pass(order, fc, fs)
            .unwrap()
            .filter_inplace(&mut got);
        let worst = got
            .iter()
            .zip(&want)
            .map(|(g, w)| (g - w).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-10, "order {order}, {fc} Hz at {fs} Hz: {worst}");
    }
}
