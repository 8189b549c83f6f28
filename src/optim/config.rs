//! Method configuration as scenario files spell it (`[[methods]]` tables).
//! STUB: the optimiser work replaces this file; the names below are the
//! contract the experiment runner builds against.

use super::solver::Solver;
use serde::{Deserialize, Serialize};

/// One method of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MethodConfig {
    /// Label used in CSVs and figures (e.g. "NEPSO").
    pub name: String,
    /// Generation budget.
    pub generations: usize,
}

/// Interpretation options shared by the swarm methods of a scenario.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwarmOptions {}

/// A configuration error that names the field and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("method `{method}`, field `{field}`: {message}")]
pub struct ConfigError {
    /// The method label.
    pub method: String,
    /// The offending field.
    pub field: String,
    /// What was wrong and what is allowed.
    pub message: String,
}

/// Build the solver a method describes.
pub fn build_solver(
    method: &MethodConfig,
    _options: &SwarmOptions,
) -> Result<Box<dyn Solver>, ConfigError> {
    Err(ConfigError {
        method: method.name.clone(),
        field: "algorithm".into(),
        message: "solvers not implemented yet".into(),
    })
}
