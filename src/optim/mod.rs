//! Optimisers: the problem abstraction, the step-wise solver interface, the
//! shared swarm core with its five velocity rules, and context baselines.
//!
//! * [`problem`]: bounds, direction, cost (apart from the solvers);
//! * [`solver`]: the ask/tell interface and [`run_to_end`];
//! * [`swarm`]: the one swarm core every PSO method shares;
//! * [`rules`]: the velocity rules, eqs. (13), (15)–(18), as pure functions;
//! * [`nepso`]: the experience repository, kernel smoother (22), e_best (19–21);
//! * [`cmaes`], [`random_search`]: baselines NOT from the paper;
//! * [`config`]: scenario-facing method parameters and interpretation options.

pub mod cmaes;
pub mod config;
pub mod float_serde;
pub mod nepso;
pub mod problem;
pub mod random_search;
pub mod rules;
pub mod solver;
pub mod swarm;

pub use config::{build_solver, Algorithm, ConfigError, MethodConfig, SwarmOptions};
pub use problem::{Bounds, BoundsError, Direction, Evaluation, Problem};
pub use solver::{run_to_end, BestSoFar, InnerState, Progress, Solver, SolverState};
