//! The EN 50318:2018 dynamic validation (paper Table 7): simple AC catenary, two
//! reference pantographs 200 m apart, 275 and 320 km/h.
//!
//! Every quantity is taken in the standard's validation range, 0–20 Hz: the contact force,
//! the contact point's height and the steady arms' uplift are filtered 0–20 Hz (an FFT
//! brick-wall filter over the whole record, zero phase); σ per band by band-pass filtering
//! the same way. Statistics are taken over
//! an evaluation section of two central spans, where both pantographs run free of the
//! start transient and far from the ends.
//!
//! Working height: a pantograph's drive holds its uplift force, not its height, while the
//! reference model has a frame spring `k1` to ground whose zero is open. The case first
//! runs with the zero at the static operating height, then shifts each pantograph's zero
//! by `(f_sta − F̄)/k1` — a constant extra force `f_sta − F̄` on the frame — so that its
//! mean contact force `F̄` over the section meets the static uplift `f_sta`, and reports
//! the second run ([`Case::calibrate_working_height`]).

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use serde::Serialize;

use nalgebra::{DMatrix, DVector};
use panhead_ocl_model::validation::verdict;
use panhead_ocl_model::{Catenary, CatenaryConfig};
use panhead_pantograph::{
    ContactPoint, LumpedConfig, LumpedPantograph, Pantograph, PantographError, Sensor,
};

use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, RunOutput, Simulation, SpeedProfile,
};

use crate::error::DatasetError;

/// The reference case's layout (the parameter sheet leaves these open).
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The catenary (default: EN 50318 with 20 spans).
    pub catenary: CatenaryConfig,
    /// The pantograph (default: EN 50318 lumped model).
    pub pantograph: LumpedConfig,
    /// Distance between the leading and trailing pantographs (m).
    pub spacing: f64,
    /// Start of the trailing pantograph (m).
    pub start: f64,
    /// Evaluation section `[a, b]` (m).
    pub section: (f64, f64),
    /// Time integration.
    pub params: IntegrationParameters,
    /// Shift each pantograph's working height after a first run so that its mean contact
    /// force in the section equals its static uplift (see the module docs).
    pub calibrate_working_height: bool,
}

impl Default for Case {
    fn default() -> Self {
        let mut catenary = CatenaryConfig::default();
        catenary.geometry.spans = 20;
        Self {
            catenary,
            pantograph: LumpedConfig::default(),
            spacing: 200.0,
            start: 5.0,
            section: (550.0, 660.0),
            params: IntegrationParameters::default(),
            calibrate_working_height: true,
        }
    }
}

/// A pantograph whose static force is raised by `extra` (N, summed over its DoFs), i.e.
/// whose frame-spring zero is shifted by `extra / k1`.
struct Shifted<'a> {
    inner: &'a (dyn Pantograph + Sync),
    extra: f64,
}

impl Pantograph for Shifted<'_> {
    fn dofs(&self) -> usize {
        self.inner.dofs()
    }
    fn mass(&self) -> &DMatrix<f64> {
        self.inner.mass()
    }
    fn stiffness(&self) -> &DMatrix<f64> {
        self.inner.stiffness()
    }
    fn damping(&self) -> &DMatrix<f64> {
        self.inner.damping()
    }
    fn static_force(&self, speed_kmh: f64) -> Result<DVector<f64>, PantographError> {
        let f = self.inner.static_force(speed_kmh)?;
        let total = f.sum();
        Ok(f * (1.0 + self.extra / total))
    }
    fn contacts(&self) -> &[ContactPoint] {
        self.inner.contacts()
    }
    fn contact_shape_into(
        &self,
        contact: usize,
        y: f64,
        out: &mut DVector<f64>,
    ) -> Result<(), PantographError> {
        self.inner.contact_shape_into(contact, y, out)
    }
    fn sensors(&self) -> &[Sensor] {
        self.inner.sensors()
    }
    fn sensor_shape(&self, sensor: usize) -> Result<DVector<f64>, PantographError> {
        self.inner.sensor_shape(sensor)
    }
}

/// The quantities of Table 7.
pub const QUANTITIES: [&str; 8] = [
    "mean",
    "std",
    "std_0_5",
    "std_5_20",
    "max",
    "min",
    "position_range",
    "uplift_max",
];

/// Acceptance ranges `[min, max]` of EN 50318:2018 in the order of [`QUANTITIES`], for
/// (275 km/h leading, 275 trailing, 320 leading, 320 trailing). Forces in N, lengths in mm.
pub const RANGES: [[(f64, f64); 8]; 4] = [
    [
        (141.5, 146.5),
        (31.9, 34.8),
        (26.4, 28.9),
        (16.2, 22.4),
        (219.0, 244.0),
        (71.0, 86.0),
        (19.0, 49.0),
        (39.0, 48.0),
    ],
    [
        (141.5, 146.5),
        (50.0, 54.5),
        (41.2, 45.4),
        (25.2, 34.7),
        (241.0, 290.0),
        (14.0, 50.0),
        (53.0, 70.0),
        (45.0, 54.0),
    ],
    [
        (166.5, 171.5),
        (49.5, 62.9),
        (38.7, 44.4),
        (29.0, 46.2),
        (295.0, 343.0),
        (55.0, 82.0),
        (39.0, 51.0),
        (57.0, 64.0),
    ],
    [
        (166.5, 171.5),
        (30.2, 43.8),
        (14.3, 23.3),
        (26.7, 38.2),
        (252.0, 317.0),
        (21.0, 86.0),
        (18.0, 35.0),
        (50.0, 61.0),
    ],
];

/// One value beside its range.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// `"leading"` or `"trailing"`.
    pub pantograph: String,
    /// One of [`QUANTITIES`].
    pub quantity: String,
    /// The simulated value.
    pub value: f64,
    /// Lower end of the range.
    pub min: f64,
    /// Upper end of the range.
    pub max: f64,
}

impl Check {
    /// Whether the value lies in its range.
    pub fn pass(&self) -> bool {
        self.value >= self.min && self.value <= self.max
    }
}

/// The table `panhead validate en50318` prints: the case, each value beside its range,
/// and how many lie in range.
pub struct En50318Table<'a> {
    /// The case the values come from.
    pub case: &'a Case,
    /// Its values ([`run_all`]).
    pub checks: &'a [Check],
}

impl std::fmt::Display for En50318Table<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let case = self.case;
        writeln!(f, "EN 50318:2018 dynamic validation (paper Table 7)")?;
        writeln!(
            f,
            "{} spans, two EN 50318 pantographs {} m apart, section {}–{} m, all quantities filtered 0–20 Hz\n",
            case.catenary.geometry.spans, case.spacing, case.section.0, case.section.1
        )?;
        writeln!(
            f,
            "{:>6} {:<9} {:<15} {:>9} {:>17}  result",
            "km/h", "pantograph", "quantity", "value", "range"
        )?;
        for c in self.checks {
            writeln!(
                f,
                "{:>6} {:<9} {:<15} {:>9.1} {:>17}  {}",
                c.speed_kmh,
                c.pantograph,
                c.quantity,
                c.value,
                format!("[{}, {}]", c.min, c.max),
                verdict(c.pass())
            )?;
        }
        let passed = self.checks.iter().filter(|c| c.pass()).count();
        write!(f, "\n{passed} of {} values in range", self.checks.len())
    }
}

/// Zero-phase brick-wall band filter: keeps the bins with `lo < f ≤ hi` (and DC when
/// `lo < 0`).
pub fn band_filter(x: &[f64], dt: f64, lo: f64, hi: f64) -> Vec<f64> {
    let n = x.len();
    let mut planner = FftPlanner::new();
    let mut buf: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, 0.0)).collect();
    planner.plan_fft_forward(n).process(&mut buf);
    let df = 1.0 / (n as f64 * dt);
    for (k, c) in buf.iter_mut().enumerate() {
        let f = (k.min(n - k)) as f64 * df;
        if !(f > lo && f <= hi) {
            *c = Complex::default();
        }
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    buf.iter().map(|c| c.re / n as f64).collect()
}

fn stats(v: &[f64]) -> (f64, f64) {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (
        m,
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt(),
    )
}

/// The eight statistics of one pantograph in the section, in the order of [`QUANTITIES`].
pub fn statistics(out: &RunOutput, pantograph: usize, section: (f64, f64), span: f64) -> Vec<f64> {
    let contacts: Vec<_> = out
        .contacts
        .iter()
        .filter(|c| c.pantograph == pantograph)
        .collect();
    let n = contacts[0].force.len();
    let total: Vec<f64> = (0..n)
        .map(|i| contacts.iter().map(|c| c.force[i]).sum())
        .collect();
    let x = &contacts[0].x;
    let inside: Vec<usize> = (0..n)
        .filter(|&i| x[i] >= section.0 && x[i] <= section.1)
        .collect();
    let pick = |v: &[f64]| inside.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let f20 = pick(&band_filter(&total, out.dt, -1.0, 20.0));
    let f5 = pick(&band_filter(&total, out.dt, -1.0, 5.0));
    let f520 = pick(&band_filter(&total, out.dt, 5.0, 20.0));
    let (mean, std) = stats(&f20);
    let height = pick(&band_filter(&contacts[0].height, out.dt, -1.0, 20.0));
    let uplift = out
        .observed
        .iter()
        .filter(|o| o.x >= section.0 && o.x <= section.1)
        .flat_map(|o| {
            let u = band_filter(&o.uplift, out.dt, -1.0, 20.0);
            (0..n)
                .filter(move |&i| (x[i] - o.x).abs() <= span / 2.0)
                .map(move |i| u[i])
        })
        .fold(f64::NEG_INFINITY, f64::max);
    vec![
        mean,
        std,
        stats(&f5).1,
        stats(&f520).1,
        f20.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        f20.iter().copied().fold(f64::INFINITY, f64::min),
        1e3 * (height.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - height.iter().copied().fold(f64::INFINITY, f64::min)),
        1e3 * uplift,
    ]
}

/// Runs the case at one speed and returns its 16 checks (leading, then trailing).
pub fn run_speed(case: &Case, speed_kmh: f64) -> Result<Vec<Check>, DatasetError> {
    run_speeds(case, &[speed_kmh])
}

/// Runs both speeds (275 and 320 km/h) and returns the 32 checks.
pub fn run_all(case: &Case) -> Result<Vec<Check>, DatasetError> {
    run_speeds(case, &[275.0, 320.0])
}

/// One catenary, pantograph and factorization for every speed.
fn run_speeds(case: &Case, speeds: &[f64]) -> Result<Vec<Check>, DatasetError> {
    let cat = Catenary::new(&case.catenary)?;
    let panto = LumpedPantograph::new(&case.pantograph)?;
    let sim = Simulation::new(&cat, case.params)?;
    let mut all = Vec::new();
    for &v in speeds {
        all.extend(run_on(&sim, &panto, case, v)?);
    }
    Ok(all)
}

/// Runs leading and trailing pantographs with extra static forces `extra` (N).
fn simulate(
    sim: &Simulation<'_>,
    panto: &(dyn Pantograph + Sync),
    case: &Case,
    speed_kmh: f64,
    extra: [f64; 2],
) -> Result<RunOutput, DatasetError> {
    let lead = Shifted {
        inner: panto,
        extra: extra[0],
    };
    let trail = Shifted {
        inner: panto,
        extra: extra[1],
    };
    let runs = [
        PantographRun {
            model: &lead,
            start: case.start + case.spacing,
            speed: SpeedProfile::constant(speed_kmh),
        },
        PantographRun {
            model: &trail,
            start: case.start,
            speed: SpeedProfile::constant(speed_kmh),
        },
    ];
    let duration = (case.section.1 + 10.0 - case.start) / (speed_kmh / 3.6);
    Ok(sim.run(&runs, &LineGeometry::straight(), duration)?)
}

fn run_on(
    sim: &Simulation<'_>,
    panto: &(dyn Pantograph + Sync),
    case: &Case,
    speed_kmh: f64,
) -> Result<Vec<Check>, DatasetError> {
    let span = case.catenary.geometry.span_length;
    let mut out = simulate(sim, panto, case, speed_kmh, [0.0; 2])?;
    if case.calibrate_working_height {
        let f_sta = panto.static_force(speed_kmh)?.sum();
        let extra = [0, 1].map(|p| f_sta - statistics(&out, p, case.section, span)[0]);
        out = simulate(sim, panto, case, speed_kmh, extra)?;
    }
    let row = if speed_kmh < 300.0 { 0 } else { 2 };
    let mut checks = Vec::new();
    for (p, name) in [(0, "leading"), (1, "trailing")] {
        let values = statistics(&out, p, case.section, span);
        for (q, v) in values.iter().enumerate() {
            let (min, max) = RANGES[row + p][q];
            checks.push(Check {
                speed_kmh,
                pantograph: name.into(),
                quantity: QUANTITIES[q].into(),
                value: *v,
                min,
                max,
            });
        }
    }
    Ok(checks)
}
