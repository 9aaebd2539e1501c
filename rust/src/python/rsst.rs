//! Bindings of RSST ([`crate::rsst`]) and peak picking ([`crate::peaks`]): the options
//! mapping, the offline score, transitions and the streaming score.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::{count, opt_count, to_i64};
use crate::peaks::{self, PeakParams};
use crate::rsst::{
    self, default_exponents, LRule, Method, NoiseFilter, Normalize, RsstParams, ScoreKind, Spread,
    Weights,
};

/// The RSST options of `pts.rsst` as a mapping with every key present (built and
/// type-checked by `pts.scores.rsst_options`); range checks happen here and in the core.
#[derive(FromPyObject)]
pub(super) struct RsstArgs {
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
    pub(super) fn params(&self, n_r: i64, n_c: i64) -> PyResult<RsstParams> {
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

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(py_rsst, m)?)?;
    m.add_function(wrap_pyfunction!(find_transitions, m)?)?;
    m.add_class::<PyRsstStream>()?;
    Ok(())
}
