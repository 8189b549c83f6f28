//! A real ODE assertion, on purpose: the crash-isolation tests show that it
//! costs only the evaluation inside `nepso::sandbox::isolated`. Test code
//! only. The wrapper never lets safe code reach an ODE assertion, so this
//! calls ODE's C API directly (the test binaries link libode through
//! ode-sys).

use std::os::raw::{c_int, c_uint, c_void};

extern "C" {
    fn dInitODE2(flags: c_uint) -> c_int;
    fn dWorldCreate() -> *mut c_void;
    fn dBodyCreate(world: *mut c_void) -> *mut c_void;
    fn dBodySetQuaternion(body: *mut c_void, q: *const f64);
}

/// Make ODE fail a real internal assertion, which aborts the process.
///
/// It hands `dBodySetQuaternion` the zero quaternion; ODE normalises it
/// with `dNormalize4`, whose check `!bSafeNormalize4Fault` fails in
/// `dxNormalize4()` (`odemath.h`), and ODE calls the debug handler and
/// then `abort()`. Never call it outside a sandboxed child process.
pub fn trigger_ode_assertion() -> ! {
    let q = [0.0f64; 4];
    // SAFETY: ODE is initialised before the world and body are made; the
    // body pointer comes from ODE; `q` is four readable doubles (this ODE
    // build is double precision, which ode-sys checks). The last call is
    // *meant* to fail ODE's assertion and abort the process.
    unsafe {
        dInitODE2(0);
        let w = dWorldCreate();
        let b = dBodyCreate(w);
        dBodySetQuaternion(b, q.as_ptr());
    }
    // Unreachable if ODE's assertions are on (they are in this build).
    panic!("ODE accepted a zero quaternion: assertions are off in this ODE build");
}
