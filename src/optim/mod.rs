//! Optimisers: the problem abstraction, the step-wise solver interface, the
//! shared swarm core with its five velocity rules, and context baselines.
//!
//! * [`problem`]: bounds, direction, cost (apart from the solvers);
//! * [`solver`]: the ask/tell interface and [`run_to_end`];
//! * [`swarm`]: the one swarm core every PSO method shares;
//! * [`rules`]: the velocity rules, eqs. (13), (15)–(18), as pure functions;
//! * [`nepso`]: the experience repository, kernel smoother (22), e_best (19–21);
//! * [`cmaes`], [`random_search`]: baselines NOT from the paper;
//! * [`options`]: the interpretation options (`[interpretation]`), pure data;
//! * [`profile`]: the two named readings, `literal` and `paper-fit`, and the
//!   `[interpretation]` table as written ([`InterpretationSpec`]);
//! * [`limits`]: the maxima of every size, one check for every caller;
//! * [`session`]: one run as an object (ask/tell, errors instead of panics, bytes);
//! * [`config`]: scenario-facing method parameters, validation, [`build_solver`].
//!
//! Using it on your own problem:
//!
//! ```
//! use nepso::optim::{build_solver, run_to_end, Algorithm, Bounds, Direction, MethodConfig,
//!                    Problem, Profile};
//!
//! struct Shifted(Bounds);
//! impl Problem for Shifted {
//!     fn bounds(&self) -> &Bounds { &self.0 }
//!     fn direction(&self) -> Direction { Direction::Minimize }
//!     fn cost(&self, x: &[f64]) -> f64 { x.iter().map(|v| (v - 1.0).powi(2)).sum() }
//! }
//!
//! let problem = Shifted(Bounds::uniform(4, -5.0, 5.0).unwrap());
//! // Table 5 (swarm 30, 50 generations) under the default profile,
//! // paper-fit; `Profile::Literal` is the paper as printed.
//! let profile = Profile::default();
//! let method = MethodConfig::paper(Algorithm::Variant3, profile);
//! let solver = build_solver(&method, &profile.options()).unwrap();
//! let mut rng = nepso::seed::run_rng(42, &method.name, 0);
//! let state = run_to_end(solver.as_ref(), &problem, &mut rng, |_| {});
//! // Paper-fit counts the random swarm as an extra generation 0.
//! assert_eq!(state.progress.evaluations, 51 * 30);
//! assert!(state.progress.best.unwrap().evaluation.value < 1e-3);
//! ```

pub mod build;
pub mod cmaes;
pub mod config;
pub mod float_serde;
pub mod limits;
pub mod nepso;
pub mod options;
pub mod problem;
pub mod profile;
pub mod random_search;
pub mod rules;
pub mod session;
pub mod solver;
pub mod start;
pub mod swarm;

pub use build::{build_solver, ConfigError, ConfigField};
pub use config::{Algorithm, MethodConfig};
pub use options::{OptionName, SwarmOptions};
pub use problem::{Bounds, BoundsError, Direction, Evaluation, Problem};
pub use profile::{InterpretationSpec, Profile};
pub use solver::{run_to_end, BestSoFar, InnerState, Progress, Solver, SolverState};
