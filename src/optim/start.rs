//! The initial state and random stream of one job (a method's run r): the
//! one place where a run's seeds are derived, shared by `nepso run`, `nepso
//! sweep` and the library's sessions, so that a reading of a sweep and the
//! scenario it describes give the same numbers.

use super::config::MethodConfig;
use super::problem::Problem;
use super::solver::{Solver, SolverState};
use crate::seed::{init_rng, run_rng, SearchRng};
use serde::{Deserialize, Serialize};

/// How the initial swarm of a run is seeded (`experiment.seeding`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Seeding {
    /// Each method draws its initial swarm from its own stream
    /// ([`crate::seed::run_rng`]).
    #[default]
    Independent,
    /// The initial swarm of run r comes from [`crate::seed::init_rng`]
    /// (scenario seed, run, swarm size, box): methods compared on run r
    /// start identically, so their differences can be paired.
    Paired,
}

impl Seeding {
    /// Whether this is the default, [`Seeding::Independent`] (a scenario
    /// leaves it out of its content hash then).
    pub fn is_independent(&self) -> bool {
        *self == Seeding::Independent
    }
}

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
