//! The trace of the stagger in the strip accelerations (paper Section 3, Figs. 5–8), end
//! to end: the catenary, the flexible-strip pantograph and the solver give accelerations
//! whose `Rt_stag` follows the contact wire's lateral position.
//!
//! Two checks that do not depend on tuned thresholds alone:
//! - mirror symmetry: the pantograph is symmetric, so mirroring the stagger (y → −y) swaps
//!   its left and right sensors exactly, up to rounding;
//! - the paper's finding (Fig. 8(c)): `Rt_stag` over 5 m windows is "almost directly
//!   proportional to the contact wire lateral position", so its correlation with the
//!   stagger at the window centres is close to 1, and its sign says which side the wire is
//!   on (the sensor the wire moves toward sees more power). The paper's three speeds are
//!   run. (With no attachment damping the trace was weak at 100 km/h: the strips' rigid
//!   modes resonated with the dropper passing; the default damping fixes that, and
//!   `panhead validate stagger` sweeps 40–300 km/h.)
//!
//! `cargo test -p panhead --test stagger_trace -- --nocapture` prints the figures.

use panhead_datasets::trends::correlation;
use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, RunOutput, SensorTrace, Simulation,
    SpeedProfile,
};
use panhead_ocl_model::{Catenary, CatenaryConfig, StaggerConfig, StaggerGeometry};
use panhead_pantograph::{FlexibleConfig, FlexiblePantograph};
use panhead_wavelet::{rt_stag, MorletCwt, MovingWindow, Padding, ScaleBand};

const SPANS: usize = 6;
/// Distance (m) of the pantograph's start from the first support and of its end from the
/// last.
const MARGIN: f64 = 5.0;

/// The line, its zig-zag (±0.2 m, no randomness) and a simulation on it: `K_int` depends
/// on Δt only, so all speeds share it.
struct Line<'c> {
    supports: Vec<f64>,
    stagger: StaggerGeometry,
    sim: Simulation<'c>,
}

impl<'c> Line<'c> {
    fn new(cat: &'c Catenary) -> Self {
        let supports: Vec<f64> = cat.supports().iter().map(|s| s.x).collect();
        let stagger = StaggerGeometry::new(&StaggerConfig::default(), &supports, &[], &[]).unwrap();
        let sim = Simulation::new(cat, IntegrationParameters::default()).unwrap();
        Self {
            supports,
            stagger,
            sim,
        }
    }

    /// One run of the paper's pantograph on the stagger times `sign`.
    fn run(&mut self, sign: f64, speed_kmh: f64) -> RunOutput {
        let panto = FlexiblePantograph::new(&FlexibleConfig::default()).unwrap();
        let stagger = &self.stagger;
        let lateral = |x: f64| sign * stagger.lateral_at(x);
        let geometry = LineGeometry {
            lateral: &lateral,
            wear: &|_| 0.0,
        };
        let (first, last) = (self.supports[0], self.supports[self.supports.len() - 1]);
        let run = [PantographRun {
            model: &panto,
            start: first + MARGIN,
            speed: SpeedProfile::constant(speed_kmh),
        }];
        let duration = (last - first - 2.0 * MARGIN) / (speed_kmh / 3.6);
        self.sim.run(&run, &geometry, duration).unwrap()
    }
}

fn sensor<'a>(out: &'a RunOutput, name: &str) -> &'a SensorTrace {
    out.sensors
        .iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("sensor {name}"))
}

/// The mirror difference relative to the peak, the correlation of `Rt_stag` with the
/// stagger, and the windows with the right sign out of those with |y| > 0.1 m.
fn trace(line: &mut Line<'_>, speed_kmh: f64) -> (f64, f64, usize, usize) {
    let out = line.run(1.0, speed_kmh);
    let mirrored = line.run(-1.0, speed_kmh);

    // Mirror symmetry: right under +y is left under −y.
    let (right, left) = (sensor(&out, "leading_right"), sensor(&out, "leading_left"));
    let peak = right
        .acceleration
        .iter()
        .fold(0.0f64, |m, a| m.max(a.abs()));
    let mirror = sensor(&mirrored, "leading_left")
        .acceleration
        .iter()
        .zip(&right.acceleration)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    // Rt_stag over the paper's 5 m windows (75 % overlap), 5–50 Hz, away from the first
    // and the last span (where the run starts and ends).
    let dt = out.dt;
    let n = right.acceleration.len();
    let mut cwt = MorletCwt::new(n, dt, &ScaleBand::default(), Padding::Minimal).unwrap();
    let sawp_r = cwt.sawp(&right.acceleration).unwrap();
    let sawp_l = cwt.sawp(&left.acceleration).unwrap();
    let window = MovingWindow::default();
    let (from, to) = (line.supports[1], line.supports[SPANS - 1]);
    let wr = window.apply(&right.x, &sawp_r, from, to).unwrap();
    let wl = window.apply(&left.x, &sawp_l, from, to).unwrap();
    let rt = rt_stag(&wr.mean, &wl.mean).unwrap();
    let lateral: Vec<f64> = wr
        .centre
        .iter()
        .map(|&x| line.stagger.lateral_at(x))
        .collect();
    let r = correlation(&rt, &lateral);
    // Where the wire is on the right, the right sensor sees more power.
    let (mut agree, mut count) = (0, 0);
    for (v, y) in rt.iter().zip(&lateral) {
        if y.abs() > 0.1 {
            count += 1;
            if v.signum() == y.signum() {
                agree += 1;
            }
        }
    }
    (mirror / peak, r, agree, count)
}

#[test]
fn strip_accelerations_carry_the_stagger() {
    let mut config = CatenaryConfig::default();
    config.geometry.spans = SPANS;
    let cat = Catenary::new(&config).unwrap();
    let mut line = Line::new(&cat);
    let all: Vec<_> = [100.0, 200.0, 300.0]
        .map(|v| (v, trace(&mut line, v)))
        .into();
    for &(speed, (mirror, r, agree, count)) in &all {
        println!(
            "{speed} km/h: mirror difference {mirror:.1e} of the peak; Rt_stag's correlation with the stagger {r:.3}, sign right in {agree} of {count} windows with |y| > 0.1 m"
        );
    }
    // Measured: correlation 0.982 / 0.990 / 0.986 and every sign right at 100 / 200 / 300 km/h.
    for (speed, (mirror, r, agree, count)) in all {
        assert!(mirror <= 1e-7, "{speed} km/h: mirror difference {mirror}");
        assert!(r > 0.95, "{speed} km/h: correlation {r}");
        assert!(
            agree == count,
            "{speed} km/h: sign right in {agree} of {count}"
        );
    }
}
