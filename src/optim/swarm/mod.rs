//! The shared swarm core: positions, velocities, personal bests, local best
//! through a topology, global best, best so far, counters, velocity clamping
//! and bound handling. The five methods differ only in their
//! [`Rule`], which picks an
//! [`Update`](super::rules::Update) and its two attractors.
//!
//! * this file: the solver, its start and what it learns from an
//!   evaluation (the ask/tell of [`Solver`]);
//! * `state.rs`: what a run carries (positions, bests, the repository, the
//!   asynchronous sweep's plan) and the reused scratch buffers;
//! * `moves.rs`: one step of the rule (velocity, clamp, move, bounds),
//!   particle by particle or the whole flat swarm at once;
//! * `dispatch.rs`: the copies of the step compiled for AVX2 and the wide
//!   stream, chosen at run time (the same bits in every copy).

mod dispatch;
mod moves;
// `pub(crate)` so that `solver.rs` can name the state without the algorithm.
pub(crate) mod state;

pub use moves::{clamp_velocity, handle_bound};
pub use state::{Scratch, SwarmState, SweepFactors, SweepPlan};

use super::nepso::Repository;
use super::options::{InitialVelocity, SwarmOptions, UpdateOrder, VelocityClamp};
use super::problem::{Bounds, Direction, Evaluation};
use super::rules::{Draws, Rule};
use super::solver::{
    sanitize, update_progress, update_progress_partial, InnerState, Progress, Solver, SolverState,
};
use crate::seed::SearchRng;

/// A swarm method: the shared core plus one [`Rule`].
#[derive(Debug, Clone)]
pub struct SwarmSolver {
    rule: Rule,
    n: usize,
    total_asks: usize,
    options: SwarmOptions,
}

impl SwarmSolver {
    /// A solver with `n` particles and `total_asks` generations in all
    /// (initial swarm included).
    pub fn new(rule: Rule, n: usize, total_asks: usize, options: SwarmOptions) -> Self {
        SwarmSolver {
            rule,
            n,
            total_asks,
            options,
        }
    }

    /// The rule.
    pub fn rule(&self) -> Rule {
        self.rule
    }

    /// The swarm state inside a solver state.
    pub fn swarm(state: &SolverState) -> &SwarmState {
        match &state.inner {
            InnerState::Swarm(s) => s,
            other => panic!("swarm solver given a foreign state: {other:?}"),
        }
    }

    pub(super) fn swarm_mut(state: &mut SolverState) -> &mut SwarmState {
        match &mut state.inner {
            InnerState::Swarm(s) => s,
            other => panic!("swarm solver given a foreign state: {other:?}"),
        }
    }

    /// The initial swarm: positions uniform in the box, velocities per
    /// `initial_velocity`.
    pub fn init_swarm<D: Draws>(
        &self,
        bounds: &Bounds,
        direction: Direction,
        rng: &mut D,
    ) -> SwarmState {
        let dim = bounds.dim();
        let n = self.n;
        let lower = bounds.lower().to_vec();
        let upper = bounds.upper().to_vec();
        let mut positions = Vec::with_capacity(n * dim);
        for _ in 0..n {
            for d in 0..dim {
                positions.push(lower[d] + rng.uniform01() * (upper[d] - lower[d]));
            }
        }
        let mut velocities = vec![0.0; n * dim];
        if self.options.initial_velocity == InitialVelocity::Uniform {
            let f = match self.options.velocity_clamp {
                VelocityClamp::None => 1.0,
                VelocityClamp::Fraction(f) => f,
            };
            for i in 0..n {
                for d in 0..dim {
                    let w = upper[d] - lower[d];
                    velocities[i * dim + d] = f * w * (2.0 * rng.uniform01() - 1.0);
                }
            }
        }
        let repository = match self.rule {
            Rule::Nepso { m, .. } => Some(Repository::new(dim, m)),
            _ => None,
        };
        SwarmState {
            dim,
            n,
            pbest: positions.clone(),
            positions,
            velocities,
            pbest_value: vec![direction.worst(); n],
            gbest: 0,
            lower,
            upper,
            direction,
            asked: 0,
            pending: false,
            switched: false,
            repository,
            cursor: 0,
            sweep: None,
            scratch: Scratch::default(),
        }
    }

    /// Absorb the evaluations of the current positions.
    pub fn absorb(s: &mut SwarmState, values: &[f64]) {
        for (i, &raw) in values.iter().enumerate() {
            Self::absorb_particle(s, i, raw);
        }
        Self::update_gbest(s);
    }

    /// [`SwarmSolver::absorb`] from the evaluations themselves (no copy of
    /// their values).
    pub(super) fn absorb_evaluations(s: &mut SwarmState, evaluations: &[Evaluation]) {
        for (i, e) in evaluations.iter().enumerate() {
            Self::absorb_particle(s, i, e.value);
        }
        Self::update_gbest(s);
    }

    /// The gbest over every pbest, earlier particles first on ties.
    pub(super) fn update_gbest(s: &mut SwarmState) {
        for i in 0..s.n {
            if s.direction.better(s.pbest_value[i], s.pbest_value[s.gbest]) {
                s.gbest = i;
            }
        }
    }

    /// Absorb the evaluation of particle `i` alone: its pbest, the
    /// repository, and the gbest at once (the asynchronous update).
    pub fn absorb_one(s: &mut SwarmState, i: usize, raw: f64) {
        Self::absorb_particle(s, i, raw);
        if s.direction.better(s.pbest_value[i], s.pbest_value[s.gbest]) {
            s.gbest = i;
        }
    }

    /// Particle `i`'s pbest and its repository entry (not the gbest).
    pub(super) fn absorb_particle(s: &mut SwarmState, i: usize, raw: f64) {
        let dim = s.dim;
        let v = sanitize(raw, s.direction);
        if s.direction.better(v, s.pbest_value[i]) {
            s.pbest_value[i] = v;
            let (a, b) = (i * dim, (i + 1) * dim);
            s.pbest[a..b].copy_from_slice(&s.positions[a..b]);
        }
        if let Some(repo) = s.repository.as_mut() {
            let x = &s.positions[i * dim..(i + 1) * dim];
            let norm = &mut s.scratch.get_mut().sample;
            // Sized first, then written: a loop of `push`es does not vectorise.
            norm.resize(dim, 0.0);
            for (((n, &xd), &lo), &hi) in norm.iter_mut().zip(x).zip(&s.lower).zip(&s.upper) {
                *n = (xd - lo) / (hi - lo);
            }
            repo.push(norm, v);
        }
    }
}

impl Solver for SwarmSolver {
    fn init(&self, bounds: &Bounds, direction: Direction, rng: &mut SearchRng) -> SolverState {
        SolverState {
            progress: Progress {
                generation: 0,
                evaluations: 0,
                best: None,
            },
            inner: InnerState::Swarm(self.init_swarm(bounds, direction, rng)),
        }
    }

    /// Synchronous: every particle's position. Asynchronous: ONE particle's
    /// (the next of the sweep); a generation is then `n` ask/tell pairs.
    fn ask_into(&self, state: &mut SolverState, rng: &mut SearchRng, out: &mut Vec<f64>) -> usize {
        let s = Self::swarm_mut(state);
        assert!(!s.pending, "ask called twice without tell");
        s.pending = true;
        match self.options.update {
            UpdateOrder::Synchronous => {
                if s.asked > 0 {
                    self.step_dispatch(s, rng);
                }
                s.asked += 1;
                out.clear();
                out.extend_from_slice(&s.positions);
                s.n
            }
            UpdateOrder::Asynchronous => {
                // The first sweep evaluates the initial swarm as it is.
                if s.asked > 0 {
                    self.step_one_dispatch(s, rng);
                }
                out.clear();
                out.extend_from_slice(s.position(s.cursor));
                1
            }
        }
    }

    fn tell(&self, state: &mut SolverState, evaluations: &[Evaluation], _rng: &mut SearchRng) {
        let SolverState { progress, inner } = state;
        let s = match inner {
            InnerState::Swarm(s) => s,
            other => panic!("swarm solver given a foreign state: {other:?}"),
        };
        assert!(s.pending, "tell called without ask");
        s.pending = false;
        match self.options.update {
            UpdateOrder::Synchronous => {
                assert_eq!(
                    evaluations.len(),
                    s.n,
                    "tell needs one evaluation per asked position"
                );
                Self::absorb_evaluations(s, evaluations);
                update_progress(progress, s.direction, s.dim, &s.positions, evaluations);
            }
            UpdateOrder::Asynchronous => {
                assert_eq!(
                    evaluations.len(),
                    1,
                    "asynchronous tell takes one evaluation"
                );
                let i = s.cursor;
                Self::absorb_one(s, i, evaluations[0].value);
                let sweep_done = i + 1 == s.n;
                update_progress_partial(
                    progress,
                    s.direction,
                    s.position(i),
                    evaluations,
                    sweep_done,
                );
                s.cursor += 1;
                if sweep_done {
                    s.cursor = 0;
                    s.asked += 1;
                    // The factor buffers go back to the scratch, for reuse.
                    if let Some(f) = s.sweep.take().and_then(|p| p.factors) {
                        let buffers = s.scratch.get_mut();
                        (buffers.u1, buffers.u2) = (f.u1, f.u2);
                    }
                }
            }
        }
    }

    fn is_done(&self, state: &SolverState) -> bool {
        state.progress.generation >= self.total_asks
    }
}
