//! What one run is: [`RunSpec`] and the [`Run`] trait a streamed job implements.

use crate::setup::{LineGeometry, PantographRun};
use crate::structure::StructureVariant;

/// One run of a batch: its pantographs, the line geometry they see and its duration (s).
pub struct RunSpec<'a> {
    /// The pantographs.
    pub pantographs: Vec<PantographRun<'a>>,
    /// Lateral position and wear of the contact wire.
    pub geometry: LineGeometry<'a>,
    /// Duration (s).
    pub duration: f64,
}

/// A run as [`Simulation::run_stream`](super::Simulation::run_stream) takes it: [`RunSpec`]'s parts, read through
/// methods so that a job may own what its run sees (its draw of the line geometry, say),
/// and optionally its own [`StructureVariant`].
pub trait Run: Sync {
    /// The pantographs.
    fn pantographs(&self) -> &[PantographRun<'_>];
    /// The contact wire's lateral position at `x` (m).
    fn lateral(&self, x: f64) -> f64;
    /// The contact wire's wear depth at `x` (m, ≥ 0).
    fn wear(&self, x: f64) -> f64;
    /// Duration (s).
    fn duration(&self) -> f64;
    /// How this run's structure differs from the simulation's; none by default.
    fn variant(&self) -> Option<&StructureVariant> {
        None
    }
}

impl Run for RunSpec<'_> {
    fn pantographs(&self) -> &[PantographRun<'_>] {
        &self.pantographs
    }
    fn lateral(&self, x: f64) -> f64 {
        (self.geometry.lateral)(x)
    }
    fn wear(&self, x: f64) -> f64 {
        (self.geometry.wear)(x)
    }
    fn duration(&self) -> f64 {
        self.duration
    }
}

impl<R: Run + ?Sized> Run for &R {
    fn pantographs(&self) -> &[PantographRun<'_>] {
        (**self).pantographs()
    }
    fn lateral(&self, x: f64) -> f64 {
        (**self).lateral(x)
    }
    fn wear(&self, x: f64) -> f64 {
        (**self).wear(x)
    }
    fn duration(&self) -> f64 {
        (**self).duration()
    }
    fn variant(&self) -> Option<&StructureVariant> {
        (**self).variant()
    }
}

/// A spec and its place in the caller's list.
pub(crate) struct Indexed<'s, 'a>(pub usize, pub &'s RunSpec<'a>);

impl Run for Indexed<'_, '_> {
    fn pantographs(&self) -> &[PantographRun<'_>] {
        &self.1.pantographs
    }
    fn lateral(&self, x: f64) -> f64 {
        self.1.lateral(x)
    }
    fn wear(&self, x: f64) -> f64 {
        self.1.wear(x)
    }
    fn duration(&self) -> f64 {
        self.1.duration
    }
}
