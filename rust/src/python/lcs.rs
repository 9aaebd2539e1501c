//! Bindings of the LCS core ([`crate::lcs`], [`crate::mlcs`]): lengths, subsequences,
//! matrices, eq. (11) and eq. (1).

use std::borrow::Cow;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};

use super::seqs::{self, Joint};
use super::symbols::{as_refs, symbol_head_and_list, symbol_lists, symbol_pair, symbol_sets};
use super::{count, opt_threads, to_i64};
use crate::lcs;

/// |LCS(a, b)| of two int64 symbol arrays.
#[pyfunction]
fn lcs_len(
    py: Python<'_>,
    a: PyReadonlyArray1<'_, i64>,
    b: PyReadonlyArray1<'_, i64>,
) -> PyResult<usize> {
    let (a, b, _) = symbol_pair(&a, &b, ["a", "b"])?;
    Ok(detach_if_long(py, a.len(), b.len(), || {
        lcs::lcs_len(&a, &b)
    }))
}

/// LCS tables of more cells than this run with the GIL released (a release and re-acquire
/// costs ≈ 0.1 µs, against ≈ 1 µs for a table of this size, so short calls keep the GIL).
pub(super) const GIL_RELEASE_CELLS: u128 = 1 << 16;

/// `f()`, with the GIL released when an `na × nb` table is long enough to be worth it.
pub(super) fn detach_if_long<T: Send>(
    py: Python<'_>,
    na: usize,
    nb: usize,
    f: impl FnOnce() -> T + Send,
) -> T {
    if (na as u128) * (nb as u128) > GIL_RELEASE_CELLS {
        py.detach(f)
    } else {
        f()
    }
}

/// |LCS(a, b)| of two strings (one symbol per character).
#[pyfunction]
fn lcs_len_str(py: Python<'_>, a: &str, b: &str) -> usize {
    detach_if_long(py, a.len(), b.len(), || lcs::lcs_len_str(a, b))
}

/// |LCS(a, b)|, bit-parallel (O(⌈|a|/64⌉·|b|)).
///
/// a, b: str (one symbol per character), int array-likes (symbols >= 0) or pts.Encoding.
/// Two strs take a direct path (no array round trip); numpy integer arrays, lists of ints,
/// bytes and Encodings are read natively; anything else is validated by
/// pts._validate.as_symbols.
#[pyfunction]
pub(super) fn lcs_len_any(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
) -> PyResult<usize> {
    if let (Ok(sa), Ok(sb)) = (a.cast::<PyString>(), b.cast::<PyString>()) {
        let (sa, sb) = (sa.to_str()?, sb.to_str()?);
        return Ok(detach_if_long(py, sa.len(), sb.len(), || {
            lcs::lcs_len_str(sa, sb)
        }));
    }
    lcs_len_objects(py, a, b)
}

/// |LCS(a, b)| of two sequences in any accepted form ([`seqs::read`]).
pub(super) fn lcs_len_objects(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
) -> PyResult<usize> {
    // Two short lists (tuples) of small ints: read to the stack in one pass each.
    if let (Some((pa, na, ta)), Some((pb, nb, tb))) = (int_items(a), int_items(b)) {
        const SMALL: usize = 1024;
        if na + nb <= SMALL {
            let mut buf = [0u8; SMALL];
            let (bx, rest) = buf.split_at_mut(na);
            // SAFETY: the GIL is held; `pa`/`pb` are live exact lists (tuples) of `na`/`nb`
            // items, and nothing runs Python code before the slices are read.
            if unsafe {
                seqs::small_ints(py, pa, ta, bx) && seqs::small_ints(py, pb, tb, &mut rest[..nb])
            } {
                return Ok(lcs::lcs_len_u8(bx, &rest[..nb]));
            }
        }
    }
    // Two short int64 arrays of small symbols (PTS codes): copied to the stack, no allocation.
    // SAFETY: the slices are read here, with the GIL held and no Python code running.
    if let (Some(x), Some(y)) = unsafe { (seqs::int64_slice(a), seqs::int64_slice(b)) } {
        const SMALL: usize = 512;
        let small = |s: &[i64]| s.iter().fold(0u64, |m, &v| m | v as u64) < 256;
        if x.len() + y.len() <= SMALL && small(x) && small(y) {
            let mut buf = [0u8; SMALL];
            for (d, &v) in buf.iter_mut().zip(x.iter().chain(y)) {
                *d = v as u8;
            }
            let (bx, by) = buf[..x.len() + y.len()].split_at(x.len());
            return Ok(lcs::lcs_len_u8(bx, by));
        }
    }
    let (sa, sb) = (seqs::read(a, "a")?, seqs::read(b, "b")?);
    if let (seqs::Seq::Bytes(x), seqs::Seq::Bytes(y)) = (&sa, &sb) {
        return Ok(detach_if_long(py, x.len(), y.len(), || {
            lcs::lcs_len_u8(x, y)
        }));
    }
    if let (Some(x), Some(y)) = (codes(&sa), codes(&sb)) {
        return Ok(detach_if_long(py, x.len(), y.len(), || {
            lcs::lcs_len(&x, &y)
        }));
    }
    // A symbol ≥ 2³²: both remapped jointly.
    Ok(match seqs::joint(vec![sa, sb]) {
        Joint::Bytes(v) => {
            let (x, y) = (&v[0], &v[1]);
            detach_if_long(py, x.len(), y.len(), || lcs::lcs_len_u8(x, y))
        }
        Joint::Codes(v) => {
            let (x, y) = (&v[0], &v[1]);
            detach_if_long(py, x.len(), y.len(), || lcs::lcs_len(x, y))
        }
    })
}

/// An exact list or tuple: (the object, its length, whether it is a tuple).
fn int_items(o: &Bound<'_, PyAny>) -> Option<(*mut pyo3::ffi::PyObject, usize, bool)> {
    if let Ok(l) = o.cast_exact::<PyList>() {
        return Some((o.as_ptr(), l.len(), false));
    }
    o.cast_exact::<PyTuple>()
        .ok()
        .map(|t| (o.as_ptr(), t.len(), true))
}

/// The `u32` codes of a sequence without wide symbols.
fn codes(s: &seqs::Seq) -> Option<Cow<'_, [u32]>> {
    match s {
        seqs::Seq::Bytes(v) => Some(Cow::Owned(v.iter().map(|&c| u32::from(c)).collect())),
        seqs::Seq::Codes(v) => Some(Cow::Borrowed(v.as_slice())),
        seqs::Seq::Wide(_) => None,
    }
}

/// One longest common subsequence of two int64 symbol arrays.
#[pyfunction]
#[pyo3(name = "lcs")]
fn py_lcs<'py>(
    py: Python<'py>,
    a: PyReadonlyArray1<'py, i64>,
    b: PyReadonlyArray1<'py, i64>,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let (a, b, inverse) = symbol_pair(&a, &b, ["a", "b"])?;
    let s = py.detach(|| lcs::lcs(&a, &b))?;
    let out: Vec<i64> = match inverse {
        Some(inv) => s.into_iter().map(|c| inv[c as usize]).collect(),
        None => s.into_iter().map(i64::from).collect(),
    };
    Ok(out.into_pyarray(py))
}

/// |LCS(a, s)| for each s in seqs (int64 array).
#[pyfunction]
fn lcs_many<'py>(
    py: Python<'py>,
    a: PyReadonlyArray1<'py, i64>,
    seqs: Vec<PyReadonlyArray1<'py, i64>>,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let (a, seqs) = symbol_head_and_list(&a, &seqs, "a", "seqs")?;
    let out = py.detach(|| lcs::lcs_many(&a, &as_refs(&seqs)));
    Ok(to_i64(out).into_pyarray(py))
}

/// The len(seqs_a) × len(seqs_b) int64 matrix of LCS lengths (threads: None = all cores).
#[pyfunction]
#[pyo3(signature = (seqs_a, seqs_b, *, threads=None))]
fn lcs_matrix<'py>(
    py: Python<'py>,
    seqs_a: Vec<PyReadonlyArray1<'py, i64>>,
    seqs_b: Vec<PyReadonlyArray1<'py, i64>>,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let threads = opt_threads(threads)?;
    let n_a = seqs_a.len();
    let mut all = seqs_a;
    all.extend(seqs_b);
    let mut a = symbol_lists(&all, "seqs")?;
    let b = a.split_off(n_a);
    let flat = py.detach(|| lcs::lcs_matrix(&as_refs(&a), &as_refs(&b), threads))?;
    let m = Array2::from_shape_vec((a.len(), b.len()), to_i64(flat))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(m.into_pyarray(py))
}

/// The LCS-length matrix of two lists (or tuples) of sequences in any accepted form
/// (`seqs_b=None`: `seqs_a` against itself), read natively; int64 (len(seqs_a), len(seqs_b)).
#[pyfunction]
#[pyo3(signature = (seqs_a, seqs_b=None, *, threads=None))]
fn lcs_matrix_any<'py>(
    py: Python<'py>,
    seqs_a: &Bound<'py, PyAny>,
    seqs_b: Option<&Bound<'py, PyAny>>,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let threads = opt_threads(threads)?;
    let mut all = read_list(seqs_a, "seqs_a")?;
    let n_a = all.len();
    if let Some(b) = seqs_b {
        all.extend(read_list(b, "seqs_b")?);
    }
    let n_b = all.len() - n_a;
    let flat = match seqs::joint(all) {
        Joint::Bytes(v) => {
            let (a, b) = split_ab(&v, n_a, seqs_b.is_some());
            py.detach(|| lcs::lcs_matrix_bytes(&a, &b, threads))?
        }
        Joint::Codes(v) => {
            let (a, b) = split_ab(&v, n_a, seqs_b.is_some());
            py.detach(|| lcs::lcs_matrix(&a, &b, threads))?
        }
    };
    let cols = if seqs_b.is_some() { n_b } else { n_a };
    let m = Array2::from_shape_vec((n_a, cols), to_i64(flat))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(m.into_pyarray(py))
}

/// The items of a list or tuple of sequences, each read by [`seqs::read`] (named
/// `name[i]` in errors).
fn read_list(seqs: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<seqs::Seq>> {
    let items: Vec<Bound<'_, PyAny>> = if let Ok(l) = seqs.cast::<PyList>() {
        l.iter().collect()
    } else if let Ok(t) = seqs.cast::<PyTuple>() {
        t.iter().collect()
    } else {
        return Err(PyTypeError::new_err(format!(
            "{name} must be a list or tuple of sequences, got {}",
            seqs.get_type().name()?
        )));
    };
    items
        .iter()
        .enumerate()
        .map(|(i, s)| seqs::read(s, &format!("{name}[{i}]")))
        .collect()
}

/// |LCS(reference, current)| / |reference| (paper eq. 11).
#[pyfunction]
fn similarity_pts(
    py: Python<'_>,
    reference: PyReadonlyArray1<'_, i64>,
    current: PyReadonlyArray1<'_, i64>,
) -> PyResult<f64> {
    let (r, c, _) = symbol_pair(&reference, &current, ["reference", "current"])?;
    Ok(detach_if_long(py, r.len(), c.len(), || {
        lcs::similarity_pts(&r, &c)
    })?)
}

/// (symbols, positions, exact) of an MLCS.
type MlcsOut<'py> = (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray2<i64>>, bool);

/// MLCS of k int64 symbol arrays: (symbols, positions (len × k), exact).
#[pyfunction]
#[pyo3(signature = (seqs, *, max_front=20_000, max_seconds=None))]
fn mlcs<'py>(
    py: Python<'py>,
    seqs: Vec<PyReadonlyArray1<'py, i64>>,
    max_front: i64,
    max_seconds: Option<f64>,
) -> PyResult<MlcsOut<'py>> {
    let refs: Vec<&PyReadonlyArray1<'_, i64>> = seqs.iter().collect();
    let (v, inverse) = symbol_sets(&refs, &|i| format!("seqs[{i}]"))?;
    let max_front = count(max_front, "max_front")?;
    let k = v.len();
    let deadline = match max_seconds {
        None => None,
        Some(s) if s.is_finite() && s >= 0.0 => Some(std::time::Duration::from_secs_f64(s)),
        Some(s) => {
            return Err(PyValueError::new_err(format!(
                "max_seconds must be a finite number >= 0 or None, got {s}"
            )))
        }
    };
    let m = py.detach(|| crate::mlcs::mlcs_bounded(&as_refs(&v), max_front, deadline))?;
    let symbols: Vec<i64> = match inverse {
        Some(inv) => m.symbols.iter().map(|&c| inv[c as usize]).collect(),
        None => m.symbols.iter().map(|&c| i64::from(c)).collect(),
    };
    let mut pos = Array2::<i64>::zeros((m.positions.len(), k));
    for (j, row) in m.positions.iter().enumerate() {
        for (i, &p) in row.iter().enumerate() {
            pos[(j, i)] = p as i64;
        }
    }
    Ok((symbols.into_pyarray(py), pos.into_pyarray(py), m.exact))
}

/// Paper eq. (1): (index of the reference, Σ_{j≠i} |LCS(o_i, o_j)| per sequence).
#[pyfunction]
fn select_reference<'py>(
    py: Python<'py>,
    seqs: Vec<PyReadonlyArray1<'py, i64>>,
) -> PyResult<(usize, Bound<'py, PyArray1<i64>>)> {
    let seqs = symbol_lists(&seqs, "seqs")?;
    let (best, scores) = py.detach(|| lcs::select_reference(&as_refs(&seqs)))?;
    Ok((best, to_i64(scores).into_pyarray(py)))
}

/// The A and B rows of jointly recoded sequences (the first `n_a` are A); B is A itself when
/// no B was given.
fn split_ab<T>(v: &[Vec<T>], n_a: usize, own_b: bool) -> (Vec<&[T]>, Vec<&[T]>) {
    let (a, b) = v.split_at(n_a);
    (as_refs(a), as_refs(if own_b { b } else { a }))
}

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(lcs_len, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_len_str, m)?)?;
    m.add_function(wrap_pyfunction!(py_lcs, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_many, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_matrix_any, m)?)?;
    m.add_function(wrap_pyfunction!(similarity_pts, m)?)?;
    m.add_function(wrap_pyfunction!(select_reference, m)?)?;
    m.add_function(wrap_pyfunction!(mlcs, m)?)?;
    Ok(())
}
