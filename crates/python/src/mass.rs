//! `strip_mass`: each strip's mass from its first bending mode, on NumPy arrays.

use panhead_datasets::estimate_strip_mass;
use panhead_pantograph::{FlexibleConfig, FlexiblePantograph};
use pyo3::prelude::*;

use crate::arrays::{same_length, signal};
use crate::errors::dataset;

/// Each strip's mass from its own right and left accelerations (m/s², sampled every `dt`
/// seconds; `leading` and `trailing` are `(right, left)` pairs), against the default
/// pantograph's strip: the peak of the power of `right + left` over that of `right − left`
/// is the strip's first bending mode, and the mass factor is `(f_model / f_peak)²`. A dict
/// `{reference_hz, nominal_kg, leading: {peak_hz, factor, mass_kg}, trailing, factor}`,
/// as `panhead infer` reports it. Needs about 2.5 s of signal sampled above about 130 Hz.
#[pyfunction]
#[pyo3(signature = (leading, trailing, dt))]
pub fn strip_mass<'py>(
    py: Python<'py>,
    leading: (Bound<'py, PyAny>, Bound<'py, PyAny>),
    trailing: (Bound<'py, PyAny>, Bound<'py, PyAny>),
    dt: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (lr, ll) = (
        signal("leading[0]", &leading.0, 2)?,
        signal("leading[1]", &leading.1, 2)?,
    );
    let (tr, tl) = (
        signal("trailing[0]", &trailing.0, 2)?,
        signal("trailing[1]", &trailing.1, 2)?,
    );
    let (lr, ll, tr, tl) = (
        lr.as_slice()?,
        ll.as_slice()?,
        tr.as_slice()?,
        tl.as_slice()?,
    );
    same_length("leading[1]", ll, "leading[0]", lr)?;
    same_length("trailing[0]", tr, "leading[0]", lr)?;
    same_length("trailing[1]", tl, "leading[0]", lr)?;
    let estimate = py.detach(|| -> Result<_, panhead_datasets::DatasetError> {
        let pantograph = FlexiblePantograph::new(&FlexibleConfig::default())?;
        estimate_strip_mass(&pantograph, [(lr, ll), (tr, tl)], dt)
    });
    let estimate = estimate.map_err(dataset)?;
    let text = serde_json::to_string(&estimate).expect("plain numbers");
    py.import("json")?.call_method1("loads", (text,))
}
