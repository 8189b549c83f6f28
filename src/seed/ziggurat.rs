//! The fast path of rand_distr's `StandardNormal`, inlined into
//! [`super::WideStream`]'s loops with the same bits.
//!
//! rand_distr 0.5 draws a normal with a 256-layer ziggurat. Its first step
//! takes one `next_u64`, `bits`: the layer is `i = bits & 0xff`, the
//! uniform is `u = f64::from_bits((bits >> 12) | 1024 << 52) - 3.0`
//! (in [-1, 1)), and `x = u * X[i]` is returned at once when
//! `|x| < X[i + 1]`, about 99 % of the time. Everything else (the wedges,
//! the tail) draws more words. rand_distr does not inline that function
//! into a caller's loop, so the Gaussian rules lost what the stream gains
//! (measured 1 % slower through the stream).
//!
//! Here the fast step is written out and the rest is left to rand_distr:
//! when [`Layers::fast`] does not accept, the caller lets rand_distr draw
//! from the same word on, so it decides and computes everything else.
//!
//! The layer table `X` is private to rand_distr. It is read back through
//! its public API, not copied: a probe generator hands `StandardNormal`
//! one chosen word, `u = 2^-20` in layer `i`, and the value returned from
//! that word alone is `2^-20 X[i]`, exact (a power-of-two scaling), so
//! `X[i]` is that value times `2^20`. Acceptance falls with `|u|`
//! (rounding is monotone), so the largest `|x|` that rand_distr accepts
//! at once in each layer is found by bisection over the mantissa, asking
//! rand_distr itself. Then the model is checked against rand_distr on
//! every layer: at both ends of `u`, around 0, and on both sides of the
//! bound, for `u` and `-u`. A layer that cannot be read (the last: its
//! `X[256]` is 0, it never accepts at once) is never accepted here; if
//! any check fails, none is. So whenever [`Layers::fast`] accepts,
//! rand_distr would have returned the same value from the same word, and
//! every other word is rand_distr's to decide. The tests compare both on
//! 200 000 random words and fail on a width off by one unit in the last
//! place or a bound off by one part in 10^9.

use super::splitmix64;
use rand::RngCore;
use rand_distr::{Distribution, StandardNormal};
use std::sync::OnceLock;

/// Layers of the ziggurat.
const LAYERS: usize = 256;
/// `1024 << 52`: the exponent that puts 52 random bits in [2, 4).
const EXP_ONE: u64 = 1024 << 52;
/// The largest mantissa.
const M_MAX: u64 = (1 << 52) - 1;
/// The mantissa of `u = 0`.
const M_ZERO: u64 = 1 << 51;
/// The probe's `u`, 2^-20: mantissa bits `2^51 + 2^31` under [`EXP_ONE`]
/// give `2 + 1 + 2^-20`, less 3.
const PROBE_MANTISSA: u64 = M_ZERO + (1 << 31);
const PROBE_U: f64 = 1.0 / (1u64 << 20) as f64;

/// The layer widths and acceptance bounds of the fast step.
#[derive(Debug)]
pub(super) struct Layers {
    /// `X[i]`, or 0 where not recovered.
    x: [f64; LAYERS],
    /// The largest `|x|` rand_distr accepts at once in layer `i`, or -1
    /// (never accepted here).
    bound: [f64; LAYERS],
}

impl Layers {
    /// The normal that rand_distr's `StandardNormal` returns from `bits`
    /// (one `next_u64`) without drawing more, if the fast step accepts; on
    /// `None` the caller must let rand_distr draw from this word on.
    #[inline(always)]
    pub(super) fn fast(&self, bits: u64) -> Option<f64> {
        let i = (bits & 0xff) as usize;
        let x = u_of(bits) * self.x[i];
        if x.abs() <= self.bound[i] {
            Some(x)
        } else {
            None
        }
    }

    /// How many layers the fast step serves (the rest go to rand_distr).
    #[cfg(test)]
    fn served(&self) -> usize {
        self.bound.iter().filter(|&&b| b >= 0.0).count()
    }
}

/// rand_distr's uniform in [-1, 1) from a word.
#[inline(always)]
fn u_of(bits: u64) -> f64 {
    f64::from_bits((bits >> 12) | EXP_ONE) - 3.0
}

/// The word of layer `i` with mantissa `m`.
fn word(i: usize, m: u64) -> u64 {
    ((m & M_MAX) << 12) | i as u64
}

/// `-u` for the `u` of mantissa `m` (exact: `u = m 2^-51 - 1`).
fn mirror(m: u64) -> u64 {
    (1 << 52) - m
}

/// The table, read back from rand_distr once per process (about 13 000
/// probe draws; a millisecond or two).
pub(super) fn layers() -> &'static Layers {
    static TABLE: OnceLock<Layers> = OnceLock::new();
    TABLE.get_or_init(read_back)
}

/// A generator that serves one chosen word, then SplitMix64 words (so
/// that rand_distr's slow paths end), and counts the words.
struct Probe {
    first: u64,
    calls: u64,
}

impl Probe {
    /// rand_distr's normal from `first`, and how many words it took.
    fn sample(first: u64) -> (f64, u64) {
        let mut p = Probe { first, calls: 0 };
        let x: f64 = StandardNormal.sample(&mut p);
        (x, p.calls)
    }

    /// Whether rand_distr returns from `first` alone.
    fn at_once(first: u64) -> bool {
        Probe::sample(first).1 == 1
    }
}

impl RngCore for Probe {
    fn next_u32(&mut self) -> u32 {
        self.next_u64() as u32
    }
    fn next_u64(&mut self) -> u64 {
        self.calls += 1;
        if self.calls == 1 {
            self.first
        } else {
            splitmix64(self.first ^ self.calls)
        }
    }
    fn fill_bytes(&mut self, dest: &mut [u8]) {
        for chunk in dest.chunks_mut(8) {
            let w = self.next_u64().to_le_bytes();
            chunk.copy_from_slice(&w[..chunk.len()]);
        }
    }
}

/// Recover `X` and the bounds, then check the model; see the module's
/// documentation.
fn read_back() -> Layers {
    let mut x = [0.0; LAYERS];
    let mut bound = [-1.0; LAYERS];
    for i in 0..LAYERS {
        let (v, calls) = Probe::sample(word(i, PROBE_MANTISSA));
        // Layer 255 never accepts at once (rand_distr's X[256] is 0).
        if calls != 1 || !v.is_finite() || v <= 0.0 {
            continue;
        }
        x[i] = v / PROBE_U;
        // Acceptance falls with |u| (rounding is monotone), so the largest
        // accepted mantissa above u = 0 is found by bisection.
        let lo = if Probe::at_once(word(i, M_MAX)) {
            M_MAX
        } else {
            let (mut lo, mut hi) = (PROBE_MANTISSA, M_MAX);
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if Probe::at_once(word(i, mid)) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            lo
        };
        bound[i] = (u_of(word(i, lo)) * x[i]).abs();
    }
    let layers = Layers { x, bound };
    if model_holds(&layers) {
        layers
    } else {
        Layers {
            x,
            bound: [-1.0; LAYERS],
        }
    }
}

/// Whether, on every served layer, the fast step and rand_distr agree on
/// whether a word is accepted at once and on the value: at both ends of
/// `u`, around 0, at the probe, and on both sides of the bound, for `u`
/// and `-u`.
fn model_holds(layers: &Layers) -> bool {
    for i in 0..LAYERS {
        if layers.bound[i] < 0.0 {
            continue;
        }
        // The largest mantissa accepted here, by bisection.
        let mine = |m: u64| layers.fast(word(i, m)).is_some();
        let (mut lo, mut hi) = (M_ZERO, M_MAX);
        if mine(hi) {
            lo = hi;
        } else {
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if mine(mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
        }
        let probes = [
            0,
            1,
            M_ZERO - 1,
            M_ZERO,
            M_ZERO + 1,
            PROBE_MANTISSA,
            lo,
            hi,
            mirror(lo),
            mirror(hi),
            M_MAX,
        ];
        for m in probes {
            let bits = word(i, m);
            let (theirs, calls) = Probe::sample(bits);
            match layers.fast(bits) {
                Some(mine) if calls != 1 || mine.to_bits() != theirs.to_bits() => return false,
                None if calls == 1 => return false,
                _ => {}
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn the_table_is_read_back_and_serves_all_but_the_last_layer() {
        let l = layers();
        assert_eq!(l.served(), LAYERS - 1, "layers served: {}", l.served());
        // rand_distr's widths decrease from the base strip's 3.91 to 0.
        assert!(l.x[0] > 3.9 && l.x[0] < 3.92, "X[0] = {}", l.x[0]);
        assert!(l.x.windows(2).all(|w| w[1] < w[0]));
    }

    #[test]
    fn fast_values_are_rand_distrs() {
        // Every accepted word gives rand_distr's value from that word alone;
        // about 99 % of random words are accepted.
        let l = layers();
        let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(77);
        let mut accepted = 0;
        let n = 200_000;
        for _ in 0..n {
            let bits: u64 = r.random();
            let (theirs, calls) = Probe::sample(bits);
            if let Some(mine) = l.fast(bits) {
                accepted += 1;
                assert_eq!(calls, 1, "word {bits:#x}");
                assert_eq!(mine.to_bits(), theirs.to_bits(), "word {bits:#x}");
            }
        }
        assert!(accepted > n * 98 / 100, "accepted {accepted} of {n}");
    }

    #[test]
    fn a_wrong_width_fails_the_check() {
        let good = layers();
        let mut x = good.x;
        x[37] = f64::from_bits(x[37].to_bits() + 1);
        let bad = Layers {
            x,
            bound: good.bound,
        };
        assert!(!model_holds(&bad));
        let mut bound = good.bound;
        bound[100] *= 1.0 + 1e-9;
        let bad = Layers { x: good.x, bound };
        assert!(!model_holds(&bad));
        let mut bound = good.bound;
        bound[200] *= 1.0 - 1e-9;
        let bad = Layers { x: good.x, bound };
        assert!(!model_holds(&bad));
    }
}
