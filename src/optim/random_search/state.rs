//! What a random search carries between generations (serialised in
//! checkpoints). Apart from the algorithm so that `solver.rs`, which names
//! every solver's state in `InnerState`, imports this data and not the
//! algorithm that implements its trait.

use super::super::problem::Direction;
use serde::{Deserialize, Serialize};

/// The state of a random search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RandomState {
    /// Lower corner.
    pub lower: Vec<f64>,
    /// Upper corner.
    pub upper: Vec<f64>,
    /// Minimise or maximise.
    pub direction: Direction,
    /// The positions of the last ask, flat.
    pub positions: Vec<f64>,
    /// Whether an ask awaits its tell.
    pub pending: bool,
}
