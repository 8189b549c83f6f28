//! The power of the adoption's two tests (reported, not decisive; the
//! method was written before the runs, docs/study-cpg.md "Adoption on
//! block D"):
//!
//! * T1, the design: the exact one-sided Fisher power at n against n
//!   seeds, NEPSO at its rate in the prior block's reading against each
//!   PSO at its rate pooled over the prior block and the `pooled` ones;
//!   and, once the block is in, the smallest NEPSO rate detectable with
//!   probability 0.8 against each PSO's count on it.
//! * T2: the fraction of [`T2_RESAMPLES`] resamples (n values drawn with
//!   replacement from the prior block's NEPSO finals and n from each
//!   PSO's) in which the exact one-sided Mann–Whitney test rejects at
//!   [`ALPHA`]: the power if the new block looks like the prior one.

use super::super::table11::{MethodScore, ReadingScore};
use super::rule::ALPHA;
use crate::seed::run_rng;
use crate::stats::{fisher_detectable_rate, fisher_power, mann_whitney_greater};
use rand::Rng;
use rayon::prelude::*;

/// How many resamples estimate T2's power.
pub(crate) const T2_RESAMPLES: usize = 2000;

/// The target power of the detectable rate.
pub(crate) const TARGET: f64 = 0.8;

/// The label of T2's resampling streams (with the method's label and the
/// resample's index: `seed::run_rng(block seed, "<label> <method>", i)`).
pub(crate) const T2_STREAM: &str = "adoption T2 power";

/// One line of `adoption-power.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct PowerRow {
    /// `T1` or `T2`.
    pub test: &'static str,
    /// The candidate the row is about, or `design` (before the block).
    pub candidate: String,
    /// The PSO.
    pub method: String,
    /// Seeds per method.
    pub seeds: usize,
    /// What the power assumes, in words.
    pub assumption: String,
    /// The power, where it is one number.
    pub power: Option<f64>,
    /// The smallest NEPSO eq. 28 rate detected with probability
    /// [`TARGET`] (T1 on the new block).
    pub detectable: Option<f64>,
}

fn nepso(s: &ReadingScore) -> Option<&MethodScore> {
    s.methods.iter().find(|m| m.is_nepso)
}

/// T1's design power: NEPSO at `prior`'s rate, each PSO at its count
/// pooled over `prior` and `pooled` (matched by label).
pub(crate) fn t1_design(
    prior: &ReadingScore,
    pooled: &[ReadingScore],
    seeds: usize,
) -> Vec<PowerRow> {
    let Some(n) = nepso(prior) else {
        return Vec::new();
    };
    let p1 = n.eq28_rate();
    prior
        .methods
        .iter()
        .filter(|m| !m.is_nepso)
        .map(|m| {
            let (mut k, mut total) = (m.eq28_runs(), m.runs.len());
            for other in pooled {
                if let Some(o) = other.methods.iter().find(|o| o.method == m.method) {
                    k += o.eq28_runs();
                    total += o.runs.len();
                }
            }
            let p0 = k as f64 / total.max(1) as f64;
            PowerRow {
                test: "T1",
                candidate: "design".into(),
                method: m.method.clone(),
                seeds,
                assumption: format!(
                    "NEPSO at {}/{} (`{}`), the PSO at {k}/{total} (pooled over {} block(s))",
                    n.eq28_runs(),
                    n.runs.len(),
                    prior.reading,
                    1 + pooled.len()
                ),
                power: Some(fisher_power(seeds as u64, p1, seeds as u64, p0, ALPHA)),
                detectable: None,
            }
        })
        .collect()
}

/// T1 on the new block: per PSO of `candidate`, the smallest NEPSO rate
/// detectable with probability [`TARGET`] against the PSO's count.
pub(crate) fn t1_detectable(candidate: &ReadingScore) -> Vec<PowerRow> {
    candidate
        .methods
        .iter()
        .filter(|m| !m.is_nepso)
        .map(|m| {
            let n = m.runs.len();
            PowerRow {
                test: "T1",
                candidate: candidate.reading.clone(),
                method: m.method.clone(),
                seeds: n,
                assumption: format!("the PSO at its count here, {}/{n}", m.eq28_runs()),
                power: None,
                detectable: fisher_detectable_rate(
                    n as u64,
                    n as u64,
                    m.eq28_rate(),
                    ALPHA,
                    TARGET,
                ),
            }
        })
        .collect()
}

/// T2's power by resampling `prior`'s finals `resamples` times
/// ([`T2_RESAMPLES`] in the study), `seeds` a side, streams seeded by
/// `block_seed`.
pub(crate) fn t2_resampled(
    prior: &ReadingScore,
    seeds: usize,
    block_seed: u64,
    resamples: usize,
) -> Vec<PowerRow> {
    let Some(n) = nepso(prior) else {
        return Vec::new();
    };
    let x = n.finals();
    prior
        .methods
        .iter()
        .filter(|m| !m.is_nepso)
        .map(|m| {
            let y = m.finals();
            let label = format!("{T2_STREAM} {}", m.method);
            let rejected = (0..resamples)
                .into_par_iter()
                .filter(|&i| {
                    let mut rng = run_rng(block_seed, &label, i as u64);
                    let mut draw = |v: &[f64]| -> Vec<f64> {
                        (0..seeds)
                            .map(|_| v[rng.random_range(0..v.len())])
                            .collect()
                    };
                    let (a, b) = (draw(&x), draw(&y));
                    mann_whitney_greater(&a, &b).1 < ALPHA
                })
                .count();
            PowerRow {
                test: "T2",
                candidate: "design".into(),
                method: m.method.clone(),
                seeds,
                assumption: format!(
                    "{seeds} finals drawn with replacement from NEPSO's {} and the PSO's {} of \
                     `{}` ({resamples} resamples)",
                    x.len(),
                    y.len(),
                    prior.reading
                ),
                power: Some(rejected as f64 / resamples as f64),
                detectable: None,
            }
        })
        .filter(|_| !x.is_empty())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::sweep::table11::RunEnd;

    fn method(name: &str, nepso: bool, values: &[(f64, bool)]) -> MethodScore {
        MethodScore {
            method: name.into(),
            is_nepso: nepso,
            runs: values
                .iter()
                .map(|&(value, eq28)| RunEnd {
                    value,
                    eq28,
                    first_eq28: None,
                    gait: None,
                })
                .collect(),
            paper: None,
            best_gait: None,
        }
    }

    fn reading(name: &str, methods: Vec<MethodScore>) -> ReadingScore {
        ReadingScore {
            reading: name.into(),
            fields: String::new(),
            profile: "custom".into(),
            methods,
            table69_fit: None,
        }
    }

    #[test]
    fn t1_pools_the_pso_counts_and_matches_fisher_power() {
        let prior = reading(
            "p",
            vec![
                method("V3", false, &[(1.0, true), (1.0, false)]),
                method("NEPSO", true, &[(2.0, true), (2.0, true)]),
            ],
        );
        let other = reading("q", vec![method("V3", false, &[(1.0, true), (1.0, true)])]);
        let rows = t1_design(&prior, &[other], 30);
        assert_eq!(rows.len(), 1);
        assert!(
            rows[0].assumption.contains("the PSO at 3/4"),
            "{}",
            rows[0].assumption
        );
        assert_eq!(rows[0].power, Some(fisher_power(30, 1.0, 30, 0.75, ALPHA)));
    }

    #[test]
    fn t2_is_certain_for_separated_samples_and_rare_for_equal_ones() {
        let high: Vec<(f64, bool)> = (0..20).map(|i| (100.0 + f64::from(i), true)).collect();
        let low: Vec<(f64, bool)> = (0..20).map(|i| (f64::from(i), false)).collect();
        let r = reading(
            "p",
            vec![method("V3", false, &low), method("NEPSO", true, &high)],
        );
        let rows = t2_resampled(&r, 10, 1444, 100);
        assert_eq!(rows[0].power, Some(1.0));
        let same = reading(
            "p",
            vec![method("V3", false, &low), method("NEPSO", true, &low)],
        );
        let p = t2_resampled(&same, 10, 1444, 100)[0].power.unwrap();
        // Resampling ties inflate nothing much: about ALPHA, not near 1.
        assert!(p < 0.15, "{p}");
        // The same streams: the same number.
        assert_eq!(t2_resampled(&same, 10, 1444, 100)[0].power, Some(p));
    }
}
