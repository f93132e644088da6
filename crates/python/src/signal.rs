//! `sawp`, `cwt` and `rt_stag`: the wavelet stage on NumPy arrays.

use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2};
use panhead_wavelet::{MorletCwt, MovingWindow, Padding, ScaleBand};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::arrays::{same_length, signal};
use crate::errors::value;

/// Two arrays returned together (window centres and values).
type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Most complex values `cwt` returns (2 GiB): longer signals take `sawp`, which never
/// holds the whole transform.
const MAX_CWT_VALUES: usize = 1 << 27;

fn band(band: (f64, f64), dj: f64) -> ScaleBand {
    ScaleBand {
        fmin: band.0,
        fmax: band.1,
        dj,
    }
}

fn padding(name: &str) -> PyResult<Padding> {
    match name {
        "minimal" => Ok(Padding::Minimal),
        "torrence_compo" => Ok(Padding::TorrenceCompo),
        _ => Err(PyValueError::new_err(format!(
            "padding: {name:?}; allowed \"minimal\" or \"torrence_compo\""
        ))),
    }
}

/// The SAWP of `x`, refused where it overflows (as `panhead sawp` does).
fn sawp_of(cwt: &mut MorletCwt, name: &str, x: &[f64]) -> PyResult<Vec<f64>> {
    let sawp = cwt.sawp(x).map_err(value)?;
    if let Some(i) = sawp.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}: the SAWP overflows at sample {i} (its power must stay below about 1e300)"
        )));
    }
    Ok(sawp)
}

/// Scale-averaged wavelet power of `signal` sampled every `dt` seconds, one value per
/// sample (its units squared): Morlet ω₀ = 6 over `band` (Hz) with scales `dj` octaves
/// apart (Torrence & Compo 1998, Eq. 24; the same numbers as `panhead sawp`).
#[pyfunction]
#[pyo3(signature = (signal, dt, band=(5.0, 50.0), dj=1.0 / 12.0, padding="minimal"))]
pub fn sawp<'py>(
    py: Python<'py>,
    signal: &Bound<'py, PyAny>,
    dt: f64,
    band: (f64, f64),
    dj: f64,
    padding: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = self::signal_arg("signal", signal)?;
    let x = x.as_slice()?;
    let (band, padding) = (self::band(band, dj), self::padding(padding)?);
    let out = py.detach(|| {
        let mut cwt = MorletCwt::new(x.len(), dt, &band, padding).map_err(value)?;
        sawp_of(&mut cwt, "signal", x)
    })?;
    Ok(out.into_pyarray(py))
}

fn signal_arg<'py>(
    name: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<numpy::PyReadonlyArray1<'py, f64>> {
    signal(name, obj, 2)
}

/// The Morlet transform of `signal`: `(W, scales, frequencies)`, `W` complex of shape
/// `(len(scales), len(signal))` in the signal's units, scales in seconds from the
/// smallest, their Fourier frequencies in Hz.
#[pyfunction]
#[pyo3(signature = (signal, dt, band=(5.0, 50.0), dj=1.0 / 12.0, padding="minimal"))]
#[allow(clippy::type_complexity)]
pub fn cwt<'py>(
    py: Python<'py>,
    signal: &Bound<'py, PyAny>,
    dt: f64,
    band: (f64, f64),
    dj: f64,
    padding: &str,
) -> PyResult<(
    Bound<'py, PyArray2<Complex64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
)> {
    let x = signal_arg("signal", signal)?;
    let x = x.as_slice()?;
    let (band, padding) = (self::band(band, dj), self::padding(padding)?);
    // Bounded before any buffer is planned.
    let scales = band.scales().map_err(value)?.len();
    let values = scales.saturating_mul(x.len());
    if values > MAX_CWT_VALUES {
        return Err(PyValueError::new_err(format!(
            "signal: the transform would hold {scales} scales × {} samples = {values} complex values; at most {MAX_CWT_VALUES} (2 GiB): take sawp() or a shorter signal",
            x.len()
        )));
    }
    let (w, scales, freqs) = py.detach(|| -> PyResult<_> {
        let mut cwt = MorletCwt::new(x.len(), dt, &band, padding).map_err(value)?;
        let rows = cwt.transform(x).map_err(value)?;
        let flat: Vec<Complex64> = rows.into_iter().flatten().collect();
        let w = Array2::from_shape_vec((cwt.scales().len(), x.len()), flat)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok((w, cwt.scales().to_vec(), cwt.frequencies()))
    })?;
    Ok((
        w.into_pyarray(py),
        scales.into_pyarray(py),
        freqs.into_pyarray(py),
    ))
}

/// `Rt_stag = log10(SAWP_right / SAWP_left)` of a strip's two sensors (paper Eq. 21),
/// per sample; with `positions` (m, increasing, one per sample), in the paper's distance
/// windows instead: `(centres, rt)` of windows `window` m long at `overlap` over
/// `section = (start, end)` m (default: the positions' extent), SAWP averaged per window
/// before the ratio (as the study does).
#[pyfunction]
#[pyo3(signature = (right, left, dt, *, band=(5.0, 50.0), dj=1.0 / 12.0, positions=None, window=5.0, overlap=0.75, section=None))]
#[allow(clippy::too_many_arguments)]
pub fn rt_stag<'py>(
    py: Python<'py>,
    right: &Bound<'py, PyAny>,
    left: &Bound<'py, PyAny>,
    dt: f64,
    band: (f64, f64),
    dj: f64,
    positions: Option<&Bound<'py, PyAny>>,
    window: f64,
    overlap: f64,
    section: Option<(f64, f64)>,
) -> PyResult<Py<PyAny>> {
    let (r, l) = (signal_arg("right", right)?, signal_arg("left", left)?);
    let (r, l) = (r.as_slice()?, l.as_slice()?);
    same_length("left", l, "right", r)?;
    let x = positions.map(|p| signal_arg("positions", p)).transpose()?;
    let x = x.as_ref().map(|x| x.as_slice()).transpose()?;
    if let Some(x) = x {
        same_length("positions", x, "right", r)?;
    }
    let band = self::band(band, dj);
    let mw = MovingWindow {
        length: window,
        overlap,
    };
    let (centres, rt) = py.detach(|| -> PyResult<_> {
        let mut cwt = MorletCwt::new(r.len(), dt, &band, Padding::Minimal).map_err(value)?;
        let (sr, sl) = (
            sawp_of(&mut cwt, "right", r)?,
            sawp_of(&mut cwt, "left", l)?,
        );
        let Some(x) = x else {
            return Ok((None, panhead_wavelet::rt_stag(&sr, &sl).map_err(value)?));
        };
        let (start, end) = section.unwrap_or((x[0], x[x.len() - 1]));
        let wr = mw.apply(x, &sr, start, end).map_err(value)?;
        let wl = mw.apply(x, &sl, start, end).map_err(value)?;
        let rt = panhead_wavelet::rt_stag(&wr.mean, &wl.mean).map_err(value)?;
        Ok((Some(wr.centre), rt))
    })?;
    let rt = rt.into_pyarray(py);
    Ok(match centres {
        Some(c) => (c.into_pyarray(py), rt)
            .into_pyobject(py)?
            .into_any()
            .unbind(),
        None => rt.into_any().unbind(),
    })
}

/// Means of `values` (one per sample at increasing `positions`, m) over the paper's
/// distance windows: `window` m long at `overlap`, from `section[0]` to `section[1]` m
/// (default: the positions' extent), a partial last window dropped. `(centres, means)`:
/// the window SAWP that `table3` and `table4` take, from `sawp` of each sensor.
#[pyfunction]
#[pyo3(signature = (values, positions, *, window=5.0, overlap=0.75, section=None))]
pub fn window_means<'py>(
    py: Python<'py>,
    values: &Bound<'py, PyAny>,
    positions: &Bound<'py, PyAny>,
    window: f64,
    overlap: f64,
    section: Option<(f64, f64)>,
) -> PyResult<ArrayPair<'py>> {
    let (v, x) = (
        signal("values", values, 1)?,
        signal("positions", positions, 1)?,
    );
    let (v, x) = (v.as_slice()?, x.as_slice()?);
    same_length("positions", x, "values", v)?;
    let (start, end) = section.unwrap_or((x[0], x[x.len() - 1]));
    let mw = MovingWindow {
        length: window,
        overlap,
    };
    let w = py.detach(|| mw.apply(x, v, start, end)).map_err(value)?;
    Ok((w.centre.into_pyarray(py), w.mean.into_pyarray(py)))
}
