//! # panhead-python
//!
//! The Python module `panhead` (its native part, `panhead._panhead`), built by maturin
//! from this crate over `panhead-wavelet`, `-features`, `-datasets` and `-study`: `pip install ./crates/python`. It is a thin layer over the Rust
//! libraries; each function checks its arrays at the boundary (module `arrays`), releases the
//! GIL while it computes, and turns every error into a Python exception that names the
//! field and its allowed range (`ValueError`, `TypeError`, `OSError`; a Rust panic
//! becomes `pyo3_runtime.PanicException`). Long calls (module `run`) run on a worker thread
//! while the calling thread watches for Ctrl-C (`KeyboardInterrupt`).
//!
//! The Python API, its units and a walk-through are in `docs/python.md`; the typed
//! signatures in `python/panhead/_panhead.pyi`.

mod arrays;
mod errors;
mod features;
mod mass;
mod run;
mod signal;

use pyo3::prelude::*;

/// The native module; `panhead/__init__.py` re-exports it.
#[pymodule]
fn _panhead(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    let band = panhead_datasets::DEFAULT_BAND;
    m.add("DEFAULT_BAND", (band.fmin, band.fmax))?;
    m.add("MAX_SAMPLES", arrays::MAX_SAMPLES)?;
    m.add_function(wrap_pyfunction!(signal::sawp, m)?)?;
    m.add_function(wrap_pyfunction!(signal::cwt, m)?)?;
    m.add_function(wrap_pyfunction!(signal::rt_stag, m)?)?;
    m.add_function(wrap_pyfunction!(signal::window_means, m)?)?;
    m.add_function(wrap_pyfunction!(mass::strip_mass, m)?)?;
    m.add_function(wrap_pyfunction!(features::detect_steady_arms, m)?)?;
    m.add_function(wrap_pyfunction!(features::table3, m)?)?;
    m.add_function(wrap_pyfunction!(features::table4, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::generate, m)?)?;
    m.add_function(wrap_pyfunction!(run::infer, m)?)?;
    Ok(())
}
