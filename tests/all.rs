//! The integration tests, as one test binary: each file of `tests/` is a
//! module here (a new test file needs its line below), so the tests share
//! one build of their dependencies' generic code and one link, instead of
//! one crate each. Two tests that set the sandbox's process-wide time limit
//! run as binaries of their own (`[[test]]` in Cargo.toml).
//!
//! `cargo test --test all` runs them; `cargo test --test all golden` the
//! ones whose path contains `golden`. Modules of the robot or the
//! experiments floor are compiled only with their feature (an inner
//! `#![cfg(feature = ...)]` at the top of the file).

mod support;

mod adoption_blocks;
mod biped_animate;
mod biped_batch;
mod biped_cli;
mod biped_cpg;
mod biped_gaits;
mod biped_model;
mod biped_parity;
mod biped_readings;
mod biped_robust;
mod biped_robustness;
mod biped_separation;
mod cpg_study;
mod disk_fuzz;
mod docs_pages;
mod experiment_check;
mod experiment_cli;
mod experiment_gaits;
mod experiment_golden;
mod experiment_lock;
mod experiment_merge_timing;
mod experiment_robust_columns;
mod experiment_runner;
mod experiment_walks;
mod experiment_write_faults;
mod formats;
mod layering;
mod limits_entry_points;
mod ode_crash;
mod ode_lifecycle;
mod ode_parity;
mod ode_physics;
mod ode_sandbox_batch;
mod ode_threads;
mod ode_validation;
mod optim_async;
mod optim_draw_paths;
mod optim_end_to_end;
mod optim_functions;
mod optim_nepso;
mod optim_pinned;
mod optim_properties;
mod optim_rules;
mod parse_fuzz;
mod profiles;
mod readme_verdicts;
mod report_markdown;
mod reproduce_report;
mod sweep;
mod sweep_adoption;
mod sweep_share_jobs;
mod sweep_walk_cli;
mod table11_screen;
mod trace;
