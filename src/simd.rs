//! The hand-written vector copies of the optimiser floor, and a switch for
//! each. Four are left: the copies that gained less than 3 % of a run (the
//! kernel's AVX2 lane sums, the AVX2 copies of the synchronous and the
//! asynchronous step) were removed (docs/performance.md). Every copy gives the same bits as the portable code (tests compare
//! them on every CPU that can run them), so a switch changes only the time:
//! it exists so that a benchmark can measure what a copy gains
//! (`cargo bench --bench optimisers`, table in docs/performance.md), and so
//! that a suspicion of a copy can be checked by turning it off.
//!
//! `NEPSO_SIMD_OFF` (a comma-separated list of [`VectorCopy::name`]s, or
//! `all`) turns copies off for a whole process, e.g. a CPG search:
//! `NEPSO_SIMD_OFF=all nepso run ...`; the tests' and benchmarks' `set_enabled` does it at run time.

use std::sync::atomic::{AtomicU32, Ordering};

/// A hand-written vector copy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VectorCopy {
    /// ChaCha8 blocks on 512-bit registers and the AVX-512DQ conversion of
    /// words to floats (`seed::wide`).
    ChachaAvx512,
    /// ChaCha8 blocks two per 256-bit register and the two-halves
    /// conversion (`seed::wide`), on AVX2 CPUs without AVX-512.
    ChachaAvx2,
    /// The kernel smoother of eq. (22) compiled for AVX-512F and FMA
    /// (`optim::nepso`).
    KernelAvx512,
    /// The kernel smoother compiled for AVX2 and FMA.
    KernelAvx2,
}

impl VectorCopy {
    /// Every copy.
    pub const ALL: [VectorCopy; 4] = [
        VectorCopy::ChachaAvx512,
        VectorCopy::ChachaAvx2,
        VectorCopy::KernelAvx512,
        VectorCopy::KernelAvx2,
    ];

    /// Its name in `NEPSO_SIMD_OFF`.
    pub fn name(self) -> &'static str {
        match self {
            VectorCopy::ChachaAvx512 => "chacha-avx512",
            VectorCopy::ChachaAvx2 => "chacha-avx2",
            VectorCopy::KernelAvx512 => "kernel-avx512",
            VectorCopy::KernelAvx2 => "kernel-avx2",
        }
    }

    fn bit(self) -> u32 {
        1 << (self as u32)
    }
}

/// The copies switched off; `UNREAD` until `NEPSO_SIMD_OFF` was read.
static OFF: AtomicU32 = AtomicU32::new(UNREAD);
const UNREAD: u32 = u32::MAX;

/// The mask of `NEPSO_SIMD_OFF`.
fn from_env() -> u32 {
    std::env::var("NEPSO_SIMD_OFF").map_or(0, |v| parse(&v))
}

/// The mask of a list of copy names (unknown names are ignored: this is a
/// measuring aid, and a typo only leaves a copy on).
fn parse(v: &str) -> u32 {
    v.split(',')
        .map(str::trim)
        .flat_map(|n| {
            VectorCopy::ALL
                .into_iter()
                .filter(move |c| n == "all" || c.name() == n)
        })
        .fold(0, |m, c| m | c.bit())
}

fn mask() -> u32 {
    let m = OFF.load(Ordering::Relaxed);
    if m != UNREAD {
        return m;
    }
    let read = from_env();
    // A concurrent first reader computes the same value.
    let _ = OFF.compare_exchange(UNREAD, read, Ordering::Relaxed, Ordering::Relaxed);
    OFF.load(Ordering::Relaxed)
}

/// Whether `copy` may run (the CPU must still have its features).
#[inline]
pub fn enabled(copy: VectorCopy) -> bool {
    mask() & copy.bit() == 0
}

/// Switch `copy` on or off for the whole process (`NEPSO_SIMD_OFF` is the
/// user's switch). A test hook (feature `test-hooks`), for the benchmarks
/// that measure what a copy gains.
#[cfg(any(test, feature = "test-hooks"))]
pub fn set_enabled(copy: VectorCopy, on: bool) {
    let m = mask();
    let new = if on { m & !copy.bit() } else { m | copy.bit() };
    OFF.store(new, Ordering::Relaxed);
}

#[cfg(test)]
mod tests {
    use super::*;

    // The process-wide switch is not flipped here: other tests run in this
    // process at the same time (a switch changes only their time, but
    // they are timed by nobody; the benchmark flips it).
    #[test]
    fn names_parse_into_the_mask() {
        assert_eq!(parse(""), 0);
        assert_eq!(parse("nonsense"), 0);
        assert_eq!(parse("all"), (1 << VectorCopy::ALL.len()) - 1);
        assert_eq!(
            parse("kernel-avx2, chacha-avx2"),
            VectorCopy::KernelAvx2.bit() | VectorCopy::ChachaAvx2.bit()
        );
        let mut names: Vec<&str> = VectorCopy::ALL.iter().map(|c| c.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), VectorCopy::ALL.len());
    }
}
