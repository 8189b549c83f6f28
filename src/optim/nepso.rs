//! NEPSO's parts (Section 4): the experience repository (the last M
//! evaluations, FIFO), the Gaussian kernel smoother of eq. (22), the
//! bandwidth rules, and the estimated best position of eqs. (19)–(21).
//!
//! Everything works on coordinates normalised to [0, 1] per dimension, so
//! one bandwidth means the same fraction of the range in every dimension.
//!
//! Storage is dimension-major (`coords[d * capacity + slot]`) so the inner
//! distance loop runs over contiguous entries and vectorises.

use super::config::{Bandwidth, Sampling};
use super::problem::Direction;
use super::rules::Draws;
use serde::{Deserialize, Serialize};

/// The experience repository: positions (normalised) and finite values of
/// the last `capacity` evaluations. Oldest entries are overwritten first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Repository {
    dim: usize,
    capacity: usize,
    len: usize,
    /// Slot the next entry is written to (the oldest one once full).
    head: usize,
    /// Dimension-major coordinates, `dim * capacity`.
    coords: Vec<f64>,
    /// Values, `capacity`; only the first `len` slots (in slot order) are used.
    values: Vec<f64>,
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
            len: 0,
            head: 0,
            coords: vec![0.0; dim * capacity],
            values: vec![0.0; capacity],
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
            self.coords[d * self.capacity + slot] = c;
        }
        self.values[slot] = value;
        self.head = (self.head + 1) % self.capacity;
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
                    .map(|d| self.coords[d * self.capacity + s])
                    .collect();
                (x, self.values[s])
            })
            .collect()
    }

    /// Coordinate `d` of the entry in storage slot `s` (slot order, not age).
    #[inline]
    fn coord(&self, d: usize, s: usize) -> f64 {
        self.coords[d * self.capacity + s]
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
                    let col = &self.coords[d * self.capacity..d * self.capacity + self.len];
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

    /// The kernel-smoother estimate of eq. (22) at normalised position `x`,
    /// with the product Gaussian kernel `exp(-sum_d q_d (x_d - x^t_d)^2)`
    /// (the 1/sqrt(2 pi) factors cancel between numerator and denominator).
    ///
    /// The exponents are shifted by their maximum (the nearest entry gets
    /// weight 1), so the ratio stays defined when every raw weight would
    /// underflow: it then degrades to the value of the nearest entry (ties:
    /// the average of the tied entries). `scratch` is reused (length M).
    /// Returns `None` on an empty repository.
    pub fn estimate(&self, x: &[f64], q: &[f64], scratch: &mut Vec<f64>) -> Option<f64> {
        if self.len == 0 {
            return None;
        }
        let n = self.len;
        scratch.clear();
        scratch.resize(n, 0.0);
        // Squared scaled distances, dimension by dimension over contiguous
        // entries (slots 0..len are exactly the used ones, in any order).
        for d in 0..self.dim {
            let col = &self.coords[d * self.capacity..d * self.capacity + n];
            let xd = x[d];
            let qd = q[d];
            for (acc, &c) in scratch.iter_mut().zip(col) {
                let diff = c - xd;
                *acc += qd * diff * diff;
            }
        }
        let min = scratch.iter().copied().fold(f64::INFINITY, f64::min);
        let mut num = 0.0;
        let mut den = 0.0;
        for (&e, &r) in scratch.iter().zip(&self.values[..n]) {
            let w = (min - e).exp();
            num += w * r;
            den += w;
        }
        let g = num / den;
        if g.is_finite() {
            Some(g)
        } else {
            // Only reachable when values near f64::MAX overflow the sum:
            // fall back to the nearest entry's value.
            let s = scratch
                .iter()
                .position(|&e| e == min)
                .expect("min is one of the entries");
            Some(self.values[s])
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
            Sampling::BoundingBox => {
                for (d, o) in out.iter_mut().enumerate() {
                    let col = &self.coords[d * self.capacity..d * self.capacity + self.len];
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
    /// `None` on an empty repository. `sample` and `scratch` are reused.
    #[allow(clippy::too_many_arguments)]
    pub fn estimated_best<D: Draws>(
        &self,
        k: usize,
        domain: Sampling,
        direction: Direction,
        q: &[f64],
        rng: &mut D,
        sample: &mut [f64],
        best: &mut [f64],
        scratch: &mut Vec<f64>,
    ) -> Option<f64> {
        if self.len == 0 {
            return None;
        }
        let mut best_value = direction.worst();
        let mut have = false;
        for _ in 0..k {
            self.sample(domain, q, rng, sample);
            let g = self.estimate(sample, q, scratch)?;
            if !have || direction.better(g, best_value) {
                best_value = g;
                best.copy_from_slice(sample);
                have = true;
            }
        }
        Some(best_value)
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
