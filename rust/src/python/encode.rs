//! Bindings of PTS encoding ([`crate::encode`], [`crate::pts_stream`]): channel specs,
//! offline encoding of one or many recordings, prefixes and the online encoder.

use numpy::ndarray::{Array2, ArrayView2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::rsst::RsstArgs;
use super::{count, opt_threads, to_i64};
use crate::encode::{self, ChannelSpec};
use crate::error::Error;
use crate::peaks::PeakParams;
use crate::pts_stream;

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
pub(super) fn columns(x: ArrayView2<'_, f64>) -> Vec<Vec<f64>> {
    x.columns().into_iter().map(|c| c.to_vec()).collect()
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

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyChannelSpec>()?;
    m.add_function(wrap_pyfunction!(py_encode, m)?)?;
    m.add_function(wrap_pyfunction!(encode_many, m)?)?;
    m.add_function(wrap_pyfunction!(encode_prefixes, m)?)?;
    m.add_class::<PyPtsStream>()?;
    Ok(())
}
