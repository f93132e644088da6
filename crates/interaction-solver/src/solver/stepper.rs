//! One run advanced step by step.

use super::batch::Batch;
use super::spec::RunSpec;
use crate::error::SolverError;
use crate::output::RunOutput;

/// A run advanced step by step, from [`Simulation::start`](super::Simulation::start): for streaming samples
/// (hardware in the loop, long lines) instead of waiting for the whole trace.
///
/// ```
/// use panhead_interaction_solver::{
///     IntegrationParameters, LineGeometry, PantographRun, RunSpec, Simulation, StepOutcome,
/// };
/// use panhead_ocl_model::{Catenary, CatenaryConfig};
/// use panhead_pantograph::{LumpedConfig, LumpedPantograph};
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut config = CatenaryConfig::default();
/// config.geometry.spans = 2;
/// let cat = Catenary::new(&config)?;
/// let panto = LumpedPantograph::new(&LumpedConfig::default())?;
/// let sim = Simulation::new(&cat, IntegrationParameters::default())?;
/// let spec = RunSpec {
///     pantographs: vec![PantographRun::constant(&panto, 10.0, 150.0)],
///     geometry: LineGeometry::straight(),
///     duration: 0.1,
/// };
/// let mut run = sim.start(&spec)?;
/// while run.step()? == StepOutcome::Stepped {
///     let f = run.contact_forces()[0];
///     assert!(f >= 0.0);
/// }
/// assert_eq!(run.step()?, StepOutcome::Finished);
/// assert_eq!(run.finish().contacts[0].force.len(), 400);
/// # Ok(())
/// # }
/// ```
pub struct Stepper<'r> {
    pub(super) batch: Batch<'r, &'r RunSpec<'r>, 1>,
}

/// What a call of [`Stepper::step`] did, and why it stopped there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum StepOutcome {
    /// One time step was taken; the run goes on.
    Stepped,
    /// The run had reached its duration: nothing was done (and nothing will be).
    Finished,
}

impl Stepper<'_> {
    /// Advances one time step, or reports [`StepOutcome::Finished`], doing nothing, once
    /// the run's duration is reached. A step that fails (the contact iteration did not
    /// settle, a non-finite state) is an error.
    pub fn step(&mut self) -> Result<StepOutcome, SolverError> {
        if self.batch.lane(0).is_done() {
            return Ok(StepOutcome::Finished);
        }
        self.batch.step()?;
        Ok(StepOutcome::Stepped)
    }

    /// Time reached (s).
    pub fn time(&self) -> f64 {
        self.batch.lane(0).step as f64 * self.batch.dt()
    }

    /// Steps of the whole run.
    pub fn steps(&self) -> usize {
        self.batch.lane(0).steps
    }

    /// Each contact's force at the latest step (N), in the run's contact order.
    pub fn contact_forces(&self) -> &[f64] {
        &self.batch.lane(0).system.contact
    }

    /// The traces recorded so far.
    pub fn output(&self) -> &RunOutput {
        &self.batch.lane(0).out
    }

    /// Ends the run (wherever it stands) and returns its traces.
    pub fn finish(mut self) -> RunOutput {
        self.batch.take(0).expect("one lane").1
    }
}
