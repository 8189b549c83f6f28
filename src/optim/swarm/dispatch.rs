//! Where a step draws from: the wide stream of the generator's words (the
//! ChaCha8 blocks on vector registers, [`WideStream`]) where this CPU has
//! it, else the generator itself. The same numbers in the same order either
//! way, so the same bits; `tests/optim_draw_paths.rs` compares the paths.
//! The step itself is one portable copy: its AVX2 copies gained 2–3 % of a
//! run (docs/performance.md, "Hand-written vector copies") and were removed.

use super::state::SwarmState;
use super::SwarmSolver;
use crate::seed::{SearchRng, WideStream};

impl SwarmSolver {
    /// [`SwarmSolver::step`], drawing every factor first from the wide
    /// stream where the CPU has one: the same bits and the same generator
    /// state after it.
    pub(super) fn step_dispatch(&self, s: &mut SwarmState, rng: &mut SearchRng) {
        if WideStream::preferred().is_some() {
            self.step_drawn_first(s, &mut WideStream::new(rng));
        } else {
            self.step(s, rng);
        }
    }

    /// [`SwarmSolver::step_one`], with particle 0 (which draws the whole
    /// sweep's factors) reading the wide stream where the CPU has one, as
    /// [`SwarmSolver::step_dispatch`] does: the same bits, and the same
    /// generator state after it.
    pub(super) fn step_one_dispatch(&self, s: &mut SwarmState, rng: &mut SearchRng) {
        if s.cursor == 0 && WideStream::preferred().is_some() {
            self.step_one(s, &mut WideStream::new(rng));
        } else {
            self.step_one(s, rng);
        }
    }
}
