//! NEPSO's parts (Section 4): the experience repository (the last M
//! evaluations, FIFO), the Gaussian kernel smoother of eq. (22), the
//! bandwidth rules, and the estimated best position of eqs. (19)–(21).
//!
//! Everything works on coordinates normalised to [0, 1] per dimension, so
//! one bandwidth means the same fraction of the range in every dimension.
//!
//! Storage is dimension-major (`coords[d * stride + slot]`, the stride
//! rounded up to whole blocks of [`BLOCK`] zero-padded slots) so the inner
//! distance loop runs over contiguous entries and vectorises.

use super::options::{Bandwidth, Sampling};
use super::problem::Direction;
use super::rules::Draws;
use crate::simd::{enabled, VectorCopy};
use serde::{Deserialize, Serialize};

/// The experience repository: positions (normalised) and finite values of
/// the last `capacity` evaluations. Oldest entries are overwritten first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Repository {
    dim: usize,
    capacity: usize,
    /// `capacity` rounded up to a multiple of [`BLOCK`].
    stride: usize,
    len: usize,
    /// Slot the next entry is written to (the oldest one once full).
    head: usize,
    /// Dimension-major coordinates, `dim * stride`.
    coords: Vec<f64>,
    /// Values, `capacity`; only the first `len` slots (in slot order) are used.
    values: Vec<f64>,
    /// [`Repository::prepare`]'s output for the last `q` it was asked for,
    /// kept up to date by [`Repository::push`]: a cache, not state.
    #[serde(skip)]
    base_cache: BaseCache,
}

/// The per-slot constants `sum_d q_d (x^t_d)^2` for one `q`, for every slot
/// of the stride (empty `q`: nothing cached yet). Never serialised, and
/// equal to every other cache (it is a function of the repository and `q`).
#[derive(Debug, Clone, Default)]
struct BaseCache {
    q: Vec<f64>,
    base: Vec<f64>,
    /// How many of the latest pushes (the slots just before `head`) are not
    /// in `base` yet: they are computed together at the next
    /// [`Repository::prepare_cached`], vectorised over the slots, instead of
    /// one dependent chain of adds per push.
    stale: usize,
}

impl PartialEq for BaseCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// The compiled copies of the kernel estimate (eq. 22): the portable one
/// and two with wider instruction sets, chosen at run time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum KernelCopy {
    Portable,
    Avx2,
    Avx512,
}

impl KernelCopy {
    /// Its name (the test hook's labels).
    #[cfg_attr(not(any(test, feature = "test-hooks")), allow(dead_code))]
    fn name(self) -> &'static str {
        match self {
            KernelCopy::Portable => "portable",
            KernelCopy::Avx2 => "avx2",
            KernelCopy::Avx512 => "avx512",
        }
    }

    /// Its switch in [`crate::simd`] (the portable copy has none).
    fn vector_copy(self) -> Option<VectorCopy> {
        match self {
            KernelCopy::Portable => None,
            KernelCopy::Avx2 => Some(VectorCopy::KernelAvx2),
            KernelCopy::Avx512 => Some(VectorCopy::KernelAvx512),
        }
    }

    /// Whether this CPU has every feature the copy is compiled with.
    fn supported(self) -> bool {
        match self {
            KernelCopy::Portable => true,
            #[cfg(target_arch = "x86_64")]
            KernelCopy::Avx2 => {
                std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
            }
            #[cfg(target_arch = "x86_64")]
            KernelCopy::Avx512 => {
                std::is_x86_feature_detected!("avx512f")
                    && std::is_x86_feature_detected!("avx2")
                    && std::is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
}

impl Repository {
    /// An empty repository for `dim`-dimensional positions.
    pub fn new(dim: usize, capacity: usize) -> Self {
        assert!(
            dim > 0 && capacity > 0,
            "repository needs dim, capacity >= 1"
        );
        Repository {
            dim,
            capacity,
            stride: capacity.div_ceil(BLOCK) * BLOCK,
            len: 0,
            head: 0,
            coords: vec![0.0; dim * capacity.div_ceil(BLOCK) * BLOCK],
            values: vec![0.0; capacity],
            base_cache: BaseCache::default(),
        }
    }

    /// Number of stored entries.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is stored.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The maximum size M.
    #[inline]
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Whether `len == M`.
    #[inline]
    pub fn is_full(&self) -> bool {
        self.len == self.capacity
    }

    /// Dimension.
    #[inline]
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Add an entry (normalised position, value). A non-finite value is
    /// refused (returns `false`): it would turn eq. (22) into NaN.
    pub fn push(&mut self, x_norm: &[f64], value: f64) -> bool {
        debug_assert_eq!(x_norm.len(), self.dim);
        if !value.is_finite() || x_norm.iter().any(|c| !c.is_finite()) {
            return false;
        }
        let slot = self.head;
        for (d, &c) in x_norm.iter().enumerate() {
            self.coords[d * self.stride + slot] = c;
        }
        self.values[slot] = value;
        if !self.base_cache.q.is_empty() {
            self.base_cache.stale = (self.base_cache.stale + 1).min(self.capacity);
        }
        // No division: the head only ever moves by one.
        self.head = if slot + 1 == self.capacity {
            0
        } else {
            slot + 1
        };
        if self.len < self.capacity {
            self.len += 1;
        }
        true
    }

    /// Slot of the `i`-th oldest entry.
    #[inline]
    fn slot(&self, i: usize) -> usize {
        if self.len < self.capacity {
            i
        } else {
            (self.head + i) % self.capacity
        }
    }

    /// The entries, oldest first: (normalised position, value).
    pub fn entries(&self) -> Vec<(Vec<f64>, f64)> {
        (0..self.len)
            .map(|i| {
                let s = self.slot(i);
                let x = (0..self.dim)
                    .map(|d| self.coords[d * self.stride + s])
                    .collect();
                (x, self.values[s])
            })
            .collect()
    }

    /// Coordinate `d` of the entry in storage slot `s` (slot order, not age).
    #[inline]
    fn coord(&self, d: usize, s: usize) -> f64 {
        self.coords[d * self.stride + s]
    }

    /// Per-dimension kernel coefficients `q_d = 1 / (2 h_d^2)` for a rule.
    /// Data-driven rules use the standard deviation of the stored
    /// coordinates; a bandwidth is never below `1e-6` of the range.
    pub fn kernel_coefficients(&self, rule: Bandwidth, fixed_h: f64, q: &mut Vec<f64>) {
        q.clear();
        let n = self.len.max(1) as f64;
        let dimf = self.dim as f64;
        for d in 0..self.dim {
            let h = match rule {
                Bandwidth::Fixed => fixed_h,
                Bandwidth::Scott | Bandwidth::Silverman => {
                    let col = &self.coords[d * self.stride..d * self.stride + self.len];
                    let mean = col.iter().sum::<f64>() / n;
                    let var = col.iter().map(|c| (c - mean) * (c - mean)).sum::<f64>() / n;
                    let base = var.sqrt() * n.powf(-1.0 / (dimf + 4.0));
                    if rule == Bandwidth::Scott {
                        base
                    } else {
                        base * (4.0 / (dimf + 2.0)).powf(1.0 / (dimf + 4.0))
                    }
                }
            };
            let h = h.max(1e-6);
            q.push(1.0 / (2.0 * h * h));
        }
    }

    /// `base_t = sum_d q_d (x^t_d)^2` for every stored slot: the part of the
    /// squared kernel distance that does not depend on the sample, computed
    /// once per generation (and per bandwidth) instead of once per sample.
    /// `base` covers `len` rounded up to whole blocks (padding slots hold
    /// zeros or old entries, finite either way, and are ignored later).
    pub fn prepare(&self, q: &[f64], base: &mut Vec<f64>) {
        let n = self.len.div_ceil(BLOCK) * BLOCK;
        base.clear();
        base.resize(n, 0.0);
        for (d, &qd) in q.iter().enumerate().take(self.dim) {
            let col = &self.coords[d * self.stride..d * self.stride + n];
            for (b, &c) in base.iter_mut().zip(col) {
                *b += qd * c * c;
            }
        }
    }

    /// [`Repository::prepare`] from a cache: while `q` stays the same (a
    /// fixed bandwidth), only the slots [`Repository::push`] wrote since are
    /// computed, all together, so a new generation, or the next particle of
    /// an asynchronous sweep, does not redo the whole repository. Same bits
    /// as `prepare`.
    pub fn prepare_cached(&mut self, q: &[f64], base: &mut Vec<f64>) {
        let same = self.base_cache.q.len() == q.len()
            && self
                .base_cache
                .q
                .iter()
                .zip(q)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        let cache = &mut self.base_cache;
        if !same {
            cache.q.clear();
            cache.q.extend_from_slice(q);
            cache.base.clear();
            cache.base.resize(self.stride, 0.0);
            for (d, &qd) in q.iter().enumerate().take(self.dim) {
                let col = &self.coords[d * self.stride..(d + 1) * self.stride];
                for (b, &c) in cache.base.iter_mut().zip(col) {
                    *b += qd * c * c;
                }
            }
        } else if cache.stale > 0 {
            // The slots pushed since, as one or two runs of slots (the ring
            // may wrap): the same sum per slot, in the same order.
            let first = (self.head + self.capacity - cache.stale) % self.capacity;
            let runs = if first + cache.stale <= self.capacity {
                [(first, first + cache.stale), (0, 0)]
            } else {
                [(first, self.capacity), (0, self.head)]
            };
            for (a, b) in runs {
                cache.base[a..b].fill(0.0);
                for (d, &qd) in q.iter().enumerate().take(self.dim) {
                    let col = &self.coords[d * self.stride + a..d * self.stride + b];
                    for (bt, &c) in cache.base[a..b].iter_mut().zip(col) {
                        *bt += qd * c * c;
                    }
                }
            }
        }
        cache.stale = 0;
        let n = self.len.div_ceil(BLOCK) * BLOCK;
        base.clear();
        base.extend_from_slice(&self.base_cache.base[..n]);
    }

    /// The kernel-smoother estimate of eq. (22) at normalised position `x`,
    /// with the product Gaussian kernel `exp(-sum_d q_d (x_d - x^t_d)^2)`
    /// (the 1/sqrt(2 pi) factors cancel between numerator and denominator).
    /// Allocates; the search uses [`Repository::estimate_many`].
    /// Returns `None` on an empty repository.
    pub fn estimate(&self, x: &[f64], q: &[f64]) -> Option<f64> {
        if self.len == 0 {
            return None;
        }
        let mut base = Vec::new();
        self.prepare(q, &mut base);
        let mut scratch = Vec::new();
        let mut out = [0.0];
        self.estimate_many(x, q, &base, &mut scratch, &mut out);
        Some(out[0])
    }

    /// Eq. (22) at each of `samples.len() / dim` normalised positions
    /// (sample-major), written to `out`. `base` comes from
    /// [`Repository::prepare`] with the same `q`; `scratch` is reused.
    ///
    /// The exponent of entry t is `-(base_t - sum_d 2 q_d x_d x^t_d)`, i.e.
    /// the squared distance less the constant `sum_d q_d x_d^2`, which
    /// cancels in the ratio. The exponents are then shifted by their
    /// maximum (the nearest entry gets weight exactly 1), so the ratio stays
    /// defined when every raw weight would underflow (far samples, small h):
    /// it degrades to the value of the nearest entry (the average of tied
    /// entries). The repository never holds a non-finite value, so the
    /// estimate is finite unless values near f64::MAX overflow the sum; then
    /// the nearest entry's value is returned. On an empty repository `out`
    /// is left untouched and `false` is returned.
    pub fn estimate_many(
        &self,
        samples: &[f64],
        q: &[f64],
        base: &[f64],
        scratch: &mut Vec<f64>,
        out: &mut [f64],
    ) -> bool {
        if self.len == 0 {
            return false;
        }
        // The widest copy that is switched on and that this CPU can run.
        let copy = [KernelCopy::Avx512, KernelCopy::Avx2]
            .into_iter()
            .find(|c| c.vector_copy().is_some_and(enabled) && c.supported())
            .unwrap_or(KernelCopy::Portable);
        self.estimate_many_with(copy, samples, q, base, scratch, out);
        true
    }

    /// [`Repository::estimate_many`] by copy `copy`, or by the portable
    /// copy when this CPU cannot run `copy` ([`KernelCopy::supported`]).
    fn estimate_many_with(
        &self,
        copy: KernelCopy,
        samples: &[f64],
        q: &[f64],
        base: &[f64],
        scratch: &mut Vec<f64>,
        out: &mut [f64],
    ) {
        let copy = if copy.supported() {
            copy
        } else {
            KernelCopy::Portable
        };
        match copy {
            KernelCopy::Portable => self.estimate_many_impl(samples, q, base, scratch, out),
            // SAFETY: `copy.supported()` was checked just above: the CPU
            // has every feature the copy is compiled with. Each copy
            // runs the same Rust code; Rust never fuses or reorders
            // floating-point operations on its own, and the explicit
            // `mul_add`s are correctly rounded everywhere (hardware FMA
            // here, libm's `fma` in the portable copy), so all copies give
            // identical bits.
            #[cfg(target_arch = "x86_64")]
            KernelCopy::Avx2 => unsafe { self.estimate_many_avx2(samples, q, base, scratch, out) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            KernelCopy::Avx512 => unsafe {
                self.estimate_many_avx512(samples, q, base, scratch, out)
            },
            #[cfg(not(target_arch = "x86_64"))]
            _ => self.estimate_many_impl(samples, q, base, scratch, out),
        }
    }

    /// [`Repository::estimate_many`] without run-time dispatch (the portable
    /// copy), so that a test can check that every copy gives the same bits.
    /// A test hook (feature `test-hooks`).
    #[cfg(any(test, feature = "test-hooks"))]
    pub fn estimate_many_portable(
        &self,
        samples: &[f64],
        q: &[f64],
        base: &[f64],
        scratch: &mut Vec<f64>,
        out: &mut [f64],
    ) {
        if self.len == 0 {
            return;
        }
        self.estimate_many_impl(samples, q, base, scratch, out);
    }

    /// [`Repository::estimate_many`] from every copy this CPU can run
    /// (portable, AVX2, AVX-512), each with its name, so that a test can
    /// check that they give the same bits whatever the machine's own copy.
    /// A test hook (feature `test-hooks`).
    #[cfg(any(test, feature = "test-hooks"))]
    pub fn estimate_many_every_copy(
        &self,
        samples: &[f64],
        q: &[f64],
        base: &[f64],
    ) -> Vec<(&'static str, Vec<f64>)> {
        let k = samples.len() / self.dim;
        let mut scratch = Vec::new();
        let mut out = Vec::new();
        if self.len == 0 {
            return out;
        }
        for copy in [KernelCopy::Portable, KernelCopy::Avx2, KernelCopy::Avx512] {
            if copy.supported() {
                let mut o = vec![0.0; k];
                self.estimate_many_with(copy, samples, q, base, &mut scratch, &mut o);
                out.push((copy.name(), o));
            }
        }
        out
    }

    /// [`Repository::estimate_many`] compiled with AVX-512F enabled.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,avx512f,fma")]
    fn estimate_many_avx512(
        &self,
        samples: &[f64],
        q: &[f64],
        base: &[f64],
        scratch: &mut Vec<f64>,
        out: &mut [f64],
    ) {
        self.estimate_many_impl(samples, q, base, scratch, out);
    }

    /// [`Repository::estimate_many`] compiled with AVX2 enabled.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn estimate_many_avx2(
        &self,
        samples: &[f64],
        q: &[f64],
        base: &[f64],
        scratch: &mut Vec<f64>,
        out: &mut [f64],
    ) {
        self.estimate_many_impl(samples, q, base, scratch, out);
    }

    #[inline(always)]
    fn estimate_many_impl(
        &self,
        samples: &[f64],
        q: &[f64],
        base: &[f64],
        scratch: &mut Vec<f64>,
        out: &mut [f64],
    ) {
        let n = self.len;
        let padded = n.div_ceil(BLOCK) * BLOCK;
        let dim = self.dim;
        let stride = self.stride;
        let k = samples.len() / dim;
        debug_assert!(n > 0 && base.len() == padded && out.len() == k);
        // Every entry used below is written first: no need to zero it.
        scratch.resize(padded + dim, 0.0);
        let (e_all, coef) = scratch.split_at_mut(padded);
        let values = &self.values[..n];
        for (s, o) in samples.chunks_exact(dim).zip(out.iter_mut()) {
            for d in 0..dim {
                coef[d] = 2.0 * q[d] * s[d];
            }
            // e_t = base_t - sum_d coef_d c_td, in blocks of BLOCK entries so
            // the partial sums stay in registers across the dimensions; the
            // zero padding means there is no scalar tail.
            for t0 in (0..padded).step_by(BLOCK) {
                let mut acc = [0.0; BLOCK];
                acc.copy_from_slice(&base[t0..t0 + BLOCK]);
                for (d, &a) in coef.iter().enumerate() {
                    let col = &self.coords[d * stride + t0..d * stride + t0 + BLOCK];
                    for j in 0..BLOCK {
                        acc[j] = (-a).mul_add(col[j], acc[j]);
                    }
                }
                e_all[t0..t0 + BLOCK].copy_from_slice(&acc);
            }
            let e = &mut e_all[..n];
            let min = min_of(e);
            // Weights w_t = exp(min - e_t) in (0, 1], then the ratio.
            for ei in e.iter_mut() {
                *ei = exp_nonpositive(min - *ei);
            }
            let (num, den) = weighted_sums(e, values);
            let g = num / den;
            *o = if g.is_finite() {
                g
            } else {
                // w == 1 marks the nearest entry.
                let t = e.iter().position(|&w| w == 1.0).unwrap_or(0);
                values[t]
            };
        }
    }

    /// Draw one sample of eq. (19), in normalised coordinates, into `out`.
    pub fn sample<D: Draws>(&self, domain: Sampling, q: &[f64], rng: &mut D, out: &mut [f64]) {
        match domain {
            Sampling::Uniform => {
                for o in out.iter_mut() {
                    *o = rng.uniform01();
                }
            }
            Sampling::AroundEntries => {
                let s = ((rng.uniform01() * self.len as f64) as usize).min(self.len - 1);
                for (d, o) in out.iter_mut().enumerate() {
                    // h_d = 1 / sqrt(2 q_d); Gaussian noise of that scale.
                    let h = (0.5 / q[d]).sqrt();
                    let sign = if rng.uniform01() < 0.5 { -1.0 } else { 1.0 };
                    let z = sign * rng.abs_normal();
                    *o = (self.coord(d, s) + h * z).clamp(0.0, 1.0);
                }
            }
            Sampling::Entries => {
                let s = ((rng.uniform01() * self.len as f64) as usize).min(self.len - 1);
                for (d, o) in out.iter_mut().enumerate() {
                    *o = self.coord(d, s);
                }
            }
            Sampling::BoundingBox => {
                for (d, o) in out.iter_mut().enumerate() {
                    let col = &self.coords[d * self.stride..d * self.stride + self.len];
                    let lo = col.iter().copied().fold(f64::INFINITY, f64::min);
                    let hi = col.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    *o = lo + rng.uniform01() * (hi - lo);
                }
            }
        }
    }

    /// The estimated best position, eqs. (19)–(21): draw `k` samples, estimate
    /// each with eq. (22), keep the best by `direction` (first on ties).
    /// Writes the normalised position into `best`; returns its estimate, or
    /// `None` on an empty repository. `buf` holds the reused buffers; `base`
    /// must come from [`Repository::prepare`] with the same `q`.
    #[allow(clippy::too_many_arguments)]
    pub fn estimated_best<D: Draws>(
        &self,
        k: usize,
        domain: Sampling,
        direction: Direction,
        q: &[f64],
        base: &[f64],
        rng: &mut D,
        buf: &mut KernelBuffers,
        best: &mut [f64],
    ) -> Option<f64> {
        if self.len == 0 || k == 0 {
            return None;
        }
        let dim = self.dim;
        buf.samples.clear();
        buf.samples.resize(k * dim, 0.0);
        for s in buf.samples.chunks_exact_mut(dim) {
            self.sample(domain, q, rng, s);
        }
        buf.estimates.clear();
        buf.estimates.resize(k, 0.0);
        self.estimate_many(&buf.samples, q, base, &mut buf.weights, &mut buf.estimates);
        let mut j = 0;
        for i in 1..k {
            if direction.better(buf.estimates[i], buf.estimates[j]) {
                j = i;
            }
        }
        best.copy_from_slice(&buf.samples[j * dim..(j + 1) * dim]);
        Some(buf.estimates[j])
    }
}

/// Reused buffers of [`Repository::estimated_best`].
#[derive(Debug, Clone, Default)]
pub struct KernelBuffers {
    /// K samples, sample-major.
    pub samples: Vec<f64>,
    /// Their estimates.
    pub estimates: Vec<f64>,
    /// Per-entry exponents, then weights.
    pub weights: Vec<f64>,
}

/// Entries per block of the distance loop: 32 = four independent AVX-512
/// (eight AVX2) accumulators, enough to hide the subtraction chain over d.
pub const BLOCK: usize = 32;

/// Lanes of the reductions: 16 independent partial results hide the
/// latency of the add/min chains (two AVX-512, four AVX2 registers).
const LANES: usize = 16;

/// Minimum of a non-empty slice without NaN, in [`LANES`] lanes: the tail
/// is folded into the lanes and the lanes are reduced as a tree, so there
/// is no long scalar chain. The minimum does not depend on the order, so
/// this equals a plain fold (up to the sign of a zero minimum, which the
/// caller's `exp(min - e)` does not see: both give weight 1).
#[inline(always)]
fn min_of(e: &[f64]) -> f64 {
    let mut m = [f64::INFINITY; LANES];
    let full = e.len() / LANES * LANES;
    for t0 in (0..full).step_by(LANES) {
        let c: &[f64; LANES] = e[t0..t0 + LANES].try_into().expect("LANES long");
        for j in 0..LANES {
            m[j] = if c[j] < m[j] { c[j] } else { m[j] };
        }
    }
    for (j, &x) in e[full..].iter().enumerate() {
        m[j] = if x < m[j] { x } else { m[j] };
    }
    let mut width = LANES;
    while width > 1 {
        width /= 2;
        for j in 0..width {
            m[j] = if m[j + width] < m[j] {
                m[j + width]
            } else {
                m[j]
            };
        }
    }
    m[0]
}

/// `(sum w_t r_t, sum w_t)` with [`LANES`] partial sums combined in a fixed
/// order, so the result is the same whatever vector width the compiler uses.
#[inline(always)]
fn weighted_sums(w: &[f64], r: &[f64]) -> (f64, f64) {
    let mut num = [0.0; LANES];
    let mut den = [0.0; LANES];
    let full = w.len() / LANES * LANES;
    // Two separate passes: each is a plain lane-wise loop the vectoriser
    // maps onto whole registers.
    for t0 in (0..full).step_by(LANES) {
        let a: &[f64; LANES] = w[t0..t0 + LANES].try_into().expect("LANES long");
        for j in 0..LANES {
            den[j] += a[j];
        }
    }
    for t0 in (0..full).step_by(LANES) {
        let a: &[f64; LANES] = w[t0..t0 + LANES].try_into().expect("LANES long");
        let b: &[f64; LANES] = r[t0..t0 + LANES].try_into().expect("LANES long");
        for j in 0..LANES {
            num[j] += a[j] * b[j];
        }
    }
    combine_lanes(num, den, w, r)
}

/// The lanes of [`weighted_sums`] combined pairwise, then the tail (the
/// entries past the last whole group of [`LANES`]) added in order.
#[inline(always)]
fn combine_lanes(mut num: [f64; LANES], mut den: [f64; LANES], w: &[f64], r: &[f64]) -> (f64, f64) {
    let full = w.len() / LANES * LANES;
    // Pairwise combination of the lanes, then the tail in order.
    let mut width = LANES;
    while width > 1 {
        width /= 2;
        for j in 0..width {
            num[j] += num[j + width];
            den[j] += den[j + width];
        }
    }
    let (mut n, mut d) = (num[0], den[0]);
    for (a, b) in w[full..].iter().zip(&r[full..]) {
        n += a * b;
        d += a;
    }
    (n, d)
}

/// `exp(x)` for `x <= 0`, branch-free so the weight loop vectorises:
/// Cody–Waite reduction `x = k ln 2 + r`, |r| <= ln 2 / 2, a degree-12 Taylor
/// polynomial (truncation below 2e-16 relative), and `2^k` built from its
/// bits. Results below `exp(-708)` (about 3e-308) are flushed to 0: such a
/// weight is negligible next to the nearest entry's weight of 1. Pure IEEE
/// operations, so the value is the same on every platform.
#[inline(always)]
pub fn exp_nonpositive(x: f64) -> f64 {
    const LOG2E: f64 = std::f64::consts::LOG2_E;
    // fdlibm's split of ln 2: LN2_HI has 32 trailing zero bits, so k * LN2_HI
    // is exact for |k| < 2^20.
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    // 1.5 * 2^52: adding it rounds to an integer held in the low bits.
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    let xc = if x < -708.0 { -708.0 } else { x };
    let t = xc.mul_add(LOG2E, MAGIC);
    let k = t - MAGIC;
    let r = (-k).mul_add(LN2_LO, (-k).mul_add(LN2_HI, xc));
    // Degree-12 Taylor polynomial, evaluated as two interleaved Horner
    // halves in r^2 (Estrin-like): same terms, shorter dependency chain.
    // `mul_add` is correctly rounded on every platform (one instruction
    // where the CPU has FMA), so the value is still platform-independent.
    let r2 = r * r;
    let mut pe: f64 = 1.0 / 479_001_600.0; // r^12
    pe = pe.mul_add(r2, 1.0 / 3_628_800.0); // r^10
    pe = pe.mul_add(r2, 1.0 / 40_320.0); // r^8
    pe = pe.mul_add(r2, 1.0 / 720.0); // r^6
    pe = pe.mul_add(r2, 1.0 / 24.0); // r^4
    pe = pe.mul_add(r2, 0.5); // r^2
    pe = pe.mul_add(r2, 1.0); // r^0
    let mut po: f64 = 1.0 / 39_916_800.0; // r^11
    po = po.mul_add(r2, 1.0 / 362_880.0); // r^9
    po = po.mul_add(r2, 1.0 / 5_040.0); // r^7
    po = po.mul_add(r2, 1.0 / 120.0); // r^5
    po = po.mul_add(r2, 1.0 / 6.0); // r^3
    po = po.mul_add(r2, 1.0); // r^1
    let p = r.mul_add(po, pe);
    // k + 1023 into the exponent field: the low bits of t hold k.
    let scale = f64::from_bits(t.to_bits().wrapping_add(1023) << 52);
    if x < -708.0 {
        0.0
    } else {
        p * scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn push_refuses_non_finite() {
        let mut r = Repository::new(2, 3);
        assert!(!r.push(&[0.1, 0.2], f64::NAN));
        assert!(!r.push(&[0.1, 0.2], f64::INFINITY));
        assert!(!r.push(&[f64::NAN, 0.2], 1.0));
        assert!(r.is_empty());
        assert!(r.push(&[0.1, 0.2], 1.0));
        assert_eq!(r.len(), 1);
    }
}
