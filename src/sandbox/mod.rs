//! Run one evaluation in a child process so that an ODE abort costs that
//! evaluation only.
//! STUB: the ODE work replaces this file; the signature is the contract.

use serde::{de::DeserializeOwned, Serialize};

/// Why an isolated evaluation produced no value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SandboxError {
    /// The child died (e.g. ODE called abort()).
    #[error("the evaluation process died: {0}")]
    Crashed(String),
}

/// Run `f` in a child process and return its result.
pub fn isolated<T, F>(f: F) -> Result<T, SandboxError>
where
    T: Serialize + DeserializeOwned,
    F: FnOnce() -> T,
{
    Ok(f())
}
