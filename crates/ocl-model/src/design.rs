//! The catenary's parts (droppers, supports) and how they are put together: the wire,
//! dropper and support matrices, and the pre-sag design that finds the dropper lengths giving the contact wire its target shape.

use nalgebra::{DMatrix, DVector};

use crate::banded::SymBanded;
use crate::beam;
use crate::config::CatenaryConfig;
use crate::layout::{Layout, Wire};
use crate::OclError;

/// A dropper: a bar between the MW and the CW that carries tension only.
#[derive(Debug, Clone, PartialEq)]
pub struct Dropper {
    /// Longitudinal position (m).
    pub x: f64,
    /// Span (0-based) and position in the span (0-based).
    pub span: usize,
    /// Index within the span, 0-based (dropper "1" of the standard is 0).
    pub index_in_span: usize,
    /// DoF of the CW vertical position at the clamp.
    pub cw_dof: usize,
    /// DoF of the MW vertical position at the clamp.
    pub mw_dof: usize,
    /// Unstretched length `L_d` (m).
    pub length: f64,
    /// Axial stiffness `EA/L_d` (N/m).
    pub stiffness: f64,
    /// Mass (kg), half lumped at each clamp.
    pub mass: f64,
}

impl Dropper {
    /// Tension (N) for the configuration `q`, negative when the bar would be compressed.
    pub fn tension(&self, q: &[f64]) -> f64 {
        self.stiffness * (q[self.mw_dof] - q[self.cw_dof] - self.length)
    }
}

/// A mast position: the MW support spring and, at intermediate masts, the steady arm.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// Longitudinal position (m).
    pub x: f64,
    /// `true` for the two end anchors that pin both wires.
    pub anchor: bool,
    /// DoF of the MW vertical position.
    pub mw_dof: usize,
    /// DoF of the CW vertical position.
    pub cw_dof: usize,
    /// Stiffness of the MW support spring (N/m).
    pub mw_stiffness: f64,
    /// Unloaded height of the MW support spring (m): the mast height `h_mast`.
    pub mw_rest_height: f64,
    /// Stiffness of the CW spring (N/m): steady arm, or anchor at the ends.
    pub cw_stiffness: f64,
    /// Unloaded height of the CW spring (m).
    pub cw_rest_height: f64,
}

pub(crate) fn add_dropper(k: &mut SymBanded, d: &Dropper) {
    k.add(d.cw_dof, d.cw_dof, d.stiffness);
    k.add(d.mw_dof, d.mw_dof, d.stiffness);
    k.add(d.cw_dof, d.mw_dof, -d.stiffness);
}

/// Balancing force of the dropper's unstretched length, `k_d·L_d·(e_MW − e_CW)`, times `s`.
pub(crate) fn add_dropper_balance(f: &mut [f64], d: &Dropper, s: f64) {
    f[d.mw_dof] += s * d.stiffness * d.length;
    f[d.cw_dof] -= s * d.stiffness * d.length;
}

/// Wire matrices and uniform gravity of one wire into `k`, `m`, `f`.
fn assemble_wire(
    config: &CatenaryConfig,
    layout: &Layout,
    wire: Wire,
    k: &mut SymBanded,
    m: &mut SymBanded,
    f: &mut [f64],
) {
    let w = match wire {
        Wire::Contact => &config.contact_wire,
        Wire::Messenger => &config.messenger_wire,
    };
    let mesh = layout.wire(wire);
    beam::assemble_wire(&mesh.x, &mesh.w_dof, w, config.gravity, k, m, f);
}

/// Nodal point weights of clamps and half droppers (N, downward is negative).
fn clamp_loads(config: &CatenaryConfig, droppers: &[Dropper], f: &mut [f64], wire: Wire) {
    for d in droppers {
        let (dof, clamp) = match wire {
            Wire::Contact => (d.cw_dof, config.clamps.contact_wire_mass),
            Wire::Messenger => (d.mw_dof, config.clamps.messenger_wire_mass),
        };
        f[dof] -= (clamp + 0.5 * d.mass) * config.gravity;
    }
}

/// `(K without droppers, M, f_g + support/anchor/steady-arm balancing forces)`.
pub(crate) fn assemble(
    config: &CatenaryConfig,
    layout: &Layout,
    droppers: &[Dropper],
    supports: &[Support],
) -> (SymBanded, SymBanded, Vec<f64>) {
    let (n, kd) = (layout.dofs, layout.half_bandwidth);
    let mut k = SymBanded::zeros(n, kd);
    let mut m = SymBanded::zeros(n, kd);
    let mut f = vec![0.0; n];
    for wire in [Wire::Contact, Wire::Messenger] {
        assemble_wire(config, layout, wire, &mut k, &mut m, &mut f);
        clamp_loads(config, droppers, &mut f, wire);
    }
    for d in droppers {
        m.add(
            d.cw_dof,
            d.cw_dof,
            config.clamps.contact_wire_mass + 0.5 * d.mass,
        );
        m.add(
            d.mw_dof,
            d.mw_dof,
            config.clamps.messenger_wire_mass + 0.5 * d.mass,
        );
    }
    for s in supports {
        k.add(s.mw_dof, s.mw_dof, s.mw_stiffness);
        f[s.mw_dof] += s.mw_stiffness * s.mw_rest_height;
        k.add(s.cw_dof, s.cw_dof, s.cw_stiffness);
        f[s.cw_dof] += s.cw_stiffness * s.cw_rest_height;
        if !s.anchor {
            m.add(s.cw_dof, s.cw_dof, config.steady_arm.mass);
        }
    }
    (k, m, f)
}

pub(crate) struct Design {
    pub(crate) droppers: Vec<Dropper>,
    pub(crate) supports: Vec<Support>,
}

/// CW target height (m, from the design level) at a dropper `x_in_span` from its support.
pub fn cw_target_height(config: &CatenaryConfig, x_in_span: f64) -> f64 {
    let p = &config.geometry.dropper_positions;
    let (x1, x9) = (p[0], p[p.len() - 1]);
    if x_in_span <= x1 || x_in_span >= x9 {
        0.0
    } else {
        -4.0 * config.geometry.presag * (x_in_span - x1) * (x9 - x_in_span) / (x9 - x1).powi(2)
    }
}

/// Point loads at `dofs` that put those DoFs at `targets` on the structure `k`, loaded by
/// `f`: returns `(loads, displacement)`.
fn loads_for_targets(
    k: &SymBanded,
    f: &[f64],
    dofs: &[usize],
    targets: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), OclError> {
    let chol = k.cholesky()?;
    let q0 = chol.solve(f);
    let m = dofs.len();
    let mut influence = Vec::with_capacity(m);
    let mut g = DMatrix::zeros(m, m);
    for (j, &dj) in dofs.iter().enumerate() {
        let mut e = vec![0.0; k.order()];
        e[dj] = 1.0;
        chol.solve_inplace(&mut e);
        for (i, &di) in dofs.iter().enumerate() {
            g[(i, j)] = e[di];
        }
        influence.push(e);
    }
    let rhs = DVector::from_iterator(m, dofs.iter().zip(targets).map(|(&d, t)| t - q0[d]));
    let loads = g
        .lu()
        .solve(&rhs)
        .ok_or_else(|| OclError::Design("singular dropper influence matrix".into()))?;
    let mut q = q0;
    for (load, e) in loads.iter().zip(&influence) {
        q.iter_mut().zip(e).for_each(|(a, b)| *a += load * b);
    }
    Ok((loads.iter().copied().collect(), q))
}

/// The initial static problem (Ikeda): dropper tensions that give the CW its target
/// shape; the MW shape under those tensions with the MW at the encumbrance at every mast;
/// the dropper lengths from both shapes. Dropper self-weight depends on the lengths, so
/// the three steps repeat until the lengths settle.
pub(crate) fn design(config: &CatenaryConfig, layout: &Layout) -> Result<Design, OclError> {
    let (n, kd) = (layout.dofs, layout.half_bandwidth);
    let g = &config.geometry;
    let enc = g.encumbrance;
    let ea = config.dropper.axial_stiffness;
    let nsup = layout.supports.len();
    let mut droppers: Vec<Dropper> = layout
        .droppers
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let span = i / g.dropper_positions.len();
            let index_in_span = i % g.dropper_positions.len();
            let length = enc + cw_target_height(config, g.dropper_positions[index_in_span]);
            Dropper {
                x,
                span,
                index_in_span,
                cw_dof: layout.cw.w_dof[layout.cw.node_at(x)],
                mw_dof: layout.mw.w_dof[layout.mw.node_at(x)],
                length,
                stiffness: ea / length,
                mass: config.dropper.linear_mass * length,
            }
        })
        .collect();
    let sup_dofs = |mesh: &crate::layout::WireMesh| -> Vec<usize> {
        layout
            .supports
            .iter()
            .map(|&x| mesh.w_dof[mesh.node_at(x)])
            .collect()
    };
    let (cw_sup, mw_sup) = (sup_dofs(&layout.cw), sup_dofs(&layout.mw));
    let anchor_k = config.support.anchor_stiffness;
    let mut result = None;
    for _ in 0..50 {
        // Step 1: the CW alone, held by the droppers and the two end anchors.
        let mut k = SymBanded::zeros(n, kd);
        let mut m = SymBanded::zeros(n, kd);
        let mut f = vec![0.0; n];
        assemble_wire(config, layout, Wire::Contact, &mut k, &mut m, &mut f);
        clamp_loads(config, &droppers, &mut f, Wire::Contact);
        for &d in [cw_sup[0], cw_sup[nsup - 1]].iter() {
            k.add(d, d, anchor_k);
        }
        // Unconstrained MW DoFs must not make K singular: pin them while solving the CW.
        for &d in &layout.mw.w_dof {
            k.add(d, d, 1.0);
            k.add(d + 1, d + 1, 1.0);
        }
        let mut dofs: Vec<usize> = droppers.iter().map(|d| d.cw_dof).collect();
        let mut targets: Vec<f64> = droppers
            .iter()
            .map(|d| cw_target_height(config, g.dropper_positions[d.index_in_span]))
            .collect();
        dofs.extend([cw_sup[0], cw_sup[nsup - 1]]);
        targets.extend([0.0, 0.0]);
        let (cw_loads, q_cw) = loads_for_targets(&k, &f, &dofs, &targets)?;
        let tensions = &cw_loads[..droppers.len()];
        if let Some((i, t)) = tensions.iter().enumerate().find(|(_, t)| **t <= 0.0) {
            let d = &droppers[i];
            return Err(OclError::Design(format!(
                "dropper {} of span {} (x = {} m) would need a compressive force {t:.1} N \
                 to hold the contact wire at its design height: the wires' weight, presag and \
                 dropper positions do not fit together",
                d.index_in_span + 1,
                d.span + 1,
                d.x
            )));
        }
        // Step 2: the MW under the dropper tensions, at the encumbrance at every mast.
        let mut k = SymBanded::zeros(n, kd);
        let mut f = vec![0.0; n];
        assemble_wire(config, layout, Wire::Messenger, &mut k, &mut m, &mut f);
        clamp_loads(config, &droppers, &mut f, Wire::Messenger);
        for (d, t) in droppers.iter().zip(tensions) {
            f[d.mw_dof] -= t;
        }
        let sup_k: Vec<f64> = (0..nsup)
            .map(|s| {
                if s == 0 || s == nsup - 1 {
                    anchor_k
                } else {
                    config.support.stiffness
                }
            })
            .collect();
        for (&d, &ks) in mw_sup.iter().zip(&sup_k) {
            k.add(d, d, ks);
        }
        for &d in &layout.cw.w_dof {
            k.add(d, d, 1.0);
            k.add(d + 1, d + 1, 1.0);
        }
        let (mw_loads, q_mw) = loads_for_targets(&k, &f, &mw_sup, &vec![enc; nsup])?;
        // Step 3: lengths, with the bar's stretch under its tension removed.
        let mut change: f64 = 0.0;
        for (d, t) in droppers.iter_mut().zip(tensions) {
            let installed = q_mw[d.mw_dof] - q_cw[d.cw_dof];
            let length = ea * installed / (ea + t);
            change = change.max((length - d.length).abs());
            d.length = length;
            d.stiffness = ea / length;
            d.mass = config.dropper.linear_mass * installed;
        }
        let supports: Vec<Support> = (0..nsup)
            .map(|s| {
                let anchor = s == 0 || s == nsup - 1;
                let cw_stiffness = if anchor {
                    anchor_k
                } else {
                    config.steady_arm.stiffness
                };
                let cw_rest_height = if anchor {
                    cw_loads[droppers.len() + usize::from(s != 0)] / anchor_k
                } else {
                    q_cw[cw_sup[s]]
                };
                Support {
                    x: layout.supports[s],
                    anchor,
                    mw_dof: mw_sup[s],
                    cw_dof: cw_sup[s],
                    mw_stiffness: sup_k[s],
                    mw_rest_height: mw_loads[s] / sup_k[s],
                    cw_stiffness,
                    cw_rest_height,
                }
            })
            .collect();
        result = Some(supports);
        if change < 1e-12 {
            break;
        }
    }
    Ok(Design {
        droppers,
        supports: result.expect("at least one design iteration"),
    })
}
