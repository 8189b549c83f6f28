//! Method configuration as scenario files spell it (`[[methods]]` tables):
//! the algorithms, Table 5's defaults, and which interpretation options an
//! algorithm reads. [`super::build::build_solver`] checks a method and
//! builds its solver.
//!
//! Every parameter of the paper's Tables 5 and 10 is a [`MethodConfig`]
//! field; every place where Sections 3–4 leave the implementation open is a
//! named [`SwarmOptions`] field with a documented default (see
//! `docs/interpretations/optim.md`).
//!
//! A parameter left out takes Table 5's value ([`MethodConfig::with_defaults`]:
//! swarm 30, 50 generations, c1 = c2 = 1.7, K = 10, M = 300, variant 1's
//! alpha from the profile). Scenarios apply it when they are parsed, the
//! Python package and [`super::session::Session::with_defaults`] when they
//! build a run; [`super::build::build_solver`] itself still refuses a missing parameter,
//! so a caller that assembles a `MethodConfig` by hand is told what it left
//! out instead of getting a value it did not choose.

use super::options::SwarmOptions;
use super::profile::Profile;
use serde::{Deserialize, Serialize};

/// Which algorithm a method runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Algorithm {
    /// Canonical PSO, eq. (13) with a local best.
    Canonical,
    /// PSO variant 1, eq. (15): inertia `alpha` and a local best.
    Variant1,
    /// PSO variant 2, eq. (16): the global best.
    Variant2,
    /// PSO variant 3, the Gaussian swarm of eq. (17).
    Variant3,
    /// NEPSO, eq. (18) with the experience repository and eqs. (19)–(22).
    Nepso,
    /// CMA-ES baseline (NOT from the paper; context only).
    Cmaes,
    /// Uniform random search baseline (NOT from the paper; context only).
    Random,
}

impl Algorithm {
    /// All names accepted in scenario files.
    pub const NAMES: &'static str = "canonical, variant1, variant2, variant3, nepso, cmaes, random";

    /// The name a scenario file gives the algorithm (`canonical`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Canonical => "canonical",
            Algorithm::Variant1 => "variant1",
            Algorithm::Variant2 => "variant2",
            Algorithm::Variant3 => "variant3",
            Algorithm::Nepso => "nepso",
            Algorithm::Cmaes => "cmaes",
            Algorithm::Random => "random",
        }
    }

    /// The algorithm a scenario name stands for ([`Algorithm::NAMES`]).
    pub fn from_name(name: &str) -> Option<Algorithm> {
        Self::ALL.into_iter().find(|a| a.name() == name)
    }

    /// Every algorithm, the paper's five first, then the two baselines.
    pub const ALL: [Algorithm; 7] = [
        Algorithm::Canonical,
        Algorithm::Variant1,
        Algorithm::Variant2,
        Algorithm::Variant3,
        Algorithm::Nepso,
        Algorithm::Cmaes,
        Algorithm::Random,
    ];
}

/// Table 5's swarm size N.
pub const TABLE5_SWARM: usize = 30;
/// Table 5's "Max generation".
pub const TABLE5_GENERATIONS: usize = 50;
/// Table 5's learning factors c1 = c2.
pub const TABLE5_C: f64 = 1.7;
/// Table 5's sampling number K (NEPSO).
pub const TABLE5_K: usize = 10;
/// Table 5's repository size M (NEPSO).
pub const TABLE5_M: usize = 300;

fn table5_swarm() -> usize {
    TABLE5_SWARM
}

fn table5_generations() -> usize {
    TABLE5_GENERATIONS
}

/// One method of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MethodConfig {
    /// Label used in CSVs and figures (e.g. "NEPSO").
    pub name: String,
    /// The algorithm.
    pub algorithm: Algorithm,
    /// Swarm size N (population size lambda for CMA-ES, samples per
    /// generation for random search); Table 5's 30 when left out.
    #[serde(default = "table5_swarm")]
    pub swarm: usize,
    /// Generation budget ("Max generation" of Tables 5 and 10); Table 5's
    /// 50 when left out. Whether the initial swarm is one of them is
    /// [`SwarmOptions::initial_swarm`].
    #[serde(default = "table5_generations")]
    pub generations: usize,
    /// Cognition learning factor c1 (canonical, variants 1 and 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c1: Option<f64>,
    /// Social learning factor c2 (canonical, variants 1 and 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c2: Option<f64>,
    /// Inertia coefficient alpha (variant 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Sampling number K (NEPSO).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k: Option<usize>,
    /// Repository size M (NEPSO).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m: Option<usize>,
    /// Initial step size of CMA-ES as a fraction of the box width
    /// (default 0.3; not from the paper).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma0: Option<f64>,
}

impl MethodConfig {
    /// A method with only the common fields set; fill the algorithm's
    /// parameters afterwards.
    pub fn new(name: &str, algorithm: Algorithm, swarm: usize, generations: usize) -> Self {
        MethodConfig {
            name: name.to_string(),
            algorithm,
            swarm,
            generations,
            c1: None,
            c2: None,
            alpha: None,
            k: None,
            m: None,
            sigma0: None,
        }
    }

    /// Table 5 of the paper for one of the five PSO methods (swarm 30,
    /// 50 generations, c1 = c2 = 1.7, alpha = 1.66 as printed, K = 10,
    /// M = 300), labelled as in the scenario files. The baselines get the
    /// same swarm and budget. This is the literal profile's method;
    /// [`MethodConfig::paper`] takes the profile.
    pub fn table5(algorithm: Algorithm) -> Self {
        Self::paper(algorithm, Profile::Literal)
    }

    /// Table 5's method for `algorithm` under `profile` (variant 1's alpha
    /// is the profile's), labelled as in the scenario files ("NEPSO",
    /// "Canonical PSO", ...).
    pub fn paper(algorithm: Algorithm, profile: Profile) -> Self {
        let name = match algorithm {
            Algorithm::Canonical => "Canonical PSO",
            Algorithm::Variant1 => "PSO Variant 1",
            Algorithm::Variant2 => "PSO Variant 2",
            Algorithm::Variant3 => "PSO Variant 3",
            Algorithm::Nepso => "NEPSO",
            Algorithm::Cmaes => "CMA-ES (not in paper)",
            Algorithm::Random => "Random search (not in paper)",
        };
        Self::new(name, algorithm, TABLE5_SWARM, TABLE5_GENERATIONS).with_defaults(profile)
    }

    /// Fill every parameter the algorithm reads and `self` leaves out with
    /// Table 5's value: c1 = c2 = 1.7 (canonical, variants 1 and 2),
    /// variant 1's alpha from `profile` ([`Profile::variant1_alpha`]),
    /// K = 10 and M = 300 (NEPSO). A parameter that is set stays as it is,
    /// and so does one the algorithm does not read (so [`build_solver`](super::build_solver)
    /// still reports it). CMA-ES's `sigma0` is not the paper's and keeps
    /// its own default in [`build_solver`](super::build_solver).
    pub fn with_defaults(mut self, profile: Profile) -> Self {
        let fill_c = matches!(
            self.algorithm,
            Algorithm::Canonical | Algorithm::Variant1 | Algorithm::Variant2
        );
        if fill_c {
            self.c1 = self.c1.or(Some(TABLE5_C));
            self.c2 = self.c2.or(Some(TABLE5_C));
        }
        if self.algorithm == Algorithm::Variant1 {
            self.alpha = self.alpha.or(Some(profile.variant1_alpha()));
        }
        if self.algorithm == Algorithm::Nepso {
            self.k = self.k.or(Some(TABLE5_K));
            self.m = self.m.or(Some(TABLE5_M));
        }
        self
    }
}

/// The options `algorithm` reads, with every other field at its default:
/// two option sets with the same effective options give the same runs, so
/// a sweep runs such cells once. The list per algorithm mirrors what
/// `swarm.rs` reads (tested in `tests/sweep.rs`: changing a dropped field
/// changes no run).
pub fn effective_options(algorithm: Algorithm, o: &SwarmOptions) -> SwarmOptions {
    let d = SwarmOptions::default();
    let mut e = o.clone();
    let lbest = matches!(algorithm, Algorithm::Canonical | Algorithm::Variant1);
    if !lbest {
        e.topology = d.topology;
        e.ring_radius = d.ring_radius;
    }
    if algorithm != Algorithm::Nepso {
        e.bandwidth = d.bandwidth;
        e.bandwidth_h = d.bandwidth_h;
        e.sampling = d.sampling;
        e.e_best = d.e_best;
        e.when_full = d.when_full;
        e.nepso_rule = d.nepso_rule;
    }
    if matches!(algorithm, Algorithm::Cmaes | Algorithm::Random) {
        // The baselines read only the budget.
        e = SwarmOptions {
            initial_swarm: o.initial_swarm,
            ..d
        };
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn algorithm_names_are_the_scenario_names() {
        for a in Algorithm::ALL {
            let via_serde: Algorithm = toml::Value::String(a.name().into()).try_into().unwrap();
            assert_eq!(via_serde, a);
            assert_eq!(Algorithm::from_name(a.name()), Some(a));
            assert!(Algorithm::NAMES.contains(a.name()));
        }
        assert_eq!(Algorithm::from_name("pso"), None);
    }

    #[test]
    fn method_parses_from_toml() {
        let m: MethodConfig = toml::from_str(
            "name = \"NEPSO\"\nalgorithm = \"nepso\"\nswarm = 30\ngenerations = 50\nk = 10\nm = 300",
        )
        .unwrap();
        assert_eq!(m, MethodConfig::table5(Algorithm::Nepso));
        assert!(toml::from_str::<MethodConfig>(
            "name = \"x\"\nalgorithm = \"pso\"\nswarm = 30\ngenerations = 50"
        )
        .is_err());
        assert!(toml::from_str::<MethodConfig>(
            "name = \"x\"\nalgorithm = \"nepso\"\nswarm = 30\ngenerations = 50\nkk = 1"
        )
        .is_err());
    }
}
