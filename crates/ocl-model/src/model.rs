//! The assembled catenary: matrices, the initial static problem and static solutions.

use crate::banded::{BandedCholesky, SymBanded};
use crate::beam;
use crate::config::CatenaryConfig;
use crate::design::{add_dropper, add_dropper_balance, assemble, design};
use crate::installation::InstallationSample;
use crate::layout::{Layout, Wire};
use crate::OclError;

pub use crate::design::{cw_target_height, Dropper, Support};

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
