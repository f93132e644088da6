//! The types a user shares across threads are `Send + Sync`: one `Simulation` serves runs
//! on every core, and a study's configurations, models and results move between threads.

fn send_sync<T: Send + Sync>() {}
fn send<T: Send>() {}

#[test]
fn shared_types_are_send_and_sync() {
    use panhead_interaction_solver as solver;
    send_sync::<solver::Simulation<'static>>();
    send_sync::<solver::RunSpec<'static>>();
    send_sync::<solver::PantographRun<'static>>();
    send_sync::<solver::LineGeometry<'static>>();
    send_sync::<solver::RunOutput>();
    send_sync::<solver::IntegrationParameters>();
    send_sync::<solver::SolverError>();
    send_sync::<solver::StructurePoint>();
    send_sync::<solver::ModelError>();
    send::<solver::Stepper<'static>>();
    send_sync::<panhead_ocl_model::Catenary>();
    send_sync::<panhead_ocl_model::CatenaryConfig>();
    send_sync::<panhead_ocl_model::StaggerGeometry>();
    send_sync::<panhead_ocl_model::InstallationSample>();
    send_sync::<panhead_pantograph::FlexiblePantograph>();
    send_sync::<panhead_pantograph::LumpedPantograph>();
    send_sync::<panhead_wavelet::MorletCwt>();
    send_sync::<panhead_features::FeatureTable>();
    send_sync::<panhead_ml::TrainedModel>();
    send_sync::<panhead_ml::Tree>();
    send_sync::<panhead_datasets::Scenario>();
    send_sync::<panhead_datasets::StudySetup>();
    send_sync::<panhead_datasets::Line>();
    send_sync::<panhead_datasets::SimulationResult>();
    send_sync::<panhead_datasets::DatasetError>();
    send::<panhead_datasets::Processor>();
}

/// Runs on two threads sharing one `Simulation` give what runs on one thread give.
#[test]
fn one_simulation_serves_threads() {
    use panhead_interaction_solver::{
        IntegrationParameters, LineGeometry, PantographRun, Simulation, SpeedProfile,
    };
    let mut config = panhead_ocl_model::CatenaryConfig::default();
    config.geometry.spans = 3;
    config.mesh.contact_wire_elements = 4;
    config.mesh.messenger_wire_elements = 2;
    let cat = panhead_ocl_model::Catenary::new(&config).unwrap();
    let panto = panhead_pantograph::LumpedPantograph::new(&Default::default()).unwrap();
    let run = |sim: &Simulation<'_>, speed: f64| {
        let p = [PantographRun {
            model: &panto,
            start: 10.0,
            speed: SpeedProfile::constant(speed),
        }];
        sim.run(&p, &LineGeometry::straight(), 0.5)
            .unwrap()
            .contacts[0]
            .force
            .clone()
    };
    let alone = Simulation::new(&cat, IntegrationParameters::default()).unwrap();
    let expected = [run(&alone, 150.0), run(&alone, 250.0)];
    let shared = Simulation::new(&cat, IntegrationParameters::default()).unwrap();
    let got = std::thread::scope(|s| {
        let a = s.spawn(|| run(&shared, 150.0));
        let b = s.spawn(|| run(&shared, 250.0));
        [a.join().unwrap(), b.join().unwrap()]
    });
    assert_eq!(got, expected);
}
