//! The per-run small system of a step (paper Eq. 17): the forces of the active contacts
//! and slack droppers, from the known state and the compliances between them, iterated
//! until the active set is consistent. Its buffers live in [`SmallSystem`], one per run,
//! so that a step allocates nothing for it.

use nalgebra::DVector;

use super::pantograph::PantoState;
use super::Simulation;
use crate::error::SolverError;
use crate::output::SlackEvent;
use crate::structure::StructurePoint;

/// A source of a nonlinear force in the small system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Source {
    Contact(usize),
    Dropper(usize),
}

/// One contact point at the current step.
pub(super) struct ContactNow {
    /// Position along the line (m) and lateral position (m).
    pub x: f64,
    pub y: f64,
    /// The pantograph it belongs to.
    pub panto: usize,
    /// The contact wire's point there.
    pub point: StructurePoint,
    /// Pantograph row `N_p(y)`.
    pub np: DVector<f64>,
    /// `K_int,p⁻¹·N_pᵀ`: the pantograph's response to a unit contact force.
    pub knp: DVector<f64>,
    /// Height of the pantograph's zero position (m).
    pub base: f64,
    /// Wear depth there (m).
    pub wear: f64,
}

/// What a step knows before the small system: the catenary's and the droppers' state
/// without this step's contact and slack forces.
pub(super) struct Known<'a> {
    /// Catenary DoF `i` (m).
    pub q: &'a dyn Fn(usize) -> f64,
    /// Each dropper's elongation (m).
    pub elongation: &'a [f64],
    /// Each dropper's force offset `g` (N), see the slack law in `Batch::new`.
    pub offset: &'a [f64],
    /// The run's pantographs, their trial states predicted.
    pub pantographs: &'a [PantoState],
}

/// The state and buffers of one run's small system.
#[derive(Default)]
pub(super) struct SmallSystem {
    /// Whether each contact is in contact, and each dropper slack.
    pub active: Vec<bool>,
    pub slack: Vec<bool>,
    /// This step's contact forces (N), and the slack droppers' forces `(dropper, N)`.
    pub contact: Vec<f64>,
    pub dropper: Vec<(usize, f64)>,
    gap: Vec<f64>,
    cc: Vec<f64>,
    was_slack: Vec<bool>,
    sources: Vec<Source>,
    matrix: Vec<f64>,
    rhs: Vec<f64>,
    near: Vec<bool>,
}

impl SmallSystem {
    /// A run's system with its droppers' initial slack state.
    pub fn new(slack: Vec<bool>) -> Self {
        Self {
            slack,
            ..Self::default()
        }
    }
}

impl Simulation<'_> {
    /// The DoFs and weights of a source's load (or of the quantity observed there).
    fn points(&self, src: Source, contacts: &[ContactNow]) -> StructurePoint {
        match src {
            Source::Contact(c) => contacts[c].point,
            Source::Dropper(d) => {
                StructurePoint::pair(self.droppers[d].top, self.droppers[d].bottom)
            }
        }
    }

    /// Rows `[lo, hi)` where a source's influence columns are stored.
    fn window(&self, src: Source, contacts: &[ContactNow]) -> (usize, usize) {
        self.influence
            .span(self.points(src, contacts).dofs().iter().copied())
    }

    /// Response of the catenary at `at` (contact displacement or dropper elongation) to a
    /// unit force of source `from`: `Σᵢ Σⱼ wᵢ·wⱼ·(K_int⁻¹)[dofᵢ, dofⱼ]`.
    fn response(&self, at: Source, from: Source, contacts: &[ContactNow]) -> f64 {
        let (at, from) = (self.points(at, contacts), self.points(from, contacts));
        let mut r = 0.0;
        for (fd, fw) in from.terms() {
            let col = self.influence.column(fd);
            let mut s = 0.0;
            for (ad, aw) in at.terms() {
                s += aw * col.at(ad);
            }
            r += fw * s;
        }
        r
    }

    /// Solves step `step`'s small system into `sys` (its forces, active contacts and
    /// slack droppers), logging slack changes in `events`; the iterations spent.
    pub(super) fn solve_small_system(
        &self,
        step: usize,
        contacts: &[ContactNow],
        known: &Known<'_>,
        sys: &mut SmallSystem,
        events: &mut Vec<SlackEvent>,
    ) -> Result<usize, SolverError> {
        let k_cont = self.params.contact_stiffness;
        let nc = contacts.len();
        if sys.active.len() != nc {
            sys.active.clear();
            sys.active.resize(nc, true);
        }
        sys.gap.clear();
        sys.gap.extend(contacts.iter().map(|c| {
            let wp = c.base + c.np.dot(&known.pantographs[c.panto].trial);
            let wc: f64 = c.point.terms().map(|(d, w)| w * (known.q)(d)).sum();
            wp - wc - c.wear
        }));
        // Contact-to-contact compliances (catenary plus pantograph) do not change within
        // the step.
        sys.cc.clear();
        sys.cc.resize(nc * nc, 0.0);
        for (i, c1) in contacts.iter().enumerate() {
            for (j, c2) in contacts.iter().enumerate() {
                let h = if c1.panto == c2.panto {
                    c1.np.dot(&c2.knp)
                } else {
                    0.0
                };
                sys.cc[i * nc + j] =
                    h + self.response(Source::Contact(i), Source::Contact(j), contacts);
            }
        }
        sys.was_slack.clear();
        sys.was_slack.extend_from_slice(&sys.slack);
        for iteration in 1..=self.params.max_iterations {
            sys.sources.clear();
            sys.sources
                .extend((0..nc).filter(|&c| sys.active[c]).map(Source::Contact));
            sys.sources.extend(
                (0..self.droppers.len())
                    .filter(|&d| sys.slack[d])
                    .map(Source::Dropper),
            );
            for src in &sys.sources {
                if let Source::Dropper(d) = *src {
                    let (t, b) = (self.droppers[d].top, self.droppers[d].bottom);
                    self.influence.ensure(&self.factor, t);
                    self.influence.ensure(&self.factor, b);
                }
            }
            let m = sys.sources.len();
            sys.matrix.clear();
            sys.matrix.resize(m * m, 0.0);
            sys.rhs.clear();
            sys.rhs.resize(m, 0.0);
            for (i, &si) in sys.sources.iter().enumerate() {
                for (j, &sj) in sys.sources.iter().enumerate() {
                    sys.matrix[i * m + j] = match (si, sj) {
                        (Source::Contact(ci), Source::Contact(cj)) => sys.cc[ci * nc + cj],
                        (Source::Contact(_), Source::Dropper(_)) => self.response(si, sj, contacts),
                        (Source::Dropper(_), _) => -self.response(si, sj, contacts),
                    };
                }
                match si {
                    Source::Contact(c) => {
                        sys.matrix[i * m + i] += 1.0 / k_cont;
                        sys.rhs[i] = sys.gap[c];
                    }
                    Source::Dropper(d) => {
                        let (k, g) = (self.dropper_step_stiffness[d], known.offset[d]);
                        sys.matrix[i * m + i] += 1.0 / k;
                        sys.rhs[i] = known.elongation[d] + g / k;
                    }
                }
            }
            if !solve_in_place(&mut sys.matrix, &mut sys.rhs, m) {
                return Err(SolverError::Singular("contact/slack"));
            }
            let f = &sys.rhs;
            // Check every contact and dropper against the forces found.
            let mut changed = false;
            sys.contact.clear();
            sys.contact.resize(nc, 0.0);
            for c in 0..nc {
                let mut gap = sys.gap[c];
                for (j, &sj) in sys.sources.iter().enumerate() {
                    let r = match sj {
                        Source::Contact(cj) => sys.cc[c * nc + cj],
                        Source::Dropper(_) => self.response(Source::Contact(c), sj, contacts),
                    };
                    gap -= r * f[j];
                }
                let now = gap > 0.0;
                if now != sys.active[c] {
                    sys.active[c] = now;
                    changed = true;
                }
                if now {
                    sys.contact[c] = k_cont * gap;
                }
            }
            // A dropper outside every loaded source's influence window keeps its known
            // elongation; only those inside are corrected.
            sys.near.clear();
            sys.near.resize(self.droppers.len(), false);
            for (j, &sj) in sys.sources.iter().enumerate() {
                if f[j] != 0.0 {
                    let (lo, hi) = self.window(sj, contacts);
                    let from = self
                        .droppers_by_row
                        .partition_point(|&(r, _)| r + self.dropper_reach < lo);
                    for &(r, d) in &self.droppers_by_row[from..] {
                        if r >= hi {
                            break;
                        }
                        sys.near[d] = true;
                    }
                }
            }
            sys.dropper.clear();
            for d in 0..self.droppers.len() {
                let mut e = known.elongation[d];
                if sys.near[d] {
                    for (j, &sj) in sys.sources.iter().enumerate() {
                        if f[j] != 0.0 {
                            e += self.response(Source::Dropper(d), sj, contacts) * f[j];
                        }
                    }
                }
                let force = self.dropper_step_stiffness[d].mul_add(e, known.offset[d]);
                let now = force < 0.0;
                if now != sys.slack[d] {
                    sys.slack[d] = now;
                    changed = true;
                }
                if now {
                    sys.dropper.push((d, force));
                }
            }
            if !changed {
                for (d, (&was, &is)) in sys.was_slack.iter().zip(sys.slack.iter()).enumerate() {
                    if was != is {
                        events.push(SlackEvent {
                            step,
                            dropper: d,
                            slack: is,
                        });
                    }
                }
                return Ok(iteration);
            }
        }
        Err(SolverError::ActiveSetNotConverged {
            step,
            iterations: self.params.max_iterations,
        })
    }
}

/// Solves `A·x = b` for the `m × m` row-major `a` by Gaussian elimination with partial
/// pivoting, in place: `b` becomes `x`, `a` is overwritten. `false` when `A` is singular.
/// (The system is a handful of contacts and droppers; this keeps its solve off the heap.)
pub(super) fn solve_in_place(a: &mut [f64], b: &mut [f64], m: usize) -> bool {
    for k in 0..m {
        let p = (k..m)
            .max_by(|&i, &j| a[i * m + k].abs().total_cmp(&a[j * m + k].abs()))
            .unwrap_or(k);
        if a[p * m + k] == 0.0 || !a[p * m + k].is_finite() {
            return false;
        }
        if p != k {
            for j in 0..m {
                a.swap(k * m + j, p * m + j);
            }
            b.swap(k, p);
        }
        let pivot = a[k * m + k];
        for i in k + 1..m {
            let l = a[i * m + k] / pivot;
            if l != 0.0 {
                for j in k + 1..m {
                    a[i * m + j] -= l * a[k * m + j];
                }
                b[i] -= l * b[k];
            }
        }
    }
    for k in (0..m).rev() {
        let mut s = b[k];
        for j in k + 1..m {
            s -= a[k * m + j] * b[j];
        }
        b[k] = s / a[k * m + k];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::solve_in_place;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn the_small_solve_matches_nalgebras_lu() {
        // Non-symmetric, needing pivots (a zero leading entry), as the dropper rows are.
        let m = 5;
        let a: Vec<f64> = (0..m * m)
            .map(|k| {
                if k == 0 {
                    0.0
                } else {
                    ((k * 37 % 11) as f64 - 5.0) / 3.0
                }
            })
            .collect();
        let b: Vec<f64> = (0..m).map(|i| i as f64 - 1.5).collect();
        let (mut a1, mut x) = (a.clone(), b.clone());
        assert!(solve_in_place(&mut a1, &mut x, m));
        let reference = DMatrix::from_row_slice(m, m, &a)
            .lu()
            .solve(&DVector::from_vec(b))
            .unwrap();
        for (u, v) in x.iter().zip(reference.iter()) {
            assert!((u - v).abs() < 1e-12 * v.abs().max(1.0), "{u} vs {v}");
        }
        let mut singular = vec![1.0, 2.0, 2.0, 4.0];
        assert!(!solve_in_place(&mut singular, &mut [1.0, 1.0], 2));
    }
}
