//! The 10-DOF biped of Table 1, PD control (eq. 8) and the two-stage fitness
//! (eqs. 27–28), as an optimisation problem over the CPG parameters.
//!
//! Every reading of the paper made here is in
//! `docs/interpretations/biped.md`.

pub mod config;
pub mod episode;
pub mod fitness;
pub mod model;
pub mod robustness;
pub mod trajectory;

pub use config::{
    Aggregate, BipedConfig, ControlConfig, FallCriterion, RobustConfig, SimConfig, Stepper,
};
pub use episode::{run_episode, EpisodeError};
pub use fitness::{fitness, Branch, FitnessConfig, Measurements};
pub use model::ModelConfig;
pub use trajectory::Trajectory;

use crate::cpg::ParamSpace;
use crate::optim::{Bounds, Direction, Evaluation, Problem};
use crate::sandbox::SandboxError;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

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
    /// `eq27`, `eq28` or `failed:<reason>`.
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
    /// The robust objective's common random numbers: one multiplier vector
    /// per episode (empty when `robust.episodes = 0`).
    crn: Vec<Vec<f64>>,
    /// The sandbox workers of [`Self::outcomes`]: forked on first use, they
    /// keep a copy of this (immutable) problem.
    workers: crate::sandbox::Workers,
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
        let r = &config.robust;
        let crn = (0..r.episodes)
            .map(|k| robustness::multipliers(r.seed.unwrap_or(0), k, space.specs().len(), r.rel))
            .collect();
        Ok(BipedProblem {
            config,
            space,
            bounds,
            crn,
            workers: crate::sandbox::Workers::new(),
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

    /// The search box.
    pub fn bounds_ref(&self) -> &Bounds {
        &self.bounds
    }

    /// The fitness the search sees: the nominal one ([`Self::nominal_outcome`])
    /// or, with `robust.episodes = K > 0`, the mean or quantile over the K
    /// episodes of [`Self::robust_outcome_in_process`], with the configured
    /// isolation (all K episodes in one child).
    pub fn outcome(&self, x: &[f64]) -> Outcome {
        if self.crn.is_empty() {
            return self.nominal_outcome(x);
        }
        self.isolated(|| self.robust_outcome_in_process(x))
    }

    /// The robust fitness in this process: K episodes at
    /// `clip(x_i m_ki)` with the common multipliers `m_k`; value = the
    /// aggregate of their fitness values (failures count with the failure
    /// fitness); tag `eq28` when every episode ended in eq. 28, else `eq27`,
    /// or the first failure's tag when an episode failed. No measurements.
    pub fn robust_outcome_in_process(&self, x: &[f64]) -> Outcome {
        let outs: Vec<Outcome> = self
            .crn
            .iter()
            .map(|m| {
                if x.len() != m.len() {
                    return self.outcome_in_process(x, None);
                }
                self.outcome_in_process(&robustness::perturb(x, &self.bounds, m), None)
            })
            .collect();
        let values: Vec<f64> = outs.iter().map(|o| o.value).collect();
        let failed = outs.iter().find(|o| o.tag.starts_with("failed"));
        let tag = match failed {
            Some(f) => f.tag.clone(),
            None if outs.iter().all(|o| o.tag == "eq28") => "eq28".into(),
            None => "eq27".into(),
        };
        Outcome {
            value: robustness::aggregate(&values, &self.config.robust),
            tag,
            measurements: None,
            error: failed.and_then(|f| f.error.clone()),
        }
    }

    /// One episode with the configured isolation (the fitness of eqs. 27–28).
    pub fn nominal_outcome(&self, x: &[f64]) -> Outcome {
        self.isolated(|| self.outcome_in_process(x, None))
    }

    fn isolated(&self, f: impl Fn() -> Outcome) -> Outcome {
        if !self.config.isolate {
            return f();
        }
        self.settle(crate::sandbox::isolated(f))
    }

    /// The outcome of an isolated evaluation: a sandbox failure becomes the
    /// failure fitness with a `failed:<reason>` tag.
    fn settle(&self, r: Result<Outcome, SandboxError>) -> Outcome {
        match r {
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

    /// [`Self::outcome`] of every position, in order, and equal to it
    /// position by position. With isolation on, the positions go to
    /// persistent sandbox workers ([`crate::sandbox::Workers`], forked once
    /// per problem and worker thread) instead of a child process each: a
    /// fork costs more than a short episode. The batch is split into chunks
    /// (about two per worker thread, so that threads still balance episodes
    /// of very different lengths) that run in parallel.
    pub fn outcomes(&self, xs: &[Vec<f64>]) -> Vec<Outcome> {
        let in_process = |x: &[f64]| {
            if self.crn.is_empty() {
                self.outcome_in_process(x, None)
            } else {
                self.robust_outcome_in_process(x)
            }
        };
        if !self.config.isolate {
            // rayon's indexed collect keeps input order; each evaluation
            // builds its own world, so results do not depend on the thread
            // count.
            return xs.par_iter().map(|x| in_process(x)).collect();
        }
        let chunk = xs
            .len()
            .div_ceil(2 * rayon::current_num_threads().max(1))
            .max(1);
        let chunks: Vec<Vec<Outcome>> = xs
            .par_chunks(chunk)
            .map(|c| {
                self.workers
                    .run(c, in_process)
                    .into_iter()
                    .map(|r| self.settle(r))
                    .collect()
            })
            .collect();
        chunks.into_iter().flatten().collect()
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
        self.outcomes(xs)
            .into_iter()
            .map(|o| Evaluation {
                value: o.value,
                tag: Some(o.tag),
            })
            .collect()
    }
}
