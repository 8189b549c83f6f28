//! What a CMA-ES run carries between generations (serialised in
//! checkpoints). Apart from the algorithm so that `solver.rs`, which names
//! every solver's state in `InnerState`, imports this data and not the
//! algorithm that implements its trait.

use super::super::problem::Direction;
use serde::{Deserialize, Serialize};

/// The state of a CMA-ES run (normalised coordinates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CmaState {
    /// Lower corner.
    pub lower: Vec<f64>,
    /// Upper corner.
    pub upper: Vec<f64>,
    /// Minimise or maximise.
    pub direction: Direction,
    /// Distribution mean.
    pub mean: Vec<f64>,
    /// Step size.
    pub sigma: f64,
    /// Covariance, row-major `n x n`.
    pub cov: Vec<f64>,
    /// Evolution path of sigma.
    pub ps: Vec<f64>,
    /// Evolution path of C.
    pub pc: Vec<f64>,
    /// Eigenvectors of `cov` (row-major, as columns), from the last ask.
    pub basis: Vec<f64>,
    /// Square roots of the eigenvalues of `cov`, from the last ask.
    pub scales: Vec<f64>,
    /// Candidates of the last ask (normalised, repaired), flat.
    pub candidates: Vec<f64>,
    /// Completed updates.
    pub updates: usize,
    /// Whether an ask awaits its tell.
    pub pending: bool,
}
