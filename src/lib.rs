//! # nepso
//!
//! A reproduction of Kim, Lee & Lee, *Central Pattern Generator Parameter
//! Search for a Biped Walking Robot Using Nonparametric Estimation Based
//! Particle Swarm Optimization*, in Rust on the Open Dynamics Engine.
//!
//! The crate has three floors (ARCHITECTURE.md); each imports only from
//! the floors below it:
//!
//! 1. **the optimiser**, always built: [`seed`] (every random stream a
//!    pure function of the scenario seed), [`stats`], [`optim`] (problems,
//!    the ask/tell solvers, the one swarm core with its five velocity rules,
//!    the context baselines, the size limits) and [`functions`] (the paper's
//!    test functions). `cargo build --no-default-features` is this floor
//!    alone: no ODE, no command line.
//! 2. **the robot**, feature `biped`: `ode` (the safe wrapper over the
//!    `ode-sys` bindings; no raw pointer leaves it), `sandbox` (evaluations
//!    in child processes, so an ODE abort costs one evaluation), `cpg` (the
//!    Matsuoka network, eqs. 1–7, and the named parameter vector) and
//!    `biped` (the 10-DOF biped of Table 1, PD control, the two-stage
//!    fitness).
//! 3. **the experiments**, feature `cli` (the default): `plot`,
//!    `experiment` (scenario files, seeded runs, checkpoints, CSV outputs),
//!    `study` (the interpretation studies: sweeps and their scores) and
//!    `report`. The command line (`src/cli/`) is the binary's, not a module
//!    of this library: it parses arguments, calls these, and prints.
//!
//! Every place where the paper is ambiguous is a named interpretation; see
//! `docs/INTERPRETATIONS.md`.

// A `pub` item that no path from the crate root reaches is `pub(crate)`:
// the public API is what the module tree exposes (ARCHITECTURE.md, "The
// public API"), and this keeps the two from drifting apart.
#![warn(unreachable_pub)]
// The optimiser floor: no ODE, no command line.
pub mod functions;
pub mod optim;
pub mod seed;
pub mod simd;
pub mod stats;

// The robot floor (feature `biped`).
#[cfg(feature = "biped")]
pub mod biped;
#[cfg(feature = "biped")]
pub mod cpg;
#[cfg(feature = "biped")]
pub mod ode;
#[cfg(feature = "biped")]
pub mod sandbox;

// The experiments floor (feature `cli`).
#[cfg(feature = "cli")]
pub mod experiment;
#[cfg(feature = "cli")]
pub mod plot;
#[cfg(feature = "cli")]
pub mod report;
#[cfg(feature = "cli")]
pub mod study;
