//! Experiments: scenario files, seeded runs, checkpoints, CSV outputs,
//! sharding and merging.
//!
//! The flow of `nepso run`: [`LoadedScenario::load`] parses and validates a
//! file, [`Experiment::build`] makes the problem and one solver per method,
//! [`run`] executes the selected (method, run) [`Job`]s on a thread pool,
//! checkpointing each after every generation, and when every job has its
//! record, [`outputs::write_all`] writes `curves.csv`, `summary.csv`, the
//! convergence figure and (biped) `best-params.csv` and the best gaits.
//!
//! Determinism: run r of method m draws from
//! `seed::run_rng(scenario seed, m's label, r)` and from nothing else, and
//! the outputs are assembled from the records in scenario order, so the CSVs
//! are byte-identical for any number of threads, shards, kills and resumes.
//! The one exception is the wall-clock `mean_time_us` (empty with
//! `--no-timing`).

pub mod best_params;
pub(crate) mod budget;
pub(crate) mod cbor;
pub mod check;
pub(crate) mod csv_text;
pub(crate) mod curves;
pub mod gaits;
pub(crate) mod job;
pub mod limits;
pub mod lock;
pub(crate) mod merge;
pub mod outputs;
pub mod param_file;
pub(crate) mod progress;
pub(crate) mod runner;
pub mod scenario;
pub mod seeding;
pub(crate) mod setup;
pub mod store;
pub(crate) mod summary;
pub mod trace;
pub(crate) mod write;

pub use job::{parse_runs, parse_shard, Job, Selection};
pub use merge::merge;
pub use runner::{install_interrupt_handler, run, stop_requested, RunOptions, RunOutcome};
pub use scenario::{LoadedScenario, Scenario, ScenarioError, Seeding};
pub use setup::{Experiment, ProblemInstance};
pub use summary::{Summary, SummaryRow};
pub use write::WriteError;
