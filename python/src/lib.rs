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

#[cfg(feature = "biped")]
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

/// The seed of the initial swarm of run `run` under paired seeding
/// (`experiment.seeding = "paired"`), as `nepso run` derives it
/// (`nepso::seed::init_seed`): a function of the scenario seed, the run,
/// the swarm size and the box only. `Optimizer(seed=run_seed(s, name, r),
/// init_seed=init_seed(s, r, swarm, bounds))` is run `r` of that method in
/// a paired scenario.
#[pyfunction]
fn init_seed(scenario_seed: u64, run: u64, swarm: usize, bounds: Vec<(f64, f64)>) -> u64 {
    let (lower, upper): (Vec<f64>, Vec<f64>) = bounds.into_iter().unzip();
    nepso::seed::init_seed(scenario_seed, run, swarm, &lower, &upper)
}

/// The names of the profiles: "literal" and "paper-fit" (the default).
#[pyfunction]
fn profiles() -> Vec<&'static str> {
    nepso::optim::Profile::ALL
        .iter()
        .map(|p| p.name())
        .collect()
}

#[pymodule]
fn _nepso(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("EvaluationCrashed", m.py().get_type::<EvaluationCrashed>())?;
    m.add_function(wrap_pyfunction!(run_seed, m)?)?;
    m.add_function(wrap_pyfunction!(init_seed, m)?)?;
    m.add_function(wrap_pyfunction!(profiles, m)?)?;
    m.add("DEFAULT_PROFILE", nepso::optim::Profile::default().name())?;
    m.add("ALGORITHMS", convert::algorithm_names())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    optimizer::register(m)?;
    functions::register(m)?;
    #[cfg(feature = "biped")]
    biped::register(m)?;
    Ok(())
}
