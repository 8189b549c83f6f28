//! CMA-ES, (mu/mu_w, lambda) with the standard default parameters of
//! Hansen's tutorial (arXiv:1604.00772, Table 1): a context baseline, NOT
//! from the paper. It works on coordinates normalised to [0, 1]; candidates
//! outside the box are repaired by clipping and the repaired points enter
//! the update (so the distribution follows what was evaluated). The initial
//! mean is uniform in the box, the initial step `sigma0` of the range.

// `pub(crate)` so that `solver.rs` can name the state without the algorithm.
pub(crate) mod state;

pub use state::CmaState;

use super::problem::{Bounds, Direction, Evaluation};
use super::rules::Draws;
use super::solver::{sanitize, update_progress};
use super::solver::{InnerState, Progress, Solver, SolverState};
use crate::seed::SearchRng;
use nalgebra::{DMatrix, SymmetricEigen};
use rand::Rng;
use rand_distr::StandardNormal;

/// The strategy parameters.
#[derive(Debug, Clone)]
pub struct CmaEs {
    lambda: usize,
    total_asks: usize,
    sigma0: f64,
}

struct Params {
    mu: usize,
    weights: Vec<f64>,
    mueff: f64,
    cc: f64,
    cs: f64,
    c1: f64,
    cmu: f64,
    damps: f64,
    chi_n: f64,
}

impl CmaEs {
    /// `lambda` candidates per generation, `total_asks` generations, initial
    /// step `sigma0` as a fraction of the box width.
    pub fn new(lambda: usize, total_asks: usize, sigma0: f64) -> Self {
        CmaEs {
            lambda,
            total_asks,
            sigma0,
        }
    }

    fn params(&self, n: usize) -> Params {
        let nf = n as f64;
        let mu = self.lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((self.lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mueff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        let c1 = 2.0 / ((nf + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nf + 2.0).powi(2) + mueff));
        let damps = 1.0 + 2.0 * (((mueff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        Params {
            mu,
            weights,
            mueff,
            cc,
            cs,
            c1,
            cmu,
            damps,
            chi_n,
        }
    }
}

/// `B` (row-major, columns are eigenvectors) and `D` (square roots of the
/// eigenvalues, floored) of a covariance. The products below are plain
/// loops, not nalgebra's (which dispatches to SIMD/FMA kernels at run time),
/// so CMA-ES gives the same bits on every CPU.
fn eigen(cov: &[f64], n: usize) -> (Vec<f64>, Vec<f64>) {
    let c = DMatrix::from_row_slice(n, n, cov);
    let e = SymmetricEigen::new(c);
    let d = e.eigenvalues.iter().map(|l| l.max(1e-30).sqrt()).collect();
    let mut b = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            b[i * n + j] = e.eigenvectors[(i, j)];
        }
    }
    (b, d)
}

fn state_mut(state: &mut SolverState) -> &mut CmaState {
    match &mut state.inner {
        InnerState::Cmaes(s) => s,
        _ => panic!("CMA-ES given a foreign state"),
    }
}

/// The mu best candidates' steps `(x - mean) / sigma`, and their weighted
/// sum `yw`.
fn selected_steps(s: &CmaState, order: &[usize], p: &Params) -> (Vec<Vec<f64>>, Vec<f64>) {
    let n = s.mean.len();
    let old = &s.mean;
    let ys: Vec<Vec<f64>> = order[..p.mu]
        .iter()
        .map(|&k| {
            (0..n)
                .map(|i| (s.candidates[k * n + i] - old[i]) / s.sigma)
                .collect()
        })
        .collect();
    let mut yw = vec![0.0; n];
    for (w, y) in p.weights.iter().zip(&ys) {
        for i in 0..n {
            yw[i] += w * y[i];
        }
    }
    (ys, yw)
}

/// The step-size path: `(1 - cs) ps + sqrt(cs (2 - cs) mueff) C^(-1/2) yw`,
/// with `C^(-1/2) yw = B D^-1 B^T yw` from the ask's decomposition (C has
/// not changed since).
fn step_size_path(s: &CmaState, p: &Params, yw: &[f64]) -> Vec<f64> {
    let n = s.mean.len();
    let (b, d) = (&s.basis, &s.scales);
    let mut bt_yw = vec![0.0; n];
    for j in 0..n {
        for i in 0..n {
            bt_yw[j] += b[i * n + j] * yw[i];
        }
        bt_yw[j] /= d[j];
    }
    let cs_f = (p.cs * (2.0 - p.cs) * p.mueff).sqrt();
    let mut ps = s.ps.clone();
    for i in 0..n {
        let mut v = 0.0;
        for j in 0..n {
            v += b[i * n + j] * bt_yw[j];
        }
        ps[i] = (1.0 - p.cs) * ps[i] + cs_f * v;
    }
    ps
}

/// The new covariance: the old one kept, plus the rank-one update of the
/// path `pc` and the rank-mu update of the selected steps.
fn covariance(s: &CmaState, p: &Params, ys: &[Vec<f64>], pc: &[f64], hs: f64) -> Vec<f64> {
    let n = s.mean.len();
    let keep = 1.0 - p.c1 - p.cmu + p.c1 * (1.0 - hs) * p.cc * (2.0 - p.cc);
    let mut new_c = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut rank_mu = 0.0;
            for (w, y) in p.weights.iter().zip(ys) {
                rank_mu += w * y[i] * y[j];
            }
            let v = keep * 0.5 * (s.cov[i * n + j] + s.cov[j * n + i])
                + p.c1 * pc[i] * pc[j]
                + p.cmu * rank_mu;
            // Symmetric by construction.
            new_c[i * n + j] = v;
            new_c[j * n + i] = v;
        }
    }
    new_c
}

impl Solver for CmaEs {
    fn init(&self, bounds: &Bounds, direction: Direction, rng: &mut SearchRng) -> SolverState {
        let n = bounds.dim();
        let mut cov = vec![0.0; n * n];
        for i in 0..n {
            cov[i * n + i] = 1.0;
        }
        let mean = (0..n).map(|_| rng.uniform01()).collect();
        SolverState {
            progress: Progress {
                generation: 0,
                evaluations: 0,
                best: None,
            },
            inner: InnerState::Cmaes(CmaState {
                lower: bounds.lower().to_vec(),
                upper: bounds.upper().to_vec(),
                direction,
                mean,
                sigma: self.sigma0,
                cov,
                ps: vec![0.0; n],
                pc: vec![0.0; n],
                basis: Vec::new(),
                scales: Vec::new(),
                candidates: Vec::new(),
                updates: 0,
                pending: false,
            }),
        }
    }

    fn ask_into(&self, state: &mut SolverState, rng: &mut SearchRng, out: &mut Vec<f64>) -> usize {
        let s = state_mut(state);
        assert!(!s.pending, "ask called twice without tell");
        let n = s.mean.len();
        let (b, d) = eigen(&s.cov, n);
        s.candidates.clear();
        s.basis.clone_from(&b);
        s.scales.clone_from(&d);
        let mut z = vec![0.0; n];
        out.clear();
        for _ in 0..self.lambda {
            for zi in z.iter_mut() {
                *zi = rng.sample(StandardNormal);
            }
            for i in 0..n {
                // y = B (D z)
                let mut y = 0.0;
                for j in 0..n {
                    y += b[i * n + j] * d[j] * z[j];
                }
                let u = (s.mean[i] + s.sigma * y).clamp(0.0, 1.0);
                s.candidates.push(u);
                out.push(s.lower[i] + u * (s.upper[i] - s.lower[i]));
            }
        }
        s.pending = true;
        self.lambda
    }

    fn tell(&self, state: &mut SolverState, evaluations: &[Evaluation], _rng: &mut SearchRng) {
        let SolverState { progress, inner } = state;
        let InnerState::Cmaes(s) = inner else {
            panic!("CMA-ES given a foreign state");
        };
        assert!(s.pending, "tell called without ask");
        assert_eq!(
            evaluations.len(),
            self.lambda,
            "one evaluation per candidate"
        );
        let n = s.mean.len();
        let p = self.params(n);
        let values: Vec<f64> = evaluations
            .iter()
            .map(|e| sanitize(e.value, s.direction))
            .collect();
        let mut order: Vec<usize> = (0..self.lambda).collect();
        order.sort_by(|&a, &b| match s.direction {
            Direction::Minimize => values[a].total_cmp(&values[b]),
            Direction::Maximize => values[b].total_cmp(&values[a]),
        });
        // Real-space positions for the best-so-far.
        let real: Vec<f64> = s
            .candidates
            .chunks(n)
            .flat_map(|u| (0..n).map(move |i| (i, u[i])))
            .map(|(i, u)| s.lower[i] + u * (s.upper[i] - s.lower[i]))
            .collect();
        update_progress(progress, s.direction, n, &real, evaluations);

        let old = &s.mean;
        let (ys, yw) = selected_steps(s, &order, &p);
        let mean: Vec<f64> = (0..n).map(|i| old[i] + s.sigma * yw[i]).collect();
        let ps = step_size_path(s, &p, &yw);
        let g = (s.updates + 1) as f64;
        let norm_ps = ps.iter().map(|v| v * v).sum::<f64>().sqrt();
        let hsig = norm_ps / (1.0 - (1.0 - p.cs).powf(2.0 * g)).sqrt() / p.chi_n
            < 1.4 + 2.0 / (n as f64 + 1.0);
        let hs = if hsig { 1.0 } else { 0.0 };
        let cc_f = hs * (p.cc * (2.0 - p.cc) * p.mueff).sqrt();
        let pc: Vec<f64> = (0..n)
            .map(|i| (1.0 - p.cc) * s.pc[i] + cc_f * yw[i])
            .collect();
        let new_c = covariance(s, &p, &ys, &pc, hs);
        let sigma = s.sigma * ((p.cs / p.damps) * (norm_ps / p.chi_n - 1.0)).exp();
        let ok = new_c.iter().all(|v| v.is_finite()) && sigma.is_finite() && sigma > 0.0;
        if ok {
            s.cov = new_c;
            // The box is [0, 1]^n: a step beyond its size is meaningless.
            s.sigma = sigma.min(1.0);
            s.ps = ps;
            s.pc = pc;
        }
        s.mean = mean.iter().map(|m| m.clamp(0.0, 1.0)).collect();
        s.updates += 1;
        s.pending = false;
    }

    fn is_done(&self, state: &SolverState) -> bool {
        state.progress.generation >= self.total_asks
    }
}
