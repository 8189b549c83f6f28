//! Conversions between Python values and the library's serde types.

use nepso::optim::Algorithm;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use serde::de::DeserializeOwned;

/// The scenario spelling of every algorithm (`canonical`, ..., `random`).
pub fn algorithm_names() -> Vec<String> {
    Algorithm::ALL
        .iter()
        .map(|a| {
            serde_json::to_value(a)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default()
        })
        .collect()
}

/// A Python value (a dict of plain values, a string) deserialised into a
/// library type through JSON, so that serde gives the same messages as for
/// a scenario file (unknown field, unknown variant, wrong type).
pub fn from_python<T: DeserializeOwned>(
    py: Python<'_>,
    what: &str,
    obj: &Bound<'_, PyAny>,
) -> PyResult<T> {
    let text: String = py
        .import("json")?
        .call_method1("dumps", (obj,))?
        .extract()?;
    from_json(what, &text)
}

/// A library value as plain Python values (dicts, lists, numbers,
/// strings), through JSON as [`from_python`] reads them.
pub fn to_python<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// An optional non-negative integer argument (a size: swarm, generations,
/// K, M). A Python int that does not fit 64 bits (a negative one, or one
/// of more than 64 bits) is a ValueError naming the argument, as a size
/// above the library's limits is, rather than pyo3's OverflowError; the
/// limits themselves are the library's (`nepso::optim::limits`).
pub fn size(name: &str, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    unsigned::<usize>(name, obj)
}

/// An optional seed (any integer from 0 to 2^64 - 1), with the same
/// conversion errors as [`size`].
pub fn seed(name: &str, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u64>> {
    unsigned::<u64>(name, obj)
}

fn unsigned<'py, T: FromPyObject<'py>>(
    name: &str,
    obj: Option<&Bound<'py, PyAny>>,
) -> PyResult<Option<T>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    match obj.extract::<T>() {
        Ok(v) => Ok(Some(v)),
        Err(e) if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) => {
            Err(PyValueError::new_err(format!(
                "{name}: got {obj}; allowed: an integer from 0 to 2^64 - 1"
            )))
        }
        Err(e) => Err(e),
    }
}

/// [`from_python`] from JSON text.
pub fn from_json<T: DeserializeOwned>(what: &str, text: &str) -> PyResult<T> {
    serde_json::from_str(text).map_err(|e| {
        // serde_json appends " at line 1 column N" (of our own JSON text,
        // which means nothing to the caller): keep only the message.
        let msg = e.to_string();
        let msg = match msg.rfind(" at line ") {
            Some(i) => msg[..i].to_string(),
            None => msg,
        };
        PyValueError::new_err(format!("{what}: {msg}"))
    })
}

/// Rows of a 2-D float array, or one row of a 1-D array, as vectors.
/// Returns the rows, their length and whether the input was 1-D.
pub fn rows(obj: &Bound<'_, PyAny>) -> PyResult<(Vec<Vec<f64>>, usize, bool)> {
    use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
    let py = obj.py();
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (obj, "float64"))?;
    let ndim: usize = arr.getattr("ndim")?.extract()?;
    match ndim {
        1 => {
            let a: PyReadonlyArray1<f64> = arr.extract()?;
            let v = a.as_array().to_vec();
            let d = v.len();
            Ok((vec![v], d, true))
        }
        2 => {
            let a: PyReadonlyArray2<f64> = arr.extract()?;
            let d = a.shape()[1];
            let v = a.as_array();
            Ok((v.rows().into_iter().map(|r| r.to_vec()).collect(), d, false))
        }
        n => Err(PyValueError::new_err(format!(
            "expected a 1-D point or a 2-D array of points (one per row), got {n} dimensions"
        ))),
    }
}

/// A 1-D float sequence (list, tuple, array) as a vector.
pub fn values(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    use numpy::PyReadonlyArray1;
    if let Ok(a) = obj.extract::<PyReadonlyArray1<f64>>() {
        return Ok(a.as_array().to_vec());
    }
    let py = obj.py();
    let arr = py
        .import("numpy")?
        .call_method1("asarray", (obj, "float64"))?;
    let ndim: usize = arr.getattr("ndim")?.extract()?;
    if ndim != 1 {
        return Err(PyValueError::new_err(format!(
            "expected a 1-D sequence of values, got an array with {ndim} dimensions"
        )));
    }
    let a: PyReadonlyArray1<f64> = arr.extract()?;
    Ok(a.as_array().to_vec())
}
