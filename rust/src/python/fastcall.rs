//! The raw CPython fast-call entry of `pts.lcs_len` (`_core.lcs_len_any`): two `str` are
//! measured without PyO3's call machinery, any other positional pair is read natively
//! ([`super::lcs::lcs_len_objects`]); keywords and wrong counts go to the PyO3 function.
//!
//! One of two raw-FFI spots in the binding (the other: list reads in `seqs.rs`), kept for its
//! measured gain: a 50 × 50 call from Python
//! (timeit, through a lambda) takes 93 ns through it against 109 ns through the PyO3 function
//! `lcs_len_str` (≈ 15 % of the call; Intel Xeon, AVX-512).

use pyo3::ffi;
use pyo3::prelude::*;
use pyo3::types::PyCFunction;

use super::lcs::GIL_RELEASE_CELLS;
use crate::lcs;

/// `lcs_len_any`'s docstring with its text signature, as the fast-call entry shows it.
const LCS_LEN_ANY_DOC: &std::ffi::CStr = c"lcs_len_any(a, b)
--

|LCS(a, b)|, bit-parallel (O(\u{2308}|a|/64\u{2309}\u{b7}|b|)).

a, b: str (one symbol per character), int array-likes (symbols >= 0) or pts.Encoding.
Two strs take a direct path (no array round trip); numpy integer arrays, lists of ints,
bytes and Encodings are read natively; anything else is validated by
pts._validate.as_symbols.";

/// The `METH_FASTCALL` entry point of `lcs_len_any` (`pts.lcs_len`): two positional `str` are
/// measured here, without PyO3's call machinery (argument parsing, GIL bookkeeping: about
/// 20 ns, a fifth of a 50 × 50 call); every other call — other types, keywords, a wrong count, a
/// panic — goes unchanged to the PyO3 function `lcs_len_any` ([`LCS_LEN_ANY_FULL`]), which
/// validates and raises as before.
///
/// # Safety
/// CPython calls it with the GIL held, `args` holding `nargs` borrowed references followed by
/// one per name in `kwnames` (a tuple or null).
unsafe extern "C" fn lcs_len_fastcall(
    _module: *mut ffi::PyObject,
    args: *const *mut ffi::PyObject,
    nargs: ffi::Py_ssize_t,
    kwnames: *mut ffi::PyObject,
) -> *mut ffi::PyObject {
    if nargs == 2 && kwnames.is_null() {
        let (a, b) = (*args, *args.add(1));
        if ffi::PyUnicode_Check(a) != 0 && ffi::PyUnicode_Check(b) != 0 {
            let (mut na, mut nb): (ffi::Py_ssize_t, ffi::Py_ssize_t) = (0, 0);
            let pa = ffi::PyUnicode_AsUTF8AndSize(a, &mut na);
            if pa.is_null() {
                return std::ptr::null_mut(); // e.g. a lone surrogate: the UnicodeEncodeError is set
            }
            let pb = ffi::PyUnicode_AsUTF8AndSize(b, &mut nb);
            if pb.is_null() {
                return std::ptr::null_mut();
            }
            // SAFETY: CPython's UTF-8 buffers, valid UTF-8 of the given sizes, live as long as
            // the strings, which the caller holds for the duration of the call.
            let (sa, sb) = (
                std::str::from_utf8_unchecked(std::slice::from_raw_parts(pa.cast(), na as usize)),
                std::str::from_utf8_unchecked(std::slice::from_raw_parts(pb.cast(), nb as usize)),
            );
            let run = || std::panic::catch_unwind(|| lcs::lcs_len_str(sa, sb));
            let result = if (na as u128) * (nb as u128) > GIL_RELEASE_CELLS {
                // SAFETY: the thread holds the GIL here; the buffers stay valid without it (the
                // caller keeps the strings alive) and nothing below touches Python objects.
                let state = ffi::PyEval_SaveThread();
                let r = run();
                ffi::PyEval_RestoreThread(state);
                r
            } else {
                run()
            };
            if let Ok(n) = result {
                return ffi::PyLong_FromSize_t(n);
            }
        } else {
            // Any other pair: read natively (arrays, lists, Encodings) without PyO3's argument
            // parsing, which would be a third of a short comparison.
            // SAFETY: CPython holds the GIL for this call; the token and the borrowed
            // references do not outlive it.
            let py = Python::assume_attached();
            let (ba, bb) = (
                Bound::from_borrowed_ptr(py, a),
                Bound::from_borrowed_ptr(py, b),
            );
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                super::lcs::lcs_len_objects(py, &ba, &bb)
            }));
            match r {
                Ok(Ok(n)) => return ffi::PyLong_FromSize_t(n),
                Ok(Err(e)) => {
                    e.restore(py);
                    return std::ptr::null_mut();
                }
                Err(_) => {} // a panic: the full function reports it
            }
        }
    }
    match LCS_LEN_ANY_FULL.get() {
        Some(full) => call_with_tuple(full.as_ptr(), args, nargs, kwnames),
        None => {
            ffi::PyErr_SetString(
                ffi::PyExc_SystemError,
                c"pts._core.lcs_len_any is not initialised".as_ptr(),
            );
            std::ptr::null_mut()
        }
    }
}

/// The PyO3 `lcs_len_any`, behind the fast-call entry (set when the module is created).
static LCS_LEN_ANY_FULL: std::sync::OnceLock<Py<PyAny>> = std::sync::OnceLock::new();

/// `f(*args[..nargs], **dict(zip(kwnames, args[nargs..])))` (`PyObject_Vectorcall` is not in
/// the 3.11 limited API): a new reference, or null with the exception set.
///
/// # Safety
/// The GIL is held; `f` is a live object and `args`/`nargs`/`kwnames` a fast-call argument
/// vector (as CPython passes to a `METH_FASTCALL | METH_KEYWORDS` function).
unsafe fn call_with_tuple(
    f: *mut ffi::PyObject,
    args: *const *mut ffi::PyObject,
    nargs: ffi::Py_ssize_t,
    kwnames: *mut ffi::PyObject,
) -> *mut ffi::PyObject {
    let positional = ffi::PyTuple_New(nargs);
    if positional.is_null() {
        return std::ptr::null_mut();
    }
    for i in 0..nargs {
        let o = *args.offset(i);
        ffi::Py_IncRef(o);
        ffi::PyTuple_SetItem(positional, i, o); // steals the new reference; cannot fail here
    }
    let mut keywords = std::ptr::null_mut();
    if !kwnames.is_null() {
        keywords = ffi::PyDict_New();
        let mut ok = !keywords.is_null();
        for j in 0..ffi::PyTuple_Size(kwnames) {
            if !ok {
                break;
            }
            let name = ffi::PyTuple_GetItem(kwnames, j);
            ok = ffi::PyDict_SetItem(keywords, name, *args.offset(nargs + j)) == 0;
        }
        if !ok {
            ffi::Py_DecRef(positional);
            if !keywords.is_null() {
                ffi::Py_DecRef(keywords);
            }
            return std::ptr::null_mut();
        }
    }
    let out = ffi::PyObject_Call(f, positional, keywords);
    ffi::Py_DecRef(positional);
    if !keywords.is_null() {
        ffi::Py_DecRef(keywords);
    }
    out
}

/// Adds `lcs_len_any` to `m`: the fast-call entry in front of `full` (the PyO3 function), same
/// name and signature.
pub(super) fn register_lcs_len_any(
    m: &Bound<'_, PyModule>,
    full: Bound<'_, PyCFunction>,
) -> PyResult<()> {
    // A second init (not done by CPython for this module) would keep the first function.
    let _ = LCS_LEN_ANY_FULL.set(full.into_any().unbind());
    // The method table must outlive the function: one leaked per module init.
    let def = Box::leak(Box::new(ffi::PyMethodDef {
        ml_name: c"lcs_len_any".as_ptr(),
        ml_meth: ffi::PyMethodDefPointer {
            PyCFunctionFastWithKeywords: lcs_len_fastcall,
        },
        ml_flags: ffi::METH_FASTCALL | ffi::METH_KEYWORDS,
        ml_doc: LCS_LEN_ANY_DOC.as_ptr(),
    }));
    // SAFETY: `def` is 'static; the module and its name are live objects (NewEx takes its own
    // references); the result is a new reference or null with an exception set.
    let fast = unsafe {
        Bound::from_owned_ptr_or_err(
            m.py(),
            ffi::PyCFunction_NewEx(def, m.as_ptr(), m.name()?.as_ptr()),
        )?
    };
    m.add("lcs_len_any", fast)
}
