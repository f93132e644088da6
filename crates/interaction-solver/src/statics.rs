//! The static problems, derived from what a [`Structure`] gives: its rest state, its
//! state under point forces on the contact wire, and a pantograph's operating height.
//!
//! Each solves `K_S·q = f_S + f_extra`, where `K_S` and `f_S` are the taut stiffness and
//! constant load less the elastic terms of the tension-only elements in the slack set `S`,
//! and iterates `S` (those elongated below their length) until it repeats. The iteration
//! starts from the rest state's set, whose factor is kept.

use panhead_ocl_model::banded::{BandedCholesky, SymBanded};

use crate::error::SolverError;
use crate::structure::{Structure, StructurePoint, TensionOnly};

/// Active-set iterations allowed in one static solve.
const MAX_ITERATIONS: usize = 100;

/// Points over a period for the operating height.
const HEIGHT_POINTS: usize = 12;

/// A structure's static problems, with its rest state solved.
#[derive(Debug, Clone)]
pub(crate) struct Statics {
    stiffness: SymBanded,
    load: Vec<f64>,
    members: Vec<TensionOnly>,
    rest: Vec<f64>,
    rest_slack: Vec<bool>,
    rest_factor: BandedCholesky,
}

impl Statics {
    /// Checks `structure` ([`check`]) and solves its rest state.
    pub fn new(structure: &dyn Structure) -> Result<Self, SolverError> {
        check(structure)?;
        let members = structure.tension_only();
        let mut s = Self {
            stiffness: structure.stiffness().clone(),
            load: structure.constant_load(),
            rest_slack: vec![false; members.len()],
            members,
            rest: Vec::new(),
            rest_factor: structure.stiffness().cholesky()?,
        };
        // From every member taut (the factor just made), to the rest state's set.
        let taut = s.rest_slack.clone();
        let (rest, slack) = s.solve_from(&taut, &[])?;
        if slack != s.rest_slack {
            s.rest_factor = s.matrix(&slack).cholesky()?;
        }
        s.rest = rest;
        s.rest_slack = slack;
        Ok(s)
    }

    /// The rest state `q₀`.
    pub fn rest(&self) -> &[f64] {
        &self.rest
    }

    /// The static state under upward point forces `(x, F)` (m, N) on the contact wire.
    pub fn under(
        &self,
        structure: &dyn Structure,
        loads: &[(f64, f64)],
    ) -> Result<Vec<f64>, SolverError> {
        let mut extra = vec![0.0; self.load.len()];
        for &(x, f) in loads {
            checked_point(structure, x)?.add_force(f, &mut extra);
        }
        Ok(self.solve_from(&self.rest_slack, &extra)?.0)
    }

    /// Mean height (m) of the contact wire under a static upward `force` (N) moved over
    /// one period of the structure from `x` (within the line): where a pantograph pressing
    /// with that force rides on average. Without a period, the height at `x`.
    pub fn operating_height(
        &self,
        structure: &dyn Structure,
        x: f64,
        force: f64,
    ) -> Result<f64, SolverError> {
        let Some(period) = structure.period() else {
            let q = self.under(structure, &[(x, force)])?;
            return Ok(checked_point(structure, x)?.value(&q));
        };
        let (start, end) = structure.extent();
        let x0 = x.min(end - period).max(start);
        let mut sum = 0.0;
        for k in 0..HEIGHT_POINTS {
            let xk = x0 + period * (k as f64 + 0.5) / HEIGHT_POINTS as f64;
            let q = self.under(structure, &[(xk, force)])?;
            sum += checked_point(structure, xk)?.value(&q);
        }
        Ok(sum / HEIGHT_POINTS as f64)
    }

    /// `K_S` for the slack set `slack`.
    fn matrix(&self, slack: &[bool]) -> SymBanded {
        let mut k = self.stiffness.clone();
        for (m, _) in self.members.iter().zip(slack).filter(|(_, s)| **s) {
            k.add(m.top, m.top, -m.stiffness);
            k.add(m.bottom, m.bottom, -m.stiffness);
            k.add(m.top.min(m.bottom), m.top.max(m.bottom), m.stiffness);
        }
        k
    }

    /// The active-set iteration from the slack set `slack`: the state and its set.
    fn solve_from(
        &self,
        slack: &[bool],
        extra: &[f64],
    ) -> Result<(Vec<f64>, Vec<bool>), SolverError> {
        let mut slack = slack.to_vec();
        for _ in 0..MAX_ITERATIONS {
            // A slack member's share of the constant load, `k·L` up at its top and down
            // at its bottom, is taken out with its stiffness.
            let mut f = self.load.clone();
            for (m, _) in self.members.iter().zip(&slack).filter(|(_, s)| **s) {
                f[m.top] -= m.stiffness * m.length;
                f[m.bottom] += m.stiffness * m.length;
            }
            if !extra.is_empty() {
                f.iter_mut().zip(extra).for_each(|(a, b)| *a += b);
            }
            let q = if slack == self.rest_slack {
                self.rest_factor.solve(&f)
            } else {
                self.matrix(&slack).cholesky()?.solve(&f)
            };
            let now: Vec<bool> = self
                .members
                .iter()
                .map(|m| m.elongation(&q) < 0.0)
                .collect();
            if now == slack {
                return Ok((q, slack));
            }
            slack = now;
        }
        Err(SolverError::StaticNotConverged {
            iterations: MAX_ITERATIONS,
        })
    }
}

/// The structure's contact point at `x`, its DoFs checked against the structure's size.
pub(crate) fn checked_point(
    structure: &dyn Structure,
    x: f64,
) -> Result<StructurePoint, SolverError> {
    let p = structure.contact_point(x)?;
    let n = structure.dofs();
    match p.dofs().iter().find(|&&d| d >= n) {
        Some(&d) => Err(SolverError::InvalidParameter {
            field: format!("contact point at x = {x} m: DoF"),
            value: d as f64,
            allowed: format!("below the structure's {n} DoFs"),
        }),
        None => Ok(p),
    }
}

/// Checks that what `structure` gives fits together: sizes, indices, damping.
pub(crate) fn check(structure: &dyn Structure) -> Result<(), SolverError> {
    let n = structure.dofs();
    let bad = |field: &str, value: f64, allowed: String| {
        Err(SolverError::InvalidParameter {
            field: format!("structure {field}"),
            value,
            allowed,
        })
    };
    if n == 0 {
        return bad("dofs", 0.0, "at least 1".into());
    }
    let (mass, stiffness) = (structure.mass(), structure.stiffness());
    for (name, order) in [
        ("mass order", mass.order()),
        ("stiffness order", stiffness.order()),
    ] {
        if order != n {
            return bad(name, order as f64, format!("the structure's {n} DoFs"));
        }
    }
    let load = structure.constant_load();
    if load.len() != n {
        return bad("constant load length", load.len() as f64, format!("{n}"));
    }
    if let Some(v) = load.iter().find(|v| !v.is_finite()) {
        return bad("constant load", *v, "finite".into());
    }
    let (alpha, beta) = structure.rayleigh();
    for (name, v) in [("Rayleigh alpha", alpha), ("Rayleigh beta", beta)] {
        if !(v.is_finite() && v >= 0.0) {
            return bad(name, v, "finite and ≥ 0".into());
        }
    }
    let (start, end) = structure.extent();
    if !(start.is_finite() && end.is_finite() && end > start) {
        return bad(
            "extent end",
            end,
            format!("finite and above its start {start}"),
        );
    }
    let kd = stiffness.half_bandwidth();
    for (i, m) in structure.tension_only().iter().enumerate() {
        let field = format!("tension-only element {i}");
        if m.top.max(m.bottom) >= n {
            return bad(
                &format!("{field} DoF"),
                m.top.max(m.bottom) as f64,
                format!("below {n}"),
            );
        }
        if m.top.abs_diff(m.bottom) > kd {
            return bad(
                &format!("{field} reach"),
                m.top.abs_diff(m.bottom) as f64,
                format!("within the stiffness half-bandwidth {kd}"),
            );
        }
        if !(m.stiffness.is_finite() && m.stiffness > 0.0 && m.length.is_finite()) {
            return bad(
                &format!("{field} stiffness"),
                m.stiffness,
                "finite and > 0, length finite".into(),
            );
        }
    }
    if let Some(&(x, d)) = structure.observed().iter().find(|o| o.1 >= n) {
        return bad(
            &format!("observed point at x = {x} m: DoF"),
            d as f64,
            format!("below {n}"),
        );
    }
    Ok(())
}
