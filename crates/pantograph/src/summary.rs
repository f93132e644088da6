//! What `panhead pantograph` reports of a flexible-strip pantograph: the strip's mass,
//! inertia and free–free modes, its rigid modes on the attachments, the system's modes.

use std::fmt;

use serde::Serialize;

use crate::flexible::FlexiblePantograph;
use crate::model::natural_frequencies;
use crate::PantographError;

/// A flexible-strip pantograph's properties (`panhead pantograph --json` holds the first
/// four fields).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PantographSummary {
    /// One strip's mass (kg).
    pub strip_mass_kg: f64,
    /// One strip's roll inertia about its centre (kg·m²).
    pub strip_inertia_kgm2: f64,
    /// The free–free strip's bending modes below the cut-off (Hz).
    pub strip_modes_hz: Vec<f64>,
    /// The whole pantograph's undamped modes (Hz), increasing.
    pub system_modes_hz: Vec<f64>,
    /// The strip's rigid heave and roll on its attachments (Hz).
    #[serde(skip)]
    pub rigid_strip_hz: [f64; 2],
    /// The cut-off of the strip's modes (Hz).
    #[serde(skip)]
    pub cutoff_hz: f64,
}

impl PantographSummary {
    /// The summary of `p`.
    pub fn new(p: &FlexiblePantograph) -> Result<Self, PantographError> {
        let s = p.strip();
        Ok(Self {
            strip_mass_kg: s.mass,
            strip_inertia_kgm2: s.inertia,
            strip_modes_hz: s.modes.iter().map(|m| m.frequency_hz).collect(),
            system_modes_hz: natural_frequencies(p)?,
            rigid_strip_hz: p.rigid_strip_frequencies(),
            cutoff_hz: p.config().cutoff_hz,
        })
    }
}

/// The lines `panhead pantograph` prints, beside the paper's values.
impl fmt::Display for PantographSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [heave, roll] = self.rigid_strip_hz;
        let list = |v: &[f64]| {
            v.iter()
                .map(|f| format!("{f:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        writeln!(f, "Flexible-strip pantograph (paper Section 2.3)")?;
        writeln!(
            f,
            "strip mass     {:.3} kg   (paper: 3.9 kg)",
            self.strip_mass_kg
        )?;
        writeln!(
            f,
            "strip inertia  {:.3} kg·m² (paper: 0.65 kg·m²)",
            self.strip_inertia_kgm2
        )?;
        writeln!(
            f,
            "strip rigid modes on the attachments: heave {heave:.2} Hz, roll {roll:.2} Hz"
        )?;
        writeln!(
            f,
            "free–free strip modes below {} Hz [Hz]: {}",
            self.cutoff_hz,
            list(&self.strip_modes_hz)
        )?;
        write!(f, "system modes [Hz]: {}", list(&self.system_modes_hz))
    }
}
