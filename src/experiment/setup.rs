//! From a validated scenario to the objects a run needs: the problem and one
//! solver per method.

use super::scenario::{LoadedScenario, ProblemKind, Scenario, ScenarioError, INTERPRETATION};
use crate::biped::{BipedError, BipedProblem};
use crate::optim::{build_solver, ConfigField, Problem, Solver};

/// The problem of a scenario.
pub enum ProblemInstance {
    /// A test function.
    Function(Box<dyn Problem + Send>),
    /// The CPG parameter search.
    Biped(Box<BipedProblem>),
}

impl ProblemInstance {
    /// The problem as the solvers see it.
    pub fn as_problem(&self) -> &dyn Problem {
        match self {
            ProblemInstance::Function(p) => p.as_ref(),
            ProblemInstance::Biped(p) => p.as_ref(),
        }
    }

    /// The biped problem, when it is one.
    pub fn biped(&self) -> Option<&BipedProblem> {
        match self {
            ProblemInstance::Biped(p) => Some(p),
            ProblemInstance::Function(_) => None,
        }
    }
}

/// Point a biped configuration error at its key (`sim.t_pre` is `t_pre` in
/// `[biped.sim]`).
fn biped_error(loaded: &LoadedScenario, e: BipedError) -> ScenarioError {
    #[allow(unreachable_patterns)] // future variants carry no field
    match e {
        BipedError::Config { field, message } => {
            let path = format!("biped.{field}");
            let (table, key) = path.rsplit_once('.').unwrap_or(("biped", field.as_str()));
            loaded.error(table, key, message)
        }
        other => loaded.error("biped", "", other.to_string()),
    }
}

/// A scenario ready to run.
pub struct Experiment {
    /// The scenario and its text.
    pub loaded: LoadedScenario,
    /// Its content hash.
    pub hash: String,
    /// The problem.
    pub problem: ProblemInstance,
    /// One solver per method, in the scenario's order.
    pub solvers: Vec<Box<dyn Solver>>,
}

impl Experiment {
    /// Build the problem and the solvers; errors name the scenario field.
    pub fn build(loaded: LoadedScenario) -> Result<Self, ScenarioError> {
        let s = &loaded.scenario;
        let problem = match s.problem.kind {
            ProblemKind::Function => {
                let name = s.problem.function.as_deref().unwrap_or_default();
                let dim = s.problem.dimension.unwrap_or(0);
                let f = crate::functions::by_name(name, dim)
                    .map_err(|e| loaded.error("problem", "function", e.to_string()))?;
                ProblemInstance::Function(f)
            }
            ProblemKind::Biped => {
                let mut config = s.biped.clone().unwrap_or_default();
                // The robust objective's common random numbers come from
                // the scenario seed, never from a solver's stream.
                if config.robust.seed.is_none() {
                    config.robust.seed = Some(crate::seed::splitmix64(
                        s.experiment.seed ^ crate::seed::fnv1a("biped.robust"),
                    ));
                }
                let p = BipedProblem::new(config).map_err(|e| biped_error(&loaded, e))?;
                ProblemInstance::Biped(Box::new(p))
            }
        };
        let mut solvers = Vec::with_capacity(s.methods.len());
        for (i, m) in s.methods.iter().enumerate() {
            let solver = build_solver(m, &s.interpretation).map_err(|e| {
                // Option errors are about the shared [interpretation] table.
                match e.field {
                    ConfigField::Option(o) => loaded.error(
                        INTERPRETATION,
                        o.name(),
                        format!("{} (checked for method `{}`)", e.message, m.name),
                    ),
                    ConfigField::Method(f) => {
                        loaded.error(&format!("methods[{i}]"), f, e.message.clone())
                    }
                }
            })?;
            solvers.push(solver);
        }
        Ok(Self::assemble(loaded, problem, solvers))
    }

    /// Assemble an experiment from already-built parts, with solvers of the
    /// caller's own. A test hook (feature `test-hooks`).
    #[cfg(feature = "test-hooks")]
    pub fn from_parts(
        loaded: LoadedScenario,
        problem: ProblemInstance,
        solvers: Vec<Box<dyn Solver>>,
    ) -> Self {
        Self::assemble(loaded, problem, solvers)
    }

    fn assemble(
        loaded: LoadedScenario,
        problem: ProblemInstance,
        solvers: Vec<Box<dyn Solver>>,
    ) -> Self {
        assert_eq!(solvers.len(), loaded.scenario.methods.len());
        let hash = loaded.content_hash();
        Experiment {
            loaded,
            hash,
            problem,
            solvers,
        }
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.loaded.scenario
    }

    /// Every (method, run) job in output order.
    pub fn all_jobs(&self) -> Vec<super::Job> {
        let runs = self.scenario().experiment.runs;
        (0..self.scenario().methods.len())
            .flat_map(|m| (0..runs).map(move |r| super::Job { method: m, run: r }))
            .collect()
    }
}
