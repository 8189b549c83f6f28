//! Benchmark functions: the paper's eqs. (23)–(26) exactly as printed, the
//! standard Griewank, and a few common others.
//! STUB: the optimiser work replaces this file; `by_name` is the contract.

use crate::optim::Problem;

/// Why a function could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown test function `{0}`")]
pub struct FunctionError(pub String);

/// A test function by its scenario name, in `dim` dimensions.
pub fn by_name(name: &str, _dim: usize) -> Result<Box<dyn Problem + Send>, FunctionError> {
    Err(FunctionError(name.to_string()))
}
