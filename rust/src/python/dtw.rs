//! Bindings of DTW ([`crate::dtw`]) and the eq. (9)/(10) sums ([`crate::similarity`]).

use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use super::encode::columns;
use super::opt_count;
use crate::dtw::{self, Metric};
use crate::similarity;

/// DTW distance of two 1-D float64 series (metric "euclidean" or "abs").
#[pyfunction]
#[pyo3(name = "dtw")]
#[pyo3(signature = (a, b, *, window=None, metric="euclidean"))]
fn py_dtw(
    py: Python<'_>,
    a: PyReadonlyArray1<'_, f64>,
    b: PyReadonlyArray1<'_, f64>,
    window: Option<i64>,
    metric: &str,
) -> PyResult<f64> {
    let metric = Metric::parse(metric)?;
    let window = opt_count(window, "window")?;
    let (a, b) = (a.as_array().to_vec(), b.as_array().to_vec());
    Ok(py.detach(|| dtw::dtw(&a, &b, window, metric))?)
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
    m.add_function(wrap_pyfunction!(euclidean_sum, m)?)?;
    m.add_function(wrap_pyfunction!(dtw_sum, m)?)?;
    Ok(())
}
