//! The fast solver: Newmark average acceleration with influence columns and a small
//! contact/slack active-set system per step (Gregori et al. 2017; paper Eqs. 14–17).
//!
//! Average-acceleration Newmark is the trapezoidal rule, which lets each step be written
//! for the increment `δ = q_{n+1} − q_n` with the state `(q, s = K·q, p = M·q̇)`:
//!
//! `K_int·δ = f_{n+1} + f_n − 2·s_n + (4/Δt)·p_n`,
//! `s_{n+1} = s_n + K·δ`, `p_{n+1} = (2/Δt)·M·δ − p_n`,
//!
//! and since `K_int = A·M + B·K` (Rayleigh damping), `K·δ = (K_int·δ − A·M·δ)/B`: one
//! banded solve and one banded product per step. The unknown contact and slack forces
//! enter `f_{n+1}` at a few DoFs, so `δ = δ_kn + Σ f·u*` with `u*` columns of `K_int⁻¹`
//! (the crate's `influence` module); the forces come from a small system over the active contacts
//! and slack droppers, iterated until the active set is consistent.

use panhead_ocl_model::banded::BandedCholesky;

use crate::error::SolverError;
use crate::influence::Influence;
use crate::output::RunOutput;
use crate::params::IntegrationParameters;
use crate::setup::{LineGeometry, PantographRun};
use crate::statics::Statics;
use crate::step::{DenseStep, StepCoefficients};
use crate::structure::{Structure, TensionOnly};

mod batch;
mod energy;
mod lane;
mod pantograph;
mod rows;
mod spec;
mod stepper;
mod system;
mod width;

use batch::Batch;
pub(crate) use spec::Indexed;
pub use spec::{Run, RunSpec};
pub use stepper::{StepOutcome, Stepper};
pub use width::{
    l2_cache_bytes, lane_width_for_cache, LANES, LANE_BYTES_PER_ROW, LANE_CACHE_FACTOR, LANE_WIDTHS,
};

/// A structure prepared for interaction runs: `K_int` factored once, influence columns
/// cached; any number of runs reuse both, from any number of threads (`Simulation` is
/// `Send + Sync` and runs take `&self`; each influence column is computed once, by the
/// first run that needs it, and is the same whichever that is).
pub struct Simulation<'s> {
    structure: &'s (dyn Structure + Sync),
    params: IntegrationParameters,
    dense: DenseStep,
    factor: BandedCholesky,
    influence: Influence,
    droppers: Vec<TensionOnly>,
    /// Droppers sorted by their lower DoF: `(min(top, bottom), index)`.
    droppers_by_row: Vec<(usize, usize)>,
    /// The largest `|top − bottom|` of a dropper.
    dropper_reach: usize,
    /// Each dropper's damping `β·k` (N·s/m) and its step stiffness `k' = k + (2/Δt)·β·k`
    /// (N/m): see the slack law in `Batch::new`.
    dropper_damping: Vec<f64>,
    dropper_step_stiffness: Vec<f64>,
    f_const: Vec<f64>,
    statics: Statics,
}

impl<'s> Simulation<'s> {
    /// Factors `K_int` of `structure` for `params` and sizes the influence windows.
    pub fn new(
        structure: &'s (dyn Structure + Sync),
        params: IntegrationParameters,
    ) -> Result<Self, SolverError> {
        params.validate()?;
        let statics = Statics::new(structure)?;
        let (a0, a1, _) = params.newmark();
        let (alpha, beta) = structure.rayleigh();
        let (a, b) = (a0 + a1 * alpha, 1.0 + a1 * beta);
        let mut kint = structure.mass().clone();
        kint.scale_add(a, b, structure.stiffness());
        let factor = kint.cholesky()?;
        let coef = StepCoefficients {
            a2: 2.0 * a1,
            am: a,
            inv_b: 1.0 / b,
            two_dt: a1,
        };
        let influence = Influence::new(&factor, params.influence_tolerance);
        let droppers = structure.tension_only();
        let mut droppers_by_row: Vec<(usize, usize)> = droppers
            .iter()
            .enumerate()
            .map(|(i, d)| (d.top.min(d.bottom), i))
            .collect();
        droppers_by_row.sort_unstable();
        let dropper_reach = droppers
            .iter()
            .map(|d| d.top.abs_diff(d.bottom))
            .max()
            .unwrap_or(0);
        let dropper_damping: Vec<f64> = droppers.iter().map(|d| beta * d.stiffness).collect();
        let dropper_step_stiffness = droppers
            .iter()
            .zip(&dropper_damping)
            .map(|(d, c)| a1.mul_add(*c, d.stiffness))
            .collect();
        Ok(Self {
            structure,
            params,
            dense: DenseStep::new(&factor, structure.mass(), coef)?,
            factor,
            influence,
            droppers,
            droppers_by_row,
            dropper_reach,
            dropper_damping,
            dropper_step_stiffness,
            f_const: structure.constant_load(),
            statics,
        })
    }

    /// The integration parameters.
    pub fn params(&self) -> &IntegrationParameters {
        &self.params
    }

    /// The structure's static rest state `q₀` (tension-only elements slack where they
    /// would be compressed), solved once from its stiffness and constant load.
    pub fn static_state(&self) -> &[f64] {
        self.statics.rest()
    }

    /// The structure's static state under upward point forces `(x, F)` (m, N) on the
    /// contact wire, slack elements iterated as for the rest state.
    ///
    /// ```
    /// use panhead_interaction_solver::{IntegrationParameters, Simulation, Structure};
    /// use panhead_ocl_model::{Catenary, CatenaryConfig};
    ///
    /// # fn main() -> Result<(), Box<dyn std::error::Error>> {
    /// let mut config = CatenaryConfig::default();
    /// config.geometry.spans = 3;
    /// let cat = Catenary::new(&config)?;
    /// let sim = Simulation::new(&cat, IntegrationParameters::default())?;
    /// // The uplift of the contact wire under 100 N at mid-span: its static elasticity.
    /// let x = 1.5 * config.geometry.span_length;
    /// let point = cat.contact_point(x)?;
    /// let uplift = point.value(&sim.static_state_under(&[(x, 100.0)])?)
    ///     - point.value(sim.static_state());
    /// assert!(uplift > 0.03 && uplift < 0.05);
    /// # Ok(())
    /// # }
    /// ```
    pub fn static_state_under(&self, loads: &[(f64, f64)]) -> Result<Vec<f64>, SolverError> {
        self.statics.under(self.structure, loads)
    }

    /// Half-width (rows) of the stored influence columns.
    pub fn influence_half_width(&self) -> usize {
        self.influence.half_width()
    }

    /// Runs `pantographs` over the line for `duration` seconds.
    pub fn run(
        &self,
        pantographs: &[PantographRun<'_>],
        geometry: &LineGeometry<'_>,
        duration: f64,
    ) -> Result<RunOutput, SolverError> {
        let spec = RunSpec {
            pantographs: pantographs.to_vec(),
            geometry: LineGeometry {
                lateral: geometry.lateral,
                wear: geometry.wear,
            },
            duration,
        };
        let mut out = None;
        self.run_stream(1, &mut Some(&spec).into_iter().map(Ok), &mut |_, o| {
            out = Some(o);
            Ok::<(), SolverError>(())
        })?;
        Ok(out.expect("one run"))
    }

    /// Runs several independent runs on this structure together, [`LANES`] at a time:
    /// they share `K_int`'s factor and each banded solve and product works on all of them
    /// at once. Results are those of [`Self::run`] for each, bit for bit, in order.
    pub fn run_batch(&self, specs: &[RunSpec<'_>]) -> Result<Vec<RunOutput>, SolverError> {
        self.run_batch_with(specs, LANES)
    }

    /// [`Self::run_batch`] with `lanes` runs advancing together (one of [`LANE_WIDTHS`]).
    pub fn run_batch_with(
        &self,
        specs: &[RunSpec<'_>],
        lanes: usize,
    ) -> Result<Vec<RunOutput>, SolverError> {
        let mut all: Vec<Option<RunOutput>> = (0..specs.len()).map(|_| None).collect();
        let mut jobs = specs.iter().enumerate().map(|(i, s)| Ok(Indexed(i, s)));
        self.run_stream(lanes, &mut jobs, &mut |job: Indexed<'_, '_>, out| {
            all[job.0] = Some(out);
            Ok::<(), SolverError>(())
        })?;
        Ok(all.into_iter().map(|o| o.expect("every run")).collect())
    }

    /// Runs every job that `next` yields, `lanes` at a time (one of [`LANE_WIDTHS`]),
    /// and hands each finished run to `done` with its job, on this thread. A lane whose
    /// run ends takes the next job at once, so runs of any lengths, speeds and
    /// installations ([`Run::variant`]) mix without a lane idling. Each run's result is
    /// that of the run alone, bit for bit, whatever the lanes beside it: the passes give
    /// every lane exactly the rows a run alone would solve. Threads may call this on one
    /// `Simulation` at once.
    pub fn run_stream<J: Run, E: From<SolverError>>(
        &self,
        lanes: usize,
        next: &mut dyn Iterator<Item = Result<J, E>>,
        done: &mut dyn FnMut(J, RunOutput) -> Result<(), E>,
    ) -> Result<(), E> {
        match lanes {
            1 => self.drive::<J, E, 1>(next, done),
            2 => self.drive::<J, E, 2>(next, done),
            4 => self.drive::<J, E, 4>(next, done),
            8 => self.drive::<J, E, 8>(next, done),
            16 => self.drive::<J, E, 16>(next, done),
            _ => Err(SolverError::InvalidParameter {
                field: "lanes".into(),
                value: lanes as f64,
                allowed: format!("one of {LANE_WIDTHS:?}"),
            }
            .into()),
        }
    }

    fn drive<J: Run, E: From<SolverError>, const B: usize>(
        &self,
        next: &mut dyn Iterator<Item = Result<J, E>>,
        done: &mut dyn FnMut(J, RunOutput) -> Result<(), E>,
    ) -> Result<(), E> {
        let mut batch = Batch::<J, B>::new(self);
        let mut more = true;
        loop {
            for l in 0..B {
                while more && batch.is_free(l) {
                    match next.next() {
                        Some(job) => {
                            batch.place(l, job?)?;
                            // A run of no steps is done at once.
                            if let Some((job, out)) = batch.take_finished(l) {
                                done(job, out)?;
                            }
                        }
                        None => more = false,
                    }
                }
            }
            if batch.is_empty() {
                return Ok(());
            }
            batch.step()?;
            for l in 0..B {
                if let Some((job, out)) = batch.take_finished(l) {
                    done(job, out)?;
                }
            }
        }
    }

    /// Starts `spec` to be advanced step by step ([`Stepper`]): the same run as
    /// [`Self::run`] gives, sample for sample.
    pub fn start<'r>(&'r self, spec: &'r RunSpec<'r>) -> Result<Stepper<'r>, SolverError> {
        let mut batch = Batch::new(self);
        batch.place(0, spec)?;
        Ok(Stepper { batch })
    }

    /// Row `i` of `K_int⁻¹·φ` for slack-at-rest forces `(top, bottom, φ)`.
    fn phi_response(&self, phi: &[(usize, usize, f64)], i: usize) -> f64 {
        phi.iter()
            .map(|&(t, b, f)| f * (self.influence.column(t).at(i) - self.influence.column(b).at(i)))
            .sum()
    }
}

/// The most time steps one run may take: 250 s at the default Δt = 0.25 ms, over twice the
/// longest run the method needs (the paper's 770 m line at 40 km/h, 69 s), and about
/// 0.4 GB of traces for the flexible-strip pantograph. A slower or longer run is refused
/// before anything is allocated.
pub const MAX_RUN_STEPS: usize = 1_000_000;

/// The steps of a run of `duration` (s) at time step `dt` (s), refused by name above
/// [`MAX_RUN_STEPS`] (checked by every run before it allocates; callers that prepare
/// many runs may check theirs first, to name the run).
pub fn check_run_steps(duration: f64, dt: f64) -> Result<usize, SolverError> {
    let steps = duration / dt;
    if !(steps <= MAX_RUN_STEPS as f64) {
        return Err(SolverError::InvalidParameter {
            field: "run steps (duration / dt)".into(),
            value: steps,
            allowed: format!(
                "at most {MAX_RUN_STEPS} ({:.0} s at dt = {dt} s): a pantograph this slow \
                 over this line would hold more than {:.1} GB of traces",
                MAX_RUN_STEPS as f64 * dt,
                MAX_RUN_STEPS as f64 * 400.0 / 1e9
            ),
        });
    }
    Ok(steps.round() as usize)
}
