//! Optimisers: the problem abstraction, the step-wise solver interface, the
//! shared swarm core with its five velocity rules, and context baselines.

pub mod config;
pub mod problem;
pub mod solver;

pub use config::{build_solver, ConfigError, MethodConfig, SwarmOptions};
pub use problem::{Bounds, BoundsError, Direction, Evaluation, Problem};
pub use solver::{run_to_end, BestSoFar, InnerState, Progress, Solver, SolverState};
