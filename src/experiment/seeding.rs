//! The initial state and random stream of one job: the one place where a
//! run's seeds are derived, shared by `nepso run` and `nepso sweep`, so
//! that a reading of a sweep and the scenario it describes give the same
//! numbers.

use super::scenario::Seeding;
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
