//! Table 3, Table 4 and steady-arm detection on windowed SAWP arrays.

use panhead_features::{
    table4_names, DetectionConfig, Extremum, SteadyArm, StripSignals, Table3Config,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyMapping};

use crate::arrays::{same_length, signal};
use crate::errors::value;

/// Steady arms on a strip's windowed `Rt_stag` (one value per window, the first window's
/// centre at `first_centre` m, windows `spacing` m apart): peaks and notches of at least
/// `min_prominence` and `min_width` m at half prominence (paper §5.1.3), or with `span`
/// (m) at most one per span on a comb, fitted to the extrema or, with `teeth` (m), known:
/// a tooth at every `teeth + k·span`, each with an arm. A list of dicts `{window, position,
/// kind, prominence, width, placed}` by increasing position.
#[pyfunction]
#[pyo3(signature = (rt, first_centre, *, min_prominence=0.15, min_width=10.0, spacing=1.25, span=None, teeth=None))]
#[allow(clippy::too_many_arguments)]
pub fn detect_steady_arms<'py>(
    py: Python<'py>,
    rt: &Bound<'py, PyAny>,
    first_centre: f64,
    min_prominence: f64,
    min_width: f64,
    spacing: f64,
    span: Option<f64>,
    teeth: Option<f64>,
) -> PyResult<Bound<'py, PyList>> {
    let rt = signal("rt", rt, 1)?;
    let rt = rt.as_slice()?;
    let config = DetectionConfig {
        min_prominence,
        min_width,
        spacing,
        span,
        teeth,
    };
    let arms = py
        .detach(|| panhead_features::detect_steady_arms(rt, first_centre, &config))
        .map_err(value)?;
    let out = PyList::empty(py);
    for a in arms {
        let d = PyDict::new(py);
        d.set_item("window", a.window)?;
        d.set_item("position", a.position)?;
        d.set_item(
            "kind",
            match a.kind {
                Extremum::Peak => "peak",
                Extremum::Notch => "notch",
            },
        )?;
        d.set_item("prominence", a.prominence)?;
        d.set_item("width", a.width)?;
        d.set_item("placed", a.placed)?;
        out.append(d)?;
    }
    Ok(out)
}

/// One strip's `(sawp_right, sawp_left)` window arrays.
fn strip(name: &str, pair: &Bound<'_, PyAny>) -> PyResult<StripSignals> {
    let (r, l): (Bound<'_, PyAny>, Bound<'_, PyAny>) = pair.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected a pair (sawp_right, sawp_left) of arrays"
        ))
    })?;
    let r = signal(&format!("{name}[0] (sawp_right)"), &r, 1)?;
    let l = signal(&format!("{name}[1] (sawp_left)"), &l, 1)?;
    same_length(
        &format!("{name}[1]"),
        l.as_slice()?,
        &format!("{name}[0]"),
        r.as_slice()?,
    )?;
    Ok(StripSignals {
        name: name.into(),
        sawp_right: r.as_slice()?.to_vec(),
        sawp_left: l.as_slice()?.to_vec(),
    })
}

/// Table 3's 18 features per strip (paper §5.1.2) from each strip's window SAWP:
/// `strips` maps a strip's name to `(sawp_right, sawp_left)`; the result maps
/// `{strip}_{feature}` to its value, strips in the mapping's order.
#[pyfunction]
#[pyo3(signature = (strips, *, extremum_prominence=0.2, spacing=1.25))]
pub fn table3<'py>(
    py: Python<'py>,
    strips: &Bound<'py, PyAny>,
    extremum_prominence: f64,
    spacing: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let strips = strips.cast::<PyMapping>().map_err(|_| {
        PyTypeError::new_err("strips: expected a mapping {name: (sawp_right, sawp_left)}")
    })?;
    let mut signals = Vec::new();
    for item in strips.items()?.iter() {
        let (name, pair): (String, Bound<'_, PyAny>) = item.extract()?;
        signals.push(strip(&name, &pair)?);
    }
    if signals.is_empty() {
        return Err(PyValueError::new_err(
            "strips: at least one strip is needed",
        ));
    }
    let config = Table3Config {
        extremum_prominence,
        spacing,
    };
    let (names, values) = py
        .detach(|| panhead_features::table3(&signals, &config))
        .map_err(value)?;
    let d = PyDict::new(py);
    for (n, v) in names.iter().zip(values) {
        d.set_item(n, v)?;
    }
    Ok(d)
}

/// Table 4's 8 features (paper §5.1.3) at each steady arm: `leading` and `trailing` are
/// `(sawp_right, sawp_left)` window arrays on one grid, `arms` the window indices (or
/// the dicts of `detect_steady_arms`), `st_amp` and `st_ct` the nominal stagger (m). A
/// dict of columns (`arm` first, the feature names after).
#[pyfunction]
pub fn table4<'py>(
    py: Python<'py>,
    leading: &Bound<'py, PyAny>,
    trailing: &Bound<'py, PyAny>,
    arms: &Bound<'py, PyAny>,
    st_amp: f64,
    st_ct: f64,
) -> PyResult<Bound<'py, PyDict>> {
    for (name, v) in [("st_amp", st_amp), ("st_ct", st_ct)] {
        if !v.is_finite() {
            return Err(PyValueError::new_err(format!(
                "{name}: {v}; must be finite (m)"
            )));
        }
    }
    let strips = [strip("leading", leading)?, strip("trailing", trailing)?];
    let mut windows = Vec::new();
    for (i, a) in arms.try_iter()?.enumerate() {
        let a = a?;
        let k = match a.cast::<PyDict>() {
            Ok(d) => d.get_item("window")?.ok_or_else(|| {
                PyValueError::new_err(format!("arms[{i}]: a dict without \"window\""))
            })?,
            Err(_) => a,
        };
        let k: usize = k
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("arms[{i}]: expected a window index ≥ 0")))?;
        windows.push(k);
    }
    let hits: Vec<SteadyArm> = windows
        .iter()
        .map(|&window| SteadyArm {
            window,
            position: 0.0,
            kind: Extremum::Peak,
            prominence: 0.0,
            width: 0.0,
            placed: false,
        })
        .collect();
    let rows = py
        .detach(|| panhead_features::table4([&strips[0], &strips[1]], &hits, st_amp, st_ct))
        .map_err(value)?;
    let d = PyDict::new(py);
    d.set_item("arm", numpy::PyArray1::from_slice(py, &windows))?;
    for (j, name) in table4_names("leading", "trailing").iter().enumerate() {
        let column: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        d.set_item(name, numpy::PyArray1::from_vec(py, column))?;
    }
    Ok(d)
}
