//! The assembled catenary: matrices, the initial static problem and static solutions.

use nalgebra::{DMatrix, DVector};

use crate::banded::{BandedCholesky, SymBanded};
use crate::beam;
use crate::config::CatenaryConfig;
use crate::installation::InstallationSample;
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

/// Where a point of a wire lies on the mesh: `w(x) = Σ weights[i]·q[dofs[i]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WirePoint {
    /// The four DoFs of the element `[w₁, θ₁, w₂, θ₂]`.
    pub dofs: [usize; 4],
    /// Hermite shape-function values at the point.
    pub weights: [f64; 4],
}

impl WirePoint {
    /// Vertical position of the wire at the point for the configuration `q`.
    pub fn value(&self, q: &[f64]) -> f64 {
        self.dofs
            .iter()
            .zip(&self.weights)
            .map(|(&d, w)| w * q[d])
            .sum()
    }

    /// Adds a vertical point force `f` (N, up) to the load vector `rhs`.
    pub fn add_force(&self, f: f64, rhs: &mut [f64]) {
        for (&d, w) in self.dofs.iter().zip(&self.weights) {
            rhs[d] += w * f;
        }
    }
}

/// A static equilibrium of the catenary.
#[derive(Debug, Clone)]
pub struct StaticState {
    /// Generalized coordinates: heights (m) and slopes (rad) in the layout's DoF order.
    pub q: Vec<f64>,
    /// Tension of each dropper (N), zero when slack.
    pub dropper_tension: Vec<f64>,
    /// Whether each dropper is slack.
    pub slack: Vec<bool>,
    /// Active-set iterations used.
    pub iterations: usize,
}

/// The catenary model: layout, droppers, supports and the constant system matrices.
///
/// Coordinates `q` are absolute: vertical positions measured from the CW design level
/// (m, positive up) and slopes. The static problem is then `K·q = f_g + f_bal`, with the
/// balancing forces of mast heights, steady arms and dropper lengths (paper Eq. 2).
#[derive(Debug, Clone)]
pub struct Catenary {
    config: CatenaryConfig,
    layout: Layout,
    droppers: Vec<Dropper>,
    supports: Vec<Support>,
    /// Wires, supports, anchors and steady arms (no droppers).
    k_base: SymBanded,
    /// `k_base` plus every dropper.
    stiffness: SymBanded,
    mass: SymBanded,
    /// Gravity and the balancing forces of supports, anchors and steady arms.
    f_base: Vec<f64>,
    nominal: StaticState,
}

const MAX_SLACK_ITERATIONS: usize = 100;

impl Catenary {
    /// Builds the nominal catenary: dropper lengths are designed so that the CW meets
    /// its target heights (Ikeda's method), and the static state is solved.
    pub fn new(config: &CatenaryConfig) -> Result<Self, OclError> {
        Self::build(config, None)
    }

    /// Builds the catenary as installed: the nominal design, then the mast-height and
    /// dropper-length deviations of `sample` applied, then the static state re-solved
    /// (droppers may slacken).
    ///
    /// A dropper made `ΔL` longer keeps the axial stiffness of its designed length: the
    /// installation tolerance (σ 6.6 mm) moves where it goes slack, and the change of
    /// `EA/L` it would bring (under 1 %) is left out, so that the installed line differs
    /// from the nominal one by loads and slack thresholds alone and every run of a study
    /// can share the nominal line's factorization (`panhead-interaction-solver`'s
    /// `StructureVariant`).
    pub fn with_installation(
        config: &CatenaryConfig,
        sample: &InstallationSample,
    ) -> Result<Self, OclError> {
        Self::build(config, Some(sample))
    }

    fn build(
        config: &CatenaryConfig,
        sample: Option<&InstallationSample>,
    ) -> Result<Self, OclError> {
        config.validate()?;
        let layout = Layout::new(config);
        let design = design(config, &layout)?;
        let mut droppers = design.droppers;
        let mut supports = design.supports;
        if let Some(s) = sample {
            s.check_sizes(supports.len() - 2, droppers.len())?;
            let last = supports.len() - 1;
            for (sup, dh) in supports[1..last].iter_mut().zip(&s.mast_height_offsets) {
                sup.mw_rest_height += dh;
            }
            check_dropper_offsets(&droppers, &s.dropper_length_offsets)?;
            for (d, dl) in droppers.iter_mut().zip(&s.dropper_length_offsets) {
                d.length += dl;
            }
        }
        let (k_base, mass, f_base) = assemble(config, &layout, &droppers, &supports);
        let mut stiffness = k_base.clone();
        for d in &droppers {
            add_dropper(&mut stiffness, d);
        }
        let mut cat = Self {
            config: config.clone(),
            layout,
            droppers,
            supports,
            k_base,
            stiffness,
            mass,
            f_base,
            nominal: StaticState {
                q: Vec::new(),
                dropper_tension: Vec::new(),
                slack: Vec::new(),
                iterations: 0,
            },
        };
        cat.nominal = cat.solve_static(&[])?;
        Ok(cat)
    }

    /// The configuration the model was built from.
    pub fn config(&self) -> &CatenaryConfig {
        &self.config
    }

    /// Node layout and DoF numbering.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Number of DoFs.
    pub fn dofs(&self) -> usize {
        self.layout.dofs
    }

    /// The droppers, in increasing `x`.
    pub fn droppers(&self) -> &[Dropper] {
        &self.droppers
    }

    /// The supports, in increasing `x` (the first and last are anchors).
    pub fn supports(&self) -> &[Support] {
        &self.supports
    }

    /// Stiffness matrix `K_c` with every dropper taut (N/m, N, N·m).
    pub fn stiffness(&self) -> &SymBanded {
        &self.stiffness
    }

    /// Mass matrix `M_c`: consistent wire mass, clamps, half droppers and steady arms (kg).
    pub fn mass(&self) -> &SymBanded {
        &self.mass
    }

    /// Rayleigh damping `C_c = α·M_c + β·K_c` (N·s/m).
    pub fn damping(&self) -> SymBanded {
        let mut c = self.mass.clone();
        c.scale_add(
            self.config.damping.alpha,
            self.config.damping.beta,
            &self.stiffness,
        );
        c
    }

    /// Constant load `f_g + f_bal` with every dropper taut: `K_c·q_static = static_load`
    /// when no dropper is slack.
    pub fn static_load(&self) -> Vec<f64> {
        let mut f = self.f_base.clone();
        for d in &self.droppers {
            add_dropper_balance(&mut f, d, 1.0);
        }
        f
    }

    /// The static state under gravity alone.
    pub fn static_state(&self) -> &StaticState {
        &self.nominal
    }

    /// Start and end of the line (m).
    pub fn extent(&self) -> (f64, f64) {
        let s = &self.layout.supports;
        (s[0], s[s.len() - 1])
    }

    /// The mesh point of a wire at `x` (m).
    pub fn point(&self, wire: Wire, x: f64) -> Result<WirePoint, OclError> {
        let (min, max) = self.extent();
        if !(x >= min && x <= max) {
            return Err(OclError::OutsideLine { x, min, max });
        }
        let mesh = self.layout.wire(wire);
        let (i, xi, le) = mesh.element_at(x);
        let (a, b) = (mesh.w_dof[i], mesh.w_dof[i + 1]);
        Ok(WirePoint {
            dofs: [a, a + 1, b, b + 1],
            weights: beam::shape(xi, le),
        })
    }

    /// The CW mesh point at `x` (m), for moving loads.
    pub fn cw_point(&self, x: f64) -> Result<WirePoint, OclError> {
        self.point(Wire::Contact, x)
    }

    /// Static equilibrium under gravity plus `extra` nodal loads (N; empty for none),
    /// with droppers slackening: an active-set iteration removes compressed droppers and
    /// restores stretched ones until the set is consistent.
    pub fn solve_static(&self, extra: &[f64]) -> Result<StaticState, OclError> {
        let n = self.dofs();
        if !extra.is_empty() && extra.len() != n {
            return Err(OclError::WrongLength {
                field: "extra loads".into(),
                found: extra.len(),
                expected: n,
            });
        }
        let mut slack = vec![false; self.droppers.len()];
        for iterations in 1..=MAX_SLACK_ITERATIONS {
            let mut k = self.k_base.clone();
            let mut f = self.f_base.clone();
            for (d, _) in self.droppers.iter().zip(&slack).filter(|(_, s)| !**s) {
                add_dropper(&mut k, d);
                add_dropper_balance(&mut f, d, 1.0);
            }
            if !extra.is_empty() {
                f.iter_mut().zip(extra).for_each(|(a, b)| *a += b);
            }
            let q = k.cholesky()?.solve(&f);
            let new_slack: Vec<bool> = self.droppers.iter().map(|d| d.tension(&q) < 0.0).collect();
            if new_slack == slack {
                let dropper_tension = self
                    .droppers
                    .iter()
                    .zip(&slack)
                    .map(|(d, &s)| if s { 0.0 } else { d.tension(&q) })
                    .collect();
                return Ok(StaticState {
                    q,
                    dropper_tension,
                    slack,
                    iterations,
                });
            }
            slack = new_slack;
        }
        Err(OclError::SlackNotConverged {
            iterations: MAX_SLACK_ITERATIONS,
        })
    }

    /// Static elasticity at `x` (m/N): uplift of the CW at `x` under an upward force
    /// `force` (N) applied there, divided by the force. Droppers may slacken, so the
    /// result depends on `force`; a small force gives the linear elasticity.
    pub fn elasticity(&self, x: f64, force: f64) -> Result<f64, OclError> {
        crate::config::check_min("force", force, 0.0, false)?;
        let p = self.cw_point(x)?;
        let mut extra = vec![0.0; self.dofs()];
        p.add_force(force, &mut extra);
        let loaded = self.solve_static(&extra)?;
        Ok((p.value(&loaded.q) - p.value(&self.nominal.q)) / force)
    }

    /// Installed dropper lengths (m): distance between the clamps in the static state.
    pub fn installed_lengths(&self) -> Vec<f64> {
        let q = &self.nominal.q;
        self.droppers
            .iter()
            .map(|d| q[d.mw_dof] - q[d.cw_dof])
            .collect()
    }

    /// Factorisation of `K_c` (all droppers taut), e.g. for linear static solves.
    pub fn factor_stiffness(&self) -> Result<BandedCholesky, OclError> {
        self.stiffness.cholesky()
    }
}

/// Checks that every dropper of `droppers` stays longer than zero with its installation
/// offset `offsets` (m) added, naming the offset that does not.
pub fn check_dropper_offsets(droppers: &[Dropper], offsets: &[f64]) -> Result<(), OclError> {
    match droppers
        .iter()
        .zip(offsets)
        .find(|(d, dl)| !(d.length + **dl > 0.0))
    {
        Some((_, dl)) => Err(OclError::InvalidParameter {
            field: "dropper_length_offsets".into(),
            value: *dl,
            allowed: "small enough to keep every dropper longer than zero".into(),
        }),
        None => Ok(()),
    }
}

fn add_dropper(k: &mut SymBanded, d: &Dropper) {
    k.add(d.cw_dof, d.cw_dof, d.stiffness);
    k.add(d.mw_dof, d.mw_dof, d.stiffness);
    k.add(d.cw_dof, d.mw_dof, -d.stiffness);
}

/// Balancing force of the dropper's unstretched length, `k_d·L_d·(e_MW − e_CW)`, times `s`.
fn add_dropper_balance(f: &mut [f64], d: &Dropper, s: f64) {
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
fn assemble(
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

struct Design {
    droppers: Vec<Dropper>,
    supports: Vec<Support>,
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
fn design(config: &CatenaryConfig, layout: &Layout) -> Result<Design, OclError> {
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
