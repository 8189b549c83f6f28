//! Error types of the ODE wrapper and the input checks that produce them.
//!
//! Every value handed to ODE goes through one of the `check_*` helpers first,
//! because ODE answers bad input with an assertion that aborts the process.

use serde::{Deserialize, Serialize};

/// A value was rejected before it reached ODE, or ODE could not do what was
/// asked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
pub enum OdeError {
    /// An argument was out of range; `what` names it, `reason` says what is
    /// allowed.
    #[error("invalid {what}: {reason}")]
    InvalidInput {
        /// The argument (e.g. "box lengths").
        what: String,
        /// What was wrong and what is allowed.
        reason: String,
    },
    /// The operation is not possible on this object (e.g. attaching a plane
    /// to a body).
    #[error("invalid operation: {0}")]
    InvalidOperation(String),
    /// ODE returned a null object.
    #[error("ODE could not create {0}")]
    Allocation(String),
}

/// Which body quantity left its bounds in a divergence check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Quantity {
    /// The body's position.
    Position,
    /// The body's linear velocity.
    LinearVelocity,
    /// The body's angular velocity.
    AngularVelocity,
    /// The body's orientation quaternion (non-finite). Not produced by the
    /// per-step check (a finite bounded angular velocity keeps it finite);
    /// kept for callers that check orientations themselves.
    Orientation,
}

/// Why a step did not produce a usable state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
pub enum StepError {
    /// The step size (or iteration count) was rejected before ODE saw it.
    #[error("step not taken: {0}")]
    Invalid(OdeError),
    /// After the step a body's state was non-finite or beyond the world's
    /// [`DivergenceLimits`](super::DivergenceLimits). The world refuses to
    /// step again (ODE would soon assert and abort).
    #[error(
        "simulation diverged: body {body} {quantity:?} = {value:?} (limit {limit}) after step {step}"
    )]
    Diverged {
        /// Index of the body (creation order) that failed the check.
        body: usize,
        /// Which quantity failed.
        quantity: Quantity,
        /// Its value.
        value: [f64; 4],
        /// The bound it exceeded.
        limit: f64,
        /// How many steps the world had completed including this one.
        step: u64,
    },
    /// `dWorldStep`/`dWorldQuickStep` returned failure (out of memory).
    #[error("ODE's stepper reported failure (memory allocation)")]
    StepperFailed,
}

pub(crate) fn invalid(what: &str, reason: impl Into<String>) -> OdeError {
    OdeError::InvalidInput {
        what: what.to_string(),
        reason: reason.into(),
    }
}

/// `x` is finite.
#[inline]
pub(crate) fn check_finite(what: &str, x: f64) -> Result<f64, OdeError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(invalid(what, format!("{x} is not a finite number")))
    }
}

/// Every component of `v` is finite.
#[inline]
pub(crate) fn check_finite3(what: &str, v: [f64; 3]) -> Result<[f64; 3], OdeError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(invalid(what, format!("{v:?} has a non-finite component")))
    }
}

/// `x` is finite and > 0.
#[inline]
pub(crate) fn check_positive(what: &str, x: f64) -> Result<f64, OdeError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(invalid(what, format!("{x} must be finite and > 0")))
    }
}

/// `x` is finite and >= 0.
#[inline]
pub(crate) fn check_non_negative(what: &str, x: f64) -> Result<f64, OdeError> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(invalid(what, format!("{x} must be finite and >= 0")))
    }
}

/// `x` is in `[0, 1]`.
#[inline]
pub(crate) fn check_unit_interval(what: &str, x: f64) -> Result<f64, OdeError> {
    if (0.0..=1.0).contains(&x) {
        Ok(x)
    } else {
        Err(invalid(what, format!("{x} must lie in [0, 1]")))
    }
}

/// A direction: finite with a length clearly above zero (ODE normalises it
/// and asserts on a zero vector).
#[inline]
pub(crate) fn check_axis(what: &str, v: [f64; 3]) -> Result<[f64; 3], OdeError> {
    let v = check_finite3(what, v)?;
    let n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if n2 > 1e-18 && n2.is_finite() {
        Ok(v)
    } else {
        Err(invalid(
            what,
            format!("{v:?} has (near) zero length; an axis needs length > 1e-9"),
        ))
    }
}
