//! The C reference programs of `csrc/` (compiled by build.rs into the test
//! and bench binaries only): their entry points, declared once. Included
//! with `#[path] mod csrc;`.
#![allow(dead_code)]

extern "C" {
    /// The biped of Table 1 built and stepped by ODE's C API
    /// (`csrc/biped_ref.c`, whose header gives the flat layout of `flat`
    /// and `torques`): records every body's 13-double state after every
    /// step into `out_states`, and returns the total contact count, or -1
    /// on a malformed description.
    pub fn nepso_ref_biped(
        flat: *const f64,
        flat_len: i64,
        torques: *const f64,
        steps: i32,
        quick_iters: i32,
        dt: f64,
        out_states: *mut f64,
    ) -> i64;
}
