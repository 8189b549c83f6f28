//! The step-wise solver interface: state in, state out, so that a caller can
//! run, observe, stop and checkpoint a search.
//!
//! A generation is one `ask` (the positions to evaluate) followed by one
//! `tell` (their evaluations). The caller evaluates in between, so it decides
//! how (sequentially, on a thread pool, in sandboxed processes). The random
//! stream is passed in, never owned, so a checkpoint is `(state, rng)`.

use super::problem::{Bounds, Direction, Evaluation, Problem};
use crate::seed::SearchRng;
use serde::{Deserialize, Serialize};

/// The best position found so far, with its evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BestSoFar {
    /// The position.
    pub position: Vec<f64>,
    /// Its evaluation (value and tag).
    pub evaluation: Evaluation,
}

/// What every solver's state exposes to observers and to the runner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// Generations completed (ask + tell pairs).
    pub generation: usize,
    /// Objective evaluations so far.
    pub evaluations: usize,
    /// Best so far, once anything was evaluated.
    pub best: Option<BestSoFar>,
}

/// A non-finite value becomes [`Direction::worst`].
#[inline]
pub fn sanitize(v: f64, direction: Direction) -> f64 {
    if v.is_finite() {
        v
    } else {
        direction.worst()
    }
}

/// Update the best-so-far of `progress` with generation `positions` (flat,
/// particle-major) and their evaluations, and count them.
pub fn update_progress(
    progress: &mut Progress,
    direction: Direction,
    dim: usize,
    positions: &[f64],
    evaluations: &[Evaluation],
) {
    progress.generation += 1;
    progress.evaluations += evaluations.len();
    for (i, e) in evaluations.iter().enumerate() {
        let value = sanitize(e.value, direction);
        let better = match &progress.best {
            None => true,
            Some(b) => direction.better(value, b.evaluation.value),
        };
        // Only an improvement copies (the position and the tag).
        if better {
            let position = &positions[i * dim..(i + 1) * dim];
            match &mut progress.best {
                Some(b) => {
                    b.position.clear();
                    b.position.extend_from_slice(position);
                    b.evaluation.value = value;
                    b.evaluation.tag.clone_from(&e.tag);
                }
                None => {
                    progress.best = Some(BestSoFar {
                        position: position.to_vec(),
                        evaluation: Evaluation {
                            value,
                            tag: e.tag.clone(),
                        },
                    })
                }
            }
        }
    }
}

/// [`update_progress`] for the evaluations of one particle `x`: counted at
/// once, but the generation advances only when `completes_generation`.
pub fn update_progress_partial(
    progress: &mut Progress,
    direction: Direction,
    x: &[f64],
    evaluations: &[Evaluation],
    completes_generation: bool,
) {
    let before = progress.generation;
    update_progress(progress, direction, x.len(), x, evaluations);
    progress.generation = before + usize::from(completes_generation);
}

/// A search algorithm. Implementations are stateless; everything that
/// changes lives in [`SolverState`], which serialises for checkpoints.
pub trait Solver: Send + Sync {
    /// The initial state for a problem with these bounds and direction.
    fn init(&self, bounds: &Bounds, direction: Direction, rng: &mut SearchRng) -> SolverState;
    /// The positions to evaluate in the next generation, written row after
    /// row (particle-major) into `out`, which is cleared first; returns the
    /// number of rows. A caller that keeps `out` allocates nothing per
    /// generation.
    fn ask_into(&self, state: &mut SolverState, rng: &mut SearchRng, out: &mut Vec<f64>) -> usize;
    /// [`Solver::ask_into`] as one vector per row (allocates; for callers
    /// that want owned rows).
    fn ask(&self, state: &mut SolverState, rng: &mut SearchRng) -> Vec<Vec<f64>> {
        let mut flat = Vec::new();
        let rows = self.ask_into(state, rng, &mut flat);
        if rows == 0 {
            return Vec::new();
        }
        flat.chunks_exact(flat.len() / rows)
            .map(<[f64]>::to_vec)
            .collect()
    }
    /// Feed back the evaluations of the positions returned by the last `ask`,
    /// in the same order.
    fn tell(&self, state: &mut SolverState, evaluations: &[Evaluation], rng: &mut SearchRng);
    /// Whether the generation budget is used up.
    fn is_done(&self, state: &SolverState) -> bool;
}

/// The serialisable state of any solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverState {
    /// Counters and best-so-far.
    pub progress: Progress,
    /// The algorithm-specific part.
    pub inner: InnerState,
}

/// Algorithm-specific state.
///
/// This enum names each solver's state, so this file imports each
/// solver's `state.rs` (plain data, importing nothing from here), never
/// the algorithm that implements [`Solver`]: no circle. An enum, not a
/// `Box<dyn Any>`, so that a checkpoint is plain serde data and a solver
/// given a foreign state fails loudly.
// One state per run: the size difference between variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum InnerState {
    /// The five swarm methods (canonical PSO, variants 1-3, NEPSO).
    Swarm(super::swarm::state::SwarmState),
    /// CMA-ES (context baseline, not from the paper).
    Cmaes(super::cmaes::state::CmaState),
    /// Uniform random search (context baseline, not from the paper).
    Random(super::random_search::state::RandomState),
}

/// Run a solver to completion on a problem, calling `observe` after every
/// generation. The convenience loop for library users; the experiment runner
/// drives `ask`/`tell` itself to checkpoint between generations.
pub fn run_to_end<P: Problem + ?Sized>(
    solver: &dyn Solver,
    problem: &P,
    rng: &mut SearchRng,
    mut observe: impl FnMut(&SolverState),
) -> SolverState {
    let mut state = solver.init(problem.bounds(), problem.direction(), rng);
    // Reused across generations: no allocation per generation.
    let (mut xs, mut evals) = (Vec::new(), Vec::new());
    while !solver.is_done(&state) {
        solver.ask_into(&mut state, rng, &mut xs);
        problem.evaluate_rows(&xs, &mut evals);
        solver.tell(&mut state, &evals, rng);
        observe(&state);
    }
    state
}
