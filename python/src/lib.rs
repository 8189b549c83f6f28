//! `nepso._nepso`: the Python extension module. A thin layer over the
//! `nepso` library: every number comes from the library; this crate only
//! converts between Python and Rust values, releases the GIL around work
//! that takes time, and turns the library's errors into Python exceptions.
//!
//! * `optimizer`: `nepso.Optimizer`, over `nepso::optim::session::Session`;
//! * `functions`: the test functions of `nepso::functions`, vectorised;
//! * `biped`: one episode of the CPG biped, or many in parallel.
//!
//! The Python package `nepso` (folder `nepso/` beside this crate) re-exports
//! these under their public names and carries the type stubs.

use pyo3::prelude::*;

mod biped;
mod convert;
mod functions;
mod optimizer;

pyo3::create_exception!(
    _nepso,
    EvaluationCrashed,
    pyo3::exceptions::PyRuntimeError,
    "A biped evaluation whose sandboxed child process died (an ODE abort, a \
     time-out, a panic) or could not be started or read back."
);

/// The seed of run `run` of the method labelled `method` in a scenario
/// seeded `scenario_seed`, as `nepso run` derives it
/// (`nepso::seed::run_seed`). `Optimizer(seed=run_seed(s, name, r))`
/// reproduces run `r` of that method in `curves.csv`.
#[pyfunction]
fn run_seed(scenario_seed: u64, method: &str, run: u64) -> u64 {
    nepso::seed::run_seed(scenario_seed, method, run)
}

#[pymodule]
fn _nepso(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("EvaluationCrashed", m.py().get_type::<EvaluationCrashed>())?;
    m.add_function(wrap_pyfunction!(run_seed, m)?)?;
    m.add("ALGORITHMS", convert::algorithm_names())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    optimizer::register(m)?;
    functions::register(m)?;
    biped::register(m)?;
    Ok(())
}
