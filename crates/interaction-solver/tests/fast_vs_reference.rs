//! The fast path against the full-system reference path, and against closed forms.

mod common;

use common::max_diff;

use panhead_interaction_solver::reference::reference_contact_forces;
use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, Simulation, SolverError, SpeedProfile,
    StepOutcome,
};
use panhead_ocl_model::{Catenary, CatenaryConfig};
use panhead_pantograph::{
    FlexibleConfig, FlexiblePantograph, LumpedConfig, LumpedPantograph, Pantograph,
};

fn small_catenary(spans: usize) -> Catenary {
    mesh_catenary(spans, 2, 1)
}

fn mesh_catenary(spans: usize, cw: usize, mw: usize) -> Catenary {
    let mut c = CatenaryConfig::default();
    c.geometry.spans = spans;
    c.mesh.contact_wire_elements = cw;
    c.mesh.messenger_wire_elements = mw;
    Catenary::new(&c).unwrap()
}

#[test]
fn lumped_pantograph_fast_equals_reference() {
    let cat = small_catenary(2);
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let params = IntegrationParameters::default();
    // Contact impacts amplify rounding (3 MN/m against a few kilograms), so the runs are
    // chosen to stay in contact; droppers still slacken and retension.
    let run = [PantographRun {
        model: &panto,
        start: 20.0,
        speed: SpeedProfile::constant(100.0),
    }];
    let geo = LineGeometry::straight();
    let sim = Simulation::new(&cat, params).unwrap();
    let fast = sim.run(&run, &geo, 0.6).unwrap();
    let reference = reference_contact_forces(&cat, &params, &run, &geo, 0.6).unwrap();
    let peak = reference[0].iter().copied().fold(0.0, f64::max);
    let d = max_diff(&fast.contacts[0].force, &reference[0]);
    assert!(d < 1e-8 * peak, "max difference {d} N of {peak} N");
    assert!(fast.contacts[0].force.iter().all(|f| *f > 0.0));
    // The run exercised the nonlinearities: droppers slackened and retensioned.
    assert!(
        fast.slack_events.iter().any(|e| e.slack) && fast.slack_events.iter().any(|e| !e.slack)
    );
}

/// A 3-span catenary (coarse mesh) with droppers `slack` slack at rest.
fn slack_at_rest(slack: &[usize]) -> Catenary {
    let mut c = CatenaryConfig::default();
    c.geometry.spans = 3;
    c.mesh.contact_wire_elements = 2;
    c.mesh.messenger_wire_elements = 1;
    common::slack_at_rest(&c, slack)
}

#[test]
fn droppers_slack_at_rest_fast_equals_reference() {
    // One slack dropper under the pantograph's path and two far ahead of it, at rest: the
    // fast path holds their balancing forces in its state.
    let cat = slack_at_rest(&[10, 20, 22]);
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let params = IntegrationParameters::default();
    let run = [PantographRun {
        model: &panto,
        start: 60.0,
        speed: SpeedProfile::constant(100.0),
    }];
    let geo = LineGeometry::straight();
    let sim = Simulation::new(&cat, params).unwrap();
    let fast = sim.run(&run, &geo, 0.8).unwrap();
    let reference = reference_contact_forces(&cat, &params, &run, &geo, 0.8).unwrap();
    let peak = reference[0].iter().copied().fold(0.0, f64::max);
    let d = max_diff(&fast.contacts[0].force, &reference[0]);
    // 2.7e-8 of the peak here (1.03e-8 while a longer dropper took the stiffness EA/L of
    // its new length, a slightly different problem; the path that carried the slack
    // forces among the step's forces gave 1.06e-8 on that one): rounding, amplified by
    // the contact stiffness. A dropper's force or slack taken wrongly differs by newtons.
    assert!(d < 5e-8 * peak, "max difference {d} N of {peak} N");
}

#[test]
fn flexible_pantograph_with_stagger_fast_equals_reference() {
    let cat = mesh_catenary(2, 2, 1);
    let panto = FlexiblePantograph::new(&FlexibleConfig::default()).unwrap();
    let params = IntegrationParameters::default();
    // Slow: a statically placed load sits in a kink of the wire (slope ≈ F/2T), and the
    // first steps slide it down that slope; at speed the flexible strips bounce off.
    let run = [PantographRun {
        model: &panto,
        start: 15.0,
        speed: SpeedProfile::constant(10.0),
    }];
    let lateral = |x: f64| 0.3 * (std::f64::consts::PI * x / 55.0).cos();
    let wear = |x: f64| 0.0002 * (1.0 + (x / 7.0).sin());
    let geo = LineGeometry {
        lateral: &lateral,
        wear: &wear,
    };
    let sim = Simulation::new(&cat, params).unwrap();
    let fast = sim.run(&run, &geo, 0.4).unwrap();
    let reference = reference_contact_forces(&cat, &params, &run, &geo, 0.4).unwrap();
    for c in 0..2 {
        // Up to the first contact loss (after it, impacts amplify rounding).
        let f = &fast.contacts[c].force;
        let end = f.iter().position(|v| *v == 0.0).unwrap_or(f.len());
        assert_eq!(end, f.len(), "contact {c} lost at step {end}");
        let peak = reference[c][..end].iter().copied().fold(0.0, f64::max);
        let d = max_diff(&f[..end], &reference[c][..end]);
        assert!(d < 1e-8 * peak, "contact {c}: {d} N of {peak} N");
    }
    assert_eq!(fast.sensors.len(), 4);
    assert!(fast.sensors[0].acceleration.iter().all(|a| a.is_finite()));
}

#[test]
fn pantograph_at_rest_stays_in_static_equilibrium() {
    // Placed statically, a standing pantograph keeps its contact force and leaves the
    // wire where the static solution puts it.
    let cat = small_catenary(2);
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let sim = Simulation::new(&cat, IntegrationParameters::default()).unwrap();
    let run = [PantographRun {
        model: &panto,
        start: 50.0,
        speed: SpeedProfile::constant(0.0),
    }];
    let out = sim.run(&run, &LineGeometry::straight(), 0.5).unwrap();
    let f = &out.contacts[0].force;
    let f0 = f[0];
    assert!(f0 > 60.0 && f0 < 90.0, "{f0}");
    assert!(
        max_diff(f, &vec![f0; f.len()]) < 1e-6,
        "{}",
        max_diff(f, &vec![f0; f.len()])
    );
    let loaded = sim.static_state_under(&[(50.0, f0)]).unwrap();
    let p = cat.cw_point(50.0).unwrap();
    let h = out.contacts[0].height[f.len() - 1];
    assert!(
        (h - p.value(&loaded)).abs() < 1e-6,
        "{h} vs {}",
        p.value(&loaded)
    );
}

#[test]
fn bad_runs_are_clear_errors() {
    let cat = small_catenary(2);
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let sim = Simulation::new(&cat, IntegrationParameters::default()).unwrap();
    let geo = LineGeometry::straight();
    let fast = [PantographRun {
        model: &panto,
        start: 10.0,
        speed: SpeedProfile::constant(500.0),
    }];
    let e = sim.run(&fast, &geo, 0.1).unwrap_err();
    assert!(e.to_string().contains("wave speed"), "{e}");
    let off = [PantographRun {
        model: &panto,
        start: 100.0,
        speed: SpeedProfile::constant(200.0),
    }];
    assert!(matches!(
        sim.run(&off, &geo, 1.0),
        Err(SolverError::OutsideLine { .. })
    ));
    let ok = [PantographRun {
        model: &panto,
        start: 10.0,
        speed: SpeedProfile::constant(200.0),
    }];
    assert!(sim.run(&ok, &geo, -1.0).is_err());
    let mut bad = IntegrationParameters::default();
    bad.dt = 0.0;
    assert!(matches!(
        Simulation::new(&cat, bad),
        Err(SolverError::InvalidParameter { .. })
    ));
    for rest_tolerance in [-1e-20, f64::NAN] {
        let mut bad = IntegrationParameters::default();
        bad.rest_tolerance = rest_tolerance;
        let err = Simulation::new(&cat, bad)
            .err()
            .expect("a bad rest tolerance");
        assert!(err.to_string().contains("rest_tolerance"), "{err}");
    }
    let flex = FlexiblePantograph::new(&FlexibleConfig::default()).unwrap();
    let wide = |_: f64| 0.7;
    let geo = LineGeometry {
        lateral: &wide,
        wear: &|_| 0.0,
    };
    let run = [PantographRun {
        model: &flex,
        start: 10.0,
        speed: SpeedProfile::constant(200.0),
    }];
    assert!(sim
        .run(&run, &geo, 0.1)
        .unwrap_err()
        .to_string()
        .contains("off the strip"));
}

#[test]
fn batched_runs_equal_single_runs() {
    let cat = small_catenary(3);
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let sim = Simulation::new(&cat, IntegrationParameters::default()).unwrap();
    let lateral = |x: f64| 0.2 * (std::f64::consts::PI * x / 55.0).cos();
    let specs: Vec<panhead_interaction_solver::RunSpec> = (0..10)
        .map(|k| panhead_interaction_solver::RunSpec {
            pantographs: vec![PantographRun {
                model: &panto,
                start: 10.0 + k as f64,
                speed: SpeedProfile::constant(150.0 + 10.0 * k as f64),
            }],
            geometry: LineGeometry {
                lateral: &lateral,
                wear: &|_| 0.0,
            },
            duration: 0.2 + 0.01 * k as f64,
        })
        .collect();
    let batch = sim.run_batch(&specs).unwrap();
    assert_eq!(batch.len(), 10);
    for (spec, b) in specs.iter().zip(&batch) {
        let single = sim
            .run(&spec.pantographs, &spec.geometry, spec.duration)
            .unwrap();
        assert_eq!(single.contacts[0].force, b.contacts[0].force);
        assert_eq!(single.observed[1].uplift, b.observed[1].uplift);
    }
}

#[test]
fn variable_speed_fast_equals_reference() {
    // Accelerating against time, and braking then accelerating against position: the fast
    // path follows the same trajectory and the same speed-dependent static uplift as the
    // full system.
    let cat = small_catenary(2);
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let params = IntegrationParameters::default();
    let sim = Simulation::new(&cat, params).unwrap();
    let geo = LineGeometry::straight();
    for speed in [
        SpeedProfile::over_time(vec![[0.1, 80.0], [0.5, 160.0]]),
        SpeedProfile::over_position(vec![[25.0, 150.0], [35.0, 90.0], [45.0, 130.0]]),
    ] {
        let run = [PantographRun {
            model: &panto,
            start: 20.0,
            speed: speed.clone(),
        }];
        let fast = sim.run(&run, &geo, 0.6).unwrap();
        let reference = reference_contact_forces(&cat, &params, &run, &geo, 0.6).unwrap();
        let peak = reference[0].iter().copied().fold(0.0, f64::max);
        let d = max_diff(&fast.contacts[0].force, &reference[0]);
        // Braking makes the contact force peak at 233 N and the difference 3.1e-8 of it:
        // rounding amplified by the contact stiffness, as in the runs above; a step that
        // took the uplift or the position of another time would differ by newtons.
        assert!(
            d < 1e-7 * peak,
            "{speed:?}: max difference {d} N of {peak} N"
        );
        // The recorded positions are the trajectory's.
        let traj = speed.trajectory(20.0).unwrap();
        for (i, x) in fast.contacts[0].x.iter().enumerate() {
            let t = (i + 1) as f64 * params.dt;
            assert!((x - traj.position(t)).abs() < 1e-12);
        }
    }
}

#[test]
fn static_uplift_follows_the_speed() {
    // A pantograph that accelerates from 60 to 250 km/h in its first 20 m and one that
    // runs at 250 km/h throughout carry the same mean force over the last span: the
    // uplift of the moment (EN 50318's mean force is the static uplift), not the start's.
    let cat = small_catenary(4);
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let sim = Simulation::new(&cat, IntegrationParameters::default()).unwrap();
    let geo = LineGeometry::straight();
    let mean_over_last_span = |speed: SpeedProfile| {
        let traj = speed.trajectory(5.0).unwrap();
        let run = [PantographRun {
            model: &panto,
            start: 5.0,
            speed,
        }];
        let out = sim.run(&run, &geo, traj.time_at(215.0)).unwrap();
        let c = &out.contacts[0];
        let f: Vec<f64> =
            c.x.iter()
                .zip(&c.force)
                .filter(|(x, _)| **x >= 160.0 && **x < 215.0)
                .map(|(_, f)| *f)
                .collect();
        f.iter().sum::<f64>() / f.len() as f64
    };
    let varying = mean_over_last_span(SpeedProfile::over_position(vec![
        [5.0, 60.0],
        [25.0, 250.0],
    ]));
    let constant = mean_over_last_span(SpeedProfile::constant(250.0));
    let (f60, f250) = (
        panto.static_force(60.0).unwrap()[0],
        panto.static_force(250.0).unwrap()[0],
    );
    assert!(f250 - f60 > 30.0, "{f60} {f250}");
    // Measured: 126.1 N against 131.9 N, a tenth of the 57 N between the two uplifts (the
    // start's transient is not quite gone one span later); the start's uplift would leave
    // the accelerated run near 73 N.
    assert!(
        (varying - constant).abs() < 0.2 * (f250 - f60),
        "{varying} vs {constant} (uplift {f60} → {f250} N)"
    );
}

#[test]
fn stepping_equals_a_whole_run() {
    // A run advanced step by step gives exactly the whole run's samples, and it can be
    // stopped early.
    let cat = small_catenary(2);
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let sim = Simulation::new(&cat, IntegrationParameters::default()).unwrap();
    let spec = panhead_interaction_solver::RunSpec {
        pantographs: vec![PantographRun::constant(&panto, 20.0, 120.0)],
        geometry: LineGeometry::straight(),
        duration: 0.5,
    };
    let whole = sim
        .run(&spec.pantographs, &spec.geometry, spec.duration)
        .unwrap();
    let mut run = sim.start(&spec).unwrap();
    assert_eq!(run.steps(), 2000);
    let mut forces = Vec::new();
    while run.step().unwrap() == StepOutcome::Stepped {
        forces.push(run.contact_forces()[0]);
    }
    assert_eq!(run.step().unwrap(), StepOutcome::Finished);
    assert!((run.time() - 0.5).abs() < 1e-12);
    assert_eq!(forces, whole.contacts[0].force);
    assert_eq!(run.output().sensors[0].acceleration.len(), 2000);
    let out = run.finish();
    assert_eq!(out.contacts[0].force, whole.contacts[0].force);
    for (a, b) in out.sensors.iter().zip(&whole.sensors) {
        assert_eq!(a.acceleration, b.acceleration);
        assert_eq!(a.x, b.x);
    }
    assert_eq!(out.stats.steps, whole.stats.steps);
    assert_eq!(out.stats.rows_updated, whole.stats.rows_updated);
    let mut early = sim.start(&spec).unwrap();
    for _ in 0..10 {
        early.step().unwrap();
    }
    assert_eq!(
        early.finish().contacts[0].force,
        whole.contacts[0].force[..10]
    );
}
