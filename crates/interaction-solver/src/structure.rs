//! What the solver needs of a structure: the narrow interface to the catenary.
//!
//! An outside model implements [`Structure`] with this crate's vocabulary only
//! ([`SymBanded`], [`StructurePoint`], [`TensionOnly`]); the static
//! problems (rest state, state under contact forces, operating height) are derived by the
//! solver from what the trait gives ([`crate::Simulation::static_state`]).

use panhead_ocl_model::banded::SymBanded;
use panhead_ocl_model::{Catenary, InstallationSample, WirePoint};

use crate::SolverError;

/// A tension-only bar (a dropper): elastic force `k·e`, `e = q[top] − q[bottom] − length`,
/// plus its share `β·k·ė` of the structure's Rayleigh damping; it is slack, and carries
/// nothing, while that total force would be compressive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionOnly {
    /// DoF of the upper end (MW).
    pub top: usize,
    /// DoF of the lower end (CW).
    pub bottom: usize,
    /// Axial stiffness (N/m).
    pub stiffness: f64,
    /// Unstretched length (m).
    pub length: f64,
}

impl TensionOnly {
    /// Elongation `q[top] − q[bottom] − length` (m): negative means slack.
    pub fn elongation(&self, q: &[f64]) -> f64 {
        q[self.top] - q[self.bottom] - self.length
    }
}

/// The most DoFs a [`StructurePoint`] may combine.
pub const MAX_POINT_DOFS: usize = 8;

/// Where the contact wire lies at a point: `w(x) = Σ weights[i]·q[dofs[i]]`, and where a
/// point force there goes (the same weights). One to [`MAX_POINT_DOFS`] terms, stored
/// inline so that the solver's steps never allocate for them: two for a linear element,
/// four for a Hermite beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructurePoint {
    dofs: [usize; MAX_POINT_DOFS],
    weights: [f64; MAX_POINT_DOFS],
    len: usize,
}

impl StructurePoint {
    /// A point from its `(dof, weight)` terms; an error for none, more than
    /// [`MAX_POINT_DOFS`], or a weight that is not finite.
    pub fn new(terms: &[(usize, f64)]) -> Result<Self, SolverError> {
        if terms.is_empty() || terms.len() > MAX_POINT_DOFS {
            return Err(SolverError::InvalidParameter {
                field: "contact point terms".into(),
                value: terms.len() as f64,
                allowed: format!("1 to {MAX_POINT_DOFS}"),
            });
        }
        if let Some((k, &(_, w))) = terms.iter().enumerate().find(|(_, t)| !t.1.is_finite()) {
            return Err(SolverError::InvalidParameter {
                field: format!("contact point weight {k}"),
                value: w,
                allowed: "finite".into(),
            });
        }
        Ok(Self::filled(terms.iter().copied()))
    }

    /// The difference `q[a] − q[b]` (a tension-only element's elongation rate, say).
    pub(crate) fn pair(a: usize, b: usize) -> Self {
        Self::filled([(a, 1.0), (b, -1.0)].into_iter())
    }

    /// The point of `terms` (at most [`MAX_POINT_DOFS`], checked by the callers).
    fn filled(terms: impl ExactSizeIterator<Item = (usize, f64)>) -> Self {
        let mut p = Self {
            dofs: [0; MAX_POINT_DOFS],
            weights: [0.0; MAX_POINT_DOFS],
            len: terms.len(),
        };
        for (k, (d, w)) in terms.enumerate() {
            p.dofs[k] = d;
            p.weights[k] = w;
        }
        p
    }

    /// The DoFs.
    pub fn dofs(&self) -> &[usize] {
        &self.dofs[..self.len]
    }

    /// The weights, one per DoF.
    pub fn weights(&self) -> &[f64] {
        &self.weights[..self.len]
    }

    /// The `(dof, weight)` terms.
    pub fn terms(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.dofs()
            .iter()
            .copied()
            .zip(self.weights().iter().copied())
    }

    /// Height of the wire at the point for the configuration `q`.
    pub fn value(&self, q: &[f64]) -> f64 {
        self.terms().map(|(d, w)| w * q[d]).sum()
    }

    /// Adds a point force `f` (N, up) to the load vector `rhs`.
    pub fn add_force(&self, f: f64, rhs: &mut [f64]) {
        for (d, w) in self.terms() {
            rhs[d] += w * f;
        }
    }
}

impl From<WirePoint> for StructurePoint {
    fn from(p: WirePoint) -> Self {
        Self::filled(p.dofs.into_iter().zip(p.weights))
    }
}

/// A linear structure with tension-only elements, as the interaction solver sees it.
///
/// `M·q̈ + C·q̇ + K·q = f + f_contact + f_slack`, with `K` and `f` assembled as if every
/// tension-only element were taut; a slack element's elastic force is cancelled by a
/// balancing force (paper Eq. 11), so the matrices never change.
///
/// # Requirements
/// - **Rayleigh damping**, `C = α·M + β·K`: the fast method rests on `K_int = A·M + B·K`
///   to get `K·δ` from one banded solve ([`Self::rayleigh`], `α, β ≥ 0`; zero for none).
/// - `M` symmetric positive semi-definite, `K` positive definite (supports included), so
///   that `K_int` and `K` have Cholesky factors; a half-bandwidth of at most 63 for both
///   (the compiled step kernels), and every tension-only element and contact point within
///   it.
/// - Every vector and DoF index sized and bounded by [`Self::dofs`]; these are checked by
///   [`crate::Simulation::new`], which names what is wrong.
///
/// An outside model's own failures travel as [`SolverError::Structure`]
/// ([`SolverError::structure`]).
///
/// The crate's `examples/taut_string.rs` implements it for a taut string of linear
/// elements and runs a pantograph over it.
pub trait Structure {
    /// Number of DoFs.
    fn dofs(&self) -> usize;
    /// Mass matrix.
    fn mass(&self) -> &SymBanded;
    /// Stiffness matrix with every tension-only element taut.
    fn stiffness(&self) -> &SymBanded;
    /// Rayleigh damping coefficients `(α, β)` (1/s, s): `C = α·M + β·K`.
    fn rayleigh(&self) -> (f64, f64);
    /// Constant load with every tension-only element taut (gravity and balancing forces,
    /// N).
    fn constant_load(&self) -> Vec<f64>;
    /// The tension-only elements.
    fn tension_only(&self) -> Vec<TensionOnly>;
    /// Contact wire point at `x` (m): DoFs and weights.
    fn contact_point(&self, x: f64) -> Result<StructurePoint, SolverError>;
    /// Start and end of the line (m).
    fn extent(&self) -> (f64, f64);
    /// Positions (m) and DoFs of the points whose uplift is recorded (e.g. the steady
    /// arms); none by default.
    fn observed(&self) -> Vec<(f64, usize)> {
        Vec::new()
    }
    /// Transverse wave speed of the contact wire (m/s), which a pantograph must stay
    /// below; `None` (the default) when the model does not know it, and no check is made.
    fn wave_speed(&self) -> Option<f64> {
        None
    }
    /// Length of the structure's period along the line (m; a span), over which the
    /// operating height is averaged; `None` (the default) for a structure without one,
    /// whose operating height is taken at the pantograph's starting point.
    fn period(&self) -> Option<f64> {
        None
    }
}

impl Structure for Catenary {
    fn dofs(&self) -> usize {
        Catenary::dofs(self)
    }
    fn mass(&self) -> &SymBanded {
        Catenary::mass(self)
    }
    fn stiffness(&self) -> &SymBanded {
        Catenary::stiffness(self)
    }
    fn rayleigh(&self) -> (f64, f64) {
        let d = &self.config().damping;
        (d.alpha, d.beta)
    }
    fn constant_load(&self) -> Vec<f64> {
        self.static_load()
    }
    fn tension_only(&self) -> Vec<TensionOnly> {
        self.droppers()
            .iter()
            .map(|d| TensionOnly {
                top: d.mw_dof,
                bottom: d.cw_dof,
                stiffness: d.stiffness,
                length: d.length,
            })
            .collect()
    }
    fn contact_point(&self, x: f64) -> Result<StructurePoint, SolverError> {
        Ok(self.cw_point(x)?.into())
    }
    fn extent(&self) -> (f64, f64) {
        Catenary::extent(self)
    }
    fn wave_speed(&self) -> Option<f64> {
        let w = &self.config().contact_wire;
        Some((w.tension / w.linear_mass).sqrt())
    }
    fn period(&self) -> Option<f64> {
        Some(self.config().geometry.span_length)
    }
    fn observed(&self) -> Vec<(f64, usize)> {
        self.supports()
            .iter()
            .filter(|s| !s.anchor)
            .map(|s| (s.x, s.cw_dof))
            .collect()
    }
}

/// How one run's structure differs from the one a [`crate::Simulation`] was built on,
/// without touching its matrices, so that runs of different installations share one
/// factorization and advance together in a batch.
///
/// Two kinds of difference are exact in a linear structure with tension-only members:
/// - an extra constant load (a support whose unloaded height is `Δh` higher adds
///   `k·Δh` at its DoF; a prescribed displacement is a load through the stiffness);
/// - a change of each tension-only member's unstretched length (a dropper made `ΔL`
///   longer): its slack threshold moves by `ΔL`, and its balancing force `k·ΔL` (down at
///   the top, up at the bottom) joins the constant load. The member keeps its stiffness.
///
/// The rest state and a pantograph's operating height are solved for each run with its
/// own load and lengths.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StructureVariant {
    /// Extra constant load `(DoF, N)`, up positive.
    pub load: Vec<(usize, f64)>,
    /// Change of each tension-only member's unstretched length (m), in
    /// [`Structure::tension_only`] order; empty for none.
    pub length_offsets: Vec<f64>,
}

/// A structure with a [`StructureVariant`] applied: the base's matrices, its own constant
/// load and tension-only lengths.
pub(crate) struct Varied<'a> {
    base: &'a dyn Structure,
    load: Vec<f64>,
    members: Vec<TensionOnly>,
}

impl<'a> Varied<'a> {
    /// `base` with `variant`; an error names a DoF out of range, a value that is not
    /// finite, or a length list of the wrong size.
    pub fn new(base: &'a dyn Structure, variant: &StructureVariant) -> Result<Self, SolverError> {
        let n = base.dofs();
        let mut load = base.constant_load();
        let mut members = base.tension_only();
        for (k, &(d, f)) in variant.load.iter().enumerate() {
            if d >= n || !f.is_finite() {
                return Err(SolverError::InvalidParameter {
                    field: format!("structure variant load {k} (DoF {d})"),
                    value: f,
                    allowed: format!("finite, at a DoF below {n}"),
                });
            }
            load[d] += f;
        }
        let offsets = &variant.length_offsets;
        if !offsets.is_empty() && offsets.len() != members.len() {
            return Err(SolverError::InvalidParameter {
                field: "structure variant length_offsets".into(),
                value: offsets.len() as f64,
                allowed: format!("none or one per tension-only member ({})", members.len()),
            });
        }
        for (i, (m, &dl)) in members.iter_mut().zip(offsets).enumerate() {
            if !(dl.is_finite() && (m.length + dl).is_finite()) {
                return Err(SolverError::InvalidParameter {
                    field: format!("structure variant length_offsets[{i}]"),
                    value: dl,
                    allowed: "finite".into(),
                });
            }
            m.length += dl;
            // The balancing force of the longer member, k·ΔL (Structure::constant_load
            // holds every member taut).
            load[m.top] += m.stiffness * dl;
            load[m.bottom] -= m.stiffness * dl;
        }
        Ok(Self {
            base,
            load,
            members,
        })
    }

    /// The tension-only members with their lengths.
    pub fn members(&self) -> &[TensionOnly] {
        &self.members
    }
}

impl Structure for Varied<'_> {
    fn dofs(&self) -> usize {
        self.base.dofs()
    }
    fn mass(&self) -> &SymBanded {
        self.base.mass()
    }
    fn stiffness(&self) -> &SymBanded {
        self.base.stiffness()
    }
    fn rayleigh(&self) -> (f64, f64) {
        self.base.rayleigh()
    }
    fn constant_load(&self) -> Vec<f64> {
        self.load.clone()
    }
    fn tension_only(&self) -> Vec<TensionOnly> {
        self.members.clone()
    }
    fn contact_point(&self, x: f64) -> Result<StructurePoint, SolverError> {
        self.base.contact_point(x)
    }
    fn extent(&self) -> (f64, f64) {
        self.base.extent()
    }
    fn observed(&self) -> Vec<(f64, usize)> {
        self.base.observed()
    }
    fn wave_speed(&self) -> Option<f64> {
        self.base.wave_speed()
    }
    fn period(&self) -> Option<f64> {
        self.base.period()
    }
}

impl StructureVariant {
    /// The installation deviations of `sample` on the nominal `catenary`: each steady
    /// arm's mast height `Δh` as the load `k_MW·Δh` at its messenger-wire DoF, each
    /// dropper's length offset as it is. The catenary so varied equals
    /// `Catenary::with_installation(config, sample)` (tested in `tests/variant.rs`).
    pub fn installation(
        catenary: &Catenary,
        sample: &InstallationSample,
    ) -> Result<Self, SolverError> {
        let supports = catenary.supports();
        let droppers = catenary.droppers();
        sample.check_sizes(supports.len() - 2, droppers.len())?;
        panhead_ocl_model::check_dropper_offsets(droppers, &sample.dropper_length_offsets)?;
        let load = supports[1..supports.len() - 1]
            .iter()
            .zip(&sample.mast_height_offsets)
            .map(|(s, dh)| (s.mw_dof, s.mw_stiffness * dh))
            .collect();
        Ok(Self {
            load,
            length_offsets: sample.dropper_length_offsets.clone(),
        })
    }
}
