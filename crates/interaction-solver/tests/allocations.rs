//! The time loop allocates nothing: once a run is under way, its steps reuse their
//! buffers (counted by a global allocator that wraps the system's). The influence columns
//! are the exception by design: each is computed, and stored, the first time a run
//! reaches its DoF; a second run over the same path finds them all.

use std::alloc::System;

use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, RunSpec, Simulation, StepOutcome,
};
use panhead_ocl_model::{Catenary, CatenaryConfig};
use panhead_pantograph::{
    FlexibleConfig, FlexiblePantograph, LumpedConfig, LumpedPantograph, Pantograph,
};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Allocations per step of `panto` on `cat`, in a second run over the path of a first,
/// beside the slack-event log's growth (amortised doubling: the only output of unknown
/// length; the traces are reserved for the whole run).
fn allocations_per_step(
    cat: &Catenary,
    panto: &(dyn Pantograph + Sync),
    lateral: &(dyn Fn(f64) -> f64 + Sync),
) -> (usize, usize) {
    let sim = Simulation::new(cat, IntegrationParameters::default()).unwrap();
    let spec = RunSpec {
        pantographs: vec![PantographRun::constant(panto, 20.0, 250.0)],
        geometry: LineGeometry {
            lateral,
            wear: &|_| 0.0,
        },
        duration: 0.5,
    };
    let mut first = sim.start(&spec).unwrap();
    while first.step().unwrap() == StepOutcome::Stepped {}
    let mut run = sim.start(&spec).unwrap();
    for _ in 0..200 {
        run.step().unwrap();
    }
    let (mut other, mut log) = (0, 0);
    while {
        let capacity = run.output().slack_events.capacity();
        let region = Region::new(GLOBAL);
        let more = run.step().unwrap() == StepOutcome::Stepped;
        let change = region.change();
        let n = change.allocations + change.reallocations;
        if run.output().slack_events.capacity() != capacity {
            log += n;
        } else {
            other += n;
        }
        more
    } {}
    (other, log)
}

#[test]
fn steps_do_not_allocate() {
    let mut c = CatenaryConfig::default();
    c.geometry.spans = 4;
    let cat = Catenary::new(&c).unwrap();
    let lumped = LumpedPantograph::new(&LumpedConfig::default()).unwrap();
    let flexible = FlexiblePantograph::new(&FlexibleConfig::default()).unwrap();
    let zigzag = |x: f64| 0.2 * (std::f64::consts::PI * x / 57.5).sin();
    for (name, panto, lateral) in [
        (
            "lumped",
            &lumped as &(dyn Pantograph + Sync),
            &(|_| 0.0) as &(dyn Fn(f64) -> f64 + Sync),
        ),
        ("flexible", &flexible, &zigzag),
    ] {
        let (other, log) = allocations_per_step(&cat, panto, lateral);
        eprintln!("{name}: {other} allocations in 1800 steps, {log} for the slack-event log");
        assert_eq!(other, 0, "{name}: steps allocated {other} times");
        assert!(log <= 8, "{name}: the event log grew {log} times");
    }
}
