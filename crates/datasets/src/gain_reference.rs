//! A run's own calibration of its sensors' right/left gain ratio (issue #30, item 3).
//!
//! A strip's right and left sensors with gains `g_r`, `g_l` scale their SAWP by `g²` at
//! every frequency, so every `Rt_stag` of the run moves by the same `2·log10(g_r/g_l)`:
//! Table 3's level features then read a shifted stagger centre. Below the strip's rigid
//! modes the panhead heaves on its frame as one body and both sensors see almost the same
//! acceleration wherever the wire is (at 0.7–1.5 Hz `Rt_stag` moves by −0.28 to −0.85 per
//! metre of centre, against +4.8 to +6.1 in the SAWP band; `docs/robustness.md`), so the mean
//! `Rt_stag` of that band is the gain offset itself. [`balance`] divides it out of the
//! SAWP band's signals: the result depends on the gains only through `g_r·g_l`.

use panhead_features::StripSignals;
use panhead_wavelet::{MovingWindow, ScaleBand, WaveletError};
use serde::{Deserialize, Serialize};

use crate::error::DatasetError;

/// The band whose mean `Rt_stag` over a run calibrates the run's right/left gain ratio
/// (`[setup.processing.gain_reference]`; empty, the values of [`GainReference::default`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GainReference {
    /// Lowest frequency (Hz).
    pub fmin: f64,
    /// Highest frequency (Hz), below the strips' rigid heave mode (4.8 Hz).
    pub fmax: f64,
    /// Scale spacing δj (octaves).
    pub dj: f64,
}

impl Default for GainReference {
    /// 0.7–1.5 Hz, δj = 1/12: above the span-passing frequency at 100 km/h (0.5 Hz), well
    /// below the heave mode, its longest period (1/0.7 Hz = 1.4 s) well inside a 14-span
    /// run at 300 km/h (9 s).
    fn default() -> Self {
        Self {
            fmin: 0.7,
            fmax: 1.5,
            dj: 1.0 / 12.0,
        }
    }
}

impl GainReference {
    /// The band of scales.
    pub fn band(&self) -> ScaleBand {
        ScaleBand {
            fmin: self.fmin,
            fmax: self.fmax,
            dj: self.dj,
        }
    }

    /// Checks the band (the wavelet crate's rules, the fields named `gain_reference.*`).
    pub fn validate(&self) -> Result<(), DatasetError> {
        self.band().validate().map_err(|e| match e {
            WaveletError::InvalidParameter {
                field,
                value,
                allowed,
            } => WaveletError::InvalidParameter {
                field: format!("gain_reference.{field}"),
                value,
                allowed,
            }
            .into(),
            other => other.into(),
        })
    }
}

/// The gain offset `c` (log10 of the right/left power ratio) of one strip: the mean over
/// `section`'s windows of `Rt_stag` in the reference band, from the per-sample reference
/// SAWP of the right and left sensors at positions `x`.
pub fn offset(
    window: &MovingWindow,
    x: &[f64],
    right: &[f64],
    left: &[f64],
    section: (f64, f64),
) -> Result<f64, DatasetError> {
    let signals = StripSignals {
        name: "gain_reference".into(),
        sawp_right: window.apply(x, right, section.0, section.1)?.mean,
        sawp_left: window.apply(x, left, section.0, section.1)?.mean,
    };
    let rt = signals.rt_stag()?;
    Ok(rt.iter().sum::<f64>() / rt.len() as f64)
}

/// Divides the gain offset `c` out of a strip's per-sample SAWP: the right sensor's by
/// `10^(c/2)`, the left's times it, so `Rt_stag` moves by `−c` and the geometric mean of
/// the two levels stays.
pub fn balance(c: f64, sawp_right: &mut [f64], sawp_left: &mut [f64]) {
    let k = 10f64.powf(0.5 * c);
    sawp_right.iter_mut().for_each(|v| *v /= k);
    sawp_left.iter_mut().for_each(|v| *v *= k);
}

/// The same for a strip's raw samples: the offset `c` stands for an amplitude ratio
/// `g_r/g_l = 10^(c/2)`, so the right sensor's samples are divided by `10^(c/4)` and the
/// left's multiplied by it; both then carry the gain `√(g_r·g_l)` and `a_r ± a_l` separate
/// the strip's symmetric and antisymmetric motion again (the strip-mass estimate).
pub fn balance_samples(c: f64, right: &[f64], left: &[f64]) -> [Vec<f64>; 2] {
    let k = 10f64.powf(0.25 * c);
    [
        right.iter().map(|v| v / k).collect(),
        left.iter().map(|v| v * k).collect(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balancing_removes_a_constant_offset_of_rt_stag() {
        let (mut r, mut l): (Vec<f64>, Vec<f64>) = (vec![4.0, 8.0, 2.0], vec![1.0, 2.0, 4.0]);
        let before: Vec<f64> = r.iter().zip(&l).map(|(r, l)| (r / l).log10()).collect();
        let (g0, gl) = (r[0] * l[0], r[2] * l[2]);
        balance(0.3, &mut r, &mut l);
        for ((b, r), l) in before.iter().zip(&r).zip(&l) {
            assert!(((r / l).log10() - (b - 0.3)).abs() < 1e-12);
        }
        assert!((r[0] * l[0] - g0).abs() < 1e-12 && (r[2] * l[2] - gl).abs() < 1e-12);
    }

    #[test]
    fn balanced_samples_have_the_geometric_mean_gain() {
        let (gr, gl) = (1.1, 0.9);
        let x = [1.0, -2.0, 0.5];
        let (r, l): (Vec<f64>, Vec<f64>) = (
            x.iter().map(|v| gr * v).collect(),
            x.iter().map(|v| gl * v).collect(),
        );
        // The offset a gain pair gives in power: 2·log10(g_r/g_l).
        let [r, l] = balance_samples(2.0 * (gr / gl).log10(), &r, &l);
        let g = (gr * gl).sqrt();
        for ((r, l), x) in r.iter().zip(&l).zip(&x) {
            assert!((r - g * x).abs() < 1e-12 && (l - g * x).abs() < 1e-12);
        }
    }

    #[test]
    fn a_bad_reference_band_names_its_field() {
        let bad = GainReference {
            fmin: 2.0,
            fmax: 1.0,
            ..GainReference::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("gain_reference.fmax"), "{e}");
        assert!(GainReference::default().validate().is_ok());
    }
}
