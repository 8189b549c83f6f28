//! The copies of the step compiled for this CPU: AVX2 and FMA, with the
//! wide stream of the generator's words where the CPU has it. The same IEEE
//! operations in the same order in every copy (Rust never fuses or
//! reorders them), so the same bits; `tests/optim_draw_paths.rs` compares
//! every copy the CPU can run with the portable one.

use super::state::SwarmState;
use super::SwarmSolver;
use crate::seed::{SearchRng, WideStream};
use crate::simd::{enabled, VectorCopy};

impl SwarmSolver {
    /// [`SwarmSolver::step`] in its fastest copy for this CPU: the same
    /// bits and the same generator state after it in every copy.
    pub(super) fn step_dispatch(&self, s: &mut SwarmState, rng: &mut SearchRng) {
        if WideStream::preferred().is_none() {
            self.step(s, rng);
            return;
        }
        #[cfg(target_arch = "x86_64")]
        {
            if enabled(VectorCopy::StepAvx2)
                && std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("fma")
            {
                // SAFETY: the CPU has AVX2 and FMA (checked just above); the
                // stream picks a block function the CPU has (`preferred`).
                unsafe { self.step_wide(s, rng) };
                return;
            }
        }
        // The wide stream without the AVX2 copy of the step (only when that
        // copy is switched off: every vector CPU has AVX2).
        self.step_drawn_first(s, &mut WideStream::new(rng));
    }

    /// [`SwarmSolver::step_one`], at particle 0 (which draws the whole
    /// sweep's factors) from [`WideStream`] where the CPU has it, as
    /// [`SwarmSolver::step_dispatch`] does: the same bits, and the same
    /// generator state after it.
    pub(super) fn step_one_dispatch(&self, s: &mut SwarmState, rng: &mut SearchRng) {
        #[cfg(target_arch = "x86_64")]
        {
            if enabled(VectorCopy::AsyncStepAvx2)
                && std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("fma")
            {
                // SAFETY: the CPU has AVX2 and FMA (checked just above).
                unsafe { self.step_one_avx2(s, rng) };
                return;
            }
        }
        self.step_one_any(s, rng);
    }

    /// [`SwarmSolver::step_one_dispatch`]'s choice of source.
    #[inline(always)]
    pub(super) fn step_one_any(&self, s: &mut SwarmState, rng: &mut SearchRng) {
        if s.cursor == 0 && WideStream::preferred().is_some() {
            self.step_one(s, &mut WideStream::new(rng));
        } else {
            self.step_one(s, rng);
        }
    }

    /// [`SwarmSolver::step_one_any`] compiled for AVX2, as
    /// [`SwarmSolver::step_wide`] is: the sweep's normal draws at particle 0
    /// and each particle's move on 256-bit registers, the same IEEE
    /// operations in the same order, so the same bits.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn step_one_avx2(&self, s: &mut SwarmState, rng: &mut SearchRng) {
        self.step_one_any(s, rng);
    }

    /// [`SwarmSolver::step_drawn_first`] from the generator's own words
    /// sixteen blocks per refill ([`WideStream`]; `rng` moves past them at
    /// the end), compiled for AVX2 so the loops over components run on
    /// 256-bit registers: the same IEEE operations in the same order (Rust
    /// never fuses or reorders them), so the same bits. Not 512-bit: on
    /// this machine 512-bit floating-point code slowed the objective's
    /// `cos` around it by 9 % (perf samples), more than it saved.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn step_wide(&self, s: &mut SwarmState, rng: &mut SearchRng) {
        self.step_drawn_first(s, &mut WideStream::new(rng));
    }
}
