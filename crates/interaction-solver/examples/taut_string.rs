//! A structure that is not `panhead-ocl-model`'s: a taut string pinned at both ends, built
//! with this crate's vocabulary only, and a pantograph run over it.
//!
//! The elements are cubic (Hermite: a height and a slope per node) rather than linear: a
//! contact point sliding over a linear mesh meets a kink at every node, which kicks a
//! pantograph's head once per element.
//!
//! `cargo run --release -p panhead-interaction-solver --example taut_string` prints the
//! mean contact force and the mid-span uplift's extremes; `tests/moving_load.rs` checks
//! the same string against the closed form of a force moving on it.

use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, Simulation, SolverError, Structure,
    StructurePoint, SymBanded, TensionOnly,
};
use panhead_pantograph::{LumpedConfig, LumpedPantograph};

/// A string of `elements` cubic elements over `length` (m), with tension `tension` (N)
/// and linear mass `linear_mass` (kg/m); node `i` has DoFs `2i` (height, m) and `2i + 1`
/// (slope).
pub struct TautString {
    length: f64,
    tension: f64,
    linear_mass: f64,
    elements: usize,
    mass: SymBanded,
    stiffness: SymBanded,
}

/// The string's own error: a point off the string.
#[derive(Debug, thiserror::Error)]
#[error("x = {0} m is off the string")]
pub struct OffTheString(f64);

impl TautString {
    /// The string, assembled (consistent mass, the tension's geometric stiffness).
    pub fn new(length: f64, tension: f64, linear_mass: f64, elements: usize) -> Self {
        let n = 2 * (elements + 1);
        let l = length / elements as f64;
        let (g, m) = (tension / (30.0 * l), linear_mass * l / 420.0);
        let ke = [
            [36.0, 3.0 * l, -36.0, 3.0 * l],
            [3.0 * l, 4.0 * l * l, -3.0 * l, -l * l],
            [-36.0, -3.0 * l, 36.0, -3.0 * l],
            [3.0 * l, -l * l, -3.0 * l, 4.0 * l * l],
        ]
        .map(|r| r.map(|v| g * v));
        let me = [
            [156.0, 22.0 * l, 54.0, -13.0 * l],
            [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
            [54.0, 13.0 * l, 156.0, -22.0 * l],
            [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
        ]
        .map(|r| r.map(|v| m * v));
        let (mut mass, mut stiffness) = (SymBanded::zeros(n, 3), SymBanded::zeros(n, 3));
        for e in 0..elements {
            let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
            stiffness.add_element(&dofs, &ke);
            mass.add_element(&dofs, &me);
        }
        // Pinned ends: stiff springs to the rest height.
        for end in [0, 2 * elements] {
            stiffness.add(end, end, 1e10);
        }
        Self {
            length,
            tension,
            linear_mass,
            elements,
            mass,
            stiffness,
        }
    }
}

impl Structure for TautString {
    fn dofs(&self) -> usize {
        2 * (self.elements + 1)
    }
    fn mass(&self) -> &SymBanded {
        &self.mass
    }
    fn stiffness(&self) -> &SymBanded {
        &self.stiffness
    }
    fn rayleigh(&self) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn constant_load(&self) -> Vec<f64> {
        vec![0.0; self.dofs()]
    }
    fn tension_only(&self) -> Vec<TensionOnly> {
        Vec::new()
    }
    fn contact_point(&self, x: f64) -> Result<StructurePoint, SolverError> {
        if !(0.0..=self.length).contains(&x) {
            return Err(SolverError::structure(OffTheString(x)));
        }
        let le = self.length / self.elements as f64;
        let i = ((x / le) as usize).min(self.elements - 1);
        let (s, s2, s3) = (
            x / le - i as f64,
            (x / le - i as f64).powi(2),
            (x / le - i as f64).powi(3),
        );
        StructurePoint::new(&[
            (2 * i, 1.0 - 3.0 * s2 + 2.0 * s3),
            (2 * i + 1, le * (s - 2.0 * s2 + s3)),
            (2 * i + 2, 3.0 * s2 - 2.0 * s3),
            (2 * i + 3, le * (s3 - s2)),
        ])
    }
    fn extent(&self) -> (f64, f64) {
        (0.0, self.length)
    }
    fn wave_speed(&self) -> Option<f64> {
        Some((self.tension / self.linear_mass).sqrt())
    }
    fn observed(&self) -> Vec<(f64, usize)> {
        vec![(self.length / 2.0, 2 * (self.elements / 2))]
    }
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A contact wire's tension and mass on 100 m, 0.25 m elements.
    let string = TautString::new(100.0, 20_000.0, 1.35, 400);
    let panto = LumpedPantograph::new(&LumpedConfig::default())?;
    let sim = Simulation::new(&string, IntegrationParameters::default())?;
    let run = [PantographRun::constant(&panto, 5.0, 150.0)];
    let out = sim.run(&run, &LineGeometry::straight(), 2.0)?;
    let f = &out.contacts[0].force;
    let mid = &out.observed[0].uplift;
    let (lo, hi) = mid
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &u| (a.min(u), b.max(u)));
    println!(
        "{} steps: mean contact force {:.1} N, mid-span uplift {:.1} to {:.1} mm",
        f.len(),
        f.iter().sum::<f64>() / f.len() as f64,
        1e3 * lo,
        1e3 * hi
    );
    Ok(())
}
