//! Many simulations of a study on one shared line: every run's installation is a
//! [`panhead_interaction_solver::StructureVariant`] of the nominal line, so all runs share
//! its factorization and influence columns and advance in lanes of a batch; threads share
//! one [`Simulation`], each drives its own batch, and a lane whose run ends takes the next
//! at once. Each finished run is processed (SAWP, windows, features) on the thread that
//! ran it, so raw traces never pile up.
//!
//! A run's result is the run alone's, bit for bit, whatever the lane width, the lanes
//! beside it, the threads, shards or resume points (the solver's lanes are independent).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use panhead_interaction_solver::{l2_cache_bytes, lane_width_for_cache, Simulation};

use crate::error::DatasetError;
use crate::scenario::SimulationDraw;
use crate::simulation::{process, Pantographs, SimulationResult, StudyLine, StudyRun, StudySetup};

/// How [`simulate_all`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BatchOptions {
    /// Worker threads, ≥ 1.
    pub threads: usize,
    /// Runs advancing together on each thread (one of
    /// [`panhead_interaction_solver::LANE_WIDTHS`]); `None` chooses for the L2 cache
    /// ([`lane_width`]).
    pub lanes: Option<usize>,
    /// Keep each run's raw traces in its result.
    pub keep_run: bool,
}

/// What [`simulate_all`] used and spent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchStats {
    /// Runs advancing together on each thread.
    pub lanes: usize,
    /// Threads.
    pub threads: usize,
    /// Runs done.
    pub runs: usize,
    /// Wall time (s).
    pub wall_seconds: f64,
    /// Time spent processing finished runs, all threads together (s).
    pub processing_seconds: f64,
}

/// The lane width for `count` runs over `threads` threads on `line`: the cache's choice
/// ([`lane_width_for_cache`] with this machine's L2, 1 MB where it cannot be read), no
/// wider than the runs each thread gets (rounded up to a width offered).
pub fn lane_width(dofs: usize, count: usize, threads: usize) -> usize {
    let cache = lane_width_for_cache(dofs, l2_cache_bytes().unwrap_or(1 << 20));
    let per_thread = count.div_ceil(threads.max(1)).max(1);
    let fits = [1, 2, 4, 8, 16]
        .into_iter()
        .find(|&w| w >= per_thread)
        .unwrap_or(16);
    cache.min(fits)
}

/// Runs the `count` simulations `draw(0..count)` of `setup` and hands each result to
/// `consume(k, draw, result)` on the thread that processed it, as runs finish (in no
/// fixed order). After the first error no new run starts, and the error of the lowest
/// run that failed is returned.
pub fn simulate_all(
    setup: &StudySetup,
    faulty_threshold: f64,
    count: usize,
    draw: &(dyn Fn(usize) -> Result<SimulationDraw, DatasetError> + Sync),
    options: &BatchOptions,
    consume: &(dyn Fn(usize, SimulationDraw, SimulationResult) -> Result<(), DatasetError> + Sync),
) -> Result<BatchStats, DatasetError> {
    let t0 = std::time::Instant::now();
    let study = StudyLine::new(setup)?;
    let line = study.line();
    let sim = Simulation::new(line.catenary(), setup.integration)?;
    let threads = options.threads.clamp(1, count.max(1));
    let lanes = match options.lanes {
        Some(l) => l,
        None => lane_width(line.catenary().dofs(), count, threads),
    };
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    // The error of the lowest run that failed (every run taken is prepared, so that one
    // is the same whatever the threads); one from a running batch ranks last.
    let error: Mutex<Option<(usize, DatasetError)>> = Mutex::new(None);
    let fail = |k: usize, e: DatasetError| {
        failed.store(true, Ordering::Relaxed);
        let mut slot = error.lock().expect("error lock");
        if slot.as_ref().map_or(true, |(at, _)| k < *at) {
            *slot = Some((k, e));
        }
    };
    let processing = Mutex::new(0.0);
    let work = || -> Result<(), DatasetError> {
        let models = Pantographs::new();
        let mut jobs = std::iter::from_fn(|| {
            if failed.load(Ordering::Relaxed) {
                return None;
            }
            let k = next.fetch_add(1, Ordering::Relaxed);
            if k >= count {
                return None;
            }
            match draw(k).and_then(|d| StudyRun::new(&study, &models, setup, k, d)) {
                Ok(run) => Some(Ok(run)),
                Err(e) => {
                    fail(k, e);
                    None
                }
            }
        });
        let mut spent = 0.0;
        let result = sim.run_stream(lanes, &mut jobs, &mut |run: StudyRun<'_>, out| {
            let t = std::time::Instant::now();
            let tag = run.tag;
            let r = process(setup, line, &run, out, faulty_threshold, options.keep_run)
                .and_then(|r| consume(tag, run.draw, r));
            spent += t.elapsed().as_secs_f64();
            r.map_err(|e| {
                fail(tag, e);
                DatasetError::Interrupted
            })
        });
        *processing.lock().expect("processing lock") += spent;
        result
    };
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| match work() {
                Ok(()) | Err(DatasetError::Interrupted) => {}
                Err(e) => fail(usize::MAX, e),
            });
        }
    });
    if let Some((_, e)) = error.into_inner().expect("error lock") {
        return Err(e);
    }
    Ok(BatchStats {
        lanes,
        threads,
        runs: count,
        wall_seconds: t0.elapsed().as_secs_f64(),
        processing_seconds: processing.into_inner().expect("processing lock"),
    })
}

/// [`simulate_all`] whose results are what `each(k, draw, result)` makes of each run, in
/// run order whatever order the runs finish in.
pub fn simulate_ordered<T: Send>(
    setup: &StudySetup,
    faulty_threshold: f64,
    count: usize,
    draw: &(dyn Fn(usize) -> Result<SimulationDraw, DatasetError> + Sync),
    options: &BatchOptions,
    each: &(dyn Fn(usize, SimulationDraw, SimulationResult) -> Result<T, DatasetError> + Sync),
) -> Result<Vec<T>, DatasetError> {
    let rows: Mutex<Vec<Option<T>>> = Mutex::new((0..count).map(|_| None).collect());
    simulate_all(setup, faulty_threshold, count, draw, options, &|k, d, r| {
        let row = each(k, d, r)?;
        rows.lock().expect("rows lock")[k] = Some(row);
        Ok(())
    })?;
    Ok(rows
        .into_inner()
        .expect("rows lock")
        .into_iter()
        .map(|r| r.expect("every run consumed"))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::RunConfig;

    #[test]
    fn the_lowest_failing_run_names_the_error_whatever_the_threads() {
        // Runs 1 and 3 fail, the others run (a 3-span line); run 1's error is returned.
        let mut run = RunConfig::default();
        run.setup.line.catenary.geometry.spans = 3;
        let draw = run.draw().unwrap();
        for threads in [1, 2] {
            let err = simulate_all(
                &run.setup,
                0.05,
                5,
                &|k| match k {
                    // Run 1 fails after run 3 has failed (on the other thread, or after
                    // it on this one): the first error in time is not the one returned.
                    1 => {
                        std::thread::sleep(std::time::Duration::from_millis(300));
                        Err(DatasetError::Parse("run 1 refused".into()))
                    }
                    3 => Err(DatasetError::Parse("run 3 refused".into())),
                    _ => Ok(draw.clone()),
                },
                &BatchOptions {
                    threads,
                    lanes: Some(2),
                    keep_run: false,
                },
                &|_, _, _| Ok(()),
            )
            .unwrap_err();
            assert!(
                err.to_string().contains("run 1 refused"),
                "{threads}: {err}"
            );
        }
    }
}
