//! Power spectral density of an evenly sampled signal, in the wavelength domain.

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use serde::{Deserialize, Serialize};

use crate::error::{check_finite, check_min, WaveletError};

/// One-sided PSD: density at each positive spatial frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Spatial frequency (cycles per unit of the spacing, e.g. 1/m), `k/(N·Δ)`, k = 1…N/2.
    pub frequency: Vec<f64>,
    /// Wavelength (unit of the spacing, e.g. m): `1/frequency`.
    pub wavelength: Vec<f64>,
    /// Density (signal unit² × spacing unit): `2·|X_k|²·Δ/N`, halved at Nyquist.
    pub density: Vec<f64>,
}

/// Periodogram of `x` sampled every `spacing` after removing its mean.
///
/// Normalised so that `Σ density·Δf` equals the variance of `x` (Parseval), with
/// `Δf = 1/(N·spacing)`. Used for the PSD of wavelet power per scale (paper Eq. 19) and
/// of the windowed SAWP (Table 3, features 11–18).
pub fn periodogram(x: &[f64], spacing: f64) -> Result<Spectrum, WaveletError> {
    check_min("spacing", spacing, 0.0, false)?;
    check_finite("signal", x)?;
    let n = x.len();
    if n < 2 {
        return Err(WaveletError::InvalidParameter {
            field: "signal length".into(),
            value: n as f64,
            allowed: "at least 2 samples".into(),
        });
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(v - mean, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let half = n / 2;
    let df = 1.0 / (n as f64 * spacing);
    let mut out = Spectrum {
        frequency: Vec::with_capacity(half),
        wavelength: Vec::with_capacity(half),
        density: Vec::with_capacity(half),
    };
    for (k, c) in buf.iter().enumerate().take(half + 1).skip(1) {
        let two_sided = c.norm_sqr() * spacing / n as f64;
        let nyquist = n % 2 == 0 && k == half;
        out.frequency.push(k as f64 * df);
        out.wavelength.push(1.0 / (k as f64 * df));
        out.density
            .push(if nyquist { two_sided } else { 2.0 * two_sided });
    }
    Ok(out)
}

/// Welch's average of modified periodograms of `x` sampled every `spacing`: segments of
/// `segment` samples overlapping by `segment/2` (rounded down), each with its mean removed and a periodic Hann
/// window; one-sided and normalised as [`periodogram`] (the density integrates to the
/// windowed variance), the zero frequency left out. Segments that would run past the end
/// are dropped. The same as `scipy.signal.welch(x, fs=1/spacing, nperseg=segment)` from
/// its second bin on.
///
/// Averaging trades frequency resolution (`1/(segment·spacing)`) for a density whose
/// relative scatter falls as one over the square root of the number of segments, which
/// is what a peak search needs.
pub fn welch(x: &[f64], spacing: f64, segment: usize) -> Result<Spectrum, WaveletError> {
    check_min("spacing", spacing, 0.0, false)?;
    check_finite("signal", x)?;
    if segment < 2 || segment > x.len() {
        return Err(WaveletError::InvalidParameter {
            field: "segment".into(),
            value: segment as f64,
            allowed: format!("2 to the signal's {} samples", x.len()),
        });
    }
    let n = segment;
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos())
        .collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::new().plan_fft_forward(n);
    let mut buf = vec![Complex::new(0.0, 0.0); n];
    let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    let half = n / 2;
    let mut sum = vec![0.0; half];
    let step = n - n / 2; // overlap n/2 samples, as scipy rounds it
    let segments = (x.len() - n) / step + 1;
    for s in 0..segments {
        let part = &x[s * step..s * step + n];
        let mean = part.iter().sum::<f64>() / n as f64;
        for ((b, v), w) in buf.iter_mut().zip(part).zip(&window) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process_with_scratch(&mut buf, &mut scratch);
        for (acc, c) in sum.iter_mut().zip(&buf[1..=half]) {
            *acc += c.norm_sqr();
        }
    }
    let df = 1.0 / (n as f64 * spacing);
    let scale = spacing / (power * segments as f64);
    let mut out = Spectrum {
        frequency: Vec::with_capacity(half),
        wavelength: Vec::with_capacity(half),
        density: Vec::with_capacity(half),
    };
    for (i, acc) in sum.iter().enumerate() {
        let k = i + 1;
        let nyquist = n % 2 == 0 && k == half;
        out.frequency.push(k as f64 * df);
        out.wavelength.push(1.0 / (k as f64 * df));
        out.density
            .push(if nyquist { 1.0 } else { 2.0 } * acc * scale);
    }
    Ok(out)
}
