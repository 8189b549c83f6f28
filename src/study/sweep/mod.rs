//! Sweeps: a base scenario (or several) expanded into many readings, run
//! in-process and in parallel, fitted to the paper's numbers, and written as
//! tidy CSV.
//!
//! A sweep file is TOML with a `[sweep]` table ([`SweepSection`]):
//!
//! ```toml
//! [sweep]
//! seed = 1001            # the seed block (replaces experiment.seed)
//! runs = 20              # runs per method (replaces experiment.runs)
//! algorithms = ["canonical", "variant1", "variant2", "variant3", "nepso"]
//! [sweep.bases]          # or: the scenario's own tables in this file
//! rosenbrock = "../table6-rosenbrock.toml"
//! griewank = "../table8-griewank.toml"
//! [sweep.axes]           # dotted key path = list of values
//! "interpretation.velocity_clamp" = [0.2, 0.5, 1.0, "none"]
//! "methods.variant1.alpha" = [1.66, 0.66]
//! "griewank:problem.function" = ["griewank-paper", "griewank"]
//! [[sweep.claims]]       # the paper's claims, one column each
//! kind = "best"
//! name = "griewank_nepso_best"
//! base = "griewank"
//! method = "NEPSO"
//! ```
//!
//! [`Sweep::load`] reads it, [`Sweep::readings`] lists the readings,
//! [`Sweep::instantiate`] applies one to a base (a validated
//! [`crate::experiment::LoadedScenario`]), [`run_sweep`] runs them, and
//! [`score`] computes the fit, the claims and the paired statistics and
//! writes the CSVs.

pub mod adoption;
pub(crate) mod execute;
pub(crate) mod expand;
pub mod folders;
pub(crate) mod nepso_stages;
pub mod score;
pub mod screen;
pub(crate) mod spec;
pub mod table11;
pub(crate) mod table69;

pub use execute::{run_one, run_sweep, BaseInfo, SweepOptions, SweepResults};
pub use expand::{
    expand_file, is_sweep_file, value_text, Reading, ReadingSpec, Sweep, MAX_READINGS,
};
pub use folders::{
    estimate, folder_readings, run_folders, Estimate, FolderOptions, FolderOutcome, FolderReading,
    MethodRuns,
};
pub use spec::{AdoptionSpec, Claim, PriorReading, RankBy, SweepMode, SweepSection};
