//! How a pantograph moves along the line: a constant speed, or a speed profile that is
//! piecewise linear in time or in position (accelerating, braking, a change of speed
//! mid-line), integrated exactly into its position.

use serde::{Deserialize, Serialize};

use crate::error::SolverError;

/// What a profile's knots are given against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileBasis {
    /// Knots `[t_s, speed_kmh]`: time since the run's start (s), so constant acceleration
    /// between knots.
    Time,
    /// Knots `[x_m, speed_kmh]`: the pantograph's reference position along the line (m),
    /// so the speed changes linearly with distance between knots.
    Position,
}

/// A pantograph's speed along a run.
///
/// The speed is linear between knots and holds the first knot's value before it and the
/// last knot's after it; one knot is a constant speed. Speeds are never negative (the
/// pantograph does not reverse), so the position never decreases.
///
/// ```
/// use panhead_interaction_solver::SpeedProfile;
/// // Braking from 200 to 150 km/h between x = 300 m and x = 500 m.
/// let p = SpeedProfile::over_position(vec![[300.0, 200.0], [500.0, 150.0]]);
/// let t = p.trajectory(100.0).unwrap();
/// assert!((t.speed_kmh(0.0) - 200.0).abs() < 1e-12);
/// assert!((t.speed_kmh(t.time_at(400.0)) - 175.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedProfile {
    /// What the first value of each knot is.
    pub basis: ProfileBasis,
    /// The knots `[t_s or x_m, speed_kmh]`, strictly increasing in their first value
    /// (times ≥ 0 s); speeds finite and ≥ 0 km/h, > 0 against position.
    pub points: Vec<[f64; 2]>,
}

impl SpeedProfile {
    /// A constant speed (km/h).
    pub fn constant(speed_kmh: f64) -> Self {
        Self {
            basis: ProfileBasis::Time,
            points: vec![[0.0, speed_kmh]],
        }
    }

    /// Knots `[t_s, speed_kmh]`.
    pub fn over_time(points: Vec<[f64; 2]>) -> Self {
        Self {
            basis: ProfileBasis::Time,
            points,
        }
    }

    /// Knots `[x_m, speed_kmh]`.
    pub fn over_position(points: Vec<[f64; 2]>) -> Self {
        Self {
            basis: ProfileBasis::Position,
            points,
        }
    }

    /// The highest speed of the profile (km/h).
    pub fn max_speed_kmh(&self) -> f64 {
        self.points.iter().map(|p| p[1]).fold(0.0, f64::max)
    }

    /// Checks the knots; `field` names the profile in errors.
    pub fn validate(&self, field: &str) -> Result<(), SolverError> {
        let bad = |what: String, value: f64, allowed: &str| SolverError::InvalidParameter {
            field: format!("{field}.{what}"),
            value,
            allowed: allowed.into(),
        };
        if self.points.is_empty() {
            return Err(bad("points".into(), 0.0, "at least one knot"));
        }
        for (i, p) in self.points.iter().enumerate() {
            if !p[0].is_finite() || (self.basis == ProfileBasis::Time && p[0] < 0.0) {
                let allowed = match self.basis {
                    ProfileBasis::Time => "finite and ≥ 0 s",
                    ProfileBasis::Position => "finite (m)",
                };
                return Err(bad(format!("points[{i}][0]"), p[0], allowed));
            }
            // A standing pantograph is a constant speed of zero; a pantograph that moves
            // never reverses, and against position it never stops either.
            let moving = self.basis == ProfileBasis::Position && self.points.len() > 1;
            if !(p[1].is_finite() && (p[1] > 0.0 || (p[1] == 0.0 && !moving))) {
                let allowed = if moving {
                    "finite and > 0 km/h (against position a pantograph cannot stop)"
                } else {
                    "finite and ≥ 0 km/h (a pantograph does not reverse)"
                };
                return Err(bad(format!("points[{i}][1]"), p[1], allowed));
            }
            if i > 0 && p[0] <= self.points[i - 1][0] {
                return Err(bad(
                    format!("points[{i}][0]"),
                    p[0],
                    "above the previous knot's (strictly increasing)",
                ));
            }
        }
        Ok(())
    }

    /// The motion of a pantograph whose reference is at `start` (m) at t = 0.
    pub fn trajectory(&self, start: f64) -> Result<Trajectory, SolverError> {
        self.validate("speed")?;
        let ms = |p: &[f64; 2]| p[1] / 3.6;
        let mut pieces = Vec::with_capacity(self.points.len() + 1);
        match self.basis {
            ProfileBasis::Time => {
                // Constant speed up to the first knot, constant acceleration between
                // knots, constant speed after the last.
                let first = &self.points[0];
                let (mut t, mut x) = (0.0, start);
                if first[0] > 0.0 {
                    pieces.push(Piece::new(0.0, x, ms(first), 0.0, 0.0));
                    x += ms(first) * first[0];
                    t = first[0];
                }
                for w in self.points.windows(2) {
                    let (v0, v1, h) = (ms(&w[0]), ms(&w[1]), w[1][0] - w[0][0]);
                    let a = (v1 - v0) / h;
                    pieces.push(Piece::new(t, x, v0, a, 0.0));
                    x += v0 * h + 0.5 * a * h * h;
                    t = w[1][0];
                }
                pieces.push(Piece::new(
                    t,
                    x,
                    ms(&self.points[self.points.len() - 1]),
                    0.0,
                    0.0,
                ));
            }
            ProfileBasis::Position => {
                let speed_at = |x: f64| -> f64 {
                    let p = &self.points;
                    if x <= p[0][0] {
                        return ms(&p[0]);
                    }
                    for w in p.windows(2) {
                        if x < w[1][0] {
                            let f = (x - w[0][0]) / (w[1][0] - w[0][0]);
                            return ms(&w[0]) + f * (ms(&w[1]) - ms(&w[0]));
                        }
                    }
                    ms(&p[p.len() - 1])
                };
                let (mut t, mut x) = (0.0, start);
                // Knots ahead of the start, then the constant speed after the last.
                let ahead: Vec<[f64; 2]> = self
                    .points
                    .iter()
                    .filter(|p| p[0] > start)
                    .copied()
                    .collect();
                for k in &ahead {
                    let (v0, v1) = (speed_at(x), ms(k));
                    let g = (v1 - v0) / (k[0] - x);
                    let piece = Piece::new(t, x, v0, 0.0, g);
                    t += piece.time_to(k[0]);
                    x = k[0];
                    pieces.push(piece);
                }
                pieces.push(Piece::new(t, x, speed_at(x), 0.0, 0.0));
            }
        }
        let constant = pieces.iter().all(|p| p.a == 0.0 && p.g == 0.0)
            && pieces.windows(2).all(|w| w[0].v0 == w[1].v0);
        Ok(Trajectory { pieces, constant })
    }
}

/// One piece of a trajectory from time `t0`, position `x0` and speed `v0` (m/s): constant
/// acceleration `a` (m/s²), or a speed growing with distance at rate `g` (1/s, so
/// `v = v0·e^{g·τ}`), or neither (constant speed).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    t0: f64,
    x0: f64,
    v0: f64,
    a: f64,
    g: f64,
}

impl Piece {
    fn new(t0: f64, x0: f64, v0: f64, a: f64, g: f64) -> Self {
        Self { t0, x0, v0, a, g }
    }

    fn position(&self, t: f64) -> f64 {
        let tau = t - self.t0;
        if self.g != 0.0 {
            self.x0 + self.v0 * (self.g * tau).exp_m1() / self.g
        } else {
            self.x0 + self.v0 * tau + 0.5 * self.a * tau * tau
        }
    }

    fn speed(&self, t: f64) -> f64 {
        let tau = t - self.t0;
        if self.g != 0.0 {
            self.v0 * (self.g * tau).exp()
        } else {
            self.v0 + self.a * tau
        }
    }

    /// Time after `t0` at which the piece reaches `x` (≥ `x0`).
    fn time_to(&self, x: f64) -> f64 {
        let d = x - self.x0;
        if self.g != 0.0 {
            (self.g * d / self.v0).ln_1p() / self.g
        } else if self.a != 0.0 {
            // The root of x0 + v0·τ + a·τ²/2 = x that is reached first, in the stable form.
            2.0 * d / (self.v0 + (self.v0 * self.v0 + 2.0 * self.a * d).sqrt())
        } else {
            d / self.v0
        }
    }
}

/// A pantograph's reference position and speed against time, for t ≥ 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pieces: Vec<Piece>,
    /// Whether the speed is the same throughout (asked every step).
    constant: bool,
}

impl Trajectory {
    fn piece(&self, t: f64) -> &Piece {
        let i = self.pieces.partition_point(|p| p.t0 <= t);
        &self.pieces[i.saturating_sub(1)]
    }

    fn piece_at(&self, x: f64) -> &Piece {
        let i = self.pieces.partition_point(|p| p.x0 <= x);
        &self.pieces[i.saturating_sub(1)]
    }

    /// Reference position (m) at time `t` (s).
    pub fn position(&self, t: f64) -> f64 {
        self.piece(t).position(t)
    }

    /// Speed (m/s) at time `t` (s).
    pub fn speed(&self, t: f64) -> f64 {
        self.piece(t).speed(t)
    }

    /// Speed (km/h) at time `t` (s).
    pub fn speed_kmh(&self, t: f64) -> f64 {
        3.6 * self.speed(t)
    }

    /// The time (s) at which the reference reaches position `x` (m), at or after the start.
    pub fn time_at(&self, x: f64) -> f64 {
        let p = self.piece_at(x);
        p.t0 + p.time_to(x)
    }

    /// Whether the speed is the same throughout.
    pub fn is_constant(&self) -> bool {
        self.constant
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates the speed by the trapezoidal rule on a fine grid.
    fn integrated(t: &Trajectory, start: f64, end: f64) -> f64 {
        let n = 200_000;
        let h = end / n as f64;
        let mut x = start;
        for i in 0..n {
            let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
            x += 0.5 * h * (t.speed(a) + t.speed(b));
        }
        x
    }

    #[test]
    fn constant_speed_is_a_straight_line() {
        let t = SpeedProfile::constant(180.0).trajectory(10.0).unwrap();
        assert!(t.is_constant());
        assert!((t.position(2.0) - 110.0).abs() < 1e-12);
        assert!((t.time_at(60.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn time_profile_matches_its_integral_and_kinematics() {
        // 100 → 200 km/h over 10 s from t = 2 s, then braking to 150 km/h at t = 20 s.
        let p = SpeedProfile::over_time(vec![[2.0, 100.0], [12.0, 200.0], [20.0, 150.0]]);
        let t = p.trajectory(5.0).unwrap();
        assert!((t.speed_kmh(7.0) - 150.0).abs() < 1e-9);
        assert!((t.speed_kmh(30.0) - 150.0).abs() < 1e-9);
        // Constant acceleration: x = x0 + v0·τ + a·τ²/2.
        let (v0, a) = (100.0 / 3.6, (100.0 / 3.6) / 10.0);
        let x12 = 5.0 + v0 * 2.0 + v0 * 10.0 + 0.5 * a * 100.0;
        assert!((t.position(12.0) - x12).abs() < 1e-9);
        for end in [1.0, 7.5, 12.0, 19.0, 25.0] {
            assert!((t.position(end) - integrated(&t, 5.0, end)).abs() < 1e-6);
            assert!((t.time_at(t.position(end)) - end).abs() < 1e-9);
        }
    }

    #[test]
    fn position_profile_is_linear_in_distance() {
        let p = SpeedProfile::over_position(vec![[100.0, 300.0], [400.0, 200.0], [500.0, 250.0]]);
        let t = p.trajectory(150.0).unwrap();
        // At the start the speed is interpolated: 300 − 100·50/300 km/h.
        assert!((t.speed_kmh(0.0) - (300.0 - 100.0 * 50.0 / 300.0)).abs() < 1e-9);
        for x in [200.0, 350.0, 400.0, 450.0, 700.0] {
            let tx = t.time_at(x);
            assert!((t.position(tx) - x).abs() < 1e-9, "x = {x}");
            let expected = if x <= 400.0 {
                300.0 - 100.0 * (x - 100.0) / 300.0
            } else if x <= 500.0 {
                200.0 + 50.0 * (x - 400.0) / 100.0
            } else {
                250.0
            };
            assert!((t.speed_kmh(tx) - expected).abs() < 1e-9, "x = {x}");
        }
        let end = t.time_at(700.0);
        assert!((integrated(&t, 150.0, end) - 700.0).abs() < 1e-6);
    }

    #[test]
    fn bad_knots_are_named() {
        let cases = [
            SpeedProfile::over_time(vec![]),
            SpeedProfile::over_time(vec![[0.0, -5.0]]),
            SpeedProfile::over_time(vec![[-1.0, 5.0]]),
            SpeedProfile::over_position(vec![[10.0, 5.0], [10.0, 6.0]]),
            SpeedProfile::over_position(vec![[f64::NAN, 5.0]]),
        ];
        let fields = [
            "speed.points",
            "speed.points[0][1]",
            "speed.points[0][0]",
            "speed.points[1][0]",
            "speed.points[0][0]",
        ];
        for (p, f) in cases.iter().zip(fields) {
            match p.trajectory(0.0) {
                Err(SolverError::InvalidParameter { field, .. }) => assert_eq!(field, f),
                other => panic!("{p:?}: {other:?}"),
            }
        }
    }
}
