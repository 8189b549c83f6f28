//! **Test aid: deliberately crashes the process.** Used by the crash-sandbox
//! tests to show that a real ODE assertion inside
//! [`crate::sandbox::isolated`] costs only that evaluation.
//!
//! Never call these outside a sandboxed child process.

use super::world::World;
use ode_sys as sys;

/// Make ODE fail a real internal assertion, which aborts the process.
///
/// It bypasses the wrapper's validation and hands `dBodySetQuaternion` the
/// zero quaternion; ODE normalises it with `dNormalize4`, whose check
/// `!bSafeNormalize4Fault` fails in `dxNormalize4()` (`odemath.h`), and ODE
/// calls the debug handler and then `abort()`.
///
/// # Test aid
/// This function does not return: it exists only to test crash isolation.
pub fn trigger_ode_assertion() -> ! {
    let mut w = World::new().expect("a world");
    let b = w.create_body();
    let p = w.body_ptr(b);
    let q = [0.0f64; 4];
    // SAFETY: `p` is a live body and `q` four readable reals. The call is
    // *meant* to fail ODE's assertion and abort the process.
    unsafe { sys::dBodySetQuaternion(p, q.as_ptr()) };
    // Unreachable if ODE's assertions are on (they are in this build).
    panic!("ODE accepted a zero quaternion: assertions are off in this ODE build");
}
