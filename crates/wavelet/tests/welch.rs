//! Welch's PSD against committed `scipy.signal.welch` output
//! (`tests/fixtures/make_welch.py`), Parseval, and its bad input.

use panhead_wavelet::{welch, WaveletError};

const DT: f64 = 0.25e-3;

fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/tests/fixtures/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn signal() -> Vec<f64> {
    fixture("wavelet_signal.csv")
        .lines()
        .map(|l| l.trim().parse().unwrap())
        .collect()
}

#[test]
fn matches_scipy_for_odd_even_and_long_segments() {
    let x = signal();
    let rows: Vec<[f64; 3]> = fixture("welch_scipy.csv")
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    for segment in [255usize, 256, 1000] {
        let want: Vec<_> = rows.iter().filter(|r| r[0] as usize == segment).collect();
        let got = welch(&x, DT, segment).unwrap();
        assert_eq!(got.frequency.len(), want.len(), "segment {segment}");
        let peak = want.iter().map(|r| r[2]).fold(0.0, f64::max);
        for (k, r) in want.iter().enumerate() {
            assert!(
                (got.frequency[k] - r[1]).abs() < 1e-9 * r[1],
                "segment {segment} bin {k}"
            );
            assert!(
                (got.density[k] - r[2]).abs() < 1e-10 * peak,
                "segment {segment} bin {k}: {} against scipy's {}",
                got.density[k],
                r[2]
            );
        }
    }
}

#[test]
fn a_sine_between_bins_keeps_its_power() {
    // Hann-windowed segments: Σ density·Δf is the variance for a signal whose power lies
    // away from zero frequency (A²/2 for a sine of amplitude A).
    let n = 40_000;
    let x: Vec<f64> = (0..n)
        .map(|i| 2.0 * (std::f64::consts::TAU * 123.4 * i as f64 * DT).sin())
        .collect();
    let s = welch(&x, DT, 1024).unwrap();
    let df = s.frequency[0];
    let total: f64 = s.density.iter().sum::<f64>() * df;
    assert!((total - 2.0).abs() < 2e-3, "{total}");
    let peak = (0..s.density.len())
        .max_by(|&a, &b| s.density[a].total_cmp(&s.density[b]))
        .unwrap();
    assert!((s.frequency[peak] - 123.4).abs() < df);
}

#[test]
fn bad_input_is_an_error() {
    let x = signal();
    for segment in [0, 1, x.len() + 1] {
        assert!(matches!(
            welch(&x, DT, segment),
            Err(WaveletError::InvalidParameter { ref field, .. }) if field == "segment"
        ));
    }
    assert!(welch(&x, 0.0, 256).is_err());
    let mut nan = x.clone();
    nan[7] = f64::NAN;
    assert!(welch(&nan, DT, 256).is_err());
}
