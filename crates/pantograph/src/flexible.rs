//! The paper's pantograph: the lumped lower part and two flexible contact strips.
//!
//! Coordinates (paper Eq. 4): `q = [w1, w2, w3_t, θ3_t, η_t…, w3_l, θ3_l, η_l…]`, `t`
//! the trailing and `l` the leading strip, `w3` the strip's heave at its centre (m), `θ3`
//! its roll about the longitudinal axis (rad, positive lifts the right side, `+y`), `η`
//! its mass-normalised flexible modal coordinates. The vertical displacement of a strip at
//! lateral `y` is `w3 + y·θ3 + S(y)·η`. Each strip hangs from `m2` on two Kelvin–Voigt
//! attachments (`k3/4`, `c3/4`) at `±attachment_y`, so the mass matrix is
//! `diag(m1, m2, m3, I3, 1…, m3, I3, 1…)` (Eq. 5) and the stiffness is the lower chain plus
//! `k3/4·Σ Nᵀ·N` over the attachments plus `diag(ω²)` for the modes (Eq. 6), with `N`
//! the attachment's relative displacement (strip minus `w2`). Damping is analogous, with
//! a modal damping ratio for the flexible modes.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::check_min;
use crate::lumped::LumpedConfig;
use crate::model::{static_uplift, ContactPoint, Pantograph, Sensor};
use crate::strip::{StripConfig, StripModel};
use crate::PantographError;

/// Configuration of the flexible-strip pantograph.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlexibleConfig {
    /// Lower part (`m1`, `m2`, `k1`, `k2`, `c1`, `c2`) and the head suspension `k3`, `c3`,
    /// shared among the four attachments; `m3` is replaced by the strips. The default is
    /// EN 50318's but for `c3` ([`DEFAULT_ATTACHMENT_DAMPING`]; EN 50318's lumped head has
    /// none).
    pub lumped: LumpedConfig,
    /// The contact strip (both strips are equal).
    pub strip: StripConfig,
    /// Flexible strip modes below this frequency are kept (Hz); must exceed the rigid modes.
    pub cutoff_hz: f64,
    /// Lateral position of the attachments, `±attachment_y` (m).
    pub attachment_y: f64,
    /// Lateral positions of the accelerometers on each strip (m).
    pub sensor_y: Vec<f64>,
    /// Longitudinal distance between the two strips (m); the leading one is ahead by
    /// half of it, the trailing one behind.
    pub strip_spacing: f64,
    /// Damping ratio of each flexible strip mode.
    pub modal_damping: f64,
}

/// Default attachment damping `c3` of the flexible-strip pantograph (N·s/m, shared by the
/// four attachments): 10 % of critical in the strips' rigid heave on their attachments.
///
/// The paper does not give it; with none, the undamped heave (4.8 Hz) and roll (6.6 Hz)
/// modes resonate with the dropper-passing frequency or its harmonics at some speeds and
/// `Rt_stag` loses the stagger there. 10 % is the smallest damping ratio, in steps of 5 %,
/// for which `Rt_stag` follows the wire's lateral position (correlation ≥ 0.9, both
/// strips) at every speed from 40 to 300 km/h: the sweep is in `docs/pantograph.md`.
pub const DEFAULT_ATTACHMENT_DAMPING: f64 = 47.0;

impl Default for FlexibleConfig {
    fn default() -> Self {
        Self {
            lumped: LumpedConfig {
                c3: DEFAULT_ATTACHMENT_DAMPING,
                ..LumpedConfig::default()
            },
            strip: StripConfig::default(),
            cutoff_hz: 300.0,
            attachment_y: 0.55,
            sensor_y: vec![-0.55, 0.55],
            strip_spacing: 0.5,
            modal_damping: 0.02,
        }
    }
}

impl FlexibleConfig {
    /// Parses a TOML document (missing keys take their defaults).
    pub fn from_toml_str(text: &str) -> Result<Self, PantographError> {
        toml::from_str(text).map_err(|e| PantographError::Parse(e.to_string()))
    }
}

/// The flexible-strip pantograph.
#[derive(Debug, Clone)]
pub struct FlexiblePantograph {
    config: FlexibleConfig,
    strip: StripModel,
    mass: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    damping: DMatrix<f64>,
    contacts: Vec<ContactPoint>,
    sensors: Vec<Sensor>,
}

/// Rigid heave and roll, attachment springs: the frequencies the cutoff must exceed (Hz).
fn rigid_strip_frequencies(config: &FlexibleConfig, strip: &StripModel) -> [f64; 2] {
    let k = config.lumped.k3 / 4.0;
    let a = config.attachment_y;
    let tau = std::f64::consts::TAU;
    [
        (2.0 * k / strip.mass).sqrt() / tau,
        (2.0 * k * a * a / strip.inertia).sqrt() / tau,
    ]
}

impl FlexiblePantograph {
    /// Builds the strip FE model, its modes and the pantograph matrices.
    pub fn new(config: &FlexibleConfig) -> Result<Self, PantographError> {
        config.lumped.validate()?;
        check_min("cutoff_hz", config.cutoff_hz, 0.0, false)?;
        check_min("strip_spacing", config.strip_spacing, 0.0, true)?;
        check_min("modal_damping", config.modal_damping, 0.0, true)?;
        check_min("attachment_y", config.attachment_y, 0.0, false)?;
        let strip = StripModel::new(&config.strip, config.cutoff_hz)?;
        let rigid = rigid_strip_frequencies(config, &strip);
        let highest = rigid[0].max(rigid[1]);
        if config.cutoff_hz <= highest {
            return Err(PantographError::InvalidParameter {
                field: "cutoff_hz".into(),
                value: config.cutoff_hz,
                allowed: format!("above the strips' rigid modes ({highest:.2} Hz)"),
            });
        }
        let h = strip.half_length();
        if config.attachment_y > h {
            return Err(PantographError::OffStrip {
                y: config.attachment_y,
                half_length: h,
            });
        }
        for &y in &config.sensor_y {
            if !(y.abs() <= h) {
                return Err(PantographError::OffStrip { y, half_length: h });
            }
        }
        let nm = strip.modes.len();
        let n = 2 + 2 * (2 + nm);
        let l = &config.lumped;
        let mut mass = DMatrix::zeros(n, n);
        let mut stiffness = DMatrix::zeros(n, n);
        let mut damping = DMatrix::zeros(n, n);
        mass[(0, 0)] = l.m1;
        mass[(1, 1)] = l.m2;
        let kl = l.lower_block(l.k1, l.k2);
        let cl = l.lower_block(l.c1, l.c2);
        for i in 0..2 {
            for j in 0..2 {
                stiffness[(i, j)] = kl[i][j];
                damping[(i, j)] = cl[i][j];
            }
        }
        let mut model = Self {
            config: config.clone(),
            strip,
            mass,
            stiffness,
            damping,
            contacts: vec![
                ContactPoint {
                    name: "trailing".into(),
                    offset: -config.strip_spacing / 2.0,
                    half_width: h,
                },
                ContactPoint {
                    name: "leading".into(),
                    offset: config.strip_spacing / 2.0,
                    half_width: h,
                },
            ],
            sensors: Vec::new(),
        };
        for s in 0..2 {
            let b = model.strip_base(s);
            model.mass[(b, b)] = model.strip.mass;
            model.mass[(b + 1, b + 1)] = model.strip.inertia;
            // Heave is at y = 0 and roll about the centre's axis: an asymmetric strip
            // couples them by its first moment.
            model.mass[(b, b + 1)] = model.strip.mass_moment_y;
            model.mass[(b + 1, b)] = model.strip.mass_moment_y;
            for (k, mode) in model.strip.modes.iter().enumerate() {
                let w = std::f64::consts::TAU * mode.frequency_hz;
                model.mass[(b + 2 + k, b + 2 + k)] = 1.0;
                model.stiffness[(b + 2 + k, b + 2 + k)] = w * w;
                model.damping[(b + 2 + k, b + 2 + k)] = 2.0 * config.modal_damping * w;
            }
            for y in [-config.attachment_y, config.attachment_y] {
                let mut nv = model.strip_shape(s, y)?;
                nv[1] -= 1.0;
                let nnt = &nv * nv.transpose();
                model.stiffness += &nnt * (l.k3 / 4.0);
                model.damping += &nnt * (l.c3 / 4.0);
            }
            for &y in &config.sensor_y {
                let side = if y > 0.0 {
                    "right"
                } else if y < 0.0 {
                    "left"
                } else {
                    "centre"
                };
                model.sensors.push(Sensor {
                    name: format!("{}_{side}", model.contacts[s].name),
                    contact: s,
                    y,
                });
            }
        }
        Ok(model)
    }

    /// First coordinate of strip `s` (0 trailing, 1 leading).
    fn strip_base(&self, s: usize) -> usize {
        2 + s * (2 + self.strip.modes.len())
    }

    fn strip_shape(&self, s: usize, y: f64) -> Result<DVector<f64>, PantographError> {
        let mut v = DVector::zeros(self.mass.nrows());
        self.strip_shape_into(s, y, &mut v)?;
        Ok(v)
    }

    /// Strip `s`'s row at `y` in `v` (of the model's length): heave, `y`·roll, the modes.
    fn strip_shape_into(
        &self,
        s: usize,
        y: f64,
        v: &mut DVector<f64>,
    ) -> Result<(), PantographError> {
        let b = self.strip_base(s);
        v.fill(0.0);
        v[b] = 1.0;
        v[b + 1] = y;
        let modes = self.strip.modes_len();
        self.strip
            .shape_into(y, &mut v.as_mut_slice()[b + 2..b + 2 + modes])
    }

    /// The strip FE model (mass, inertia, modes).
    pub fn strip(&self) -> &StripModel {
        &self.strip
    }

    /// The configuration.
    pub fn config(&self) -> &FlexibleConfig {
        &self.config
    }

    /// Rigid heave and roll frequencies of a strip on its attachments with `m2` held (Hz).
    pub fn rigid_strip_frequencies(&self) -> [f64; 2] {
        rigid_strip_frequencies(&self.config, &self.strip)
    }
}

impl Pantograph for FlexiblePantograph {
    fn dofs(&self) -> usize {
        self.mass.nrows()
    }
    fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }
    fn stiffness(&self) -> &DMatrix<f64> {
        &self.stiffness
    }
    fn damping(&self) -> &DMatrix<f64> {
        &self.damping
    }
    fn static_force(&self, speed_kmh: f64) -> Result<DVector<f64>, PantographError> {
        let mut f = DVector::zeros(self.dofs());
        f[0] = static_uplift(speed_kmh)?;
        Ok(f)
    }
    fn contacts(&self) -> &[ContactPoint] {
        &self.contacts
    }
    fn contact_shape_into(
        &self,
        contact: usize,
        y: f64,
        out: &mut DVector<f64>,
    ) -> Result<(), PantographError> {
        if contact >= 2 {
            return Err(PantographError::NoSuchIndex {
                what: "contact",
                index: contact,
                count: 2,
            });
        }
        if out.len() != self.mass.nrows() {
            *out = DVector::zeros(self.mass.nrows());
        }
        self.strip_shape_into(contact, y, out)
    }
    fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }
}
