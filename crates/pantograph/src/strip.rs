//! The contact strip as a beam FE model: its rigid mass and inertia, its free–free
//! flexible modes, and the modal shapes at any lateral position.
//!
//! Geometry (paper Fig. 3b, Table 1): a straight graphite band of length `graphite_length`
//! centred at `y = 0` on the aluminium carrier, and at each end a quarter-circle horn of
//! the carrier section that starts tangent to the band and bends down, so that the strip
//! measures `total_width` from horn tip to horn tip. The horn radius is then
//! `(total_width − graphite_length)/2`.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{check_min, PantographError};
use crate::frame::{Element, Frame};
use crate::section::{Carrier, Graphite};

/// The strip's materials, geometry and mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StripConfig {
    /// The graphite band.
    pub graphite: Graphite,
    /// The aluminium carrier (and horns).
    pub carrier: Carrier,
    /// Length of the graphite band (m).
    pub graphite_length: f64,
    /// Width of the strip from horn tip to horn tip (m), > `graphite_length`.
    pub total_width: f64,
    /// Elements along the graphite band (≥ 2, even).
    pub band_elements: usize,
    /// Elements along each horn (≥ 1).
    pub horn_elements: usize,
    /// Right/left asymmetry `a` of the graphite's mass, in (−1, 1): its density is
    /// `(1 + a)` times the nominal on the right half of the band (`y > 0`) and `(1 − a)`
    /// on the left, as a strip worn more on one side weighs; the total mass and the
    /// stiffness stay. 0 (left out of files then) by default.
    #[serde(skip_serializing_if = "is_zero")]
    pub graphite_asymmetry: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl Default for StripConfig {
    fn default() -> Self {
        Self {
            graphite: Graphite::default(),
            carrier: Carrier::default(),
            graphite_length: 1.11,
            total_width: 1.62,
            band_elements: 40,
            horn_elements: 12,
            graphite_asymmetry: 0.0,
        }
    }
}

/// Most elements along the graphite band.
pub const MAX_BAND_ELEMENTS: usize = 200;
/// Most elements along each horn.
pub const MAX_HORN_ELEMENTS: usize = 100;

impl StripConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), PantographError> {
        self.graphite.validate()?;
        self.carrier.validate()?;
        check_min("strip.graphite_length", self.graphite_length, 0.0, false)?;
        check_min(
            "strip.total_width",
            self.total_width,
            self.graphite_length,
            false,
        )?;
        // The modes come from a dense eigenproblem of the whole frame (3 DoFs a node): the
        // element counts bound its memory, cubic work included, before it is spent.
        if self.band_elements < 2
            || self.band_elements % 2 != 0
            || self.band_elements > MAX_BAND_ELEMENTS
        {
            return Err(PantographError::InvalidParameter {
                field: "strip.band_elements".into(),
                value: self.band_elements as f64,
                allowed: format!("an even integer from 2 to {MAX_BAND_ELEMENTS}"),
            });
        }
        let a = self.graphite_asymmetry;
        if !(a.abs() < 1.0) {
            return Err(PantographError::InvalidParameter {
                field: "strip.graphite_asymmetry".into(),
                value: a,
                allowed: "in (−1, 1)".into(),
            });
        }
        if self.horn_elements == 0 || self.horn_elements > MAX_HORN_ELEMENTS {
            return Err(PantographError::InvalidParameter {
                field: "strip.horn_elements".into(),
                value: self.horn_elements as f64,
                allowed: format!("an integer from 1 to {MAX_HORN_ELEMENTS}"),
            });
        }
        Ok(())
    }

    /// The strip's frame mesh: band nodes first (increasing `y`), then the horns.
    pub fn frame(&self) -> Frame {
        let half = self.graphite_length / 2.0;
        let radius = (self.total_width - self.graphite_length) / 2.0;
        let nb = self.band_elements;
        // The band's halves (an even count of elements: none straddles the centre).
        let half_band = |sign: f64| {
            let mut g = self.graphite.clone();
            g.density *= 1.0 + sign * self.graphite_asymmetry;
            g.on(&self.carrier)
        };
        let (left, right) = (half_band(-1.0), half_band(1.0));
        let horn = self.carrier.section();
        let mut nodes: Vec<(f64, f64)> = (0..=nb)
            .map(|i| (-half + self.graphite_length * i as f64 / nb as f64, 0.0))
            .collect();
        let mut elements: Vec<Element> = (0..nb)
            .map(|i| Element {
                a: i,
                b: i + 1,
                section: if 2 * i < nb { left } else { right },
            })
            .collect();
        for side in [-1.0, 1.0] {
            let mut prev = if side < 0.0 { 0 } else { nb };
            for k in 1..=self.horn_elements {
                let phi = std::f64::consts::FRAC_PI_2 * k as f64 / self.horn_elements as f64;
                nodes.push((
                    side * (half + radius * phi.sin()),
                    -radius * (1.0 - phi.cos()),
                ));
                let id = nodes.len() - 1;
                elements.push(Element {
                    a: prev,
                    b: id,
                    section: horn,
                });
                prev = id;
            }
        }
        Frame { nodes, elements }
    }
}

/// One free–free flexible mode of the strip.
#[derive(Debug, Clone, PartialEq)]
pub struct StripMode {
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Vertical displacement `u_z` and slope at each band node (mass-normalised, 1/√kg).
    band_w: Vec<f64>,
    band_slope: Vec<f64>,
}

/// The strip's rigid properties and flexible modes.
#[derive(Debug, Clone, PartialEq)]
pub struct StripModel {
    /// Total mass (kg).
    pub mass: f64,
    /// Moment of inertia about the longitudinal axis through the centre of mass (kg·m²).
    pub inertia: f64,
    /// Height of the centre of mass relative to the band's axis (m, negative below).
    pub mass_centre_z: f64,
    /// First moment of the mass about the strip's centre, `Σ m·y` (kg·m): the coupling of
    /// heave and roll, 0 for a symmetric strip (`mass_moment_y / mass` is the lateral
    /// position of the centre of mass).
    pub mass_moment_y: f64,
    /// Flexible modes below the cutoff, by increasing frequency.
    pub modes: Vec<StripMode>,
    half_length: f64,
    band_elements: usize,
}

impl StripModel {
    /// Computes the strip's FE model and keeps the flexible modes below `cutoff_hz`.
    pub fn new(config: &StripConfig, cutoff_hz: f64) -> Result<Self, PantographError> {
        config.validate()?;
        check_min("cutoff_hz", cutoff_hz, 0.0, false)?;
        let frame = config.frame();
        let (_, m) = frame.matrices();
        let tz = frame.rigid(0, 0.0);
        let mass = (tz.transpose() * &m * &tz)[(0, 0)];
        // First moment of the mass in z: the coupling of a vertical and a lateral rigid
        // translation is zero; the centre of mass follows from rotation about z = 0.
        let mut ty = DVector::zeros(frame.dofs());
        for i in 0..frame.nodes.len() {
            ty[3 * i] = 1.0;
        }
        let r0 = frame.rigid(1, 0.0);
        // r0 = rotation about (0,0); its lateral part is −z: ty·M·r0 = −Σ m·z.
        let mass_centre_z = -(ty.transpose() * &m * &r0)[(0, 0)] / mass;
        let rc = frame.rigid(1, mass_centre_z);
        let inertia = (rc.transpose() * &m * &rc)[(0, 0)];
        // Exactly 0 for the symmetric strip (its sums cancel only to rounding), so that a
        // symmetric model keeps its bits.
        let mass_moment_y = if config.graphite_asymmetry == 0.0 {
            0.0
        } else {
            (tz.transpose() * &m * &rc)[(0, 0)]
        };
        let all = frame.modes()?;
        let nb = config.band_elements;
        let mut modes = Vec::new();
        // The first three eigenpairs are the rigid motions of the free strip in its plane.
        for j in 3..all.omega2.len() {
            let f = all.omega2[j].max(0.0).sqrt() / std::f64::consts::TAU;
            if f >= cutoff_hz {
                break;
            }
            let col = all.shapes.column(j);
            let mut band_w: Vec<f64> = (0..=nb).map(|i| col[3 * i + 1]).collect();
            let mut band_slope: Vec<f64> = (0..=nb).map(|i| col[3 * i + 2]).collect();
            // Fix the sign: the largest band displacement is positive, the right one on ties.
            let pick = (0..=nb)
                .rev()
                .max_by(|&a, &b| band_w[a].abs().total_cmp(&band_w[b].abs()))
                .unwrap_or(0);
            if band_w[pick] < 0.0 {
                band_w.iter_mut().for_each(|v| *v = -*v);
                band_slope.iter_mut().for_each(|v| *v = -*v);
            }
            modes.push(StripMode {
                frequency_hz: f,
                band_w,
                band_slope,
            });
        }
        Ok(Self {
            mass,
            inertia,
            mass_centre_z,
            mass_moment_y,
            modes,
            half_length: config.graphite_length / 2.0,
            band_elements: nb,
        })
    }

    /// Half length of the graphite band (m): contact and sensors lie within ±this.
    pub fn half_length(&self) -> f64 {
        self.half_length
    }

    /// Values of the kept modal shapes at lateral position `y` (m) on the band, `S(y)`.
    pub fn shape(&self, y: f64) -> Result<Vec<f64>, PantographError> {
        let mut out = vec![0.0; self.modes.len()];
        self.shape_into(y, &mut out)?;
        Ok(out)
    }

    /// [`Self::shape`] written into `out` (one value per mode).
    pub fn shape_into(&self, y: f64, out: &mut [f64]) -> Result<(), PantographError> {
        let h = self.half_length;
        if !(y.abs() <= h) {
            return Err(PantographError::OffStrip { y, half_length: h });
        }
        let le = 2.0 * h / self.band_elements as f64;
        let s = (y + h) / le;
        let i = (s.floor() as usize).min(self.band_elements - 1);
        let xi = s - i as f64;
        let (x2, x3) = (xi * xi, xi * xi * xi);
        let n = [
            1.0 - 3.0 * x2 + 2.0 * x3,
            le * (xi - 2.0 * x2 + x3),
            3.0 * x2 - 2.0 * x3,
            le * (x3 - x2),
        ];
        for (o, m) in out.iter_mut().zip(&self.modes) {
            *o = n[0] * m.band_w[i]
                + n[1] * m.band_slope[i]
                + n[2] * m.band_w[i + 1]
                + n[3] * m.band_slope[i + 1];
        }
        Ok(())
    }

    /// Number of flexible modes kept.
    pub fn modes_len(&self) -> usize {
        self.modes.len()
    }
}
