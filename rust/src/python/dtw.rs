//! Bindings of DTW ([`crate::dtw`]) and the eq. (9)/(10) sums ([`crate::similarity`]).

use std::borrow::Cow;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyInt, PyString};

use super::encode::columns;
use super::lcs::detach_if_long;
use super::{count, opt_count, opt_threads};
use crate::dtw::{self, Metric};
use crate::similarity;

/// A series argument: a 1-D float64 ndarray as it is (no copy), anything else through
/// `pts._validate.as_series` (which converts it or raises TypeError / ValueError).
fn series_arg<'py>(x: &Bound<'py, PyAny>, name: &str) -> PyResult<PyReadonlyArray1<'py, f64>> {
    if let Ok(arr) = x.cast::<PyArray1<f64>>() {
        return Ok(arr.try_readonly()?);
    }
    let as_series = x.py().import("pts._validate")?.getattr("as_series")?;
    Ok(as_series.call1((x, name))?.extract()?)
}

/// The values of a checked series (non-empty, finite), borrowed when contiguous; the
/// messages are `pts._validate.as_series`'s.
fn series_values<'a>(x: &'a PyReadonlyArray1<'_, f64>, name: &str) -> PyResult<Cow<'a, [f64]>> {
    let v = match x.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(x.as_array().to_vec()),
    };
    if v.is_empty() {
        return Err(PyValueError::new_err(format!("{name} is empty")));
    }
    if let Some(i) = v.iter().position(|t| !t.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name} must be finite (no NaN or inf); first bad value at flat index {i}"
        )));
    }
    Ok(v)
}

/// The `window` argument: None, or an int ≥ 0 (other values: `pts._validate.check_int`'s
/// TypeError / ValueError).
fn window_arg(window: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    let Some(w) = window else { return Ok(None) };
    if w.is_exact_instance_of::<PyInt>() {
        if let Ok(v) = w.extract::<i64>() {
            if (0..1 << 62).contains(&v) {
                return Ok(Some(v as usize));
            }
        }
    }
    let check_int = w.py().import("pts._validate")?.getattr("check_int")?;
    let v: i64 = check_int.call1((w, "window", 0))?.extract()?;
    Ok(Some(count(v, "window")?))
}

/// The `metric` argument: "euclidean" or "abs".
fn metric_arg(metric: &Bound<'_, PyAny>) -> PyResult<Metric> {
    match metric.cast::<PyString>() {
        Ok(s) => Ok(Metric::parse(s.to_str()?)?),
        Err(_) => Err(PyTypeError::new_err(format!(
            "metric must be one of ('euclidean', 'abs'), got {}",
            metric.get_type().name()?
        ))),
    }
}

/// DTW distance of two 1-D series (float64 arrays are used in place; other array-likes are
/// converted by `pts._validate.as_series`); metric "euclidean" or "abs" (required: `pts.dtw`
/// passes its default).
#[pyfunction]
#[pyo3(name = "dtw")]
#[pyo3(signature = (a, b, *, window=None, metric))]
fn py_dtw(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    window: Option<&Bound<'_, PyAny>>,
    metric: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let (ra, rb) = (series_arg(a, "a")?, series_arg(b, "b")?);
    let window = window_arg(window)?;
    let metric = metric_arg(metric)?;
    let (va, vb) = (series_values(&ra, "a")?, series_values(&rb, "b")?);
    let (va, vb): (&[f64], &[f64]) = (&va, &vb);
    Ok(detach_if_long(py, va.len(), vb.len(), || {
        dtw::dtw(va, vb, window, metric)
    })?)
}

/// The values of each series, borrowed where contiguous.
fn values<'a>(v: &'a [PyReadonlyArray1<'_, f64>]) -> Vec<Cow<'a, [f64]>> {
    v.iter()
        .map(|x| match x.as_slice() {
            Ok(s) => Cow::Borrowed(s),
            Err(_) => Cow::Owned(x.as_array().to_vec()),
        })
        .collect()
}

/// The len(seqs_a) × len(seqs_b) float64 matrix of DTW distances (seqs_b None: seqs_a with
/// itself); series are 1-D float64 arrays, threads None = all cores.
#[pyfunction]
#[pyo3(signature = (seqs_a, seqs_b=None, *, window=None, metric="euclidean", threads=None))]
fn dtw_matrix<'py>(
    py: Python<'py>,
    seqs_a: Vec<PyReadonlyArray1<'py, f64>>,
    seqs_b: Option<Vec<PyReadonlyArray1<'py, f64>>>,
    window: Option<i64>,
    metric: &str,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let metric = Metric::parse(metric)?;
    let window = opt_count(window, "window")?;
    let threads = opt_threads(threads)?;
    let va = values(&seqs_a);
    let ra: Vec<&[f64]> = va.iter().map(|v| v.as_ref()).collect();
    let vb = seqs_b.as_deref().map(values);
    let rb: Option<Vec<&[f64]>> = vb.as_ref().map(|v| v.iter().map(|x| x.as_ref()).collect());
    let nb = rb.as_ref().map_or(ra.len(), |b| b.len());
    let flat = py.detach(|| dtw::dtw_matrix(&ra, rb.as_deref(), window, metric, threads))?;
    let m = Array2::from_shape_vec((ra.len(), nb), flat)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(m.into_pyarray(py))
}

/// Σ_channels ‖cur_i − ref_i‖ over the common span (eq. 9's sum); samples × channels arrays.
#[pyfunction]
fn euclidean_sum(
    py: Python<'_>,
    reference: PyReadonlyArray2<'_, f64>,
    current: PyReadonlyArray2<'_, f64>,
) -> PyResult<f64> {
    let (r, c) = (columns(reference.as_array()), columns(current.as_array()));
    Ok(py.detach(|| {
        similarity::euclidean_sum(
            &r.iter().map(|v| v.as_slice()).collect::<Vec<_>>(),
            &c.iter().map(|v| v.as_slice()).collect::<Vec<_>>(),
        )
    })?)
}

/// Σ_channels DTW(cur_i, ref_i) (eq. 10's sum); samples × channels arrays.
#[pyfunction]
#[pyo3(signature = (reference, current, *, window=None, metric="euclidean"))]
fn dtw_sum(
    py: Python<'_>,
    reference: PyReadonlyArray2<'_, f64>,
    current: PyReadonlyArray2<'_, f64>,
    window: Option<i64>,
    metric: &str,
) -> PyResult<f64> {
    let metric = Metric::parse(metric)?;
    let window = opt_count(window, "window")?;
    let (r, c) = (columns(reference.as_array()), columns(current.as_array()));
    Ok(py.detach(|| {
        similarity::dtw_sum(
            &r.iter().map(|v| v.as_slice()).collect::<Vec<_>>(),
            &c.iter().map(|v| v.as_slice()).collect::<Vec<_>>(),
            window,
            metric,
        )
    })?)
}

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(py_dtw, m)?)?;
    m.add_function(wrap_pyfunction!(dtw_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(euclidean_sum, m)?)?;
    m.add_function(wrap_pyfunction!(dtw_sum, m)?)?;
    Ok(())
}
