//! Steady-arm detection from the peaks and notches of `Rt_stag`: the paper's rule, one arm
//! per span on a comb fitted to the detections, and the matching of detections to arms.

use serde::{Deserialize, Serialize};

use crate::error::FeatureError;
use crate::peaks::find_peaks;

/// Detection thresholds (paper Section 5.1.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectionConfig {
    /// Minimum prominence of a peak or notch of `Rt_stag`.
    pub min_prominence: f64,
    /// Minimum width at half prominence (m).
    pub min_width: f64,
    /// Spacing of the window grid (m).
    pub spacing: f64,
    /// The line's span (m) when its supports are evenly spaced: at most one detection per
    /// span is kept, on a comb of that period fitted to the run ([`one_per_span`]), and
    /// an arm is placed at every tooth that kept none (prominence 0). `None`: every
    /// extremum that passes the thresholds (the paper's rule).
    pub span: Option<f64>,
}

impl Default for DetectionConfig {
    /// Prominence ≥ 0.15, width ≥ 10 m, windows every 1.25 m, no span rule.
    fn default() -> Self {
        Self {
            min_prominence: 0.15,
            min_width: 10.0,
            spacing: 1.25,
            span: None,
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
    /// Placed on a tooth of the comb of the spans that kept no extremum, rather than
    /// found (then prominence and width are 0; [`DetectionConfig::span`]).
    pub placed: bool,
}

/// Detects steady arms on `rt` (one value per window, the first at `first_position` m),
/// by increasing position.
pub fn detect_steady_arms(
    rt: &[f64],
    first_position: f64,
    config: &DetectionConfig,
) -> Result<Vec<SteadyArm>, FeatureError> {
    for (field, value) in [("spacing", Some(config.spacing)), ("span", config.span)] {
        match value {
            Some(v) if !(v > 0.0) || !v.is_finite() => {
                return Err(FeatureError::InvalidParameter {
                    field: field.into(),
                    value: v,
                    allowed: "finite and > 0".into(),
                })
            }
            _ => {}
        }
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
                placed: false,
            });
        }
    }
    arms.sort_by_key(|a| a.window);
    Ok(match config.span {
        Some(span) => comb_arms(arms, span, first_position, config.spacing, rt.len()),
        None => arms,
    })
}

/// The fewest detections a comb is fitted to: below this many, [`detect_steady_arms`]
/// keeps what it found and places nothing.
pub const COMB_MIN_DETECTIONS: usize = 3;

/// Where the teeth of a comb of period `span` (m) through the detections `arms` stand:
/// the phase `x0` (m, in `(-span/2, span/2]`) with a tooth at every `x0 + k·span`. It is
/// the prominence-weighted circular mean of the positions, refined on the detections
/// within a quarter span of the first estimate; `None` without a detection of positive
/// prominence.
pub fn comb_phase(arms: &[SteadyArm], span: f64) -> Option<f64> {
    use std::f64::consts::TAU;
    let phase = |keep: &dyn Fn(&SteadyArm) -> bool| {
        let (mut s, mut c) = (0.0, 0.0);
        for a in arms.iter().filter(|a| keep(a)) {
            let t = TAU * a.position / span;
            s += a.prominence * t.sin();
            c += a.prominence * t.cos();
        }
        (s != 0.0 || c != 0.0).then(|| s.atan2(c) * span / TAU)
    };
    let first = phase(&|_| true)?;
    Some(phase(&|a| tooth_offset(a.position, first, span).abs() <= span / 4.0).unwrap_or(first))
}

/// Signed distance (m) of `x` from the nearest tooth of the comb `x0 + k·span`.
fn tooth_offset(x: f64, x0: f64, span: f64) -> f64 {
    let d = (x - x0) / span;
    (d - d.round()) * span
}

/// Keeps at most one of `arms` per span: steady arms stand one per span, so the
/// detections lie on a comb of period `span` (m, phase [`comb_phase`]). Each tooth keeps
/// its most prominent detection within a quarter span; detections farther from every
/// tooth are dropped. Returns them by position.
pub fn one_per_span(arms: Vec<SteadyArm>, span: f64) -> Vec<SteadyArm> {
    let Some(x0) = comb_phase(&arms, span) else {
        return arms;
    };
    let mut teeth: std::collections::BTreeMap<i64, SteadyArm> = Default::default();
    for a in arms {
        if tooth_offset(a.position, x0, span).abs() > span / 4.0 {
            continue;
        }
        let tooth = ((a.position - x0) / span).round() as i64;
        let slot = teeth.entry(tooth).or_insert(a);
        if a.prominence > slot.prominence {
            *slot = a;
        }
    }
    teeth.into_values().collect()
}

/// [`one_per_span`], then an arm placed at every tooth of the comb inside the signal
/// (`n` windows from `first_position`, `spacing` apart) that kept no detection: its
/// window is the tooth's, its kind alternates with the nearest detection's (arms zig-zag),
/// its prominence and width are 0 and it is marked `placed`. Needs
/// [`COMB_MIN_DETECTIONS`] detections; with fewer, returns them as found. The kinds of
/// the found detections are not required to alternate: on a line of little stagger the
/// extrema follow the arms' deviations, not the zig-zag, and still stand at the arms.
fn comb_arms(
    found: Vec<SteadyArm>,
    span: f64,
    first_position: f64,
    spacing: f64,
    n: usize,
) -> Vec<SteadyArm> {
    if found.len() < COMB_MIN_DETECTIONS {
        return found;
    }
    let kept = one_per_span(found, span);
    let Some(x0) = comb_phase(&kept, span) else {
        return kept;
    };
    let tooth = |x: f64| ((x - x0) / span).round() as i64;
    let last = first_position + (n.max(1) - 1) as f64 * spacing;
    // More teeth than windows: a span below the grid's spacing has nowhere to place arms
    // (and the loop below stays bounded by the signal).
    if (last - first_position) / span > n as f64 {
        return kept;
    }
    let mut arms = kept.clone();
    for k in tooth(first_position)..=tooth(last) {
        let x = x0 + k as f64 * span;
        let window = ((x - first_position) / spacing).round();
        if window < 0.0 || window >= n as f64 || kept.iter().any(|a| tooth(a.position) == k) {
            continue;
        }
        let nearest = kept
            .iter()
            .min_by_key(|a| (tooth(a.position) - k).abs())
            .expect("kept holds at least the comb's detections");
        let kind = match ((tooth(nearest.position) - k).rem_euclid(2), nearest.kind) {
            (0, kind) => kind,
            (_, Extremum::Peak) => Extremum::Notch,
            (_, Extremum::Notch) => Extremum::Peak,
        };
        let window = window as usize;
        arms.push(SteadyArm {
            window,
            position: first_position + window as f64 * spacing,
            kind,
            prominence: 0.0,
            width: 0.0,
            placed: true,
        });
    }
    arms.sort_by_key(|a| a.window);
    arms
}

/// The one rule that matches detected steady arms to the true ones: each detection, in
/// order, takes the nearest arm not yet taken within `tolerance` (m) of it; with `sides`,
/// only an arm on the side its kind shows (`sides[i] > 0` for a peak, the wire towards the
/// right sensor; `< 0` for a notch). `arms_x` are the arms' positions (m). Returns each
/// detection's arm index, `None` for a false detection.
pub fn match_arms(
    found: &[SteadyArm],
    arms_x: &[f64],
    sides: Option<&[f64]>,
    tolerance: f64,
) -> Vec<Option<usize>> {
    let mut taken = vec![false; arms_x.len()];
    found
        .iter()
        .map(|d| {
            let side_ok = |i: usize| match (sides, d.kind) {
                (None, _) => true,
                (Some(s), Extremum::Peak) => s[i] > 0.0,
                (Some(s), Extremum::Notch) => s[i] < 0.0,
            };
            let best = (0..arms_x.len())
                .filter(|&i| !taken[i] && side_ok(i) && (arms_x[i] - d.position).abs() <= tolerance)
                .min_by(|&a, &b| {
                    (arms_x[a] - d.position)
                        .abs()
                        .total_cmp(&(arms_x[b] - d.position).abs())
                });
            if let Some(i) = best {
                taken[i] = true;
            }
            best
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detections_take_the_nearest_free_arm_within_the_tolerance() {
        let at = |position: f64, kind| SteadyArm {
            window: 0,
            position,
            kind,
            prominence: 1.0,
            width: 10.0,
            placed: false,
        };
        let arms = [100.0, 155.0, 210.0];
        let found = [
            at(104.0, Extremum::Peak),
            at(101.0, Extremum::Peak),
            at(170.0, Extremum::Peak),
            at(300.0, Extremum::Notch),
            at(208.0, Extremum::Peak),
        ];
        // Any kind: 100 m taken first by the detection at 104 m, so 101 m finds none.
        assert_eq!(
            match_arms(&found, &arms, None, 13.75),
            [Some(0), None, None, None, Some(2)]
        );
        // Sides: the arm at 210 m is left of the centre, so a peak does not take it.
        let sides = [1.0, -1.0, -1.0];
        assert_eq!(
            match_arms(&found, &arms, Some(&sides), 13.75),
            [Some(0), None, None, None, None]
        );
        assert_eq!(match_arms(&found, &arms, None, 20.0)[2], Some(1));
    }
}
