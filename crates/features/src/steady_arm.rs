//! Steady-arm detection from the peaks and notches of `Rt_stag`, and Table 4's features.

use serde::{Deserialize, Serialize};

use crate::error::FeatureError;
use crate::peaks::find_peaks;
use crate::strip::StripSignals;

/// Detection thresholds (paper Section 5.1.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectionConfig {
    /// Minimum prominence of a peak or notch of `Rt_stag`.
    pub min_prominence: f64,
    /// Minimum width at half prominence (m).
    pub min_width: f64,
    /// Spacing of the window grid (m).
    pub spacing: f64,
}

impl Default for DetectionConfig {
    /// Prominence ≥ 0.15, width ≥ 10 m, windows every 1.25 m.
    fn default() -> Self {
        Self {
            min_prominence: 0.15,
            min_width: 10.0,
            spacing: 1.25,
        }
    }
}

/// Whether a detection is a maximum (wire towards the right sensor) or a minimum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Extremum {
    /// A peak of `Rt_stag`.
    Peak,
    /// A notch (minimum) of `Rt_stag`.
    Notch,
}

/// A detected steady arm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyArm {
    /// Window index on the grid.
    pub window: usize,
    /// Position (m): `first_position + window·spacing`.
    pub position: f64,
    /// Peak or notch.
    pub kind: Extremum,
    /// Prominence of the extremum.
    pub prominence: f64,
    /// Width at half prominence (m).
    pub width: f64,
}

/// Detects steady arms on `rt` (one value per window, the first at `first_position` m),
/// by increasing position.
pub fn detect_steady_arms(
    rt: &[f64],
    first_position: f64,
    config: &DetectionConfig,
) -> Result<Vec<SteadyArm>, FeatureError> {
    if !(config.spacing > 0.0) || !config.spacing.is_finite() {
        return Err(FeatureError::InvalidParameter {
            field: "spacing".into(),
            value: config.spacing,
            allowed: "finite and > 0".into(),
        });
    }
    let min_width = config.min_width / config.spacing;
    let mut arms = Vec::new();
    let neg: Vec<f64> = rt.iter().map(|v| -v).collect();
    for (signal, kind) in [(rt, Extremum::Peak), (&neg[..], Extremum::Notch)] {
        for p in find_peaks(signal, config.min_prominence, min_width)? {
            arms.push(SteadyArm {
                window: p.index,
                position: first_position + p.index as f64 * config.spacing,
                kind,
                prominence: p.prominence,
                width: p.width * config.spacing,
            });
        }
    }
    arms.sort_by_key(|a| a.window);
    Ok(arms)
}

/// Table 4's feature names for two strips `a` and `b`.
pub fn table4_names(a: &str, b: &str) -> Vec<String> {
    vec![
        format!("{a}_rt"),
        format!("{b}_rt"),
        format!("{a}_sawp_right"),
        format!("{a}_sawp_left"),
        format!("{b}_sawp_right"),
        format!("{b}_sawp_left"),
        "st_amp".into(),
        "st_ct".into(),
    ]
}

/// Names of [`table4_deviation`]'s three features for strips `a` and `b`.
pub fn table4_deviation_names(a: &str, b: &str) -> Vec<String> {
    vec![
        "nominal_y_m".into(),
        format!("{a}_rt_dev_m"),
        format!("{b}_rt_dev_m"),
    ]
}

/// Smallest |nominal lateral position| (m) of an arm whose `Rt_stag` sets a run's gain.
const GAIN_MIN_NOMINAL: f64 = 0.02;

/// An extension of Table 4 from the line's nominal geometry, which the classifier needs
/// anyway (paper §5.1.3): per detected arm its nominal lateral position `nominal[i]` (m)
/// and, per strip, the deviation from it that `Rt_stag` indicates, `rt / g − nominal`,
/// where the run's gain `g` (1/m) is the median of `rt / nominal` over its arms at least
/// 2 cm off centre (a least-squares fit through the origin over all arms when fewer than
/// three are; no deviation when the gain is not positive). `rt[s][i]` is strip `s`'s
/// `Rt_stag` at arm `i`. Because `Rt_stag` is close to proportional to the lateral position
/// (Fig. 11), a faulty arm stands out by its deviation, which a tree model cannot easily
/// form from `Rt_stag`, `St_amp` and `St_ct` alone.
pub fn table4_deviation(rt: [&[f64]; 2], nominal: &[f64]) -> Vec<[f64; 3]> {
    let gain = |r: &[f64]| -> f64 {
        let mut ratios: Vec<f64> = r
            .iter()
            .zip(nominal)
            .filter(|(_, n)| n.abs() >= GAIN_MIN_NOMINAL)
            .map(|(v, n)| v / n)
            .collect();
        if ratios.len() >= 3 {
            ratios.sort_by(f64::total_cmp);
            let m = ratios.len() / 2;
            return if ratios.len() % 2 == 1 {
                ratios[m]
            } else {
                0.5 * (ratios[m - 1] + ratios[m])
            };
        }
        let nn: f64 = nominal.iter().map(|n| n * n).sum();
        r.iter().zip(nominal).map(|(v, n)| v * n).sum::<f64>() / nn
    };
    let g = [gain(rt[0]), gain(rt[1])];
    let dev = |s: usize, i: usize| {
        if g[s] > 0.0 && g[s].is_finite() {
            rt[s][i] / g[s] - nominal[i]
        } else {
            0.0
        }
    };
    (0..nominal.len())
        .map(|i| [nominal[i], dev(0, i), dev(1, i)])
        .collect()
}

/// Table 4's 8 features at each detected steady arm: `Rt_stag` of both strips, the four
/// SAWPs, and the nominal stagger amplitude and centre (m).
pub fn table4(
    strips: [&StripSignals; 2],
    arms: &[SteadyArm],
    st_amp: f64,
    st_ct: f64,
) -> Result<Vec<Vec<f64>>, FeatureError> {
    let (ra, rb) = (strips[0].rt_stag()?, strips[1].rt_stag()?);
    if rb.len() != ra.len() {
        return Err(FeatureError::LengthMismatch {
            field: format!("{}.windows", strips[1].name),
            found: rb.len(),
            expected: ra.len(),
        });
    }
    arms.iter()
        .map(|arm| {
            let k = arm.window;
            if k >= ra.len() {
                return Err(FeatureError::InvalidParameter {
                    field: "steady arm window".into(),
                    value: k as f64,
                    allowed: format!("below {}", ra.len()),
                });
            }
            Ok(vec![
                ra[k],
                rb[k],
                strips[0].sawp_right[k],
                strips[0].sawp_left[k],
                strips[1].sawp_right[k],
                strips[1].sawp_left[k],
                st_amp,
                st_ct,
            ])
        })
        .collect()
}

#[cfg(test)]
mod deviation_tests {
    use super::*;

    #[test]
    fn a_displaced_arm_stands_out_by_its_deviation() {
        // Rt = 4.5 per metre of lateral position; arm 3 displaced 6 cm, the others 1 cm or less.
        let nominal = [0.2, -0.2, 0.2, -0.2, 0.2, -0.2];
        let dev = [0.01, -0.005, 0.0, 0.06, 0.0, 0.01];
        let rt: Vec<f64> = nominal
            .iter()
            .zip(&dev)
            .map(|(n, d)| 4.5 * (n + d))
            .collect();
        let rt2: Vec<f64> = rt.iter().map(|v| 0.9 * v).collect();
        let out = table4_deviation([&rt, &rt2], &nominal);
        for (i, row) in out.iter().enumerate() {
            assert_eq!(row[0], nominal[i]);
            // The median gain is within a few per cent of 4.5, so each deviation is close.
            assert!((row[1] - dev[i]).abs() < 0.012, "{i}: {row:?}");
            assert!((row[2] - row[1]).abs() < 1e-12, "the gain cancels");
        }
        assert!(
            out[3][1].abs()
                > 3.0
                    * out
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| *i != 3)
                        .map(|(_, r)| r[1].abs())
                        .fold(0.0, f64::max)
        );
    }

    #[test]
    fn centred_lines_fall_back_to_least_squares_or_zero() {
        // Fewer than three arms off centre: a fit through the origin.
        let nominal = [0.03, 0.0, -0.01];
        let rt = [0.135, 0.0, -0.045];
        let out = table4_deviation([&rt, &rt], &nominal);
        assert!(out.iter().all(|r| r[1].abs() < 1e-12), "{out:?}");
        // All on the centre line: no gain, no deviation, no NaN.
        let out = table4_deviation([&[0.1, -0.1], &[0.1, -0.1]], &[0.0, 0.0]);
        assert!(out.iter().all(|r| r[1] == 0.0 && r[2] == 0.0));
    }
}
