//! Many runs of the flexible-strip pantograph on one line, in batches that share the
//! factorization ([`LANES`] runs advance together) and spread over threads that share one
//! [`Simulation`] (its influence columns too). A batch gives each run exactly what a run
//! alone gives, so results depend neither on the batching nor on the number of threads.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use panhead_interaction_solver::{
    IntegrationParameters, LineGeometry, PantographRun, RunOutput, RunSpec, Simulation,
    SpeedProfile, LANES,
};
use panhead_ocl_model::{StaggerGeometry, WearProfile};
use panhead_pantograph::{FlexibleConfig, FlexiblePantograph};

use crate::error::DatasetError;
use crate::line::Line;

/// One run: the pantograph, its speed and the wire's lateral geometry and wear.
#[derive(Debug, Clone)]
pub struct RunCase {
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// The flexible-strip pantograph.
    pub pantograph: FlexibleConfig,
    /// The contact wire's lateral position.
    pub stagger: StaggerGeometry,
    /// The contact wire's wear, if any.
    pub wear: Option<WearProfile>,
}

/// Runs `cases` on `line` with `threads` threads (at least 1) and hands each output to
/// `consume` on the thread that made it (so raw traces need not be kept); returns what
/// `consume` returned, in the order of `cases`. `progress(done, total)` is called after
/// each batch.
pub fn run_cases<T: Send>(
    line: &Line,
    params: IntegrationParameters,
    cases: &[RunCase],
    threads: usize,
    consume: &(dyn Fn(usize, RunOutput) -> Result<T, DatasetError> + Sync),
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<T>, DatasetError> {
    let pantographs = cases
        .iter()
        .map(|c| FlexiblePantograph::new(&c.pantograph))
        .collect::<Result<Vec<_>, _>>()?;
    let lead = |p: &FlexiblePantograph| p.config().strip_spacing / 2.0;
    // Runs of similar length share a batch, so few lanes idle while the longest finishes.
    let mut order: Vec<usize> = (0..cases.len()).collect();
    order.sort_by(|&a, &b| {
        let (da, db) = (
            line.duration(cases[a].speed_kmh, lead(&pantographs[a])),
            line.duration(cases[b].speed_kmh, lead(&pantographs[b])),
        );
        db.total_cmp(&da).then(a.cmp(&b))
    });
    let batches: Vec<&[usize]> = order.chunks(LANES).collect();
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<T>>> = Mutex::new((0..cases.len()).map(|_| None).collect());
    let sim = Simulation::new(line.catenary(), params)?;
    let job = |b: usize| -> Result<(), DatasetError> {
        let batch = batches[b];
        let laterals: Vec<_> = batch
            .iter()
            .map(|&i| {
                let g = &cases[i].stagger;
                move |x: f64| g.lateral_at(x)
            })
            .collect();
        let wears: Vec<_> = batch
            .iter()
            .map(|&i| {
                let w = cases[i].wear.as_ref();
                move |x: f64| w.map_or(0.0, |w| w.depth_at(x))
            })
            .collect();
        let specs: Vec<RunSpec<'_>> = batch
            .iter()
            .enumerate()
            .map(|(k, &i)| RunSpec {
                pantographs: vec![PantographRun {
                    model: &pantographs[i],
                    start: line.run_start(),
                    speed: SpeedProfile::constant(cases[i].speed_kmh),
                }],
                geometry: LineGeometry {
                    lateral: &laterals[k],
                    wear: &wears[k],
                },
                duration: line.duration(cases[i].speed_kmh, lead(&pantographs[i])),
            })
            .collect();
        let outs = sim.run_batch(&specs)?;
        for (&i, out) in batch.iter().zip(outs) {
            let r = consume(i, out)?;
            results.lock().expect("results lock")[i] = Some(r);
        }
        let d = done.fetch_add(batch.len(), Ordering::Relaxed) + batch.len();
        progress(d, cases.len());
        Ok(())
    };
    crate::pool::for_each(batches.len(), threads, &job)?;
    Ok(results
        .into_inner()
        .expect("results lock")
        .into_iter()
        .map(|r| r.expect("every case ran"))
        .collect())
}
