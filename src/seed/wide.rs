//! The search generator's stream sixteen ChaCha8 blocks at a time.
//!
//! [`WideStream`] borrows a [`SearchRng`] for a stretch of draws (one
//! synchronous swarm step), serves exactly the 32-bit words the generator
//! itself would have served, in the same order, and on drop moves the
//! generator past the words it served (`set_word_pos`). Everything drawn
//! through it, and everything drawn from the generator afterwards, is
//! therefore bit for bit what drawing from the generator directly gives.
//!
//! Why: rand_chacha computes four blocks per refill, and the generator's
//! buffer is checked at every draw, so a step's draws cannot run as one
//! loop. The stream computes sixteen blocks per refill and converts a
//! whole step's uniform draws from its buffer in one loop
//! ([`WideStream::unit_f64_pairs`]). Two vector copies:
//! * AVX-512F/VL/DQ: four blocks per 512-bit register, each rotation one
//!   instruction (`vprold`), and DQ's conversion from 64-bit integers;
//! * AVX2 (the AMD EPYC machines here have no AVX-512): two blocks per
//!   256-bit register, the rotations by 16 and 8 as byte shuffles, and the
//!   conversion as the exact two-halves sum (the integers have 53 bits).
//!
//! Without AVX2 the stream is not used (see [`WideStream::fastest`]); the
//! portable block function below exists so that tests can check the word
//! order on any machine.

use super::ziggurat::{self, Layers};
use super::SearchRng;
use rand::{Rng, RngCore};
use rand_distr::StandardNormal;

/// Blocks per refill.
const BLOCKS: usize = 16;
/// Words per block.
const BLOCK_WORDS: usize = 16;
/// Words per refill.
const WORDS: usize = BLOCKS * BLOCK_WORDS;
/// "expand 32-byte k".
const SIGMA: [u32; 4] = [0x6170_7865, 0x3320_646e, 0x7962_2d32, 0x6b20_6574];
/// ChaCha8: four double rounds.
const DOUBLE_ROUNDS: usize = 4;

/// Which block function a stream uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// Scalar Rust, any CPU (for tests).
    Portable,
    /// AVX2, two blocks per register.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// AVX-512F, four blocks per register (and AVX-512DQ/VL for the
    /// conversion to floats).
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

/// A borrowed [`SearchRng`] read sixteen blocks at a time. Implements
/// [`RngCore`] with the generator's own word semantics: `next_u32` takes
/// one word, `next_u64` two (the first is the low half), `fill_bytes`
/// `ceil(len / 4)` words, little-endian.
pub struct WideStream<'a> {
    rng: &'a mut SearchRng,
    kernel: Kernel,
    key: [u32; 8],
    nonce: [u32; 2],
    /// Block counter of `buf[0]`.
    block: u64,
    /// Index of the next word to serve; `WORDS` when `buf` is used up.
    pos: usize,
    /// Whether `buf` holds the blocks from `block` on.
    filled: bool,
    buf: [u32; WORDS],
}

impl<'a> WideStream<'a> {
    /// The fastest block function this CPU has, if it has a vector one:
    /// AVX-512 (F, VL and DQ for the conversion to floats), else AVX2.
    /// Without either a caller should draw from the generator directly.
    pub fn fastest() -> Option<Kernel> {
        #[cfg(target_arch = "x86_64")]
        {
            // Every AVX-512 CPU has AVX2; checked anyway, since the vector
            // copies enable it.
            if !std::is_x86_feature_detected!("avx2") {
                return None;
            }
            if std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx512vl")
                && std::is_x86_feature_detected!("avx512dq")
            {
                return Some(Kernel::Avx512);
            }
            Some(Kernel::Avx2)
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            None
        }
    }

    /// Whether this CPU can run `kernel` (no allocation: checked at every
    /// step's stream).
    fn can_run(kernel: Kernel) -> bool {
        match kernel {
            Kernel::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => Self::fastest().is_some(),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => Self::fastest() == Some(Kernel::Avx512),
        }
    }

    /// Every block function this CPU can run, the portable one first (for
    /// tests that compare them all).
    pub fn kernels() -> Vec<Kernel> {
        let mut k = vec![Kernel::Portable];
        #[cfg(target_arch = "x86_64")]
        k.extend(
            [Kernel::Avx2, Kernel::Avx512]
                .into_iter()
                .filter(|&c| Self::can_run(c)),
        );
        k
    }

    /// The vector block function to use: the fastest this CPU has among
    /// those switched on ([`crate::simd`]); `None` without one (a caller
    /// then draws from the generator directly).
    pub fn preferred() -> Option<Kernel> {
        use crate::simd::{enabled, VectorCopy};
        match Self::fastest()? {
            Kernel::Avx512 if enabled(VectorCopy::ChachaAvx512) => Some(Kernel::Avx512),
            Kernel::Portable => None,
            _ => enabled(VectorCopy::ChachaAvx2).then_some(Kernel::Avx2),
        }
    }

    /// The stream with the preferred block function ([`Self::preferred`]).
    pub fn new(rng: &'a mut SearchRng) -> Self {
        Self::with_kernel(rng, Self::preferred().unwrap_or(Kernel::Portable))
    }

    /// The stream with a chosen block function (for tests and benchmarks).
    /// Panics if the CPU lacks it.
    pub fn with_kernel(rng: &'a mut SearchRng, kernel: Kernel) -> Self {
        assert!(
            Self::can_run(kernel),
            "this CPU cannot run the {kernel:?} block function"
        );
        let seed = rng.get_seed();
        let mut key = [0u32; 8];
        for (k, c) in key.iter_mut().zip(seed.chunks_exact(4)) {
            *k = u32::from_le_bytes([c[0], c[1], c[2], c[3]]);
        }
        let stream = rng.get_stream();
        let word = rng.get_word_pos();
        // The counter is 64 bits (a 68-bit word position); it wraps, as the
        // generator's does.
        let block = (word / BLOCK_WORDS as u128) as u64;
        WideStream {
            kernel,
            key,
            nonce: [stream as u32, (stream >> 32) as u32],
            block,
            pos: (word % BLOCK_WORDS as u128) as usize,
            filled: false,
            buf: [0; WORDS],
            rng,
        }
    }

    /// Word position (in the generator's stream) of the next word served.
    fn word_pos(&self) -> u128 {
        u128::from(self.block) * BLOCK_WORDS as u128 + self.pos as u128
    }

    /// Make `buf[pos]` valid: compute the blocks it lies in.
    #[cold]
    fn refill(&mut self) {
        if self.filled {
            // `pos == WORDS`: move on to the next sixteen blocks.
            self.block = self.block.wrapping_add(BLOCKS as u64);
            self.pos -= WORDS;
        }
        match self.kernel {
            Kernel::Portable => blocks_portable(&self.key, self.nonce, self.block, &mut self.buf),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `with_kernel` checked that the CPU has AVX2.
            Kernel::Avx2 => unsafe {
                blocks_avx2(&self.key, self.nonce, self.block, &mut self.buf)
            },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `with_kernel` checked that the CPU has AVX-512F, VL and DQ.
            Kernel::Avx512 => unsafe {
                blocks_avx512(&self.key, self.nonce, self.block, &mut self.buf)
            },
        }
        self.filled = true;
    }

    /// `next_u64` across a refill, out of line so the common case stays
    /// small enough to inline into the callers' loops (the ziggurat's).
    #[cold]
    #[inline(never)]
    fn next_u64_slow(&mut self) -> u64 {
        let lo = self.next_u32();
        let hi = self.next_u32();
        (u64::from(hi) << 32) | u64::from(lo)
    }

    /// `|z|` of a `StandardNormal` draw, as `rng.sample(StandardNormal)`
    /// gives it: the ziggurat's fast step inline, and
    /// rand_distr itself from the same word on when that step does not
    /// accept (about 1 % of draws) or the word straddles a refill.
    #[inline(always)]
    pub fn abs_normal(&mut self) -> f64 {
        self.abs_normal_with(ziggurat::layers())
    }

    /// [`WideStream::abs_normal`] with the table already at hand.
    #[inline(always)]
    fn abs_normal_with(&mut self, layers: &Layers) -> f64 {
        if self.filled && self.pos + 1 < WORDS {
            let bits = (u64::from(self.buf[self.pos + 1]) << 32) | u64::from(self.buf[self.pos]);
            if let Some(x) = layers.fast(bits) {
                self.pos += 2;
                return x.abs();
            }
        }
        self.abs_normal_slow()
    }

    /// rand_distr's whole ziggurat, from the next word on.
    #[cold]
    #[inline(never)]
    fn abs_normal_slow(&mut self) -> f64 {
        let z: f64 = self.sample(StandardNormal);
        z.abs()
    }

    /// `u1[j] = |z|` then `u2[j] = |z|` for each `j`, the same draws as
    /// [`WideStream::abs_normal`] one after the other.
    #[inline(always)]
    pub fn abs_normal_pairs(&mut self, u1: &mut [f64], u2: &mut [f64]) {
        let layers = ziggurat::layers();
        for (p, q) in u1.iter_mut().zip(u2.iter_mut()) {
            *p = self.abs_normal_with(layers);
            *q = self.abs_normal_with(layers);
        }
    }

    /// `u1[j]` then `u2[j]` for each `j`, as `rng.random::<f64>()` draws
    /// them one after the other (rand's `StandardUniform` for f64: the top
    /// 53 bits of a `next_u64`, times 2^-53). Straight from the buffer,
    /// four pairs per pass with AVX-512; only a pair that straddles a
    /// refill is drawn word by word.
    #[inline(always)]
    pub fn unit_f64_pairs(&mut self, u1: &mut [f64], u2: &mut [f64]) {
        let m = u1.len().min(u2.len());
        let mut j = 0;
        while j < m {
            if !self.filled || self.pos >= WORDS {
                self.refill();
            }
            // Whole pairs (four words) left in the buffer.
            let take = ((WORDS - self.pos) / 4).min(m - j);
            if take == 0 {
                u1[j] = unit_f64(self.next_u64());
                u2[j] = unit_f64(self.next_u64());
                j += 1;
                continue;
            }
            let w = &self.buf[self.pos..self.pos + 4 * take];
            let (o1, o2) = (&mut u1[j..j + take], &mut u2[j..j + take]);
            match self.kernel {
                Kernel::Portable => unit_pairs_portable(w, o1, o2),
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `with_kernel` checked AVX2.
                Kernel::Avx2 => unsafe { unit_pairs_avx2(w, o1, o2) },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `with_kernel` checked AVX-512F, VL and DQ.
                Kernel::Avx512 => unsafe { unit_pairs_avx512(w, o1, o2) },
            }
            self.pos += 4 * take;
            j += take;
        }
    }
}

/// `o1[k]`, `o2[k]` from words `4k..4k + 4` of `w` (two `next_u64`s each).
#[inline(always)]
fn unit_pairs_portable(w: &[u32], o1: &mut [f64], o2: &mut [f64]) {
    for k in 0..o1.len().min(o2.len()) {
        let a = (u64::from(w[4 * k + 1]) << 32) | u64::from(w[4 * k]);
        let b = (u64::from(w[4 * k + 3]) << 32) | u64::from(w[4 * k + 2]);
        o1[k] = unit_f64(a);
        o2[k] = unit_f64(b);
    }
}

/// [`unit_pairs_portable`] with AVX-512DQ/VL's conversion from 64-bit
/// integers on 256-bit registers: four pairs per pass. The same values: the
/// 53-bit integers convert exactly, and the scaling is the same product.
///
/// # Safety
/// The CPU must support AVX2, AVX-512F, AVX-512VL and AVX-512DQ; `w` must
/// hold `4 * min(o1.len(), o2.len())` words.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx512f,avx512vl,avx512dq")]
unsafe fn unit_pairs_avx512(w: &[u32], o1: &mut [f64], o2: &mut [f64]) {
    use std::arch::x86_64::*;
    const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
    let n = o1.len().min(o2.len());
    assert!(w.len() >= 4 * n);
    let scale = _mm256_set1_pd(SCALE);
    let mut k = 0;
    while k + 4 <= n {
        // SAFETY: words 4k..4k + 16 and outputs k..k + 4 are in bounds
        // (checked by the loop condition and the assert); unaligned access.
        unsafe {
            // As u64 lanes: [a_k, b_k, a_k+1, b_k+1], [a_k+2, b_k+2, ...].
            let x0 = _mm256_loadu_si256(w.as_ptr().add(4 * k) as *const __m256i);
            let x1 = _mm256_loadu_si256(w.as_ptr().add(4 * k + 8) as *const __m256i);
            // [a_k, a_k+2, a_k+1, a_k+3], then in order.
            let a = _mm256_permute4x64_epi64::<0b11_01_10_00>(_mm256_unpacklo_epi64(x0, x1));
            let b = _mm256_permute4x64_epi64::<0b11_01_10_00>(_mm256_unpackhi_epi64(x0, x1));
            let fa = _mm256_mul_pd(scale, _mm256_cvtepu64_pd(_mm256_srli_epi64::<11>(a)));
            let fb = _mm256_mul_pd(scale, _mm256_cvtepu64_pd(_mm256_srli_epi64::<11>(b)));
            _mm256_storeu_pd(o1.as_mut_ptr().add(k), fa);
            _mm256_storeu_pd(o2.as_mut_ptr().add(k), fb);
        }
        k += 4;
    }
    unit_pairs_portable(&w[4 * k..], &mut o1[k..n], &mut o2[k..n]);
}

/// [`unit_pairs_portable`] with AVX2: four pairs per pass. AVX2 has no
/// conversion from 64-bit integers, so each 53-bit integer `u` is split
/// into `hi = u >> 32` and the low 32 bits, each put under a magic
/// exponent (`2^84 + hi 2^32` and `2^52 + lo`, both exact), and
/// `(2^84 + hi 2^32 - (2^84 + 2^52)) + (2^52 + lo)` is formed: every step
/// is exact (the operands and the results are integers below 2^85 with at
/// most 53 significant bits), so the sum is `u` itself, as the portable
/// conversion gives. The scaling is the same product.
///
/// # Safety
/// The CPU must support AVX2; `w` must hold `4 * min(o1.len(), o2.len())`
/// words.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn unit_pairs_avx2(w: &[u32], o1: &mut [f64], o2: &mut [f64]) {
    use std::arch::x86_64::*;
    const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
    let n = o1.len().min(o2.len());
    assert!(w.len() >= 4 * n);
    let scale = _mm256_set1_pd(SCALE);
    let magic_lo = _mm256_set1_epi64x(0x4330_0000_0000_0000); // 2^52
    let magic_hi = _mm256_set1_epi64x(0x4530_0000_0000_0000); // 2^84
    let magic_both = _mm256_set1_pd(f64::from_bits(0x4530_0000_0010_0000)); // 2^84 + 2^52
    let to_f64 = |u: __m256i| {
        let lo = _mm256_blend_epi32::<0b1010_1010>(u, magic_lo);
        let hi = _mm256_or_si256(_mm256_srli_epi64::<32>(u), magic_hi);
        let h = _mm256_sub_pd(_mm256_castsi256_pd(hi), magic_both);
        _mm256_mul_pd(scale, _mm256_add_pd(h, _mm256_castsi256_pd(lo)))
    };
    let mut k = 0;
    while k + 4 <= n {
        // SAFETY: words 4k..4k + 16 and outputs k..k + 4 are in bounds
        // (checked by the loop condition and the assert); unaligned access.
        unsafe {
            // As u64 lanes: [a_k, b_k, a_k+1, b_k+1], [a_k+2, b_k+2, ...].
            let x0 = _mm256_loadu_si256(w.as_ptr().add(4 * k) as *const __m256i);
            let x1 = _mm256_loadu_si256(w.as_ptr().add(4 * k + 8) as *const __m256i);
            // [a_k, a_k+2, a_k+1, a_k+3], then in order.
            let a = _mm256_permute4x64_epi64::<0b11_01_10_00>(_mm256_unpacklo_epi64(x0, x1));
            let b = _mm256_permute4x64_epi64::<0b11_01_10_00>(_mm256_unpackhi_epi64(x0, x1));
            let fa = to_f64(_mm256_srli_epi64::<11>(a));
            let fb = to_f64(_mm256_srli_epi64::<11>(b));
            _mm256_storeu_pd(o1.as_mut_ptr().add(k), fa);
            _mm256_storeu_pd(o2.as_mut_ptr().add(k), fb);
        }
        k += 4;
    }
    unit_pairs_portable(&w[4 * k..], &mut o1[k..n], &mut o2[k..n]);
}

/// rand's `StandardUniform` f64 from one `next_u64`: `2^-53 (x >> 11)`,
/// in `[0, 1)` (the draws that straddle a refill, and the portable copy).
#[inline(always)]
fn unit_f64(x: u64) -> f64 {
    const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
    SCALE * (x >> 11) as f64
}

impl Drop for WideStream<'_> {
    fn drop(&mut self) {
        // The generator continues right after the last word served. This
        // also runs when a panic unwinds through the step.
        let pos = self.word_pos();
        self.rng.set_word_pos(pos);
    }
}

impl RngCore for WideStream<'_> {
    #[inline(always)]
    fn next_u32(&mut self) -> u32 {
        if !self.filled || self.pos >= WORDS {
            self.refill();
        }
        let w = self.buf[self.pos];
        self.pos += 1;
        w
    }

    #[inline(always)]
    fn next_u64(&mut self) -> u64 {
        if self.filled && self.pos + 1 < WORDS {
            let (lo, hi) = (self.buf[self.pos], self.buf[self.pos + 1]);
            self.pos += 2;
            return (u64::from(hi) << 32) | u64::from(lo);
        }
        self.next_u64_slow()
    }

    fn fill_bytes(&mut self, dest: &mut [u8]) {
        for chunk in dest.chunks_mut(4) {
            let w = self.next_u32().to_le_bytes();
            chunk.copy_from_slice(&w[..chunk.len()]);
        }
    }
}

/// One ChaCha quarter round on words `a, b, c, d` of `x`.
#[inline(always)]
fn quarter(x: &mut [u32; 16], a: usize, b: usize, c: usize, d: usize) {
    x[a] = x[a].wrapping_add(x[b]);
    x[d] = (x[d] ^ x[a]).rotate_left(16);
    x[c] = x[c].wrapping_add(x[d]);
    x[b] = (x[b] ^ x[c]).rotate_left(12);
    x[a] = x[a].wrapping_add(x[b]);
    x[d] = (x[d] ^ x[a]).rotate_left(8);
    x[c] = x[c].wrapping_add(x[d]);
    x[b] = (x[b] ^ x[c]).rotate_left(7);
}

/// Sixteen ChaCha8 blocks from counter `block` on, block after block, in
/// scalar Rust (the reference the vector copy is tested against).
pub(super) fn blocks_portable(key: &[u32; 8], nonce: [u32; 2], block: u64, out: &mut [u32; WORDS]) {
    for (j, o) in out.chunks_exact_mut(BLOCK_WORDS).enumerate() {
        let ctr = block.wrapping_add(j as u64);
        let mut input = [0u32; 16];
        input[..4].copy_from_slice(&SIGMA);
        input[4..12].copy_from_slice(key);
        input[12] = ctr as u32;
        input[13] = (ctr >> 32) as u32;
        input[14] = nonce[0];
        input[15] = nonce[1];
        let mut x = input;
        for _ in 0..DOUBLE_ROUNDS {
            quarter(&mut x, 0, 4, 8, 12);
            quarter(&mut x, 1, 5, 9, 13);
            quarter(&mut x, 2, 6, 10, 14);
            quarter(&mut x, 3, 7, 11, 15);
            quarter(&mut x, 0, 5, 10, 15);
            quarter(&mut x, 1, 6, 11, 12);
            quarter(&mut x, 2, 7, 8, 13);
            quarter(&mut x, 3, 4, 9, 14);
        }
        for ((o, &w), &i) in o.iter_mut().zip(&x).zip(&input) {
            *o = w.wrapping_add(i);
        }
    }
}

/// ChaCha's double rounds in both SIMD copies: a column round, then the
/// diagonal round (rows b, c, d rotated left by 1, 2, 3 words within each
/// block's 128-bit lane, the round, and back). `$qr` is the copy's quarter
/// round over its `$groups` register groups, `$shuffle` its 32-bit
/// shuffle within a lane: one text, so the two copies cannot drift apart.
#[cfg(target_arch = "x86_64")]
macro_rules! double_rounds {
    ($qr:ident, $shuffle:ident, $groups:expr, $b:ident, $c:ident, $d:ident) => {
        for _ in 0..DOUBLE_ROUNDS {
            $qr!();
            for g in 0..$groups {
                $b[g] = $shuffle::<0b00_11_10_01>($b[g]);
                $c[g] = $shuffle::<0b01_00_11_10>($c[g]);
                $d[g] = $shuffle::<0b10_01_00_11>($d[g]);
            }
            $qr!();
            for g in 0..$groups {
                $b[g] = $shuffle::<0b10_01_00_11>($b[g]);
                $c[g] = $shuffle::<0b01_00_11_10>($c[g]);
                $d[g] = $shuffle::<0b00_11_10_01>($d[g]);
            }
        }
    };
}

/// [`blocks_portable`] with AVX2: each register holds one row of two
/// blocks (a 128-bit lane per block), four such groups run interleaved
/// (two passes of eight blocks), the rotations by 16 and 8 are byte
/// shuffles and those by 12 and 7 two shifts and an or, and each block's
/// sixteen words are stored in order by exchanging 128-bit lanes.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) unsafe fn blocks_avx2(
    key: &[u32; 8],
    nonce: [u32; 2],
    block: u64,
    out: &mut [u32; WORDS],
) {
    use std::arch::x86_64::*;
    /// Groups of two blocks per pass.
    const GROUPS: usize = 4;
    const PASSES: usize = BLOCKS / (2 * GROUPS);
    let row = |w: &[u32]| {
        _mm256_broadcastsi128_si256(_mm_set_epi32(
            w[3] as i32,
            w[2] as i32,
            w[1] as i32,
            w[0] as i32,
        ))
    };
    let a0 = row(&SIGMA);
    let b0 = row(&key[..4]);
    let c0 = row(&key[4..]);
    // Byte orders of the rotations left by 16 and by 8 within each word.
    let rot16 = _mm256_broadcastsi128_si256(_mm_set_epi8(
        13, 12, 15, 14, 9, 8, 11, 10, 5, 4, 7, 6, 1, 0, 3, 2,
    ));
    let rot8 = _mm256_broadcastsi128_si256(_mm_set_epi8(
        14, 13, 12, 15, 10, 9, 8, 11, 6, 5, 4, 7, 2, 1, 0, 3,
    ));
    let nonce64 = (u64::from(nonce[1]) << 32) | u64::from(nonce[0]);
    let dst = out.as_mut_ptr() as *mut __m256i;
    for pass in 0..PASSES {
        // Row d of group g: per lane j, the 64-bit counter of its block,
        // then the nonce; the 64-bit adds carry into the high word as the
        // generator's counter does.
        let mut d0 = [_mm256_setzero_si256(); GROUPS];
        for (g, d) in d0.iter_mut().enumerate() {
            let c = block.wrapping_add((2 * (pass * GROUPS + g)) as u64);
            *d = _mm256_set_epi64x(
                nonce64 as i64,
                c.wrapping_add(1) as i64,
                nonce64 as i64,
                c as i64,
            );
        }
        let (mut a, mut b, mut c, mut d) = ([a0; GROUPS], [b0; GROUPS], [c0; GROUPS], d0);
        macro_rules! qr {
            () => {
                for g in 0..GROUPS {
                    a[g] = _mm256_add_epi32(a[g], b[g]);
                    d[g] = _mm256_shuffle_epi8(_mm256_xor_si256(d[g], a[g]), rot16);
                    c[g] = _mm256_add_epi32(c[g], d[g]);
                    let x = _mm256_xor_si256(b[g], c[g]);
                    b[g] = _mm256_or_si256(_mm256_slli_epi32::<12>(x), _mm256_srli_epi32::<20>(x));
                    a[g] = _mm256_add_epi32(a[g], b[g]);
                    d[g] = _mm256_shuffle_epi8(_mm256_xor_si256(d[g], a[g]), rot8);
                    c[g] = _mm256_add_epi32(c[g], d[g]);
                    let x = _mm256_xor_si256(b[g], c[g]);
                    b[g] = _mm256_or_si256(_mm256_slli_epi32::<7>(x), _mm256_srli_epi32::<25>(x));
                }
            };
        }
        double_rounds!(qr, _mm256_shuffle_epi32, GROUPS, b, c, d);
        for g in 0..GROUPS {
            let ra = _mm256_add_epi32(a[g], a0);
            let rb = _mm256_add_epi32(b[g], b0);
            let rc = _mm256_add_epi32(c[g], c0);
            let rd = _mm256_add_epi32(d[g], d0[g]);
            // Block 2k + j of this pass = lanes j of a, b, c, d.
            let k = pass * GROUPS + g;
            // SAFETY: `out` holds BLOCKS = 2 * GROUPS * PASSES blocks of
            // 64 bytes (two registers each); unaligned stores.
            unsafe {
                _mm256_storeu_si256(dst.add(4 * k), _mm256_permute2x128_si256::<0x20>(ra, rb));
                _mm256_storeu_si256(
                    dst.add(4 * k + 1),
                    _mm256_permute2x128_si256::<0x20>(rc, rd),
                );
                _mm256_storeu_si256(
                    dst.add(4 * k + 2),
                    _mm256_permute2x128_si256::<0x31>(ra, rb),
                );
                _mm256_storeu_si256(
                    dst.add(4 * k + 3),
                    _mm256_permute2x128_si256::<0x31>(rc, rd),
                );
            }
        }
    }
}

/// [`blocks_portable`] with AVX-512F: each register holds one row of four
/// blocks (a 128-bit lane per block), four such groups run interleaved for
/// instruction-level parallelism, the rotations are single instructions
/// (`vprold`), and a 4 x 4 transpose of 128-bit lanes writes each block's
/// sixteen words in order. Integer work only: unlike 512-bit
/// floating-point code, it did not slow the objective's `cos` measurably
/// (perf: 5489 against 5437 samples, while the block function itself took
/// 324 samples against 586 for the same rounds on 256-bit registers).
///
/// # Safety
/// The CPU must support AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
pub(super) unsafe fn blocks_avx512(
    key: &[u32; 8],
    nonce: [u32; 2],
    block: u64,
    out: &mut [u32; WORDS],
) {
    use std::arch::x86_64::*;
    const GROUPS: usize = BLOCKS / 4;
    // One row of the input, the same in each block's 128-bit lane.
    let row = |w: &[u32]| {
        _mm512_broadcast_i32x4(_mm_set_epi32(
            w[3] as i32,
            w[2] as i32,
            w[1] as i32,
            w[0] as i32,
        ))
    };
    let a0 = row(&SIGMA);
    let b0 = row(&key[..4]);
    let c0 = row(&key[4..]);
    // Row d of group g: per lane j, the 64-bit counter block + 4g + j, then
    // the nonce; the 64-bit adds carry into the high word as the
    // generator's counter does.
    let nonce64 = (u64::from(nonce[1]) << 32) | u64::from(nonce[0]);
    let mut d0 = [_mm512_setzero_si512(); GROUPS];
    for (g, d) in d0.iter_mut().enumerate() {
        let c = block.wrapping_add(4 * g as u64);
        *d = _mm512_set_epi64(
            nonce64 as i64,
            c.wrapping_add(3) as i64,
            nonce64 as i64,
            c.wrapping_add(2) as i64,
            nonce64 as i64,
            c.wrapping_add(1) as i64,
            nonce64 as i64,
            c as i64,
        );
    }
    let (mut a, mut b, mut c, mut d) = ([a0; GROUPS], [b0; GROUPS], [c0; GROUPS], d0);
    macro_rules! qr {
        () => {
            for g in 0..GROUPS {
                a[g] = _mm512_add_epi32(a[g], b[g]);
                d[g] = _mm512_rol_epi32::<16>(_mm512_xor_si512(d[g], a[g]));
                c[g] = _mm512_add_epi32(c[g], d[g]);
                b[g] = _mm512_rol_epi32::<12>(_mm512_xor_si512(b[g], c[g]));
                a[g] = _mm512_add_epi32(a[g], b[g]);
                d[g] = _mm512_rol_epi32::<8>(_mm512_xor_si512(d[g], a[g]));
                c[g] = _mm512_add_epi32(c[g], d[g]);
                b[g] = _mm512_rol_epi32::<7>(_mm512_xor_si512(b[g], c[g]));
            }
        };
    }
    double_rounds!(qr, _mm512_shuffle_epi32, GROUPS, b, c, d);
    let dst = out.as_mut_ptr() as *mut __m512i;
    for g in 0..GROUPS {
        let ra = _mm512_add_epi32(a[g], a0);
        let rb = _mm512_add_epi32(b[g], b0);
        let rc = _mm512_add_epi32(c[g], c0);
        let rd = _mm512_add_epi32(d[g], d0[g]);
        // 4 x 4 transpose of 128-bit lanes: block j = lanes j of a, b, c, d.
        let t0 = _mm512_shuffle_i32x4::<0b01_00_01_00>(ra, rb);
        let t1 = _mm512_shuffle_i32x4::<0b11_10_11_10>(ra, rb);
        let t2 = _mm512_shuffle_i32x4::<0b01_00_01_00>(rc, rd);
        let t3 = _mm512_shuffle_i32x4::<0b11_10_11_10>(rc, rd);
        // SAFETY: `out` holds BLOCKS = 4 * GROUPS blocks of 64 bytes;
        // unaligned stores.
        unsafe {
            _mm512_storeu_si512(
                dst.add(4 * g),
                _mm512_shuffle_i32x4::<0b10_00_10_00>(t0, t2),
            );
            _mm512_storeu_si512(
                dst.add(4 * g + 1),
                _mm512_shuffle_i32x4::<0b11_01_11_01>(t0, t2),
            );
            _mm512_storeu_si512(
                dst.add(4 * g + 2),
                _mm512_shuffle_i32x4::<0b10_00_10_00>(t1, t3),
            );
            _mm512_storeu_si512(
                dst.add(4 * g + 3),
                _mm512_shuffle_i32x4::<0b11_01_11_01>(t1, t3),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// `n` words from the generator itself, from word position `start`.
    fn reference(seed: u64, stream: u64, start: u128, n: usize) -> Vec<u32> {
        let mut r = SearchRng::seed_from_u64(seed);
        r.set_stream(stream);
        r.set_word_pos(start);
        (0..n).map(|_| r.next_u32()).collect()
    }

    fn kernels() -> Vec<Kernel> {
        WideStream::kernels()
    }

    #[test]
    fn words_equal_the_generators() {
        // Positions inside a block, at a refill boundary, and just before
        // the 64-bit block counter wraps (the carry into word 13).
        let starts: [u128; 6] = [0, 5, 63, 256 + 17, 1 << 40, (1u128 << 68) - 40];
        for kernel in kernels() {
            for &start in &starts {
                for stream in [0u64, 0x0123_4567_89ab_cdef] {
                    let want = reference(11, stream, start, 700);
                    let mut r = SearchRng::seed_from_u64(11);
                    r.set_stream(stream);
                    r.set_word_pos(start);
                    let got: Vec<u32> = {
                        let mut w = WideStream::with_kernel(&mut r, kernel);
                        (0..700).map(|_| w.next_u32()).collect()
                    };
                    assert_eq!(got, want, "{kernel:?} from word {start}, stream {stream}");
                    // The generator resumes right after the words served.
                    let next = reference(11, stream, start.wrapping_add(700) % (1 << 68), 3);
                    let resumed: Vec<u32> = (0..3).map(|_| r.next_u32()).collect();
                    assert_eq!(resumed, next, "{kernel:?} resume from {start}");
                }
            }
        }
    }

    #[test]
    fn mixed_draws_match_in_order() {
        // u64 at an odd word position straddles a refill; floats, normals
        // and bytes all take the generator's words in the same order.
        for kernel in kernels() {
            let mut a = SearchRng::seed_from_u64(5);
            let mut b = SearchRng::seed_from_u64(5);
            let mut want = Vec::new();
            let mut got = Vec::new();
            {
                let mut w = WideStream::with_kernel(&mut b, kernel);
                for i in 0..2000 {
                    match i % 5 {
                        0 => {
                            want.push(u64::from(a.next_u32()));
                            got.push(u64::from(w.next_u32()));
                        }
                        1 | 2 => {
                            want.push(a.next_u64());
                            got.push(w.next_u64());
                        }
                        3 => {
                            let (x, y): (f64, f64) = (
                                a.sample(rand_distr::StandardNormal),
                                w.sample(rand_distr::StandardNormal),
                            );
                            want.push(x.to_bits());
                            got.push(y.to_bits());
                        }
                        _ => {
                            let (mut x, mut y) = ([0u8; 7], [0u8; 7]);
                            a.fill_bytes(&mut x);
                            w.fill_bytes(&mut y);
                            want.push(u64::from_le_bytes([
                                x[0], x[1], x[2], x[3], x[4], x[5], x[6], 0,
                            ]));
                            got.push(u64::from_le_bytes([
                                y[0], y[1], y[2], y[3], y[4], y[5], y[6], 0,
                            ]));
                        }
                    }
                }
            }
            assert_eq!(got, want, "{kernel:?}");
            assert_eq!(a.next_u64(), b.next_u64(), "{kernel:?}: resumed");
            assert_eq!(a.get_word_pos(), b.get_word_pos());
        }
    }

    #[test]
    fn unit_pairs_are_rands_floats() {
        // Lengths that fit the buffer and ones that straddle a refill.
        for kernel in kernels() {
            let mut a = SearchRng::seed_from_u64(21);
            let mut b = SearchRng::seed_from_u64(21);
            let mut w = WideStream::with_kernel(&mut b, kernel);
            for m in [10usize, 16, 3, 7, 300, 16, 1, 9, 16, 1000, 16, 13] {
                let (mut u1, mut u2) = (vec![0.0; m], vec![0.0; m]);
                w.unit_f64_pairs(&mut u1, &mut u2);
                for j in 0..m {
                    assert_eq!(
                        u1[j].to_bits(),
                        a.random::<f64>().to_bits(),
                        "{kernel:?} m {m}"
                    );
                    assert_eq!(
                        u2[j].to_bits(),
                        a.random::<f64>().to_bits(),
                        "{kernel:?} m {m}"
                    );
                }
            }
        }
    }

    #[test]
    fn abs_normals_are_rand_distrs() {
        // Singles and pairs, across refills (a u64 straddling one at odd
        // word positions) and rand_distr's slow paths (about 1 % of draws).
        for kernel in kernels() {
            let mut a = SearchRng::seed_from_u64(31);
            let mut b = SearchRng::seed_from_u64(31);
            a.next_u32();
            b.next_u32();
            {
                let mut w = WideStream::with_kernel(&mut b, kernel);
                for m in [1usize, 7, 300, 2, 1000, 33, 5000] {
                    let (mut u1, mut u2) = (vec![0.0; m], vec![0.0; m]);
                    w.abs_normal_pairs(&mut u1, &mut u2);
                    for j in 0..m {
                        for got in [u1[j], u2[j]] {
                            let z: f64 = a.sample(rand_distr::StandardNormal);
                            assert_eq!(got.to_bits(), z.abs().to_bits(), "{kernel:?} m {m}");
                        }
                    }
                    let z: f64 = a.sample(rand_distr::StandardNormal);
                    assert_eq!(w.abs_normal().to_bits(), z.abs().to_bits(), "{kernel:?}");
                }
            }
            assert_eq!(a.get_word_pos(), b.get_word_pos(), "{kernel:?}");
        }
    }

    #[test]
    fn an_unused_stream_leaves_the_generator_alone() {
        let mut a = SearchRng::seed_from_u64(9);
        let mut b = SearchRng::seed_from_u64(9);
        a.next_u32();
        b.next_u32();
        drop(WideStream::new(&mut b));
        assert_eq!(a.random::<f64>().to_bits(), b.random::<f64>().to_bits());
    }
}
