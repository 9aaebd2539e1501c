//! The Python binding `pts._core`: converts arrays and errors, releases the GIL, nothing else.
//!
//! Integers arrive as `i64` and are range-checked here, so a negative count is a `ValueError`
//! that names the parameter (not an `OverflowError` from the conversion).

use numpy::ndarray::{Array2, ArrayView2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::ffi;
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::dtw::{self, Metric};
use crate::encode::{self, ChannelSpec};
use crate::error::Error;
use crate::lcs;
use crate::peaks::{self, PeakParams};
use crate::pts_stream;
use crate::rsst::{
    self, default_exponents, LRule, Method, NoiseFilter, Normalize, RsstParams, ScoreKind, Spread,
    Weights,
};
use crate::similarity;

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

fn count(v: i64, name: &str) -> PyResult<usize> {
    usize::try_from(v).map_err(|_| PyValueError::new_err(format!("{name} must be >= 0, got {v}")))
}

fn opt_count(v: Option<i64>, name: &str) -> PyResult<Option<usize>> {
    v.map(|v| count(v, name)).transpose()
}

/// A thread count: None (every core) or ≥ 1, refused otherwise (the same rule for every entry
/// point; the Python layer checks it too).
fn opt_threads(v: Option<i64>) -> PyResult<Option<usize>> {
    match v {
        Some(t) if t < 1 => Err(PyValueError::new_err(format!(
            "threads must be >= 1, got {t}"
        ))),
        Some(t) => Ok(Some(count(t, "threads")?)),
        None => Ok(None),
    }
}

/// The RSST options of `pts.rsst` as a mapping with every key present (built and
/// type-checked by `pts.scores.rsst_options`); range checks happen here and in the core.
#[derive(FromPyObject)]
struct RsstArgs {
    #[pyo3(item)]
    g: i64,
    #[pyo3(item)]
    l_rule: String,
    #[pyo3(item)]
    l_fixed: Option<i64>,
    #[pyo3(item)]
    l_max: Option<i64>,
    #[pyo3(item)]
    score: String,
    #[pyo3(item)]
    weights: String,
    #[pyo3(item)]
    noise_filter: String,
    #[pyo3(item)]
    e_mu: Option<f64>,
    #[pyo3(item)]
    e_sigma: Option<f64>,
    #[pyo3(item)]
    spread: String,
    #[pyo3(item)]
    normalize: String,
    #[pyo3(item)]
    method: String,
    #[pyo3(item)]
    fast_rank: Option<i64>,
}

impl RsstArgs {
    /// Validated core parameters for windows n_r × n_c.
    fn params(&self, n_r: i64, n_c: i64) -> PyResult<RsstParams> {
        let n_r = usize::try_from(n_r)
            .map_err(|_| PyValueError::new_err(format!("n_r must be >= 2, got {n_r}")))?;
        let n_c = usize::try_from(n_c)
            .map_err(|_| PyValueError::new_err(format!("n_c must be >= 1, got {n_c}")))?;
        let mut p = RsstParams::new(n_r, n_c);
        p.g = isize::try_from(self.g)
            .map_err(|_| PyValueError::new_err(format!("g is out of range: {}", self.g)))?;
        p.l_rule = LRule::parse(&self.l_rule, opt_count(self.l_fixed, "l_fixed")?)?;
        p.l_max = opt_count(self.l_max, "l_max")?;
        p.score = ScoreKind::parse(&self.score)?;
        p.weights = Weights::parse(&self.weights)?;
        p.noise_filter = NoiseFilter::parse(&self.noise_filter)?;
        let (dm, ds) = default_exponents(p.noise_filter);
        p.e_mu = self.e_mu.unwrap_or(dm);
        p.e_sigma = self.e_sigma.unwrap_or(ds);
        p.spread = Spread::parse(&self.spread)?;
        p.normalize = Normalize::parse(&self.normalize)?;
        p.method = Method::parse(&self.method, opt_count(self.fast_rank, "fast_rank")?)?;
        p.validate()?;
        Ok(p)
    }
}

/// RSST change score of a 1-D float64 series; `options` as built by `pts.scores.rsst_options`.
#[pyfunction]
#[pyo3(name = "rsst")]
fn py_rsst<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    n_r: i64,
    n_c: i64,
    options: RsstArgs,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = options.params(n_r, n_c)?;
    let x = x.as_array();
    let y = py.detach(|| match x.as_slice() {
        Some(s) => rsst::rsst(s, &p),
        None => rsst::rsst(&x.to_vec(), &p),
    })?;
    Ok(y.into_pyarray(py))
}

/// Transition indices (int64, ascending) of a change score; see `pts.find_transitions`.
#[pyfunction]
#[pyo3(signature = (y, *, w, threshold=0.1))]
fn find_transitions<'py>(
    py: Python<'py>,
    y: PyReadonlyArray1<'py, f64>,
    w: i64,
    threshold: f64,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let params = PeakParams {
        window: count(w, "w")?,
        threshold,
    };
    let y = y.as_array().to_vec();
    let t = py.detach(|| peaks::find_transitions(&y, &params))?;
    Ok(to_i64(t).into_pyarray(py))
}

/// One channel's spec, read from a Python mapping with every key present.
#[derive(FromPyObject)]
struct SpecArgs {
    #[pyo3(item)]
    n_r: i64,
    #[pyo3(item)]
    n_c: i64,
    #[pyo3(item)]
    rsst: RsstArgs,
    #[pyo3(item)]
    threshold: f64,
    #[pyo3(item)]
    peak_window: Option<i64>,
}

impl SpecArgs {
    fn to_spec(&self) -> PyResult<ChannelSpec> {
        let rsst = self.rsst.params(self.n_r, self.n_c)?;
        let window = match self.peak_window {
            Some(w) => count(w, "peak_window")?,
            None => rsst.n_r,
        };
        Ok(ChannelSpec {
            rsst,
            peaks: PeakParams {
                window,
                threshold: self.threshold,
            },
        })
    }
}

/// A channel spec checked and converted once from its mapping (`pts.SensorSpec` keeps one,
/// so a learning loop that encodes thousands of times with the same specs reads no mapping).
#[pyclass(name = "ChannelSpec", module = "pts._core", frozen)]
struct PyChannelSpec {
    spec: ChannelSpec,
}

#[pymethods]
impl PyChannelSpec {
    #[new]
    fn new(options: SpecArgs) -> PyResult<Self> {
        Ok(PyChannelSpec {
            spec: options.to_spec()?,
        })
    }
}

/// The core specs of `specs`: each a [`PyChannelSpec`] or a mapping as [`SpecArgs`] reads it.
fn specs_of(specs: &[Bound<'_, PyAny>]) -> PyResult<Vec<ChannelSpec>> {
    specs
        .iter()
        .enumerate()
        .map(|(i, s)| {
            if let Ok(compiled) = s.cast::<PyChannelSpec>() {
                return Ok(compiled.get().spec.clone());
            }
            let args: SpecArgs = s.extract()?; // a wrong type stays a TypeError
            args.to_spec()
                .map_err(|e| PyValueError::new_err(format!("spec {i}: {}", e_msg(&e))))
        })
        .collect()
}

fn e_msg(e: &PyErr) -> String {
    Python::attach(|py| e.value(py).to_string())
}

/// Columns of a samples × channels array as owned vectors (any strides).
fn columns(x: ArrayView2<'_, f64>) -> Vec<Vec<f64>> {
    x.columns().into_iter().map(|c| c.to_vec()).collect()
}

fn to_i64(v: Vec<usize>) -> Vec<i64> {
    v.into_iter().map(|t| t as i64).collect()
}

type EncodeOut<'py> = (
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<i64>>,
    Vec<Bound<'py, PyArray1<i64>>>,
    Bound<'py, PyArray2<f64>>,
);

/// Encodes a samples × channels recording: (codes, event_times, times per channel, scores N×C);
/// channels run on up to `threads` threads (None: every core).
#[pyfunction]
#[pyo3(name = "encode", signature = (x, specs, *, threads=1))]
fn py_encode<'py>(
    py: Python<'py>,
    x: PyReadonlyArray2<'py, f64>,
    specs: Vec<Bound<'py, PyAny>>,
    threads: Option<i64>,
) -> PyResult<EncodeOut<'py>> {
    let specs = specs_of(&specs)?;
    let threads = opt_threads(threads)?;
    let cols = columns(x.as_array());
    let n = x.as_array().nrows();
    let enc = py.detach(|| {
        let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        encode::encode_with_threads(&refs, &specs, threads)
    })?;
    Ok(encode_out(py, enc, n))
}

/// [`py_encode`]'s output for one solved recording.
fn encode_out<'py>(py: Python<'py>, enc: encode::Encoding, n: usize) -> EncodeOut<'py> {
    let c = enc.scores.len();
    let mut scores = Array2::<f64>::zeros((n, c));
    for (j, col) in enc.scores.iter().enumerate() {
        for (i, v) in col.iter().enumerate() {
            scores[(i, j)] = *v;
        }
    }
    let codes: Vec<i64> = enc.codes.iter().map(|&c| c as i64).collect();
    let times = enc
        .times
        .into_iter()
        .map(|t| to_i64(t).into_pyarray(py))
        .collect();
    (
        codes.into_pyarray(py),
        to_i64(enc.event_times).into_pyarray(py),
        times,
        scores.into_pyarray(py),
    )
}

/// [`py_encode`] of many recordings with the same specs, spread over up to `threads` threads
/// (None: every core) with the GIL released once for all of them (threads that each call
/// `encode` hand the GIL back and forth per recording). An error names the recording.
#[pyfunction]
#[pyo3(signature = (xs, specs, *, threads=1))]
fn encode_many<'py>(
    py: Python<'py>,
    xs: Vec<PyReadonlyArray2<'py, f64>>,
    specs: Vec<Bound<'py, PyAny>>,
    threads: Option<i64>,
) -> PyResult<Vec<EncodeOut<'py>>> {
    let specs = specs_of(&specs)?;
    let threads = opt_threads(threads)?;
    let recs: Vec<(Vec<Vec<f64>>, usize)> = xs
        .iter()
        .map(|x| (columns(x.as_array()), x.as_array().nrows()))
        .collect();
    let encoded = py.detach(|| {
        let refs: Vec<Vec<&[f64]>> = recs
            .iter()
            .map(|(cols, _)| cols.iter().map(|c| c.as_slice()).collect())
            .collect();
        encode::encode_many(&refs, &specs, threads)
    });
    encoded
        .into_iter()
        .zip(&recs)
        .enumerate()
        .map(|(i, (enc, (_, n)))| match enc {
            Ok(enc) => Ok(encode_out(py, enc, *n)),
            Err(Error::Interrupted) => Err(Error::Interrupted.into()),
            Err(e) => Err(PyValueError::new_err(format!("recording {i}: {e}"))),
        })
        .collect()
}

/// PTS codes of the prefixes `x[:end]` for each end, with one RSST scan per channel.
#[pyfunction]
#[pyo3(signature = (x, specs, ends, *, threads=1))]
fn encode_prefixes<'py>(
    py: Python<'py>,
    x: PyReadonlyArray2<'py, f64>,
    specs: Vec<Bound<'py, PyAny>>,
    ends: Vec<i64>,
    threads: Option<i64>,
) -> PyResult<Vec<Bound<'py, PyArray1<i64>>>> {
    let specs = specs_of(&specs)?;
    let threads = opt_threads(threads)?;
    let ends: Vec<usize> = ends
        .into_iter()
        .map(|e| count(e, "end"))
        .collect::<PyResult<_>>()?;
    let cols = columns(x.as_array());
    let out = py.detach(|| {
        let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        encode::encode_prefixes_with_threads(&refs, &specs, &ends, threads)
    })?;
    Ok(out
        .into_iter()
        .map(|c| {
            c.into_iter()
                .map(|v| v as i64)
                .collect::<Vec<_>>()
                .into_pyarray(py)
        })
        .collect())
}

/// Original symbol of each dense code, when symbols had to be remapped.
type Inverse = Option<Vec<i64>>;

/// Integer symbol sequences as dense `u32` codes. Symbols must be >= 0; when some exceed
/// `u32::MAX` all sequences are remapped jointly (LCS only compares symbols for equality) and
/// the inverse map is returned so a subsequence can be translated back.
fn symbol_sets(
    seqs: &[&PyReadonlyArray1<'_, i64>],
    names: &dyn Fn(usize) -> String,
) -> PyResult<(Vec<Vec<u32>>, Inverse)> {
    let mut needs_remap = false;
    for (i, s) in seqs.iter().enumerate() {
        for &v in s.as_array().iter() {
            if v < 0 {
                return Err(PyValueError::new_err(format!(
                    "{}: symbols must be >= 0, got {v}",
                    names(i)
                )));
            }
            needs_remap |= v > u32::MAX as i64;
        }
    }
    if !needs_remap {
        let out = seqs
            .iter()
            .map(|s| s.as_array().iter().map(|&v| v as u32).collect())
            .collect();
        return Ok((out, None));
    }
    let mut ids: std::collections::HashMap<i64, u32> = std::collections::HashMap::new();
    let mut inverse: Vec<i64> = Vec::new();
    let mut out = Vec::with_capacity(seqs.len());
    for s in seqs {
        let mut v = Vec::with_capacity(s.as_array().len());
        for &sym in s.as_array().iter() {
            let id = *ids.entry(sym).or_insert_with(|| {
                inverse.push(sym);
                (inverse.len() - 1) as u32
            });
            v.push(id);
        }
        out.push(v);
    }
    Ok((out, Some(inverse)))
}

fn symbol_pair(
    a: &PyReadonlyArray1<'_, i64>,
    b: &PyReadonlyArray1<'_, i64>,
    names: [&str; 2],
) -> PyResult<(Vec<u32>, Vec<u32>, Inverse)> {
    let (mut v, inv) = symbol_sets(&[a, b], &|i| names[i].to_string())?;
    let b = v.pop().unwrap_or_default();
    let a = v.pop().unwrap_or_default();
    Ok((a, b, inv))
}

/// One sequence followed by a list, remapped jointly; returns (first, rest).
fn symbol_head_and_list(
    a: &PyReadonlyArray1<'_, i64>,
    seqs: &[PyReadonlyArray1<'_, i64>],
    head: &str,
    list: &str,
) -> PyResult<(Vec<u32>, Vec<Vec<u32>>)> {
    let mut all: Vec<&PyReadonlyArray1<'_, i64>> = vec![a];
    all.extend(seqs.iter());
    let (mut v, _) = symbol_sets(&all, &|i| {
        if i == 0 {
            head.to_string()
        } else {
            format!("{list}[{}]", i - 1)
        }
    })?;
    let rest = v.split_off(1);
    Ok((v.pop().unwrap_or_default(), rest))
}

fn symbol_lists(seqs: &[PyReadonlyArray1<'_, i64>], what: &str) -> PyResult<Vec<Vec<u32>>> {
    let refs: Vec<&PyReadonlyArray1<'_, i64>> = seqs.iter().collect();
    Ok(symbol_sets(&refs, &|i| format!("{what}[{i}]"))?.0)
}

fn as_refs(v: &[Vec<u32>]) -> Vec<&[u32]> {
    v.iter().map(|s| s.as_slice()).collect()
}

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
const GIL_RELEASE_CELLS: u128 = 1 << 16;

/// `f()`, with the GIL released when an `na × nb` table is long enough to be worth it.
fn detach_if_long<T: Send>(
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

/// `lcs_len_any`'s docstring with its text signature, as the fast-call entry shows it.
const LCS_LEN_ANY_DOC: &std::ffi::CStr = c"lcs_len_any(a, b)
--

|LCS(a, b)|, bit-parallel (O(\u{2308}|a|/64\u{2309}\u{b7}|b|)).

a, b: str (one symbol per character), int array-likes (symbols >= 0) or pts.Encoding.
Two strs take a direct path (no array round trip); anything else is validated by
pts._validate.as_symbols.";

/// |LCS(a, b)|, bit-parallel (O(⌈|a|/64⌉·|b|)).
///
/// a, b: str (one symbol per character), int array-likes (symbols >= 0) or pts.Encoding.
/// Two strs take a direct path (no array round trip); anything else is validated by
/// pts._validate.as_symbols.
#[pyfunction]
fn lcs_len_any(py: Python<'_>, a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<usize> {
    if let (Ok(sa), Ok(sb)) = (a.cast::<PyString>(), b.cast::<PyString>()) {
        let (sa, sb) = (sa.to_str()?, sb.to_str()?);
        return Ok(detach_if_long(py, sa.len(), sb.len(), || {
            lcs::lcs_len_str(sa, sb)
        }));
    }
    let as_symbols = py.import("pts._validate")?.getattr("as_symbols")?;
    let aa: PyReadonlyArray1<'_, i64> = as_symbols.call1((a, "a"))?.extract()?;
    let bb: PyReadonlyArray1<'_, i64> = as_symbols.call1((b, "b"))?.extract()?;
    let (a, b, _) = symbol_pair(&aa, &bb, ["a", "b"])?;
    Ok(detach_if_long(py, a.len(), b.len(), || {
        lcs::lcs_len(&a, &b)
    }))
}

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

/// Streaming RSST over Rust state; see `pts.RsstStream`.
#[pyclass(name = "RsstStream", module = "pts._core")]
struct PyRsstStream {
    inner: rsst::RsstStream,
}

#[pymethods]
impl PyRsstStream {
    #[new]
    fn new(n_r: i64, n_c: i64, options: RsstArgs) -> PyResult<Self> {
        Ok(PyRsstStream {
            inner: rsst::RsstStream::new(options.params(n_r, n_c)?)?,
        })
    }

    /// Appends samples (1-D float64); returns the scores that became final.
    fn push<'py>(
        &mut self,
        py: Python<'py>,
        samples: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = samples.as_array().to_vec();
        let inner = &mut self.inner;
        Ok(py.detach(|| inner.push(&v))?.into_pyarray(py))
    }

    /// Ends the stream; returns the remaining scores.
    fn finish<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.inner.finish()?.into_pyarray(py))
    }

    /// Look-ahead (samples) of an emitted score.
    #[getter]
    fn latency(&self) -> usize {
        self.inner.latency()
    }

    /// Look-ahead of the RSST window alone, g + n_r + n_c − 2.
    #[getter]
    fn rsst_latency(&self) -> usize {
        self.inner.rsst_latency()
    }

    /// Samples pushed so far.
    fn __len__(&self) -> usize {
        self.inner.len()
    }
}

/// The online PTS encoder over Rust state; see `pts.PtsStream`.
#[pyclass(name = "PtsStream", module = "pts._core")]
struct PyPtsStream {
    inner: pts_stream::PtsStream,
}

#[pymethods]
impl PyPtsStream {
    #[new]
    fn new(specs: Vec<Bound<'_, PyAny>>) -> PyResult<Self> {
        let specs = specs_of(&specs)?;
        Ok(PyPtsStream {
            inner: pts_stream::PtsStream::new(&specs)?,
        })
    }

    /// Pushes frames (samples × channels float64); returns (codes, times) newly released.
    fn push<'py>(
        &mut self,
        py: Python<'py>,
        frames: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<CodesTimes<'py>> {
        let a = frames.as_array();
        if a.ncols() != self.inner.n_channels() {
            return Err(PyValueError::new_err(format!(
                "frames have {} channels, the encoder has {}",
                a.ncols(),
                self.inner.n_channels()
            )));
        }
        let flat: Vec<f64> = a.iter().copied().collect(); // row-major whatever the strides
        let inner = &mut self.inner;
        let (c, t) = py.detach(|| inner.push(&flat))?;
        Ok(codes_times(py, c, t))
    }

    /// Ends the stream; returns the remaining (codes, times).
    fn finish<'py>(&mut self, py: Python<'py>) -> PyResult<CodesTimes<'py>> {
        let (c, t) = self.inner.finish()?;
        Ok(codes_times(py, c, t))
    }

    /// Number of channels.
    #[getter]
    fn n_channels(&self) -> usize {
        self.inner.n_channels()
    }
}

/// (codes, times) int64 arrays.
type CodesTimes<'py> = (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>);

fn codes_times(py: Python<'_>, c: Vec<u32>, t: Vec<usize>) -> CodesTimes<'_> {
    (
        c.into_iter()
            .map(i64::from)
            .collect::<Vec<_>>()
            .into_pyarray(py),
        to_i64(t).into_pyarray(py),
    )
}

/// The native core of pts (Rust). Use the `pts` package, which validates and documents it.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::interrupt::set_hook(python_interrupted);
    m.add_function(wrap_pyfunction!(py_rsst, m)?)?;
    m.add_function(wrap_pyfunction!(find_transitions, m)?)?;
    m.add_class::<PyChannelSpec>()?;
    m.add_function(wrap_pyfunction!(py_encode, m)?)?;
    m.add_function(wrap_pyfunction!(encode_many, m)?)?;
    m.add_function(wrap_pyfunction!(encode_prefixes, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_len, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_len_str, m)?)?;
    // lcs_len_any: the raw fast-call entry in front of the PyO3 function, same name and
    // signature. The method table must outlive the function: one leaked per module init.
    let full = wrap_pyfunction!(lcs_len_any, m)?;
    // A second init (not done by CPython for this module) would keep the first function.
    let _ = LCS_LEN_ANY_FULL.set(full.into_any().unbind());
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
    m.add("lcs_len_any", fast)?;
    m.add_function(wrap_pyfunction!(py_lcs, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_many, m)?)?;
    m.add_function(wrap_pyfunction!(lcs_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(similarity_pts, m)?)?;
    m.add_function(wrap_pyfunction!(select_reference, m)?)?;
    m.add_function(wrap_pyfunction!(mlcs, m)?)?;
    m.add_function(wrap_pyfunction!(py_dtw, m)?)?;
    m.add_function(wrap_pyfunction!(euclidean_sum, m)?)?;
    m.add_function(wrap_pyfunction!(dtw_sum, m)?)?;
    m.add_class::<PyRsstStream>()?;
    m.add_class::<PyPtsStream>()?;
    crate::python_detect::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
