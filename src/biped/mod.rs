//! The 10-DOF biped of Table 1, PD control (eq. 8) and the two-stage fitness
//! (eqs. 27–28), as an optimisation problem over the CPG parameters.
//!
//! Every reading of the paper made here is in
//! `docs/interpretations/biped.md`.

pub mod animate;
pub mod config;
pub mod episode;
pub mod fitness;
pub mod model;
pub mod render;
pub mod trajectory;

pub use config::{BipedConfig, ControlConfig, SimConfig, Stepper};
pub use episode::{run_episode, EpisodeError};
pub use fitness::{fitness, Branch, FitnessConfig, Measurements};
pub use model::ModelConfig;
pub use trajectory::Trajectory;

use crate::cpg::ParamSpace;
use crate::optim::{Bounds, Direction, Evaluation, Problem};
use crate::sandbox::SandboxError;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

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

/// The full result of one evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The fitness (or `failure_fitness`).
    pub value: f64,
    /// "eq27", "eq28" or "failed:<reason>".
    pub tag: String,
    /// The measurements, when the episode ran to its end or to a fall.
    pub measurements: Option<Measurements>,
    /// The failure's message, if any.
    pub error: Option<String>,
}

/// The CPG parameter search as an optimisation problem (maximise).
pub struct BipedProblem {
    config: BipedConfig,
    space: ParamSpace,
    bounds: Bounds,
}

impl BipedProblem {
    /// Build the problem from its configuration.
    pub fn new(config: BipedConfig) -> Result<Self, BipedError> {
        config
            .validate()
            .map_err(|(field, message)| BipedError::Config { field, message })?;
        let space = ParamSpace::new(config.tau1_range);
        let bounds = Bounds::new(space.lower(), space.upper()).map_err(|e| BipedError::Config {
            field: "tau1_range".into(),
            message: e.to_string(),
        })?;
        Ok(BipedProblem {
            config,
            space,
            bounds,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &BipedConfig {
        &self.config
    }

    /// The parameter space (names, ranges, meanings).
    pub fn space(&self) -> &ParamSpace {
        &self.space
    }

    /// The name of each component of the parameter vector, in order.
    pub fn parameter_names(&self) -> Vec<String> {
        self.space.names()
    }

    /// Run one episode in this process and score it. Parameters outside the
    /// box are evaluated as given (the caller checks them if it must).
    pub fn outcome_in_process(&self, x: &[f64], traj: Option<&mut Trajectory>) -> Outcome {
        if x.len() != self.space.specs().len() {
            return Outcome {
                value: self.config.fitness.failure_fitness,
                tag: "failed:length".into(),
                measurements: None,
                error: Some(format!(
                    "expected {} parameters, got {}",
                    self.space.specs().len(),
                    x.len()
                )),
            };
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Outcome {
                value: self.config.fitness.failure_fitness,
                tag: "failed:nonfinite".into(),
                measurements: None,
                error: Some("a parameter is not finite".into()),
            };
        }
        let p = self.space.decode(x);
        match run_episode(&self.config, &p, traj) {
            Ok(m) => {
                let (v, b) = fitness(&m, &self.config.fitness);
                if v.is_finite() {
                    Outcome {
                        value: v,
                        tag: b.label().into(),
                        measurements: Some(m),
                        error: None,
                    }
                } else {
                    Outcome {
                        value: self.config.fitness.failure_fitness,
                        tag: "failed:nonfinite".into(),
                        measurements: Some(m),
                        error: Some("fitness not finite".into()),
                    }
                }
            }
            Err(e) => Outcome {
                value: self.config.fitness.failure_fitness,
                tag: e.tag().into(),
                measurements: None,
                error: Some(e.to_string()),
            },
        }
    }

    /// Evaluate with the configured isolation.
    pub fn outcome(&self, x: &[f64]) -> Outcome {
        if !self.config.isolate {
            return self.outcome_in_process(x, None);
        }
        match crate::sandbox::isolated(|| self.outcome_in_process(x, None)) {
            Ok(o) => o,
            Err(e) => Outcome {
                value: self.config.fitness.failure_fitness,
                tag: match e {
                    SandboxError::Crashed(_) => "failed:crashed",
                    SandboxError::Panicked(_) => "failed:panicked",
                    SandboxError::Protocol(_) => "failed:protocol",
                    SandboxError::Spawn(_) => "failed:spawn",
                }
                .into(),
                measurements: None,
                error: Some(e.to_string()),
            },
        }
    }

    /// Evaluate `params` once more, write its trajectory CSV and gait picture
    /// into `dir` (files named `<stem>-trajectory.csv`, `<stem>-gait.svg`/png).
    pub fn write_gait(&self, params: &[f64], dir: &Path, stem: &str) -> anyhow::Result<()> {
        let mut traj = Trajectory::default();
        let o = self.outcome_in_process(params, Some(&mut traj));
        std::fs::create_dir_all(dir)?;
        let f = std::fs::File::create(dir.join(format!("{stem}-trajectory.csv")))?;
        traj.write_csv(std::io::BufWriter::new(f), 10)?;
        let title = format!("{stem}: {} fitness {:.3}", o.tag, o.value);
        render::render_gait(
            &traj,
            &self.config.model,
            &dir.join(format!("{stem}-gait")),
            &title,
        )?;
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
    fn cost(&self, x: &[f64]) -> f64 {
        self.outcome(x).value
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        let o = self.outcome(x);
        Evaluation {
            value: o.value,
            tag: Some(o.tag),
        }
    }
    fn evaluate_batch(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
        // rayon's indexed collect keeps input order; each evaluation builds
        // its own world, so results do not depend on the thread count.
        xs.par_iter().map(|x| self.evaluate(x)).collect()
    }
}
