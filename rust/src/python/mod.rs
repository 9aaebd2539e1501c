//! The Python binding `pts._core`: converts arrays and errors, releases the GIL, nothing else.
//! One file per core module; the shared conversions live here.
//!
//! Integers arrive as `i64` and are range-checked here, so a negative count is a `ValueError`
//! that names the parameter (not an `OverflowError` from the conversion).

use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;

use crate::error::Error;

mod detect;
mod dtw;
mod encode;
mod fastcall;
mod lcs;
mod rsst;
mod seqs;
mod symbols;

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        match e {
            Error::Interrupted => PyKeyboardInterrupt::new_err("interrupted"),
            e => PyValueError::new_err(e.to_string()),
        }
    }
}

/// The core's interrupt hook ([`crate::interrupt`]): runs Python's signal handlers (taking
/// the GIL for it); an exception from them (KeyboardInterrupt on Ctrl-C) means stop. Only the
/// main thread sees signals, so computations on worker threads run to the end.
fn python_interrupted() -> bool {
    Python::attach(|py| py.check_signals().is_err())
}

pub(super) fn count(v: i64, name: &str) -> PyResult<usize> {
    usize::try_from(v).map_err(|_| PyValueError::new_err(format!("{name} must be >= 0, got {v}")))
}

pub(super) fn opt_count(v: Option<i64>, name: &str) -> PyResult<Option<usize>> {
    v.map(|v| count(v, name)).transpose()
}

/// A thread count: None (every core) or ≥ 1, refused otherwise (the same rule for every entry
/// point; the Python layer checks it too).
pub(super) fn opt_threads(v: Option<i64>) -> PyResult<Option<usize>> {
    match v {
        Some(t) if t < 1 => Err(PyValueError::new_err(format!(
            "threads must be >= 1, got {t}"
        ))),
        Some(t) => Ok(Some(count(t, "threads")?)),
        None => Ok(None),
    }
}

pub(super) fn to_i64(v: Vec<usize>) -> Vec<i64> {
    v.into_iter().map(|t| t as i64).collect()
}

/// The core's instruction-set path: (path taken, the CPU's best, the message for an invalid
/// `PTS_SIMD` value or None). See [`crate::cpu`].
#[pyfunction]
fn simd_path() -> (&'static str, &'static str, Option<String>) {
    let err = crate::cpu::requested().as_ref().err().cloned();
    (
        crate::cpu::path().name(),
        crate::cpu::detected().name(),
        err,
    )
}

/// The native core of pts (Rust). Use the `pts` package, which validates and documents it.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::interrupt::set_hook(python_interrupted);
    rsst::register(m)?;
    encode::register(m)?;
    lcs::register(m)?;
    fastcall::register_lcs_len_any(m, wrap_pyfunction!(lcs::lcs_len_any, m)?)?;
    dtw::register(m)?;
    detect::register(m)?;
    m.add_function(wrap_pyfunction!(simd_path, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
