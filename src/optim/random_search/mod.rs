//! Uniform random search: a context baseline, NOT from the paper. Every
//! generation draws `n` positions uniformly in the box.

// `pub(crate)` so that `solver.rs` can name the state without the algorithm.
pub(crate) mod state;

pub use state::RandomState;

use super::problem::{Bounds, Direction, Evaluation};
use super::rules::Draws;
use super::solver::update_progress;
use super::solver::{InnerState, Progress, Solver, SolverState};
use crate::seed::SearchRng;

/// Uniform random search with `n` samples per generation.
#[derive(Debug, Clone)]
pub struct RandomSearch {
    n: usize,
    total_asks: usize,
}

impl RandomSearch {
    /// `n` samples per generation, `total_asks` generations.
    pub fn new(n: usize, total_asks: usize) -> Self {
        RandomSearch { n, total_asks }
    }
}

impl Solver for RandomSearch {
    fn init(&self, bounds: &Bounds, direction: Direction, _rng: &mut SearchRng) -> SolverState {
        SolverState {
            progress: Progress {
                generation: 0,
                evaluations: 0,
                best: None,
            },
            inner: InnerState::Random(RandomState {
                lower: bounds.lower().to_vec(),
                upper: bounds.upper().to_vec(),
                direction,
                positions: Vec::new(),
                pending: false,
            }),
        }
    }

    fn ask_into(&self, state: &mut SolverState, rng: &mut SearchRng, out: &mut Vec<f64>) -> usize {
        let InnerState::Random(s) = &mut state.inner else {
            panic!("random search given a foreign state");
        };
        assert!(!s.pending, "ask called twice without tell");
        let dim = s.lower.len();
        s.positions.clear();
        for _ in 0..self.n {
            for d in 0..dim {
                s.positions
                    .push(s.lower[d] + rng.uniform01() * (s.upper[d] - s.lower[d]));
            }
        }
        s.pending = true;
        out.clear();
        out.extend_from_slice(&s.positions);
        self.n
    }

    fn tell(&self, state: &mut SolverState, evaluations: &[Evaluation], _rng: &mut SearchRng) {
        let SolverState { progress, inner } = state;
        let InnerState::Random(s) = inner else {
            panic!("random search given a foreign state");
        };
        assert!(s.pending, "tell called without ask");
        assert_eq!(evaluations.len(), self.n, "one evaluation per position");
        s.pending = false;
        update_progress(
            progress,
            s.direction,
            s.lower.len(),
            &s.positions,
            evaluations,
        );
    }

    fn is_done(&self, state: &SolverState) -> bool {
        state.progress.generation >= self.total_asks
    }
}
