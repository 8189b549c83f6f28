//! `nepso.Optimizer`: one run of one method, ask/tell, over
//! `nepso::optim::session::Session`.

use crate::convert;
use nepso::optim::config::{TABLE5_GENERATIONS, TABLE5_SWARM};
use nepso::optim::session::{Session, SessionError};
use nepso::optim::{Algorithm, Bounds, Direction, InterpretationSpec, MethodConfig, Profile};
use nepso::seed::SearchRng;
use numpy::ndarray::ArrayView2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, ToPyArray};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyTuple};
use rand::SeedableRng;

fn session_err(e: SessionError) -> PyErr {
    match e {
        SessionError::Config(_) | SessionError::WrongCount { .. } | SessionError::Decode(_) => {
            PyValueError::new_err(e.to_string())
        }
        SessionError::AskPending { .. } | SessionError::TellWithoutAsk | SessionError::Done => {
            PyRuntimeError::new_err(e.to_string())
        }
    }
}

/// One run of one optimiser, driven by ask/tell (or `run`).
///
/// `method` is a scenario `algorithm` name: canonical, variant1, variant2,
/// variant3, nepso, cmaes or random. `bounds` is a list of (low, high),
/// one per dimension. Everything else has the paper's default: `swarm` 30
/// and `generations` 50 (Table 5), and the parameters the algorithm needs
/// (c1 = c2 = 1.7, K = 10, M = 300, variant 1's alpha the profile's: 0.66
/// under paper-fit, 1.66 under literal); a parameter the algorithm does not
/// use is an error. `profile` is "paper-fit" (the default: the reading
/// that reproduces the paper's tables best) or "literal" (the paper as
/// printed); `interpretation` holds fields of a scenario's
/// `[interpretation]` table, which override the profile's. `seed` (default
/// 0) seeds the random stream (ChaCha8, `seed_from_u64`);
/// `nepso.run_seed(s, name, r)` gives the seed that `nepso run` uses for
/// run r of method `name`, and `init_seed=nepso.init_seed(s, r, swarm,
/// bounds)` draws the initial swarm as a scenario with paired seeding
/// does. The optimiser minimises unless `maximize=True`. Sizes above the
/// library's limits (docs/running.md) raise ValueError.
#[pyclass(module = "nepso", name = "Optimizer")]
pub struct Optimizer {
    inner: Session,
}

/// The flat rows of an ask as a new (n, d) array: one copy, straight from
/// the session's buffer into numpy's.
fn rows_to_array<'py>(py: Python<'py>, flat: &[f64], d: usize) -> Bound<'py, PyArray2<f64>> {
    ArrayView2::from_shape((flat.len() / d, d), flat)
        .expect("every position has the box's dimension")
        .to_pyarray(py)
}

#[pymethods]
impl Optimizer {
    #[new]
    #[pyo3(signature = (method, bounds, *, swarm=None, generations=None, seed=None, profile=None, c1=None, c2=None, alpha=None, k=None, m=None, sigma0=None, interpretation=None, maximize=false, name=None, init_seed=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        method: &str,
        bounds: Vec<(f64, f64)>,
        swarm: Option<&Bound<'_, PyAny>>,
        generations: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        profile: Option<&str>,
        c1: Option<f64>,
        c2: Option<f64>,
        alpha: Option<f64>,
        k: Option<&Bound<'_, PyAny>>,
        m: Option<&Bound<'_, PyAny>>,
        sigma0: Option<f64>,
        interpretation: Option<&Bound<'_, PyAny>>,
        maximize: bool,
        name: Option<String>,
        init_seed: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let algorithm: Algorithm =
            convert::from_json("method", &serde_json::Value::from(method).to_string())?;
        let mut spec: InterpretationSpec = match interpretation {
            Some(d) if !d.is_none() => convert::from_python(py, "interpretation", d)?,
            _ => InterpretationSpec::default(),
        };
        if let Some(p) = profile {
            let p: Profile = p.parse().map_err(PyValueError::new_err)?;
            spec.set_profile(p).map_err(PyValueError::new_err)?;
        }
        let (profile, options) = spec.resolve(Profile::default());
        let (lower, upper): (Vec<f64>, Vec<f64>) = bounds.into_iter().unzip();
        let bounds =
            Bounds::new(lower, upper).map_err(|e| PyValueError::new_err(format!("bounds: {e}")))?;
        let mut config = MethodConfig::new(
            name.as_deref().unwrap_or(method),
            algorithm,
            convert::size("swarm", swarm)?.unwrap_or(TABLE5_SWARM),
            convert::size("generations", generations)?.unwrap_or(TABLE5_GENERATIONS),
        );
        config.c1 = c1;
        config.c2 = c2;
        config.alpha = alpha;
        config.k = convert::size("k", k)?;
        config.m = convert::size("m", m)?;
        config.sigma0 = sigma0;
        let config = config.with_defaults(profile);
        let direction = if maximize {
            Direction::Maximize
        } else {
            Direction::Minimize
        };
        let rng = SearchRng::seed_from_u64(convert::seed("seed", seed)?.unwrap_or(0));
        let init = convert::seed("init_seed", init_seed)?.map(SearchRng::seed_from_u64);
        let inner = py
            .allow_threads(|| match init {
                Some(init) => {
                    Session::with_initial_stream(config, options, bounds, direction, init, rng)
                }
                None => Session::new(config, options, bounds, direction, rng),
            })
            .map_err(session_err)?;
        Ok(Optimizer { inner })
    }

    /// The positions to evaluate next, one per row: an array of shape
    /// (n, d). n is whatever the method asks for (the swarm size for the
    /// synchronous swarm methods).
    fn ask<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = self.inner.bounds().dim();
        let inner = &mut self.inner;
        // The step runs without the GIL; the rows are copied once, into
        // the new array.
        let flat = py
            .allow_threads(move || inner.ask_flat())
            .map_err(session_err)?;
        Ok(rows_to_array(py, flat, d))
    }

    /// Feed back one value per row of the last `ask`, in order. A value
    /// that is not finite counts as the worst possible.
    fn tell(&mut self, values: &Bound<'_, PyAny>) -> PyResult<()> {
        // A contiguous float64 array (what a vectorised function returns) is
        // read in place. A tell is short (the bests, the repository), so the
        // GIL is kept: releasing it would cost about as much, and the array
        // cannot change under us while we hold it.
        if let Ok(a) = values.extract::<PyReadonlyArray1<f64>>() {
            if let Ok(v) = a.as_slice() {
                return self.inner.tell(v).map_err(session_err);
            }
        }
        let v = convert::values(values)?;
        self.inner.tell(&v).map_err(session_err)
    }

    /// Run to the end of the budget with `f`, and return (best_x, best_f).
    /// With `vectorized=True` (the default), `f` gets the (n, d) array of an
    /// ask and returns n values; otherwise it gets one 1-D row at a time and
    /// returns a float. A function of `nepso.functions` is evaluated
    /// without leaving Rust (the GIL is released for the whole run).
    #[pyo3(signature = (f, vectorized=true))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        f: &Bound<'py, PyAny>,
        vectorized: bool,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64)> {
        if self.inner.pending().is_some() {
            return Err(PyRuntimeError::new_err(
                "run called with a pending ask: tell its values first",
            ));
        }
        if let Ok(tf) = f.downcast::<crate::functions::PyTestFunction>() {
            let func = crate::functions::build(&tf.get().name, self.inner.bounds().dim())?;
            let inner = &mut self.inner;
            let d = inner.bounds().dim();
            py.allow_threads(|| {
                // Reused for every generation: no allocation per step.
                let mut v = Vec::new();
                while !inner.is_done() {
                    let xs = inner.ask_flat()?;
                    v.clear();
                    v.extend(xs.chunks_exact(d).map(|x| func.value(x)));
                    inner.tell(&v)?;
                }
                Ok(())
            })
            .map_err(session_err)?;
        }
        while !self.inner.is_done() {
            let x = self.ask(py)?;
            let values: Vec<f64> = if vectorized {
                convert::values(&f.call1((x,))?)?
            } else {
                let mut out = Vec::with_capacity(x.len()?);
                for row in x.try_iter()? {
                    out.push(f.call1((row?,))?.extract::<f64>()?);
                }
                out
            };
            self.inner.tell(&values).map_err(session_err)?;
        }
        let best_x = self
            .best_x(py)?
            .ok_or_else(|| PyRuntimeError::new_err("the run ended without an evaluation"))?;
        let best_f = self.best_f().unwrap_or(f64::NAN);
        Ok((best_x, best_f))
    }

    /// Whether the generation budget is used up.
    #[getter]
    fn done(&self) -> bool {
        self.inner.is_done()
    }

    /// The best position so far (None before the first tell).
    #[getter]
    fn best_x<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        Ok(self
            .inner
            .best_position()
            .map(|x| PyArray1::from_slice(py, x)))
    }

    /// The best value so far (None before the first tell).
    #[getter]
    fn best_f(&self) -> Option<f64> {
        self.inner.best_value()
    }

    /// Generations completed (ask + tell pairs).
    #[getter]
    fn generation(&self) -> usize {
        self.inner.generation()
    }

    /// Values told so far.
    #[getter]
    fn evaluations(&self) -> usize {
        self.inner.evaluations()
    }

    /// Rows of the pending ask, or None.
    #[getter]
    fn pending(&self) -> Option<usize> {
        self.inner.pending()
    }

    /// The number of dimensions.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.bounds().dim()
    }

    /// The method's label (the `name` argument, default the method).
    #[getter]
    fn name(&self) -> String {
        self.inner.method().name.clone()
    }

    /// The profile whose options are in force ("paper-fit" or "literal"),
    /// or None when interpretation fields override it.
    #[getter]
    fn profile(&self) -> Option<&'static str> {
        Profile::identify(self.inner.options()).map(Profile::name)
    }

    /// The interpretation options in force, as a scenario's
    /// `[interpretation]` table spells them (every field).
    #[getter]
    fn interpretation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_python(py, &InterpretationSpec::from(self.inner.options()))
    }

    /// The method as a scenario's `[[methods]]` table spells it, with the
    /// defaults filled in (name, algorithm, swarm, generations and the
    /// algorithm's parameters).
    #[getter]
    fn method_config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_python(py, self.inner.method())
    }

    /// The whole run (method, options, box, solver state, random stream,
    /// pending ask) as bytes; `__setstate__` continues it exactly.
    fn __getstate__<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.inner.to_bytes())
    }

    /// Replace this run by one saved with `__getstate__`.
    fn __setstate__(&mut self, state: &[u8]) -> PyResult<()> {
        self.inner = Session::from_bytes(state).map_err(session_err)?;
        Ok(())
    }

    /// Pickle as `nepso._nepso._restore(bytes)`: `Optimizer.__new__` needs
    /// arguments, so the default protocol could not rebuild it.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let restore = py.import("nepso._nepso")?.getattr("_restore")?;
        let state = slf.borrow().__getstate__(py);
        PyTuple::new(
            py,
            [restore.into_any(), PyTuple::new(py, [state])?.into_any()],
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "Optimizer({:?}, dim={}, generation={}, evaluations={}, best_f={})",
            self.inner.method().name,
            self.inner.bounds().dim(),
            self.inner.generation(),
            self.inner.evaluations(),
            self.inner
                .best_value()
                .map_or("None".to_string(), |v| format!("{v:?}"))
        )
    }
}

/// Rebuild an `Optimizer` from `Optimizer.__getstate__()` bytes (pickle).
#[pyfunction]
fn _restore(state: &[u8]) -> PyResult<Optimizer> {
    Ok(Optimizer {
        inner: Session::from_bytes(state).map_err(session_err)?,
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Optimizer>()?;
    m.add_function(wrap_pyfunction!(_restore, m)?)?;
    Ok(())
}
