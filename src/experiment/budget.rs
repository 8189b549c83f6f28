//! A scenario's budget set against the paper's protocol: Table 5 (swarm
//! 30, 50 generations, 50 runs per method, Tables 6–9) for the test
//! functions, Table 10 (swarm 50, variant 3 30, 50 generations, one search
//! per method, Table 11) for the CPG search. The line it makes is printed
//! above every table whose budget is not the paper's (`nepso run`,
//! `nepso reproduce`, the reports), so that a quick value is never read as
//! a reproduction of the paper's.
//!
//! This module owns the paper's protocol numbers that the method defaults
//! do not already own ([`crate::optim::config`] owns Table 5's swarm,
//! generations, c1, c2, K and M).

use super::scenario::Scenario;
use crate::optim::config::{TABLE5_GENERATIONS, TABLE5_SWARM};
use crate::optim::Algorithm;

/// Runs per method behind Tables 6–9 ("A total of 50 runs for each
/// method").
pub(crate) const TABLE5_RUNS: usize = 50;
/// Table 10's swarm size (every method but variant 3).
pub(crate) const TABLE10_SWARM: usize = 50;
/// Table 10's swarm size of PSO variant 3.
pub(crate) const TABLE10_VARIANT3_SWARM: usize = 30;
/// Table 10's "Max generation".
pub(crate) const TABLE10_GENERATIONS: usize = 50;
/// Table 10's sampling number K (NEPSO); the scenarios of the CPG search
/// write it out (`k = 10`).
pub(crate) const TABLE10_K: usize = 10;
/// Our T_pre when a scenario leaves it out (the paper gives none; the
/// biped's configuration owns it: docs/interpretations/biped.md).
pub(crate) fn default_t_pre() -> f64 {
    crate::biped::config::SimConfig::default().t_pre
}

/// The paper's protocol for one kind of experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PaperProtocol {
    /// Where it is printed.
    pub source: &'static str,
    /// The swarm size of every method but variant 3.
    pub swarm: usize,
    /// Variant 3's swarm size.
    pub variant3_swarm: usize,
    /// "Max generation".
    pub generations: usize,
    /// Runs (searches) per method behind the printed values.
    pub runs: usize,
}

impl PaperProtocol {
    /// Table 5 (the test functions).
    pub(crate) const TABLE5: PaperProtocol = PaperProtocol {
        source: "Table 5",
        swarm: TABLE5_SWARM,
        variant3_swarm: TABLE5_SWARM,
        generations: TABLE5_GENERATIONS,
        runs: TABLE5_RUNS,
    };
    /// Table 10 (the CPG parameter search).
    pub(crate) const TABLE10: PaperProtocol = PaperProtocol {
        source: "Table 10",
        swarm: TABLE10_SWARM,
        variant3_swarm: TABLE10_VARIANT3_SWARM,
        generations: TABLE10_GENERATIONS,
        runs: 1,
    };

    /// The protocol of a scenario's kind of experiment.
    pub(crate) fn of(s: &Scenario) -> PaperProtocol {
        if s.biped.is_some() {
            Self::TABLE10
        } else {
            Self::TABLE5
        }
    }

    /// The protocol in words: `Table 10, swarm 50 (variant 3 30), 50
    /// generations, one search per method`.
    pub(crate) fn describe(&self) -> String {
        let swarm = if self.variant3_swarm == self.swarm {
            format!("swarm {}", self.swarm)
        } else {
            format!("swarm {} (variant 3 {})", self.swarm, self.variant3_swarm)
        };
        let runs = if self.runs == 1 {
            "one search per method".to_string()
        } else {
            format!("{} runs per method", self.runs)
        };
        format!(
            "{}, {swarm}, {} generations, {runs}",
            self.source, self.generations
        )
    }
}

/// A method of the paper (not one of the context baselines CMA-ES and
/// random search).
fn is_paper_method(a: Algorithm) -> bool {
    !matches!(a, Algorithm::Cmaes | Algorithm::Random)
}

/// The budget of a scenario's paper methods (the context baselines CMA-ES
/// and random search are left out).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Budget {
    /// The swarm sizes of the paper methods but variant 3, in the
    /// scenario's order (empty when variant 3 is alone).
    pub other_swarms: Vec<usize>,
    /// Variant 3's swarm size, if it is in the scenario.
    pub variant3_swarm: Option<usize>,
    /// The largest "Max generation" of the paper methods.
    pub generations: usize,
    /// Runs per method.
    pub runs: usize,
    /// The biped's T_pre (s).
    pub t_pre: Option<f64>,
}

impl Budget {
    /// The budget of `s`.
    pub(crate) fn of(s: &Scenario) -> Budget {
        let paper = is_paper_method;
        let others: Vec<usize> = s
            .methods
            .iter()
            .filter(|m| paper(m.algorithm) && m.algorithm != Algorithm::Variant3)
            .map(|m| m.swarm)
            .collect();
        Budget {
            other_swarms: others,
            variant3_swarm: s
                .methods
                .iter()
                .find(|m| m.algorithm == Algorithm::Variant3)
                .map(|m| m.swarm),
            generations: s
                .methods
                .iter()
                .filter(|m| paper(m.algorithm))
                .map(|m| m.generations)
                .max()
                .unwrap_or(0),
            runs: s.experiment.runs,
            t_pre: s.biped.as_ref().map(|b| b.sim.t_pre),
        }
    }

    /// The swarm size of the paper methods but variant 3, if they agree.
    pub(crate) fn swarm(&self) -> Option<usize> {
        let first = *self.other_swarms.first()?;
        self.other_swarms
            .iter()
            .all(|&n| n == first)
            .then_some(first)
    }

    /// Whether this budget is smaller than `p` anywhere (a swarm, the
    /// generations or the runs): a quick budget.
    pub(crate) fn is_below(&self, p: &PaperProtocol) -> bool {
        self.other_swarms.iter().any(|&n| n < p.swarm)
            || self.variant3_swarm.is_some_and(|n| n < p.variant3_swarm)
            || self.generations < p.generations
            || self.runs < p.runs
            || self.t_pre.is_some_and(|t| t < default_t_pre())
    }

    /// Whether one search of this budget is the paper's (the same swarms
    /// and generations, at least its runs, our T_pre).
    pub(crate) fn is_papers(&self, p: &PaperProtocol) -> bool {
        self.other_swarms.iter().all(|&n| n == p.swarm)
            && self.variant3_swarm.is_none_or(|n| n == p.variant3_swarm)
            && self.generations == p.generations
            && self.runs >= p.runs
            && self.t_pre.is_none_or(|t| t == default_t_pre())
    }
}

/// The line above a table whose budget is not the paper's, e.g.
/// `quick budget: swarm 10 (variant 3 6), 10 generations, T_pre 3 s, 2
/// seeds (the paper: Table 10, swarm 50 (variant 3 30), 50 generations,
/// one search per method; its T_pre is not given, ours is 10 s)`; `None`
/// when one search of the scenario is the paper's.
pub(crate) fn budget_line(s: &Scenario) -> Option<String> {
    let p = PaperProtocol::of(s);
    let b = Budget::of(s);
    if b.other_swarms.is_empty() && b.variant3_swarm.is_none() {
        return Some(context_only_line(s, &b));
    }
    if b.is_papers(&p) {
        return None;
    }
    let mut parts = Vec::new();
    match (b.swarm(), b.variant3_swarm) {
        (Some(n), Some(v)) if n != v => parts.push(format!("swarm {n} (variant 3 {v})")),
        (Some(n), _) => parts.push(format!("swarm {n}")),
        (None, Some(v)) if b.other_swarms.is_empty() => {
            parts.push(format!("swarm {v} (variant 3 alone)"))
        }
        (None, Some(v)) => parts.push(format!("swarm: variant 3 {v}, the others differ")),
        (None, None) => parts.push("swarm: differs by method".into()),
    }
    parts.push(format!("{} generations", b.generations));
    if let Some(t) = b.t_pre {
        parts.push(format!("T_pre {t} s"));
    }
    let unit = if s.biped.is_some() { "seeds" } else { "runs" };
    parts.push(format!("{} {unit}", b.runs));
    let kind = if b.is_below(&p) {
        "quick budget"
    } else {
        "budget"
    };
    let t_pre = if s.biped.is_some() {
        format!("; its T_pre is not given, ours is {} s", default_t_pre())
    } else {
        String::new()
    };
    Some(format!(
        "{kind}: {} (the paper: {}{t_pre}); the paper's values (column `paper*`) are at its budget, not this one",
        parts.join(", "),
        p.describe()
    ))
}

/// The line of a scenario without a method of the paper (context rows
/// only, e.g. CMA-ES and random search): each method's own budget, since
/// there is no paper budget to set it against.
fn context_only_line(s: &Scenario, b: &Budget) -> String {
    let mut parts: Vec<String> = s
        .methods
        .iter()
        .map(|m| format!("{} {} × {} generations", m.name, m.swarm, m.generations))
        .collect();
    if let Some(t) = b.t_pre {
        parts.push(format!("T_pre {t} s"));
    }
    let unit = if s.biped.is_some() { "seeds" } else { "runs" };
    parts.push(format!("{} {unit}", b.runs));
    format!(
        "budget: no method of the paper, context rows only: {}",
        parts.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::LoadedScenario;
    use std::path::Path;

    fn scenario(rel: &str) -> Scenario {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        LoadedScenario::load(&root.join(rel)).unwrap().scenario
    }

    #[test]
    fn the_quick_cpg_search_names_table_10() {
        let line = budget_line(&scenario("scenarios/quick/fig17-cpg-search.toml")).unwrap();
        assert_eq!(
            line,
            "quick budget: swarm 10 (variant 3 6), 10 generations, T_pre 3 s, 2 seeds (the paper: \
             Table 10, swarm 50 (variant 3 30), 50 generations, one search per method; its T_pre \
             is not given, ours is 10 s); the paper's values (column `paper*`) are at its budget, \
             not this one"
        );
    }

    #[test]
    fn the_quick_tables_name_table_5_and_the_full_ones_have_no_line() {
        let line = budget_line(&scenario("scenarios/quick/table8-griewank.toml")).unwrap();
        assert!(line.starts_with("quick budget: "), "{line}");
        assert!(
            line.contains("(the paper: Table 5, swarm 30, 50 generations, 50 runs per method)"),
            "{line}"
        );
        for full in [
            "scenarios/table8-griewank.toml",
            "scenarios/paper-fit/table8-griewank.toml",
            "scenarios/fig17-cpg-search.toml",
            "scenarios/paper-fit/fig17-cpg-search.toml",
        ] {
            assert_eq!(budget_line(&scenario(full)), None, "{full}");
        }
    }

    #[test]
    fn context_rows_alone_get_their_own_budget() {
        let line = budget_line(&scenario("scenarios/cpg-study/adoption-context.toml")).unwrap();
        assert_eq!(
            line,
            "budget: no method of the paper, context rows only: CMA-ES (not in paper) 13 × 192 \
             generations, Random search (not in paper) 50 × 50 generations, T_pre 10 s, 30 seeds"
        );
    }

    #[test]
    fn a_variant_3_alone_is_not_said_to_differ_from_others() {
        let alone = budget_line(&scenario(
            "scenarios/cpg-study/variant3-swarm50-block-a.toml",
        ));
        let alone = alone.unwrap();
        assert!(
            alone.starts_with("budget: swarm 50 (variant 3 alone), 50 generations"),
            "{alone}"
        );
        let mut mixed = scenario("scenarios/paper-fit/fig17-cpg-search.toml");
        mixed.methods[0].swarm = 40; // canonical 40, the other PSOs 50
        let mixed = budget_line(&mixed).unwrap();
        assert!(
            mixed.contains("swarm: variant 3 30, the others differ"),
            "{mixed}"
        );
    }
}
