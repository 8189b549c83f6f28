//! One episode of the CPG biped (`nepso evaluate`), or many in parallel
//! (as `nepso run` evaluates a generation), with the GIL released.

use crate::{convert, EvaluationCrashed};
use nepso::biped::{BipedConfig, BipedProblem, Outcome, Trajectory};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::{Deserialize, Serialize};

/// The tags `BipedProblem::outcome` gives when the sandbox, not the episode,
/// failed: the child died, panicked, could not be read or started.
const CRASH_TAGS: [&str; 4] = [
    "failed:crashed",
    "failed:panicked",
    "failed:protocol",
    "failed:spawn",
];

/// The problem from a `[biped]`-shaped dict (None: the defaults).
fn problem(py: Python<'_>, config: Option<&Bound<'_, PyAny>>) -> PyResult<BipedProblem> {
    let cfg: BipedConfig = match config {
        Some(c) if !c.is_none() => convert::from_python(py, "biped config", c)?,
        _ => BipedConfig::default(),
    };
    BipedProblem::new(cfg).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// A params dict as the parameter vector, checked as `nepso evaluate` does.
fn vector(
    problem: &BipedProblem,
    params: &Bound<'_, PyAny>,
    unchecked: bool,
) -> PyResult<Vec<f64>> {
    let dict = params
        .downcast::<PyDict>()
        .map_err(|_| PyValueError::new_err("params must be a dict of name -> value"))?;
    let mut named = Vec::with_capacity(dict.len());
    for (k, v) in dict.iter() {
        let name: String = k.extract()?;
        let value: f64 = v
            .extract()
            .map_err(|_| PyValueError::new_err(format!("parameter `{name}` is not a number")))?;
        named.push((name, value));
    }
    let x = problem
        .space()
        .vector_from_named(&named)
        .map_err(PyValueError::new_err)?;
    if let Err(msg) = problem.space().check(&x) {
        if !unchecked {
            return Err(PyValueError::new_err(format!(
                "{msg}; pass unchecked=True to evaluate it anyway"
            )));
        }
    }
    Ok(x)
}

/// The recorded trajectory in a form the sandbox can send back.
#[derive(Serialize, Deserialize, Default)]
struct Columns {
    time: Vec<f64>,
    torso: Vec<[f64; 3]>,
    left_foot: Vec<[f64; 3]>,
    right_foot: Vec<[f64; 3]>,
    anchors: Vec<[[f64; 3]; 6]>,
    angles: Vec<[f64; 10]>,
    targets: Vec<[f64; 10]>,
    contacts: Vec<usize>,
}

impl From<&Trajectory> for Columns {
    fn from(t: &Trajectory) -> Self {
        let mut c = Columns::default();
        for r in &t.rows {
            c.time.push(r.time);
            c.torso.push(r.torso);
            c.left_foot.push(r.left_foot);
            c.right_foot.push(r.right_foot);
            c.anchors.push(r.anchors);
            c.angles.push(r.angles);
            c.targets.push(r.targets);
            c.contacts.push(r.contacts);
        }
        c
    }
}

fn crashed(o: &Outcome) -> bool {
    CRASH_TAGS.contains(&o.tag.as_str())
}

fn crash_error(o: &Outcome, which: Option<usize>) -> PyErr {
    let at = which.map_or(String::new(), |i| format!("params[{i}]: "));
    EvaluationCrashed::new_err(format!(
        "{at}{} ({})",
        o.error.as_deref().unwrap_or("the evaluation failed"),
        o.tag
    ))
}

/// Episode with a trajectory: sandboxed as `outcome` is when `isolate` is on.
fn with_trajectory(problem: &BipedProblem, x: &[f64]) -> Result<(Outcome, Columns), String> {
    let go = || {
        let mut t = Trajectory::default();
        let o = problem.outcome_in_process(x, Some(&mut t));
        (o, Columns::from(&t))
    };
    if problem.config().isolate {
        nepso::sandbox::isolated(go).map_err(|e| e.to_string())
    } else {
        Ok(go())
    }
}

fn points3<const K: usize>(v: &[[f64; K]]) -> Array2<f64> {
    Array2::from_shape_vec((v.len(), K), v.iter().flatten().copied().collect())
        .expect("rows of K values")
}

fn outcome_dict<'py>(
    py: Python<'py>,
    o: &Outcome,
    traj: Option<Columns>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("fitness", o.value)?;
    d.set_item("branch", &o.tag)?;
    let m = o.measurements.as_ref();
    d.set_item("torso_x", m.map(|m| m.torso_x))?;
    d.set_item("left_foot_x", m.map(|m| m.left_foot_x))?;
    d.set_item("right_foot_x", m.map(|m| m.right_foot_x))?;
    d.set_item("torso_z", m.map(|m| m.torso_z))?;
    d.set_item("s_max", m.map(|m| m.s_max))?;
    d.set_item("t_f", m.map(|m| m.t_f))?;
    d.set_item("stayed_up", m.map(|m| m.stayed_up))?;
    d.set_item("error", o.error.as_deref())?;
    if let Some(c) = traj {
        let t = PyDict::new(py);
        let n = c.time.len();
        t.set_item("time", Array1::from(c.time).into_pyarray(py))?;
        t.set_item("torso", points3(&c.torso).into_pyarray(py))?;
        t.set_item("left_foot", points3(&c.left_foot).into_pyarray(py))?;
        t.set_item("right_foot", points3(&c.right_foot).into_pyarray(py))?;
        let anchors: Vec<f64> = c.anchors.iter().flatten().flatten().copied().collect();
        t.set_item(
            "anchors",
            Array3::from_shape_vec((n, 6, 3), anchors)
                .expect("six anchors of three coordinates")
                .into_pyarray(py),
        )?;
        t.set_item("angles", points3(&c.angles).into_pyarray(py))?;
        t.set_item("targets", points3(&c.targets).into_pyarray(py))?;
        t.set_item(
            "contacts",
            Array1::from(c.contacts.iter().map(|&v| v as u64).collect::<Vec<_>>()).into_pyarray(py),
        )?;
        d.set_item("trajectory", t)?;
    }
    Ok(d)
}

/// Evaluate one CPG parameter vector on the biped: one episode, scored by
/// the two-stage fitness (eqs. 27-28), as `nepso evaluate` does.
///
/// `params` maps every parameter name to its value (the `[params]` table of
/// a parameter file); `config` has the shape of its `[biped]` table (None:
/// the defaults). Values outside their ranges are refused unless
/// `unchecked=True`. With `isolate` on (the default) the episode runs in a
/// forked child, so an ODE abort raises `EvaluationCrashed` instead of
/// ending Python. An episode that diverges is not a crash: it gets the
/// failure fitness and a `failed:<reason>` branch.
#[pyfunction]
#[pyo3(signature = (params, config=None, trajectory=false, unchecked=false))]
fn evaluate<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyAny>,
    config: Option<&Bound<'py, PyAny>>,
    trajectory: bool,
    unchecked: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let problem = problem(py, config)?;
    let x = vector(&problem, params, unchecked)?;
    if trajectory {
        let (o, c) = py
            .allow_threads(|| with_trajectory(&problem, &x))
            .map_err(EvaluationCrashed::new_err)?;
        outcome_dict(py, &o, Some(c))
    } else {
        let o = py.allow_threads(|| problem.outcome(&x));
        if crashed(&o) {
            return Err(crash_error(&o, None));
        }
        outcome_dict(py, &o, None)
    }
}

/// Evaluate many parameter dicts in parallel (rayon's pool, as `nepso run`
/// evaluates a generation) and return their results in input order.
/// `on_crash="raise"` raises `EvaluationCrashed` for the first crashed
/// evaluation; `"worst"` returns it as a result with the failure fitness
/// and its `failed:<reason>` branch, as a search does.
#[pyfunction]
#[pyo3(signature = (params, config=None, unchecked=false, on_crash="raise"))]
fn evaluate_many<'py>(
    py: Python<'py>,
    params: Vec<Bound<'py, PyAny>>,
    config: Option<&Bound<'py, PyAny>>,
    unchecked: bool,
    on_crash: &str,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let raise = match on_crash {
        "raise" => true,
        "worst" => false,
        other => {
            return Err(PyValueError::new_err(format!(
                "on_crash: got {other:?}; allowed: \"raise\", \"worst\""
            )))
        }
    };
    let problem = problem(py, config)?;
    let xs = params
        .iter()
        .enumerate()
        .map(|(i, p)| {
            vector(&problem, p, unchecked)
                .map_err(|e| PyValueError::new_err(format!("params[{i}]: {}", e.value(py))))
        })
        .collect::<PyResult<Vec<_>>>()?;
    // Chunks of the list share sandbox children; each outcome is the one
    // of its own `outcome` call (nepso::sandbox::isolated_batch).
    let outcomes: Vec<Outcome> = py.allow_threads(|| problem.outcomes(&xs));
    if raise {
        if let Some((i, o)) = outcomes.iter().enumerate().find(|(_, o)| crashed(o)) {
            return Err(crash_error(o, Some(i)));
        }
    }
    outcomes.iter().map(|o| outcome_dict(py, o, None)).collect()
}

/// The parameter names, in the order of the search vector.
#[pyfunction]
#[pyo3(signature = (config=None))]
fn parameter_names(py: Python<'_>, config: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    Ok(problem(py, config)?.parameter_names())
}

/// The (low, high) range of every parameter, in the order of
/// `parameter_names` (they depend on the config's `tau1_range`).
#[pyfunction]
#[pyo3(signature = (config=None))]
fn parameter_bounds(
    py: Python<'_>,
    config: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<(f64, f64)>> {
    use nepso::optim::Problem;
    let p = problem(py, config)?;
    let b = p.bounds();
    Ok(b.lower()
        .iter()
        .copied()
        .zip(b.upper().iter().copied())
        .collect())
}

/// Limit the wall time of one sandboxed evaluation (milliseconds); a child
/// that takes longer is killed and reported as crashed. Process-wide, as
/// `nepso::sandbox::set_timeout`; None removes the limit (the default is
/// `nepso::sandbox::DEFAULT_TIMEOUT_MS`, 10 minutes).
#[pyfunction]
fn set_timeout(ms: Option<u64>) -> PyResult<()> {
    if ms == Some(0) {
        return Err(PyValueError::new_err(
            "timeout: got 0; allowed: an integer >= 1 (ms) or None",
        ));
    }
    nepso::sandbox::set_timeout(ms.map(std::time::Duration::from_millis));
    Ok(())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_many, m)?)?;
    m.add_function(wrap_pyfunction!(parameter_names, m)?)?;
    m.add_function(wrap_pyfunction!(parameter_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(set_timeout, m)?)?;
    Ok(())
}
