//! The initial state and random stream of one job: the one place where a
//! run's seeds are derived, shared by `nepso run` and `nepso sweep`, so
//! that a reading of a sweep and the scenario it describes give the same
//! numbers.

use super::scenario::{Scenario, Seeding};
use crate::optim::config::effective_options;
use crate::optim::{MethodConfig, Problem, Solver, SolverState};
use crate::seed::{init_rng, run_rng, SearchRng};

/// The initial state of run `run` of `method`, and the stream that drives
/// the rest of the run.
///
/// * `Independent`: one stream, [`run_rng`]`(seed, method name, run)`, for
///   the initial swarm and everything after it.
/// * `Paired`: the initial swarm from [`init_rng`]`(seed, run, swarm size,
///   box)`, then [`run_rng`] as above.
pub fn start_job(
    solver: &dyn Solver,
    problem: &dyn Problem,
    method: &MethodConfig,
    seeding: Seeding,
    scenario_seed: u64,
    run: usize,
) -> (SolverState, SearchRng) {
    let mut rng = run_rng(scenario_seed, &method.name, run as u64);
    let bounds = problem.bounds();
    let state = match seeding {
        Seeding::Independent => solver.init(bounds, problem.direction(), &mut rng),
        Seeding::Paired => {
            let mut init = init_rng(
                scenario_seed,
                run as u64,
                method.swarm,
                bounds.lower(),
                bounds.upper(),
            );
            solver.init(bounds, problem.direction(), &mut init)
        }
    };
    (state, rng)
}

/// Everything the runs of method `method` of `s` depend on, as one string:
/// the problem (and the robot), the seed block, the run count, the seeding,
/// the method, and the interpretation options its algorithm reads
/// ([`effective_options`]). Two cells with the same key give the same
/// numbers run for run (every run is a pure function of its key and run
/// index), so sweeps run each key once: an axis only NEPSO reads leaves the
/// PSOs' key unchanged.
pub fn job_key(s: &Scenario, method: usize) -> serde_json::Result<String> {
    let e = &s.experiment;
    let m = &s.methods[method];
    serde_json::to_string(&(
        &s.problem,
        &s.biped,
        e.seed,
        e.runs,
        e.seeding,
        m,
        effective_options(m.algorithm, &s.interpretation),
    ))
}
