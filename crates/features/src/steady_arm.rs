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
    /// Where the comb's teeth stand, when known before the detections (m: a tooth at every
    /// `teeth + k·span`; e.g. from [`span_phase`] of a signal tied to the line's
    /// supports). With [`span`](Self::span), the comb is not fitted to the detections and
    /// an arm is placed at every tooth however few extrema were found; without, unused.
    /// `None`: the comb is fitted ([`comb_phase`]).
    pub teeth: Option<f64>,
}

impl Default for DetectionConfig {
    /// Prominence ≥ 0.15, width ≥ 10 m, windows every 1.25 m, no span rule.
    fn default() -> Self {
        Self {
            min_prominence: 0.15,
            min_width: 10.0,
            spacing: 1.25,
            span: None,
            teeth: None,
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
    if let Some(t) = config.teeth.filter(|t| !t.is_finite()) {
        return Err(FeatureError::InvalidParameter {
            field: "teeth".into(),
            value: t,
            allowed: "finite (m)".into(),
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
                placed: false,
            });
        }
    }
    arms.sort_by_key(|a| a.window);
    Ok(match config.span {
        Some(span) => {
            let grid = Grid {
                first_position,
                spacing: config.spacing,
                n: rt.len(),
            };
            comb_arms(arms, span, config.teeth, &grid, rt)
        }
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
    match comb_phase(&arms, span) {
        Some(x0) => one_per_tooth(arms, span, x0),
        None => arms,
    }
}

/// [`one_per_span`] on the comb `x0 + k·span` (m) given.
fn one_per_tooth(arms: Vec<SteadyArm>, span: f64, x0: f64) -> Vec<SteadyArm> {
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

/// The window grid of a signal: `n` windows from `first_position`, `spacing` apart (m).
struct Grid {
    first_position: f64,
    spacing: f64,
    n: usize,
}

/// [`one_per_span`] (on the comb `teeth` when given), then an arm placed at every tooth of
/// the comb inside the signal that kept no detection: its window is the tooth's, its kind
/// alternates with the nearest detection's (arms zig-zag), or with none the sign of `rt`
/// there; its prominence and width are 0 and it is marked `placed`. A fitted comb needs
/// [`COMB_MIN_DETECTIONS`] detections; with fewer, returns them as found. The kinds of the
/// found detections are not required to alternate: on a line of little stagger the
/// extrema follow the arms' deviations, not the zig-zag, and still stand at the arms.
fn comb_arms(
    found: Vec<SteadyArm>,
    span: f64,
    teeth: Option<f64>,
    grid: &Grid,
    rt: &[f64],
) -> Vec<SteadyArm> {
    let (kept, x0) = match teeth {
        Some(x0) => (one_per_tooth(found, span, x0), x0),
        None if found.len() < COMB_MIN_DETECTIONS => return found,
        None => {
            let kept = one_per_span(found, span);
            match comb_phase(&kept, span) {
                Some(x0) => (kept, x0),
                None => return kept,
            }
        }
    };
    let Grid {
        first_position,
        spacing,
        n,
    } = *grid;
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
        let window = window as usize;
        let nearest = kept.iter().min_by_key(|a| (tooth(a.position) - k).abs());
        let kind = match nearest {
            Some(a) if (tooth(a.position) - k).rem_euclid(2) == 0 => a.kind,
            Some(a) => match a.kind {
                Extremum::Peak => Extremum::Notch,
                Extremum::Notch => Extremum::Peak,
            },
            None if rt[window] >= 0.0 => Extremum::Peak,
            None => Extremum::Notch,
        };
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

/// Where the component of period `span` (m) of `values` (one per window, the first at
/// `first_position`, `spacing` apart; m) peaks: the `x_h` in `(-span/2, span/2]` of the
/// least-squares fit `m + A·cos(2π(x − x_h)/span)` to the values. `None` when there is
/// none: fewer than three windows, no component of that period, or a bad `span` or
/// `spacing`.
pub fn span_phase(values: &[f64], first_position: f64, spacing: f64, span: f64) -> Option<f64> {
    use std::f64::consts::TAU;
    if values.len() < 3 || !(span > 0.0 && spacing > 0.0 && span.is_finite()) {
        return None;
    }
    // Normal equations of v ≈ m + a·cos t + b·sin t.
    let (mut g, mut r) = ([[0.0; 3]; 3], [0.0; 3]);
    for (k, v) in values.iter().enumerate() {
        let t = TAU * (first_position + k as f64 * spacing) / span;
        let basis = [1.0, t.cos(), t.sin()];
        for i in 0..3 {
            r[i] += basis[i] * v;
            for j in 0..3 {
                g[i][j] += basis[i] * basis[j];
            }
        }
    }
    let [_, a, b] = solve3(g, r)?;
    let x = b.atan2(a) * span / TAU;
    (x.is_finite() && (a != 0.0 || b != 0.0)).then_some(if x <= -span / 2.0 { x + span } else { x })
}

/// `g·u = r` by Cramer's rule; `None` when `g` is singular.
fn solve3(g: [[f64; 3]; 3], r: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(g);
    if !(d.abs() > 1e-12 * g[0][0].powi(3)) {
        return None;
    }
    Some(std::array::from_fn(|c| {
        let mut m = g;
        for (row, v) in m.iter_mut().zip(r) {
            row[c] = v;
        }
        det(m) / d
    }))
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
