//! The problem side of the optimiser, kept apart from the solvers (as argmin
//! does): a bounded box, a direction, and a cost of a position.

use serde::{Deserialize, Serialize};

/// Whether smaller or larger values are better.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Smaller is better (the test functions, eq. 21 with arg min).
    Minimize,
    /// Larger is better (the CPG fitness, eq. 21 with arg max).
    Maximize,
}

impl Direction {
    /// `true` when `a` is strictly better than `b`.
    #[inline]
    pub fn better(self, a: f64, b: f64) -> bool {
        match self {
            Direction::Minimize => a < b,
            Direction::Maximize => a > b,
        }
    }

    /// The worst possible value; what a non-finite cost is replaced by.
    #[inline]
    pub fn worst(self) -> f64 {
        match self {
            Direction::Minimize => f64::INFINITY,
            Direction::Maximize => f64::NEG_INFINITY,
        }
    }
}

/// An axis-aligned search box. Invariant: same length, finite, lower < upper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

/// Why a [`Bounds`] could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoundsError {
    /// The two vectors differ in length.
    #[error("lower has {lower} components but upper has {upper}")]
    LengthMismatch {
        /// Length of `lower`.
        lower: usize,
        /// Length of `upper`.
        upper: usize,
    },
    /// The box has no dimension.
    #[error("a search box needs at least one dimension")]
    Empty,
    /// A component is not finite or not strictly increasing.
    #[error("component {index}: need finite lower < upper, got [{lower}, {upper}]")]
    Invalid {
        /// The component.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
}

impl Bounds {
    /// A box from its corners.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self, BoundsError> {
        if lower.len() != upper.len() {
            return Err(BoundsError::LengthMismatch {
                lower: lower.len(),
                upper: upper.len(),
            });
        }
        if lower.is_empty() {
            return Err(BoundsError::Empty);
        }
        for (index, (&l, &u)) in lower.iter().zip(&upper).enumerate() {
            if !(l.is_finite() && u.is_finite() && l < u) {
                return Err(BoundsError::Invalid {
                    index,
                    lower: l,
                    upper: u,
                });
            }
        }
        Ok(Bounds { lower, upper })
    }

    /// The same interval `[lo, hi]` in each of `dim` dimensions.
    pub fn uniform(dim: usize, lo: f64, hi: f64) -> Result<Self, BoundsError> {
        Self::new(vec![lo; dim], vec![hi; dim])
    }

    /// Number of dimensions.
    #[inline]
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Lower corner.
    #[inline]
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper corner.
    #[inline]
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// `upper - lower` per component.
    pub fn widths(&self) -> Vec<f64> {
        self.lower
            .iter()
            .zip(&self.upper)
            .map(|(l, u)| u - l)
            .collect()
    }

    /// Whether `x` lies in the closed box.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dim()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(v, (l, u))| *v >= *l && *v <= *u)
    }
}

/// The result of evaluating one position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The cost or fitness. Solvers replace a non-finite value by
    /// [`Direction::worst`] before they store it. Serialised with
    /// infinities spelled as strings, so a JSON checkpoint reads back.
    #[serde(with = "super::float_serde::scalar")]
    pub value: f64,
    /// An optional short label carried along with the value, e.g. which
    /// fitness branch of the biped (eq. 27 or eq. 28) produced it, or why an
    /// evaluation failed. Solvers keep it with the best-so-far.
    pub tag: Option<String>,
}

impl Evaluation {
    /// A plain value without a tag.
    #[inline]
    pub fn new(value: f64) -> Self {
        Evaluation { value, tag: None }
    }
}

/// A problem to optimise: a box, a direction and a cost.
///
/// Implement [`Problem::cost`] for a cheap function; override
/// [`Problem::evaluate`] to attach a tag, and [`Problem::evaluate_batch`] to
/// evaluate a generation in parallel (the result order must match `xs`, so
/// that a search stays deterministic whatever the number of threads).
pub trait Problem: Sync {
    /// The search box.
    fn bounds(&self) -> &Bounds;
    /// Minimise or maximise.
    fn direction(&self) -> Direction;
    /// The cost of one position (inside `bounds`).
    fn cost(&self, x: &[f64]) -> f64;
    /// The cost with an optional tag. Defaults to [`Problem::cost`].
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        Evaluation::new(self.cost(x))
    }
    /// Evaluate many positions; the default is sequential and in order.
    fn evaluate_batch(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
        xs.iter().map(|x| self.evaluate(x)).collect()
    }
    /// Evaluate the rows of `xs` (flat, row after row, `bounds().dim()`
    /// long each) into `out` (cleared first), in order. The default goes
    /// through [`Problem::evaluate_batch`] (so a problem that evaluates a
    /// batch in parallel keeps doing so) and allocates the rows; a cheap
    /// problem overrides it to evaluate in place, as the test functions do.
    fn evaluate_rows(&self, xs: &[f64], out: &mut Vec<Evaluation>) {
        let dim = self.bounds().dim();
        let rows: Vec<Vec<f64>> = xs.chunks_exact(dim).map(<[f64]>::to_vec).collect();
        out.clear();
        out.extend(self.evaluate_batch(&rows));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_reject_bad_boxes() {
        assert!(Bounds::new(vec![0.0], vec![1.0, 2.0]).is_err());
        assert!(Bounds::new(vec![], vec![]).is_err());
        assert!(Bounds::new(vec![1.0], vec![1.0]).is_err());
        assert!(Bounds::new(vec![f64::NAN], vec![1.0]).is_err());
        let b = Bounds::uniform(3, -1.0, 2.0).unwrap();
        assert_eq!(b.widths(), vec![3.0; 3]);
        assert!(b.contains(&[0.0, 2.0, -1.0]));
        assert!(!b.contains(&[0.0, 2.1, -1.0]));
    }

    #[test]
    fn direction_orders_values() {
        assert!(Direction::Minimize.better(1.0, 2.0));
        assert!(Direction::Maximize.better(2.0, 1.0));
        assert!(!Direction::Minimize.better(1.0, 1.0));
        assert!(Direction::Minimize.better(1.0, Direction::Minimize.worst()));
    }
}
