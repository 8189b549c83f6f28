//! The five velocity rules, each only its equation, as pure functions of the
//! particle's vectors and a source of random numbers ([`Draws`]), so that a
//! test can feed them a fixed stream and compare with a hand computation.
//!
//! Every rule is `v' = w v + s1 (a - x) + s2 (b - x)` with
//!
//! | rule | w | s1 | a | s2 | b |
//! |---|---|---|---|---|---|
//! | canonical, eq. (13) | 1 | rand(0,c1) | pbest | rand(0,c2) | lbest |
//! | variant 1, eq. (15) | alpha | rand(0,c1) | pbest | rand(0,c2) | lbest |
//! | variant 2, eq. (16) | 1 | rand(0,c1) | pbest | rand(0,c2) | gbest |
//! | variant 3, eq. (17) | 0 | \|randn\| | pbest | \|randn\| | gbest |
//! | NEPSO, eq. (18) | 0 | \|randn\| | gbest | \|randn\| | e_best |
//!
//! The random factors are drawn in a fixed order: per dimension `s1` then
//! `s2` for each component; per particle `s1` then `s2` once.

use super::options::RandomDraw;
use crate::seed::{SearchRng, WideStream};
use rand::Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// The velocity rule of a swarm method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Rule {
    /// Eq. (13).
    Canonical {
        /// Cognition factor.
        c1: f64,
        /// Social factor.
        c2: f64,
    },
    /// Eq. (15).
    Variant1 {
        /// Cognition factor.
        c1: f64,
        /// Social factor.
        c2: f64,
        /// Inertia.
        alpha: f64,
    },
    /// Eq. (16).
    Variant2 {
        /// Cognition factor.
        c1: f64,
        /// Social factor.
        c2: f64,
    },
    /// Eq. (17).
    Variant3,
    /// Eq. (18) with K samples and a repository of size M.
    Nepso {
        /// Sampling number K.
        k: usize,
        /// Repository size M.
        m: usize,
    },
}

/// A source of the two kinds of random numbers the rules use.
pub trait Draws {
    /// Uniform in [0, 1).
    fn uniform01(&mut self) -> f64;
    /// |N(0, 1)|.
    fn abs_normal(&mut self) -> f64;
    /// `u1[j] = uniform01()` then `u2[j] = uniform01()` for each `j` in
    /// turn (a source may fill them faster, with the same values).
    #[inline(always)]
    fn uniform01_pairs(&mut self, u1: &mut [f64], u2: &mut [f64]) {
        for (p, q) in u1.iter_mut().zip(u2.iter_mut()) {
            *p = self.uniform01();
            *q = self.uniform01();
        }
    }
    /// `u1[j] = abs_normal()` then `u2[j] = abs_normal()` for each `j` in
    /// turn (a source may fill them faster, with the same values).
    #[inline(always)]
    fn abs_normal_pairs(&mut self, u1: &mut [f64], u2: &mut [f64]) {
        for (p, q) in u1.iter_mut().zip(u2.iter_mut()) {
            *p = self.abs_normal();
            *q = self.abs_normal();
        }
    }
}

impl Draws for SearchRng {
    #[inline]
    fn uniform01(&mut self) -> f64 {
        self.random::<f64>()
    }
    #[inline]
    fn abs_normal(&mut self) -> f64 {
        let z: f64 = self.sample(StandardNormal);
        z.abs()
    }
}

/// The generator's own words (see [`WideStream`]), so the same draws; the
/// uniform pairs come from its buffer in one vectorised loop, and the
/// normals take rand_distr's fast step inline.
impl Draws for WideStream<'_> {
    #[inline(always)]
    fn uniform01(&mut self) -> f64 {
        self.random::<f64>()
    }
    #[inline(always)]
    fn abs_normal(&mut self) -> f64 {
        WideStream::abs_normal(self)
    }
    #[inline(always)]
    fn uniform01_pairs(&mut self, u1: &mut [f64], u2: &mut [f64]) {
        self.unit_f64_pairs(u1, u2);
    }
    #[inline(always)]
    fn abs_normal_pairs(&mut self, u1: &mut [f64], u2: &mut [f64]) {
        WideStream::abs_normal_pairs(self, u1, u2);
    }
}

/// A fixed, cycling stream of numbers for tests: both `uniform01` and
/// `abs_normal` return the next value of the list. A test hook (feature
/// `test-hooks`).
#[cfg(any(test, feature = "test-hooks"))]
#[derive(Debug, Clone)]
pub struct FixedDraws {
    values: Vec<f64>,
    next: usize,
}

#[cfg(any(test, feature = "test-hooks"))]
impl FixedDraws {
    /// A stream that cycles through `values` (must be non-empty).
    pub fn new(values: Vec<f64>) -> Self {
        assert!(!values.is_empty(), "FixedDraws needs at least one value");
        FixedDraws { values, next: 0 }
    }
    fn take(&mut self) -> f64 {
        let v = self.values[self.next % self.values.len()];
        self.next += 1;
        v
    }
}

#[cfg(any(test, feature = "test-hooks"))]
impl Draws for FixedDraws {
    fn uniform01(&mut self) -> f64 {
        self.take()
    }
    fn abs_normal(&mut self) -> f64 {
        self.take()
    }
}

/// Components per chunk of [`Update::apply`]'s buffered draws.
const CHUNK: usize = 16;

/// How the two random factors of a rule are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Factors {
    /// `phi1 = rand(0, c1)`, `phi2 = rand(0, c2)` (eqs. 13, 15, 16).
    Uniform {
        /// Upper end of phi1.
        c1: f64,
        /// Upper end of phi2.
        c2: f64,
    },
    /// Both `|randn|` (eqs. 17, 18).
    AbsNormal,
}

/// One rule in the common form `v' = inertia v + s1 (a - x) + s2 (b - x)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update {
    /// Weight of the old velocity (1, alpha, or 0).
    pub inertia: f64,
    /// How s1 and s2 are drawn.
    pub factors: Factors,
    /// Per dimension or per particle.
    pub draw: RandomDraw,
}

impl Update {
    /// Canonical PSO, eq. (13): call with `a = pbest`, `b = lbest`.
    pub fn canonical(c1: f64, c2: f64, draw: RandomDraw) -> Self {
        Update {
            inertia: 1.0,
            factors: Factors::Uniform { c1, c2 },
            draw,
        }
    }
    /// Variant 1, eq. (15): call with `a = pbest`, `b = lbest`.
    pub fn variant1(c1: f64, c2: f64, alpha: f64, draw: RandomDraw) -> Self {
        Update {
            inertia: alpha,
            factors: Factors::Uniform { c1, c2 },
            draw,
        }
    }
    /// Variant 2, eq. (16): call with `a = pbest`, `b = gbest`.
    pub fn variant2(c1: f64, c2: f64, draw: RandomDraw) -> Self {
        Self::canonical(c1, c2, draw)
    }
    /// Variant 3 (Gaussian swarm), eq. (17): `a = pbest`, `b = gbest`.
    pub fn gaussian(draw: RandomDraw) -> Self {
        Update {
            inertia: 0.0,
            factors: Factors::AbsNormal,
            draw,
        }
    }
    /// NEPSO, eq. (18): call with `a = gbest`, `b = e_best`.
    pub fn nepso(draw: RandomDraw) -> Self {
        Self::gaussian(draw)
    }

    /// Add a third term `s3 (c - x)` with a factor drawn like the others
    /// (per dimension or once): `nepso_rule = "eq17_plus_ebest"` adds
    /// `|randn| (e_best - X)` to eq. (17) this way. Drawn after [`Update::apply`].
    #[inline]
    pub fn add_term<D: Draws>(&self, v: &mut [f64], x: &[f64], c: &[f64], rng: &mut D) {
        let one = |rng: &mut D| match self.factors {
            // The third factor of a uniform rule uses c2's range.
            Factors::Uniform { c2, .. } => c2 * rng.uniform01(),
            Factors::AbsNormal => rng.abs_normal(),
        };
        match self.draw {
            RandomDraw::PerDimension => {
                for d in 0..x.len() {
                    v[d] += one(rng) * (c[d] - x[d]);
                }
            }
            RandomDraw::PerParticle => {
                let s3 = one(rng);
                for d in 0..x.len() {
                    v[d] += s3 * (c[d] - x[d]);
                }
            }
        }
    }

    /// The new velocity of one particle, written into `v` (which holds the
    /// old one on entry). All slices have the same length. The draws are
    /// per component `s1` then `s2` (or one pair for the particle); the
    /// kind of draw is chosen once, outside the loop over components.
    #[inline]
    pub fn apply<D: Draws>(&self, v: &mut [f64], x: &[f64], a: &[f64], b: &[f64], rng: &mut D) {
        let n = x.len();
        assert!(v.len() == n && a.len() == n && b.len() == n);
        match self.draw {
            RandomDraw::PerDimension => {
                // The draws of a chunk first, then the arithmetic over it
                // as a loop without calls, which the compiler vectorises.
                for d0 in (0..n).step_by(CHUNK) {
                    let m = (n - d0).min(CHUNK);
                    let (mut u1, mut u2) = ([0.0; CHUNK], [0.0; CHUNK]);
                    self.draw_factors(rng, &mut u1[..m], &mut u2[..m]);
                    let r = d0..d0 + m;
                    self.apply_drawn(
                        &mut v[r.clone()],
                        &x[r.clone()],
                        &a[r.clone()],
                        &b[r],
                        &u1[..m],
                        &u2[..m],
                    );
                }
            }
            RandomDraw::PerParticle => {
                let (mut u1, mut u2) = ([0.0], [0.0]);
                self.draw_factors(rng, &mut u1, &mut u2);
                self.apply_drawn(v, x, a, b, &u1, &u2);
            }
        }
    }

    /// The raw draws behind the factors, in the stream's order: `u1[j]`
    /// then `u2[j]` for each `j`, uniform in [0, 1) or `|N(0, 1)|`.
    #[inline(always)]
    pub fn draw_factors<D: Draws>(&self, rng: &mut D, u1: &mut [f64], u2: &mut [f64]) {
        match self.factors {
            Factors::Uniform { .. } => rng.uniform01_pairs(u1, u2),
            Factors::AbsNormal => rng.abs_normal_pairs(u1, u2),
        }
    }

    /// The new velocity from draws made beforehand ([`Update::draw_factors`]):
    /// one pair per component (`u1`, `u2` as long as `x`) or one for the
    /// particle (length 1). `s1 = c1 u1`, `s2 = c2 u2` (|N(0,1)| factors
    /// are used as they are: a scale of 1.0 is exact), then
    /// `v' = inertia v + s1 (a - x) + s2 (b - x)`, evaluated left to right.
    #[inline(always)]
    pub fn apply_drawn(
        &self,
        v: &mut [f64],
        x: &[f64],
        a: &[f64],
        b: &[f64],
        u1: &[f64],
        u2: &[f64],
    ) {
        let n = x.len();
        let (v, a, b) = (&mut v[..n], &a[..n], &b[..n]);
        let w = self.inertia;
        let (c1, c2) = match self.factors {
            Factors::Uniform { c1, c2 } => (c1, c2),
            Factors::AbsNormal => (1.0, 1.0),
        };
        match self.draw {
            RandomDraw::PerDimension => {
                let (u1, u2) = (&u1[..n], &u2[..n]);
                for j in 0..n {
                    let s1 = c1 * u1[j];
                    let s2 = c2 * u2[j];
                    v[j] = w * v[j] + s1 * (a[j] - x[j]) + s2 * (b[j] - x[j]);
                }
            }
            RandomDraw::PerParticle => {
                let (s1, s2) = (c1 * u1[0], c2 * u2[0]);
                for j in 0..n {
                    v[j] = w * v[j] + s1 * (a[j] - x[j]) + s2 * (b[j] - x[j]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_draws_cycle() {
        let mut f = FixedDraws::new(vec![0.1, 0.2]);
        assert_eq!(f.uniform01(), 0.1);
        assert_eq!(f.abs_normal(), 0.2);
        assert_eq!(f.uniform01(), 0.1);
    }

    #[test]
    fn abs_normal_is_non_negative() {
        use rand::SeedableRng;
        let mut r = SearchRng::seed_from_u64(3);
        for _ in 0..1000 {
            assert!(r.abs_normal() >= 0.0);
            let u = r.uniform01();
            assert!((0.0..1.0).contains(&u));
        }
    }
}
