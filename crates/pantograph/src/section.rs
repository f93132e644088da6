//! Cross-section properties of the contact strip (paper Table 1).
//!
//! The strip is a graphite band on an aluminium carrier. The carrier is a T profile: a
//! flange of the full width and the wall thickness, on top, and a web of the wall
//! thickness below it, the whole of the given height. The graphite band sits on the
//! flange. With Table 1 this gives 1.22 kg of aluminium and 3.89 kg in all, which is the
//! paper's 3.9 kg, and it matches the paper's wear study (2.55 kg at 1 cm of graphite,
//! 4.55 kg at 2.5 cm). A closed 22 × 60 mm tube with 3 mm walls would weigh 5.0 kg.

use serde::{Deserialize, Serialize};

use crate::error::{check_min, PantographError};

/// A homogeneous rectangle: material and size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Graphite {
    /// Young's modulus (Pa).
    pub young_modulus: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Height (m): wears down in service.
    pub height: f64,
    /// Width (m), along the direction of travel.
    pub width: f64,
}

/// The aluminium carrier's T profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Carrier {
    /// Young's modulus (Pa).
    pub young_modulus: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Overall height of the profile (m).
    pub height: f64,
    /// Flange width (m).
    pub width: f64,
    /// Wall thickness of flange and web (m).
    pub thickness: f64,
}

impl Default for Graphite {
    fn default() -> Self {
        Self {
            young_modulus: 12.7e9,
            density: 2000.0,
            height: 0.020,
            width: 0.060,
        }
    }
}

impl Default for Carrier {
    fn default() -> Self {
        Self {
            young_modulus: 68e9,
            density: 2700.0,
            height: 0.022,
            width: 0.060,
            thickness: 0.003,
        }
    }
}

/// Beam properties of a section: what the frame elements need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    /// Axial stiffness EA (N).
    pub ea: f64,
    /// Bending stiffness EI about the (stiffness-weighted) neutral axis (N·m²).
    pub ei: f64,
    /// Mass per unit length (kg/m).
    pub mass: f64,
}

/// A rectangle of a material, for the parallel-axis sums: `(E, ρ, area, centroid z, own I)`.
struct Part(f64, f64, f64, f64, f64);

fn combine(parts: &[Part]) -> BeamSection {
    let ea: f64 = parts.iter().map(|p| p.0 * p.2).sum();
    let zc = parts.iter().map(|p| p.0 * p.2 * p.3).sum::<f64>() / ea;
    let ei = parts
        .iter()
        .map(|p| p.0 * (p.4 + p.2 * (p.3 - zc).powi(2)))
        .sum();
    let mass = parts.iter().map(|p| p.1 * p.2).sum();
    BeamSection { ea, ei, mass }
}

fn rect(e: f64, rho: f64, b: f64, h: f64, z0: f64) -> Part {
    Part(e, rho, b * h, z0 + h / 2.0, b * h.powi(3) / 12.0)
}

impl Carrier {
    fn parts(&self) -> [Part; 2] {
        let web = self.height - self.thickness;
        [
            rect(self.young_modulus, self.density, self.thickness, web, 0.0),
            rect(
                self.young_modulus,
                self.density,
                self.width,
                self.thickness,
                web,
            ),
        ]
    }

    /// The carrier alone (the horns).
    pub fn section(&self) -> BeamSection {
        combine(&self.parts())
    }

    /// Checks the carrier's fields.
    pub fn validate(&self) -> Result<(), PantographError> {
        check_min(
            "strip.carrier.young_modulus",
            self.young_modulus,
            0.0,
            false,
        )?;
        check_min("strip.carrier.density", self.density, 0.0, false)?;
        check_min("strip.carrier.height", self.height, self.thickness, false)?;
        check_min("strip.carrier.width", self.width, self.thickness, false)?;
        check_min("strip.carrier.thickness", self.thickness, 0.0, false)
    }
}

impl Graphite {
    /// Graphite band on the carrier's flange (the central part of the strip).
    pub fn on(&self, carrier: &Carrier) -> BeamSection {
        let [a, b] = carrier.parts();
        let g = rect(
            self.young_modulus,
            self.density,
            self.width,
            self.height,
            carrier.height,
        );
        combine(&[a, b, g])
    }

    /// Checks the graphite's fields.
    pub fn validate(&self) -> Result<(), PantographError> {
        check_min(
            "strip.graphite.young_modulus",
            self.young_modulus,
            0.0,
            false,
        )?;
        check_min("strip.graphite.density", self.density, 0.0, false)?;
        check_min("strip.graphite.height", self.height, 0.0, false)?;
        check_min("strip.graphite.width", self.width, 0.0, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_sections_by_hand() {
        let c = Carrier::default();
        let s = c.section();
        // Area 60×3 + 19×3 = 237 mm²; 2700 kg/m³ → 0.6399 kg/m.
        assert!((s.mass - 2700.0 * 237e-6).abs() < 1e-12);
        assert!((s.ea - 68e9 * 237e-6).abs() < 1e-3);
        // Centroid (180·20.5 + 57·9.5)/237 mm; I = Σ(own + A·d²).
        let zc = (180.0 * 20.5 + 57.0 * 9.5) / 237.0;
        let i = 60.0 * 27.0 / 12.0
            + 180.0 * (20.5f64 - zc).powi(2)
            + 3.0 * 19f64.powi(3) / 12.0
            + 57.0 * (9.5f64 - zc).powi(2);
        assert!((s.ei - 68e9 * i * 1e-12).abs() < 1e-9 * s.ei);
        let g = Graphite::default().on(&c);
        assert!((g.mass - (2000.0 * 1200e-6 + 2700.0 * 237e-6)).abs() < 1e-12);
        assert!(g.ei > s.ei + 12.7e9 * 60.0 * 8000.0 / 12.0 * 1e-12);
    }
}
