//! Runs of different installations on one shared structure (`StructureVariant`), and
//! lanes that give each run exactly what it gets alone, whatever its neighbours.

mod common;

use common::max_diff;

use panhead_interaction_solver::{
    IntegrationParameters, PantographRun, Run, RunOutput, Simulation, SolverError, SpeedProfile,
    StructureVariant, LANE_WIDTHS,
};
use panhead_ocl_model::{
    Catenary, CatenaryConfig, InstallationConfig, InstallationSample, LineCounts,
};
use panhead_pantograph::{LumpedConfig, LumpedPantograph};

fn config(spans: usize) -> CatenaryConfig {
    let mut c = CatenaryConfig::default();
    c.geometry.spans = spans;
    c
}

/// A sample of the paper's installation randomness (wear aside: it is the run's).
fn sample(cat: &Catenary, seed: u64, scale: f64) -> InstallationSample {
    let counts = LineCounts {
        steady_arms: cat.supports().len() - 2,
        droppers: cat.droppers().len(),
        length: cat.extent().1,
    };
    let mut c = InstallationConfig::default();
    c.mast_height_std *= scale;
    c.dropper_length_std *= scale;
    InstallationSample::draw(&c, counts, 0.2, seed).unwrap()
}

struct Job<'a> {
    pantographs: Vec<PantographRun<'a>>,
    duration: f64,
    variant: Option<StructureVariant>,
}

impl Run for Job<'_> {
    fn pantographs(&self) -> &[PantographRun<'_>] {
        &self.pantographs
    }
    fn lateral(&self, x: f64) -> f64 {
        0.2 * (std::f64::consts::PI * x / 55.0).cos()
    }
    fn wear(&self, x: f64) -> f64 {
        1e-3 * (0.3 * x).sin().abs()
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn variant(&self) -> Option<&StructureVariant> {
        self.variant.as_ref()
    }
}

fn run_one(sim: &Simulation, job: Job) -> RunOutput {
    let mut out = None;
    sim.run_stream(
        1,
        &mut std::iter::once(Ok::<_, SolverError>(job)),
        &mut |_, o| {
            out = Some(o);
            Ok(())
        },
    )
    .unwrap();
    out.unwrap()
}

#[test]
fn an_installation_on_the_nominal_line_runs_as_the_installed_line() {
    // Twice the paper's scatter, so that droppers go slack at rest and under the
    // pantograph: the shared line's loads and slack thresholds against a line assembled
    // and solved with the installation (its own factorization and static solve).
    let c = config(4);
    let nominal = Catenary::new(&c).unwrap();
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let params = IntegrationParameters::default();
    let shared = Simulation::new(&nominal, params).unwrap();
    let mut slack_at_rest = 0;
    for seed in [1, 2, 3] {
        let s = sample(&nominal, seed, 2.0);
        let installed = Catenary::with_installation(&c, &s).unwrap();
        slack_at_rest += installed
            .static_state()
            .slack
            .iter()
            .filter(|s| **s)
            .count();
        let own = Simulation::new(&installed, params).unwrap();
        let job = |variant| Job {
            pantographs: vec![PantographRun::constant(&panto, 10.0, 250.0)],
            duration: 2.0,
            variant,
        };
        let alone = run_one(&own, job(None));
        let variant = StructureVariant::installation(&nominal, &s).unwrap();
        let varied = run_one(&shared, job(Some(variant)));
        let (fa, fv) = (&alone.contacts[0].force, &varied.contacts[0].force);
        let peak = fa.iter().copied().fold(0.0, f64::max);
        let d = max_diff(fa, fv);
        // Rounding of two static solves, amplified by the contact stiffness.
        assert!(
            d < 1e-9 * peak,
            "seed {seed}: contact force differs by {d} N of {peak}"
        );
        for (a, v) in alone.observed.iter().zip(&varied.observed) {
            let d = max_diff(&a.uplift, &v.uplift);
            assert!(d < 1e-11, "seed {seed}: uplift differs by {d} m");
        }
        let slack = |o: &RunOutput| o.slack_events.len();
        assert_eq!(slack(&alone), slack(&varied), "seed {seed}");
        // The installation matters: the nominal line gives other forces.
        let plain = run_one(&shared, job(None));
        assert!(max_diff(fa, &plain.contacts[0].force) > 1.0);
    }
    assert!(slack_at_rest > 0, "no dropper slack at rest");
}

#[test]
fn a_bad_variant_is_refused_by_name() {
    let cat = Catenary::new(&config(2)).unwrap();
    let sim = Simulation::new(&cat, IntegrationParameters::default()).unwrap();
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    for (variant, field) in [
        (
            StructureVariant {
                load: vec![(cat.dofs(), 1.0)],
                length_offsets: Vec::new(),
            },
            "variant load 0",
        ),
        (
            StructureVariant {
                load: vec![(3, f64::NAN)],
                length_offsets: Vec::new(),
            },
            "variant load 0",
        ),
        (
            StructureVariant {
                load: Vec::new(),
                length_offsets: vec![0.0; 3],
            },
            "length_offsets",
        ),
    ] {
        let job = Job {
            pantographs: vec![PantographRun::constant(&panto, 10.0, 200.0)],
            duration: 0.1,
            variant: Some(variant),
        };
        let err = sim
            .run_stream(
                1,
                &mut std::iter::once(Ok::<_, SolverError>(job)),
                &mut |_, _| Ok(()),
            )
            .unwrap_err();
        assert!(err.to_string().contains(field), "{err}");
    }
    let err = sim
        .run_stream(
            3,
            &mut std::iter::empty::<Result<Job, SolverError>>(),
            &mut |_, _| Ok(()),
        )
        .unwrap_err();
    assert!(err.to_string().contains("lanes"), "{err}");
}

#[test]
fn every_lane_width_gives_each_run_the_bits_it_gets_alone() {
    // Runs of different installations, speeds (one braking), starts and lengths: with
    // lanes refilled as runs end, each lane's neighbours differ at every width.
    let c = config(5);
    let nominal = Catenary::new(&c).unwrap();
    let sim = Simulation::new(&nominal, IntegrationParameters::default()).unwrap();
    let panto = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let jobs = |_: ()| {
        (0..7).map(|k| {
            let speed = if k == 3 {
                SpeedProfile::over_time(vec![[0.0, 250.0], [0.6, 120.0]])
            } else {
                SpeedProfile::constant(150.0 + 20.0 * k as f64)
            };
            Job {
                pantographs: vec![PantographRun {
                    model: &panto,
                    start: 8.0 + 9.0 * k as f64,
                    speed,
                }],
                duration: 0.3 + 0.11 * ((3 * k) % 7) as f64,
                variant: (k % 3 != 1).then(|| {
                    StructureVariant::installation(&nominal, &sample(&nominal, k, 1.0)).unwrap()
                }),
            }
        })
    };
    let outputs = |lanes: usize| {
        let mut all: Vec<Option<RunOutput>> = (0..7).map(|_| None).collect();
        let mut order = Vec::new();
        let mut next = jobs(())
            .enumerate()
            .map(|(i, j)| Ok::<_, SolverError>((i, j)));
        let mut queue = std::iter::from_fn(|| next.next().map(|r| r.map(|(i, j)| Indexed(i, j))));
        sim.run_stream(lanes, &mut queue, &mut |job, out| {
            order.push(job.0);
            all[job.0] = Some(out);
            Ok(())
        })
        .unwrap();
        (
            all.into_iter().map(Option::unwrap).collect::<Vec<_>>(),
            order,
        )
    };
    let (alone, _) = outputs(1);
    for lanes in LANE_WIDTHS {
        let (got, order) = outputs(lanes);
        if lanes == 2 {
            // Lanes were refilled: runs ended out of their order.
            assert_ne!(order, (0..7).collect::<Vec<_>>());
        }
        for (k, (a, b)) in alone.iter().zip(&got).enumerate() {
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&a.contacts[0].force),
                bits(&b.contacts[0].force),
                "{lanes} lanes, run {k}"
            );
            assert_eq!(
                bits(&a.contacts[0].height),
                bits(&b.contacts[0].height),
                "{lanes} lanes, run {k}"
            );
            for (x, y) in a.sensors.iter().zip(&b.sensors) {
                assert_eq!(
                    bits(&x.acceleration),
                    bits(&y.acceleration),
                    "{lanes} lanes, run {k}"
                );
            }
            for (x, y) in a.observed.iter().zip(&b.observed) {
                assert_eq!(bits(&x.uplift), bits(&y.uplift), "{lanes} lanes, run {k}");
            }
            assert_eq!(
                a.stats.rows_updated, b.stats.rows_updated,
                "{lanes} lanes, run {k}"
            );
        }
    }
}

struct Indexed<'a>(usize, Job<'a>);

impl Run for Indexed<'_> {
    fn pantographs(&self) -> &[PantographRun<'_>] {
        self.1.pantographs()
    }
    fn lateral(&self, x: f64) -> f64 {
        self.1.lateral(x)
    }
    fn wear(&self, x: f64) -> f64 {
        self.1.wear(x)
    }
    fn duration(&self) -> f64 {
        self.1.duration()
    }
    fn variant(&self) -> Option<&StructureVariant> {
        self.1.variant()
    }
}
