//! `simulate` and `generate`: the long calls. Each runs on a worker thread while the
//! calling thread waits with the GIL released, waking every 50 ms to run Python's signal
//! handlers (Ctrl-C raises `KeyboardInterrupt` there) and to report progress.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::sync::Arc;
use std::time::Duration;

use panhead_datasets::output::{signals_table, windows_table};
use panhead_datasets::{
    generate_until, simulate as simulate_run, table3_names_of, table4_feature_names, DatasetSpec,
    GenerateOptions, RunConfig, Scenario,
};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde_json::json;

use crate::arrays::table_dict;
use crate::errors::{dataset, study, value};

/// Most bytes of a scenario or run file (a bound before reading it).
const MAX_FILE_BYTES: u64 = 1 << 20;

/// `work` on a worker thread; the caller waits with the GIL released and every 50 ms
/// runs `tick` (progress) and Python's signal handlers. On an exception there the
/// worker is left to `cleanup`, which gets the result channel.
fn on_worker<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce() -> T + Send + 'static,
    tick: &mut dyn FnMut(Python<'_>) -> PyResult<()>,
    cleanup: &dyn Fn(Python<'_>, Receiver<std::thread::Result<T>>),
) -> PyResult<T> {
    let (tx, rx) = channel();
    std::thread::Builder::new()
        .name("panhead".into())
        .spawn(move || {
            let _ = tx.send(std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("could not start a worker thread: {e}")))?;
    let mut rx = rx;
    loop {
        // The receiver travels into the GIL-free wait and back (it is not `Sync`).
        let (got, back) = py.detach(move || (rx.recv_timeout(Duration::from_millis(50)), rx));
        rx = back;
        match got {
            Ok(Ok(v)) => {
                tick(py)?;
                return Ok(v);
            }
            Ok(Err(panic)) => {
                let message = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "a panic".into());
                return Err(PyRuntimeError::new_err(format!(
                    "internal error (a Rust panic; please report it): {message}"
                )));
            }
            Err(RecvTimeoutError::Timeout) => {
                if let Err(e) = tick(py).and_then(|()| py.check_signals()) {
                    cleanup(py, rx);
                    return Err(e);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "the worker thread ended without a result",
                ));
            }
        }
    }
}

/// A file's text, refused when it is larger than a scenario can be.
fn read_small(path: &str) -> PyResult<String> {
    let meta = std::fs::metadata(path)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("{path}: {e}")))?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(PyValueError::new_err(format!(
            "{path}: {} bytes; a scenario or run file holds at most {MAX_FILE_BYTES}",
            meta.len()
        )));
    }
    std::fs::read_to_string(path)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("{path}: {e}")))
}

/// A dict as JSON text (through Python's `json`, so its numbers keep every digit).
fn dict_json(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    let json = obj.py().import("json")?;
    json.call_method1("dumps", (obj,))?.extract()
}

/// A scenario: a preset name (`sc1`, `sc2`, `sc3`), a TOML file's path or a dict of
/// the file's keys.
fn scenario(obj: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    if obj.cast::<PyString>().is_ok() {
        let name: String = obj.extract()?;
        let name = name.as_str();
        if let Some(s) = Scenario::preset(name) {
            return Ok(s);
        }
        if !std::path::Path::new(name).is_file() {
            return Err(PyValueError::new_err(format!(
                "scenario: {name:?} is neither sc1, sc2, sc3 nor a TOML file"
            )));
        }
        return Scenario::from_toml_str(&read_small(name)?)
            .map_err(|e| PyValueError::new_err(format!("{name}: {e}")));
    }
    if obj.cast::<PyDict>().is_ok() {
        let s: Scenario = serde_json::from_str(&dict_json(obj)?)
            .map_err(|e| PyValueError::new_err(format!("scenario: {e}")))?;
        s.validate().map_err(dataset)?;
        return Ok(s);
    }
    Err(PyTypeError::new_err(
        "scenario: expected a preset name, a TOML file's path or a dict",
    ))
}

/// A run configuration: a TOML file's path or a dict (the keys of `panhead simulate
/// --config`).
fn run_config(obj: &Bound<'_, PyAny>) -> PyResult<RunConfig> {
    if obj.cast::<PyString>().is_ok() {
        let path: String = obj.extract()?;
        let path = path.as_str();
        return RunConfig::from_toml_str(&read_small(path)?)
            .map_err(|e| PyValueError::new_err(format!("{path}: {e}")));
    }
    if obj.cast::<PyDict>().is_ok() {
        return serde_json::from_str(&dict_json(obj)?)
            .map_err(|e| PyValueError::new_err(format!("config: {e}")));
    }
    Err(PyTypeError::new_err(
        "config: expected a TOML file's path or a dict",
    ))
}

/// One simulation, processed: with `scenario`, run `index` of the dataset
/// `panhead dataset generate --scenario S --speed V --seed SEED` (the same record, bit
/// for bit); without, the run of `panhead simulate` (`config`, then `speed_kmh`,
/// `st_amp`, `st_ct` and `seed` over it). A dict: `conditions`, `steady_arms`,
/// `detected`, `table3` (name → value), `table4` (columns), `windows` (the columns of
/// `windows.csv` as arrays) and, with `keep_signals`, `signals` (those of `signals.csv`).
#[pyfunction]
#[pyo3(signature = (speed_kmh=None, *, scenario=None, seed=None, index=0, config=None, st_amp=None, st_ct=None, keep_signals=false))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    speed_kmh: Option<f64>,
    scenario: Option<&Bound<'py, PyAny>>,
    seed: Option<u64>,
    index: u64,
    config: Option<&Bound<'py, PyAny>>,
    st_amp: Option<f64>,
    st_ct: Option<f64>,
    keep_signals: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (setup, draw, threshold) = match scenario {
        Some(s) => {
            if config.is_some() || st_amp.is_some() || st_ct.is_some() {
                return Err(PyValueError::new_err(
                    "scenario: draws its own stagger and installation; config, st_amp and st_ct go without it",
                ));
            }
            let s = self::scenario(s)?;
            let speed = speed_kmh.ok_or_else(|| {
                PyValueError::new_err(
                    "speed_kmh: the dataset's nominal speed is needed with a scenario",
                )
            })?;
            let spec = DatasetSpec {
                scenario: s,
                speed_kmh: speed,
                count: index.saturating_add(1),
                seed: seed.unwrap_or(1),
            };
            spec.validate().map_err(dataset)?;
            let counts = spec.scenario.setup.counts().map_err(dataset)?;
            let draw = spec
                .scenario
                .draw(spec.seed, speed, index, counts)
                .map_err(dataset)?;
            (spec.scenario.setup, draw, spec.scenario.faulty_threshold)
        }
        None => {
            let mut c = match config {
                Some(c) => run_config(c)?,
                None => RunConfig::default(),
            };
            if let Some(v) = speed_kmh {
                c.speed_kmh = v;
            }
            if let Some(v) = st_amp {
                c.st_amp = v;
            }
            if let Some(v) = st_ct {
                c.st_ct = v;
            }
            if let Some(v) = seed {
                c.seed = v;
            }
            let draw = c.draw().map_err(dataset)?;
            (c.setup, draw, c.faulty_threshold)
        }
    };
    let conditions = draw.conditions.clone();
    let table3_names = table3_names_of(&setup);
    let r = on_worker(
        py,
        move || simulate_run(&setup, &draw, threshold, keep_signals),
        &mut |_| Ok(()),
        // Nothing is written: the run in flight finishes unseen.
        &|_, _| {},
    )?
    .map_err(dataset)?;
    let record = json!({
        "conditions": conditions,
        "steady_arms": r.arms,
        "detected": r.detected,
    });
    let out: Bound<'py, PyDict> = py
        .import("json")?
        .call_method1("loads", (record.to_string(),))?
        .cast_into()?;
    // Tables in the study's column order (a JSON map would sort them).
    let table3 = PyDict::new(py);
    for (name, v) in table3_names.into_iter().zip(&r.table3) {
        table3.set_item(name, v)?;
    }
    out.set_item("table3", table3)?;
    let table4 = PyDict::new(py);
    table4.set_item("arm", r.table4.iter().map(|t| t.0).collect::<Vec<_>>())?;
    for (j, name) in table4_feature_names().into_iter().enumerate() {
        table4.set_item(name, r.table4.iter().map(|t| t.1[j]).collect::<Vec<_>>())?;
    }
    table4.set_item("faulty", r.table4.iter().map(|t| t.2).collect::<Vec<_>>())?;
    out.set_item("table4", table4)?;
    out.set_item(
        "windows",
        table_dict(py, &windows_table(&r.windows).map_err(dataset)?)?,
    )?;
    match &r.run {
        Some(run) => out.set_item(
            "signals",
            table_dict(py, &signals_table(run, &r.stagger).map_err(dataset)?)?,
        )?,
        None => out.set_item("signals", py.None())?,
    }
    Ok(out)
}

/// Generates (or resumes) a dataset in `out`, as `panhead dataset generate` does (the
/// same files, bit for bit): `count` runs of `scenario` at `speed_kmh` from `seed`.
/// `progress(done, total)` is called on the calling thread as runs finish. Ctrl-C stops
/// it with `KeyboardInterrupt` after the runs in flight; what finished is kept, and a
/// rerun resumes. Returns the manifest as a dict.
#[pyfunction]
#[pyo3(signature = (out, scenario, speed_kmh, count, *, seed=1, threads=None, keep_signals=false, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn generate<'py>(
    py: Python<'py>,
    out: PathBuf,
    scenario: &Bound<'py, PyAny>,
    speed_kmh: f64,
    count: u64,
    seed: u64,
    threads: Option<usize>,
    keep_signals: bool,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let spec = DatasetSpec {
        scenario: self::scenario(scenario)?,
        speed_kmh,
        count,
        seed,
    };
    spec.validate().map_err(dataset)?;
    if let Some(p) = &progress {
        if !p.is_callable() {
            return Err(PyTypeError::new_err(
                "progress: expected a callable (done, total)",
            ));
        }
    }
    // The study's one rule: at least 1, every core by default.
    let threads = panhead_study::options::threads(threads).map_err(study)?;
    let options = GenerateOptions {
        threads,
        shard: None,
        keep_signals,
        lanes: None,
    };
    let counts = Arc::new((AtomicU64::new(0), AtomicU64::new(0)));
    let stop = Arc::new(AtomicBool::new(false));
    let (c, s) = (counts.clone(), stop.clone());
    let mut reported = None;
    let mut tick = |_py: Python<'_>| -> PyResult<()> {
        let now = (
            counts.0.load(Ordering::Relaxed),
            counts.1.load(Ordering::Relaxed),
        );
        if let Some(p) = &progress {
            if now.1 > 0 && reported != Some(now) {
                reported = Some(now);
                p.call1(now)?;
            }
        }
        Ok(())
    };
    let manifest = on_worker(
        py,
        move || {
            generate_until(
                &out,
                &spec,
                options,
                &|done, total| {
                    c.1.store(total, Ordering::Relaxed);
                    c.0.store(done, Ordering::Relaxed);
                },
                &s,
            )
        },
        &mut tick,
        // Files are being written: wait for the worker to stop before returning.
        &|py, rx| {
            stop.store(true, Ordering::Relaxed);
            let _ = py.detach(move || rx.recv());
        },
    )?
    .map_err(dataset)?;
    let text = serde_json::to_string(&manifest).map_err(value)?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Diagnoses a recording (CSV, Parquet, or `.npy` with its JSON sidecar; the format of
/// docs/recordings.md) with the models of a finished `panhead reproduce` folder, as
/// `panhead infer --json` does: the same dict. `columns` renames the recording's columns
/// (`{"t_s": "time"}`); `supports` gives the line's support positions (m).
#[pyfunction]
#[pyo3(signature = (recording, models, *, columns=None, supports=None))]
pub fn infer<'py>(
    py: Python<'py>,
    recording: PathBuf,
    models: PathBuf,
    columns: Option<std::collections::BTreeMap<String, String>>,
    supports: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut names = panhead_datasets::RecordingColumns::default();
    for (key, name) in columns.unwrap_or_default() {
        names.rename(&key, &name).map_err(dataset)?;
    }
    let supports = match supports {
        Some(s) => Some(
            crate::arrays::signal("supports", s, 1)?
                .as_slice()?
                .to_vec(),
        ),
        None => None,
    };
    let d = on_worker(
        py,
        move || panhead_study::infer::diagnose(&models, &recording, &names, supports),
        &mut |_| Ok(()),
        &|_, _| {},
    )?
    .map_err(study)?;
    let text = serde_json::to_string(&d).map_err(value)?;
    py.import("json")?.call_method1("loads", (text,))
}
