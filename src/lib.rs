//! # nepso
//!
//! A reproduction of Kim, Lee & Lee, *Central Pattern Generator Parameter
//! Search for a Biped Walking Robot Using Nonparametric Estimation Based
//! Particle Swarm Optimization*, in Rust on the Open Dynamics Engine.
//!
//! The crate is organised by concern, one folder each:
//!
//! * [`ode`]: the safe wrapper over the `ode-sys` bindings (no raw pointer
//!   leaves it);
//! * [`sandbox`]: runs one evaluation in a child process so that an ODE
//!   assertion (which aborts) costs that evaluation only;
//! * [`optim`]: problems, the shared swarm core, the five velocity rules
//!   (canonical PSO, variants 1–3, NEPSO) and context baselines;
//! * [`functions`]: the paper's test functions (eqs. 23–26) and a few more;
//! * [`cpg`]: the Matsuoka oscillator network (eqs. 1–7) and the named CPG
//!   parameter vector (Tables 2–3);
//! * [`biped`]: the 10-DOF biped of Table 1, PD control (eq. 8) and the
//!   two-stage fitness (eqs. 27–28);
//! * [`experiment`]: scenario files, seeded runs, checkpoints, CSV outputs,
//!   sharding and merging;
//! * [`plot`]: the convergence figures;
//! * [`seed`]: how every random stream is derived from a scenario seed;
//! * [`stats`]: descriptive and paired statistics (Wilcoxon signed-rank).
//!
//! Every place where the paper is ambiguous is a named interpretation; see
//! `docs/INTERPRETATIONS.md`.

// The optimiser floor: no ODE, no command line.
pub mod functions;
pub mod optim;
pub mod seed;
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
pub mod cli;
#[cfg(feature = "cli")]
pub mod experiment;
#[cfg(feature = "cli")]
pub mod plot;
#[cfg(feature = "cli")]
pub mod report;
