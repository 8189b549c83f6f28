//! The test functions of `nepso::functions`, callable on the rows of a
//! 2-D array (or on one 1-D point).

use crate::convert;
use nepso::functions::TestFunction;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A test function of the scenarios (`[problem] function = ...`), by its
/// scenario name. Call it on an (n, d) array to get n values, or on a 1-D
/// point to get one float. The formula is the library's; the dimension is
/// the array's (some functions allow only one, e.g. rosenbrock-paper 2).
#[pyclass(module = "nepso.functions", name = "TestFunction", frozen)]
pub struct PyTestFunction {
    pub(crate) name: String,
}

pub(crate) fn build(name: &str, dim: usize) -> PyResult<TestFunction> {
    TestFunction::new(name, dim).map_err(|e| PyValueError::new_err(e.to_string()))
}

#[pymethods]
impl PyTestFunction {
    #[new]
    fn new(name: &str) -> PyResult<Self> {
        nepso::functions::default_dim(name).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyTestFunction {
            name: name.to_string(),
        })
    }

    /// The values at the rows of `x` (an array of n values), or at the 1-D
    /// point `x` (a float).
    fn __call__(&self, py: Python<'_>, x: &Bound<'_, PyAny>) -> PyResult<PyObject> {
        // The common case, an (n, d) float64 array as `Optimizer.ask`
        // returns it: read the rows in place (no conversion, no copy).
        if let Ok(a) = x.downcast::<PyArray2<f64>>() {
            let ro = a.readonly();
            let v = ro.as_array();
            let f = build(&self.name, v.ncols())?;
            if let Some(flat) = v.as_slice() {
                let out: Vec<f64> = flat.chunks_exact(v.ncols()).map(|r| f.value(r)).collect();
                return Ok(PyArray1::from_vec(py, out).into_any().unbind());
            }
        }
        let (rows, d, one) = convert::rows(x)?;
        let f = build(&self.name, d)?;
        let out: Vec<f64> = py.allow_threads(|| rows.iter().map(|r| f.value(r)).collect());
        if one {
            Ok(out[0].into_pyobject(py)?.into_any().unbind())
        } else {
            Ok(PyArray1::from_vec(py, out).into_any().unbind())
        }
    }

    /// The scenario name (with `-`).
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The paper's (default) dimension.
    #[getter]
    fn default_dim(&self) -> PyResult<usize> {
        nepso::functions::default_dim(&self.name).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The scenario box in `dim` dimensions (default: the default
    /// dimension) as a list of (low, high).
    #[pyo3(signature = (dim=None))]
    fn bounds(&self, dim: Option<usize>) -> PyResult<Vec<(f64, f64)>> {
        let dim = match dim {
            Some(d) => d,
            None => self.default_dim()?,
        };
        use nepso::optim::Problem;
        let f = build(&self.name, dim)?;
        let b = f.bounds();
        Ok(b.lower()
            .iter()
            .copied()
            .zip(b.upper().iter().copied())
            .collect())
    }

    fn __repr__(&self) -> String {
        format!("nepso.functions.{}", self.name.replace('-', "_"))
    }
}

/// The scenario names of every test function.
#[pyfunction]
fn function_names() -> Vec<&'static str> {
    nepso::functions::names()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTestFunction>()?;
    m.add_function(wrap_pyfunction!(function_names, m)?)?;
    Ok(())
}
