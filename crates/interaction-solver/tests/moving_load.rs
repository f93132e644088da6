//! A constant force moving on a taut string: the solver against the modal closed form.

#[path = "../examples/taut_string.rs"]
mod example;

use example::TautString;
use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, Simulation, SolverError, SpeedProfile,
    Structure, StructurePoint, SymBanded, TensionOnly,
};
use panhead_pantograph::{LumpedConfig, LumpedPantograph};

const L: f64 = 100.0;
const T: f64 = 20_000.0;
const MU: f64 = 1.35;
const N: usize = 400;

/// Modal solution of a force `p` moving from `x0` at speed `v` on the pinned string,
/// starting from the static deflection under it, at rest.
fn closed_form(p: f64, x0: f64, v: f64, x: f64, t: f64) -> f64 {
    let c = (T / MU).sqrt();
    (1..400)
        .map(|n| {
            let kn = n as f64 * std::f64::consts::PI / L;
            let (w, om, phi) = (kn * c, kn * v, kn * x0);
            let q = 2.0 * p / (MU * L);
            let a = q / (w * w - om * om);
            let eta_s = q * phi.sin() / (w * w);
            let eta = a * (om * t + phi).sin() + (eta_s - a * phi.sin()) * (w * t).cos()
                - a * om * phi.cos() / w * (w * t).sin();
            eta * (kn * x).sin()
        })
        .sum()
}

#[test]
fn moving_force_on_a_taut_string() {
    let string = TautString::new(L, T, MU, N);
    // A featherweight pantograph on a very soft frame: its contact force stays at the
    // static uplift to a fraction of a percent.
    let panto = LumpedPantograph::new(&LumpedConfig {
        m1: 0.01,
        m2: 0.01,
        m3: 0.01,
        k1: 1e-3,
        k2: 1e6,
        k3: 1e6,
        c1: 0.0,
        c2: 0.0,
        c3: 0.0,
        head_half_width: 1.0,
    })
    .unwrap();
    let v_kmh = 200.0;
    let v = v_kmh / 3.6;
    let x0 = 2.0;
    let duration = (L - 2.0 * x0) / v;
    let sim = Simulation::new(&string, IntegrationParameters::default()).unwrap();
    let run = [PantographRun {
        model: &panto,
        start: x0,
        speed: SpeedProfile::constant(v_kmh),
    }];
    let out = sim.run(&run, &LineGeometry::straight(), duration).unwrap();
    let p = 9.7e-4 * v_kmh * v_kmh + 70.0;
    // Compare while the force acts: past mid-span the featherweight head starts to bounce
    // on the wave ahead of it, which the closed form (a permanent force) cannot follow.
    let f = &out.contacts[0].force;
    let end = f.iter().position(|v| *v == 0.0).unwrap_or(f.len());
    assert!(
        x0 + v * end as f64 * out.dt > 0.55 * L,
        "contact lost at step {end}"
    );
    let fmean = f[..end].iter().sum::<f64>() / end as f64;
    assert!((fmean / p - 1.0).abs() < 0.05, "{fmean} vs {p}");
    let mid = &out.observed[0].uplift;
    let peak = (0..mid.len())
        .map(|i| closed_form(p, x0, v, L / 2.0, (i + 1) as f64 * out.dt).abs())
        .fold(0.0, f64::max);
    assert!(peak > 0.05, "{peak}");
    for i in (0..end).step_by(25) {
        let t = (i + 1) as f64 * out.dt;
        let exact = closed_form(p, x0, v, L / 2.0, t);
        assert!(
            (mid[i] - exact).abs() < 1e-3 * peak,
            "t = {t}: {} vs {exact}",
            mid[i]
        );
    }
}

/// The string with one of its answers broken.
struct Broken {
    string: TautString,
    flaw: &'static str,
}

impl Structure for Broken {
    fn dofs(&self) -> usize {
        self.string.dofs()
    }
    fn mass(&self) -> &SymBanded {
        self.string.mass()
    }
    fn stiffness(&self) -> &SymBanded {
        self.string.stiffness()
    }
    fn rayleigh(&self) -> (f64, f64) {
        match self.flaw {
            "rayleigh" => (f64::NAN, 0.0),
            _ => self.string.rayleigh(),
        }
    }
    fn constant_load(&self) -> Vec<f64> {
        match self.flaw {
            "load" => vec![0.0; 3],
            _ => self.string.constant_load(),
        }
    }
    fn tension_only(&self) -> Vec<TensionOnly> {
        let member = |top, bottom| TensionOnly {
            top,
            bottom,
            stiffness: 1e5,
            length: 0.0,
        };
        match self.flaw {
            "reach" => vec![member(10, 0)],
            "member dof" => vec![member(10_000, 9_999)],
            _ => Vec::new(),
        }
    }
    fn contact_point(&self, x: f64) -> Result<StructurePoint, SolverError> {
        match self.flaw {
            "point dof" => StructurePoint::new(&[(10_000, 1.0)]),
            _ => self.string.contact_point(x),
        }
    }
    fn extent(&self) -> (f64, f64) {
        self.string.extent()
    }
}

#[test]
fn an_outside_models_flaws_are_named() {
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let run = [PantographRun::constant(&panto, 5.0, 100.0)];
    for (flaw, expected) in [
        ("rayleigh", "structure Rayleigh alpha"),
        ("load", "structure constant load length"),
        ("reach", "tension-only element 0 reach"),
        ("member dof", "tension-only element 0 DoF"),
        ("point dof", "contact point at x = 5 m: DoF"),
    ] {
        let s = Broken {
            string: TautString::new(L, T, MU, 40),
            flaw,
        };
        let err = Simulation::new(&s, IntegrationParameters::default())
            .and_then(|sim| sim.run(&run, &LineGeometry::straight(), 0.1))
            .err()
            .unwrap_or_else(|| panic!("{flaw}: accepted"));
        assert!(err.to_string().contains(expected), "{flaw}: {err}");
    }
    // The model's own error comes through as itself.
    let err = TautString::new(L, T, MU, 40)
        .contact_point(-1.0)
        .unwrap_err();
    assert!(matches!(err, SolverError::Structure(_)), "{err:?}");
    assert_eq!(
        err.to_string(),
        "structure model: x = -1 m is off the string"
    );
    assert!(std::error::Error::source(&err).is_some());
}

#[test]
fn contact_points_take_one_to_eight_finite_terms() {
    let p = StructurePoint::new(&[(3, 0.25), (4, 0.75)]).unwrap();
    assert_eq!(p.dofs(), &[3, 4]);
    assert_eq!(p.value(&[0.0, 0.0, 0.0, 2.0, 4.0]), 3.5);
    let mut f = vec![0.0; 5];
    p.add_force(8.0, &mut f);
    assert_eq!(f, [0.0, 0.0, 0.0, 2.0, 6.0]);
    assert!(StructurePoint::new(&[]).is_err());
    assert!(StructurePoint::new(&[(0, 1.0); 9]).is_err());
    assert!(StructurePoint::new(&[(0, f64::NAN)]).is_err());
}
