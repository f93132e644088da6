//! A constant force moving on a taut string: the solver against the modal closed form.

use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, Simulation, SolverError, SpeedProfile,
    Structure, TensionOnly,
};
use panhead_ocl_model::banded::SymBanded;
use panhead_ocl_model::beam;
use panhead_ocl_model::config::WireConfig;
use panhead_ocl_model::WirePoint;
use panhead_pantograph::{LumpedConfig, LumpedPantograph};

const L: f64 = 100.0;
const T: f64 = 20_000.0;
const MU: f64 = 1.35;
const N: usize = 400;
const PIN: f64 = 1e10;

/// An undamped taut string pinned at both ends (w = 0 there), weightless.
struct String {
    m: SymBanded,
    k: SymBanded,
}

impl String {
    fn new() -> Self {
        let x: Vec<f64> = (0..=N).map(|i| L * i as f64 / N as f64).collect();
        let dof: Vec<usize> = (0..=N).map(|i| 2 * i).collect();
        let mut k = SymBanded::zeros(2 * (N + 1), 3);
        let mut m = SymBanded::zeros(2 * (N + 1), 3);
        let mut f = vec![0.0; 2 * (N + 1)];
        let wire = WireConfig {
            tension: T,
            linear_mass: MU,
            bending_stiffness: 0.0,
        };
        beam::assemble_wire(&x, &dof, &wire, 0.0, &mut k, &mut m, &mut f);
        k.add(0, 0, PIN);
        k.add(2 * N, 2 * N, PIN);
        Self { m, k }
    }
}

impl Structure for String {
    fn dofs(&self) -> usize {
        2 * (N + 1)
    }
    fn mass(&self) -> &SymBanded {
        &self.m
    }
    fn stiffness(&self) -> &SymBanded {
        &self.k
    }
    fn rayleigh(&self) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn constant_load(&self) -> Vec<f64> {
        vec![0.0; self.dofs()]
    }
    fn static_state(&self) -> Vec<f64> {
        vec![0.0; self.dofs()]
    }
    fn static_state_under(&self, loads: &[(f64, f64)]) -> Result<Vec<f64>, SolverError> {
        let mut f = vec![0.0; self.dofs()];
        for &(x, p) in loads {
            self.contact_point(x)?.add_force(p, &mut f);
        }
        Ok(self.k.cholesky()?.solve(&f))
    }
    fn tension_only(&self) -> Vec<TensionOnly> {
        Vec::new()
    }
    fn contact_point(&self, x: f64) -> Result<WirePoint, SolverError> {
        let le = L / N as f64;
        let i = ((x / le).floor() as usize).min(N - 1);
        Ok(WirePoint {
            dofs: [2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3],
            weights: beam::shape(x / le - i as f64, le),
        })
    }
    fn extent(&self) -> (f64, f64) {
        (0.0, L)
    }
    fn wave_speed(&self) -> f64 {
        (T / MU).sqrt()
    }
    fn observed(&self) -> Vec<(f64, usize)> {
        vec![(L / 2.0, N)]
    }
    fn operating_height(&self, _x: f64, _force: f64) -> Result<f64, SolverError> {
        Ok(0.0)
    }
}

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
    let string = String::new();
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
