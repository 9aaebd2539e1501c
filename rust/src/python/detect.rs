//! Bindings of the change-point detector ([`crate::detect`]) and the time-aware LCS
//! ([`crate::lcs_timed`]): array conversion and the GIL, nothing else.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::detect::{detect as run_detect, DetectParams};
use crate::lcs_timed;

type DetectOut<'py> = (
    Bound<'py, PyArray1<i64>>,
    Vec<Bound<'py, PyArray1<i64>>>,
    Bound<'py, PyArray2<f64>>,
);

fn count(v: i64, name: &str, min: i64) -> PyResult<usize> {
    if v < min {
        return Err(PyValueError::new_err(format!(
            "{name} must be >= {min}, got {v}"
        )));
    }
    Ok(v as usize)
}

/// Change points of a samples × channels array: (joint change points, per-channel change
/// points, multi-scale scores N × C). See `pts.detect`.
#[pyfunction]
#[allow(clippy::too_many_arguments)] // one keyword per DetectParams field, as Python sees them
#[pyo3(name = "detect", signature = (x, *, window=8, columns=None, min_size=None, order=1, beta=1.5, products=true, shrink=0.05))]
fn py_detect<'py>(
    py: Python<'py>,
    x: PyReadonlyArray2<'py, f64>,
    window: i64,
    columns: Option<i64>,
    min_size: Option<i64>,
    order: i64,
    beta: f64,
    products: bool,
    shrink: f64,
) -> PyResult<DetectOut<'py>> {
    let params = DetectParams {
        window: count(window, "window", 2)?,
        columns: columns.map(|c| count(c, "columns", 1)).transpose()?,
        min_size: min_size.map(|m| count(m, "min_size", 1)).transpose()?,
        order: count(order, "order", 0)?,
        beta,
        products,
        shrink,
    };
    let view = x.as_array();
    let n = view.nrows();
    let cols: Vec<Vec<f64>> = view.columns().into_iter().map(|c| c.to_vec()).collect();
    let det = py.detach(|| run_detect(&cols, &params))?;
    let to_i64 = |v: &[usize]| v.iter().map(|&t| t as i64).collect::<Vec<i64>>();
    let mut scores = Array2::<f64>::zeros((n, det.scores.len()));
    for (j, col) in det.scores.iter().enumerate() {
        for (i, v) in col.iter().enumerate() {
            scores[(i, j)] = *v;
        }
    }
    Ok((
        to_i64(&det.change_points).into_pyarray(py),
        det.per_channel
            .iter()
            .map(|c| to_i64(c).into_pyarray(py))
            .collect(),
        scores.into_pyarray(py),
    ))
}

fn codes_of(a: &PyReadonlyArray1<'_, i64>) -> PyResult<Vec<u32>> {
    a.as_array()
        .iter()
        .map(|&v| {
            u32::try_from(v)
                .map_err(|_| PyValueError::new_err(format!("symbols must be in 0..2^32, got {v}")))
        })
        .collect()
}

/// `|LCS_τ(a, b)|`: equal symbols pair only within `tol` in time. See `pts.lcs_len_timed`.
#[pyfunction]
fn lcs_len_timed(
    py: Python<'_>,
    a: PyReadonlyArray1<'_, i64>,
    ta: PyReadonlyArray1<'_, f64>,
    b: PyReadonlyArray1<'_, i64>,
    tb: PyReadonlyArray1<'_, f64>,
    tol: f64,
) -> PyResult<usize> {
    let (a, b) = (codes_of(&a)?, codes_of(&b)?);
    let (ta, tb) = (ta.as_array().to_vec(), tb.as_array().to_vec());
    Ok(py.detach(|| lcs_timed::lcs_len_timed(&a, &ta, &b, &tb, tol))?)
}

/// `|LCS_τ|` of every pair (rows: `seqs_a`, columns: `seqs_b`), each a (codes, times) pair.
#[pyfunction]
fn lcs_timed_matrix<'py>(
    py: Python<'py>,
    seqs_a: Vec<(PyReadonlyArray1<'py, i64>, PyReadonlyArray1<'py, f64>)>,
    seqs_b: Vec<(PyReadonlyArray1<'py, i64>, PyReadonlyArray1<'py, f64>)>,
    tol: f64,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let conv = |s: &[(PyReadonlyArray1<'py, i64>, PyReadonlyArray1<'py, f64>)]| {
        s.iter()
            .map(|(c, t)| Ok((codes_of(c)?, t.as_array().to_vec())))
            .collect::<PyResult<Vec<(Vec<u32>, Vec<f64>)>>>()
    };
    let (a, b) = (conv(&seqs_a)?, conv(&seqs_b)?);
    let flat = py.detach(|| {
        let ra: Vec<(&[u32], &[f64])> = a
            .iter()
            .map(|(c, t)| (c.as_slice(), t.as_slice()))
            .collect();
        let rb: Vec<(&[u32], &[f64])> = b
            .iter()
            .map(|(c, t)| (c.as_slice(), t.as_slice()))
            .collect();
        lcs_timed::lcs_timed_matrix(&ra, &rb, tol)
    })?;
    let mut out = Array2::<i64>::zeros((a.len(), b.len()));
    for (k, v) in flat.into_iter().enumerate() {
        out[(k / b.len().max(1), k % b.len().max(1))] = v as i64;
    }
    Ok(out.into_pyarray(py))
}

/// Adds this file's functions to the module.
pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(py_detect, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_len_timed, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_timed_matrix, m)?)?;
    Ok(())
}
