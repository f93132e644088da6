//! NumPy arrays in and out: every input checked once, here, with a message that says
//! what to pass instead.

use numpy::{
    dtype, PyArray1, PyArrayDescrMethods, PyArrayMethods, PyReadonlyArray1, PyUntypedArray,
    PyUntypedArrayMethods,
};
use panhead_datasets::table::{Column, Table};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Most samples one signal may have (2^26, about 4.7 h at 4 kHz): a bound on memory
/// before any is spent (the transform holds a few padded copies of the signal).
pub const MAX_SAMPLES: usize = 1 << 26;

/// `obj` as a 1-D, C-contiguous float64 array of `min..=MAX_SAMPLES` finite values.
pub fn signal<'py>(
    name: &str,
    obj: &Bound<'py, PyAny>,
    min: usize,
) -> PyResult<PyReadonlyArray1<'py, f64>> {
    let py = obj.py();
    let Ok(untyped) = obj.cast::<PyUntypedArray>() else {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected a NumPy array, got {} (use numpy.asarray({name}, dtype=numpy.float64))",
            obj.get_type().name()?
        )));
    };
    if !untyped.dtype().is_equiv_to(&dtype::<f64>(py)) {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected float64 values, got {} (use {name}.astype(numpy.float64))",
            untyped.dtype().str()?
        )));
    }
    if untyped.ndim() != 1 {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a 1-D array, got shape {:?}",
            untyped.shape()
        )));
    }
    if !untyped.is_c_contiguous() {
        return Err(PyValueError::new_err(format!(
            "{name}: the array is not contiguous (a strided view); pass numpy.ascontiguousarray({name})"
        )));
    }
    let n = untyped.len();
    if n < min {
        return Err(PyValueError::new_err(format!(
            "{name}: {n} samples; at least {min} are needed"
        )));
    }
    if n > MAX_SAMPLES {
        return Err(PyValueError::new_err(format!(
            "{name}: {n} samples; at most {MAX_SAMPLES} (split the recording)"
        )));
    }
    let array = obj.cast::<PyArray1<f64>>()?.readonly();
    let values = array.as_slice()?;
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}[{i}] is {}; every value must be finite",
            values[i]
        )));
    }
    Ok(array)
}

/// Two arrays that must have as many values as each other.
pub fn same_length(name: &str, a: &[f64], other: &str, b: &[f64]) -> PyResult<()> {
    if a.len() == b.len() {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{name}: {} values, but {other} has {}; they must match",
            a.len(),
            b.len()
        )))
    }
}

/// A table as a dict of NumPy arrays (text columns as lists), in column order.
pub fn table_dict<'py>(py: Python<'py>, table: &Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, column) in table.columns() {
        match column {
            Column::F64(v) => d.set_item(name, PyArray1::from_slice(py, v))?,
            Column::I64(v) => d.set_item(name, PyArray1::from_slice(py, v))?,
            Column::U64(v) => d.set_item(name, PyArray1::from_slice(py, v))?,
            Column::Text(v) => d.set_item(name, v.clone())?,
        }
    }
    Ok(d)
}
