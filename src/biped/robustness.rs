//! Robustness of a gait: replay perturbed copies of a parameter vector.
//!
//! Draw `k` multiplies every component by `1 + rel z_ki` with `z_ki` a
//! standard normal, then clips it to the component's range. The draws are a
//! pure function of `(seed, k)`, so the first N draws do not depend on how
//! many are asked for, and the same seed gives the same vectors on any
//! number of threads. The same draws serve as the common random numbers of
//! the robust objective ([`super::RobustConfig`]).

use super::{BipedProblem, Outcome};
use crate::optim::Bounds;
use crate::seed::{splitmix64, SearchRng};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

// The limit of the copies is the configuration's (it owns the biped's
// limits); the replays check against it.
pub use super::config::{copies_over, MAX_COPIES};

/// What a replay perturbs and how often.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PerturbSpec {
    /// N, the number of perturbed copies.
    pub n: usize,
    /// R, the relative perturbation (0.01 = 1 %).
    pub rel: f64,
    /// The seed of the draws.
    pub seed: u64,
}

impl PerturbSpec {
    /// Check N (1 to [`MAX_COPIES`]) and R (in [0, 1]); the error names the
    /// field (`n` or `rel`).
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if self.n == 0 {
            return Err(("n", format!("got 0; allowed: 1 to {MAX_COPIES} copies")));
        }
        if let Some(msg) = copies_over(self.n) {
            return Err(("n", msg));
        }
        if !(self.rel.is_finite() && (0.0..=1.0).contains(&self.rel)) {
            return Err((
                "rel",
                format!(
                    "{}; allowed: a number in [0, 1]",
                    crate::optim::build::got(self.rel)
                ),
            ));
        }
        Ok(())
    }

    /// The setting of the robustness columns of `best-params.csv` and the
    /// Table 11 report: 20 draws at R = 0.01.
    pub fn report(seed: u64) -> Self {
        PerturbSpec {
            n: 20,
            rel: 0.01,
            seed,
        }
    }
}

/// The multipliers `1 + rel z_k` of draw `k` for a vector of `dim`
/// components.
pub fn multipliers(seed: u64, k: usize, dim: usize, rel: f64) -> Vec<f64> {
    let mut rng = SearchRng::seed_from_u64(splitmix64(seed ^ splitmix64(k as u64)));
    (0..dim)
        .map(|_| {
            let z: f64 = StandardNormal.sample(&mut rng);
            1.0 + rel * z
        })
        .collect()
}

/// Draw `k` of `x`: each component times its multiplier, clipped to `bounds`.
pub fn perturb(x: &[f64], bounds: &Bounds, m: &[f64]) -> Vec<f64> {
    x.iter()
        .zip(m)
        .enumerate()
        .map(|(i, (v, f))| (v * f).clamp(bounds.lower()[i], bounds.upper()[i]))
        .collect()
}

/// The N perturbed copies of `x`.
pub fn perturbed_copies(x: &[f64], bounds: &Bounds, spec: &PerturbSpec) -> Vec<Vec<f64>> {
    (0..spec.n)
        .map(|k| perturb(x, bounds, &multipliers(spec.seed, k, x.len(), spec.rel)))
        .collect()
}

/// Whether an outcome walks: eq. 28 and the torso more than 0.5 m forward.
pub fn walks(o: &Outcome) -> bool {
    o.tag == "eq28" && o.measurements.is_some_and(|m| m.torso_x > 0.5)
}

/// Count, fractions and fitness spread of a set of replays.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobustnessSummary {
    /// Number of draws.
    pub n: usize,
    /// Draws that stayed in eq. 28.
    pub eq28: usize,
    /// Draws that walk ([`walks`]).
    pub walks: usize,
    /// Smallest fitness.
    pub min: f64,
    /// Median fitness (mean of the two middle values for even N).
    pub median: f64,
    /// Largest fitness.
    pub max: f64,
}

impl RobustnessSummary {
    /// Summarise outcomes (NaN-free: failures carry the failure fitness).
    pub fn of(outcomes: &[Outcome]) -> Self {
        let v: Vec<f64> = outcomes.iter().map(|o| o.value).collect();
        let d = crate::stats::Describe::of(&v);
        RobustnessSummary {
            n: d.n,
            eq28: outcomes.iter().filter(|o| o.tag == "eq28").count(),
            walks: outcomes.iter().filter(|o| walks(o)).count(),
            min: d.min,
            median: d.median,
            max: d.max,
        }
    }

    /// Fraction of draws in eq. 28.
    pub fn eq28_fraction(&self) -> f64 {
        self.eq28 as f64 / self.n.max(1) as f64
    }

    /// Fraction of draws that walk.
    pub fn walk_fraction(&self) -> f64 {
        self.walks as f64 / self.n.max(1) as f64
    }
}

/// One replay: the perturbed vectors and their outcomes, in draw order.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// The perturbed vectors.
    pub params: Vec<Vec<f64>>,
    /// Their outcomes (nominal fitness of one episode each).
    pub outcomes: Vec<Outcome>,
}

impl Replay {
    /// The summary.
    pub fn summary(&self) -> RobustnessSummary {
        RobustnessSummary::of(&self.outcomes)
    }
}

/// Replay N perturbed copies of `x` on `problem`, in parallel, each
/// evaluated with the problem's isolation and its nominal (single-episode)
/// fitness.
pub fn replay(problem: &BipedProblem, x: &[f64], spec: &PerturbSpec) -> Replay {
    replay_with(problem, x, spec, &|| {})
}

/// [`replay`], calling `done` after each copy's episode (from the worker
/// threads, in completion order: a progress display). The outcomes are in
/// draw order whatever the order of completion.
pub fn replay_with(
    problem: &BipedProblem,
    x: &[f64],
    spec: &PerturbSpec,
    done: &(dyn Fn() + Sync),
) -> Replay {
    let params = perturbed_copies(x, problem.bounds_ref(), spec);
    let outcomes = params
        .par_iter()
        .map(|p| {
            let o = problem.nominal_outcome(p);
            done();
            o
        })
        .collect();
    Replay { params, outcomes }
}

/// One CSV row per draw: `draw,branch,fitness,torso_x,walks` and the
/// perturbed parameters at full precision.
pub fn replay_csv(names: &[String], rep: &Replay) -> String {
    use std::fmt::Write;
    let mut s = String::from("draw,branch,fitness,torso_x,walks");
    for n in names {
        s.push(',');
        s.push_str(n);
    }
    s.push('\n');
    for (k, (p, o)) in rep.params.iter().zip(&rep.outcomes).enumerate() {
        let tx = o.measurements.map(|m| format!("{:?}", m.torso_x));
        let _ = write!(
            s,
            "{k},{},{:?},{},{}",
            o.tag,
            o.value,
            tx.unwrap_or_default(),
            walks(o)
        );
        for v in p {
            let _ = write!(s, ",{v:?}");
        }
        s.push('\n');
    }
    s
}

/// The robust fitness of a set of K episode fitness values.
pub fn aggregate(values: &[f64], cfg: &super::RobustConfig) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    match cfg.aggregate {
        super::config::Aggregate::Mean => values.iter().sum::<f64>() / values.len() as f64,
        super::config::Aggregate::Quantile => {
            let mut v = values.to_vec();
            v.sort_by(f64::total_cmp);
            // Nearest rank: the ceil(q K)-th smallest (1-based), at least the first.
            let rank = ((cfg.quantile * v.len() as f64).ceil() as usize).clamp(1, v.len());
            v[rank - 1]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::biped::config::Aggregate;
    use crate::biped::RobustConfig;

    #[test]
    fn draws_are_a_prefix_and_clipped() {
        let b = Bounds::new(vec![0.0, -1.0], vec![1.0, 1.0]).unwrap();
        let x = [0.999, 0.5];
        let a = perturbed_copies(
            &x,
            &b,
            &PerturbSpec {
                n: 5,
                rel: 0.1,
                seed: 3,
            },
        );
        let c = perturbed_copies(
            &x,
            &b,
            &PerturbSpec {
                n: 8,
                rel: 0.1,
                seed: 3,
            },
        );
        assert_eq!(a[..], c[..5]);
        assert!(a.iter().all(|v| b.contains(v)));
        assert!(a.iter().any(|v| v[0] == 1.0), "some draw clips at the top");
        let d = perturbed_copies(
            &x,
            &b,
            &PerturbSpec {
                n: 5,
                rel: 0.1,
                seed: 4,
            },
        );
        assert_ne!(a, d);
    }

    #[test]
    fn aggregate_by_hand() {
        let mut c = RobustConfig::default();
        let v = [4.0, 1.0, 3.0, 2.0];
        assert_eq!(aggregate(&v, &c), 2.5);
        c.aggregate = Aggregate::Quantile;
        c.quantile = 0.25;
        assert_eq!(aggregate(&v, &c), 1.0);
        c.quantile = 0.5;
        assert_eq!(aggregate(&v, &c), 2.0);
        c.quantile = 1.0;
        assert_eq!(aggregate(&v, &c), 4.0);
        c.quantile = 0.0;
        assert_eq!(aggregate(&v, &c), 1.0);
    }
}
