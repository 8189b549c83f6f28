//! The 10-DOF biped of Table 1, PD control (eq. 8) and the two-stage fitness
//! (eqs. 27–28).
//! STUB: the biped work replaces this file; the names below are the contract
//! the experiment runner builds against.

use crate::optim::{Bounds, Direction, Problem};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Everything a scenario says about the robot, its simulation, the CPG
/// mapping and the fitness (`[biped]` table).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BipedConfig {}

/// Errors building the biped problem.
#[derive(Debug, thiserror::Error)]
pub enum BipedError {
    /// A configuration value is out of range.
    #[error("biped field `{field}`: {message}")]
    Config {
        /// The field.
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
}

/// The CPG parameter search as an optimisation problem (maximise).
pub struct BipedProblem {
    bounds: Bounds,
}

impl BipedProblem {
    /// Build the problem from its configuration.
    pub fn new(_config: BipedConfig) -> Result<Self, BipedError> {
        Ok(BipedProblem {
            bounds: Bounds::uniform(1, 0.0, 1.0).expect("valid"),
        })
    }

    /// The name of each component of the parameter vector, in order.
    pub fn parameter_names(&self) -> Vec<String> {
        vec!["stub".into()]
    }

    /// Evaluate `params` once more, write its trajectory CSV and gait picture
    /// into `dir` (files named `<stem>-trajectory.csv`, `<stem>-gait.svg`/png).
    pub fn write_gait(&self, _params: &[f64], _dir: &Path, _stem: &str) -> anyhow::Result<()> {
        Ok(())
    }
}

impl Problem for BipedProblem {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn direction(&self) -> Direction {
        Direction::Maximize
    }
    fn cost(&self, _x: &[f64]) -> f64 {
        0.0
    }
}
