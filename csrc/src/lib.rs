//! The C reference programs of nepso's parity tests and benchmarks: ODE
//! driven from C (`*.c` in this crate's folder, `csrc/`), with exactly the
//! ODE calls of `nepso::ode::World`, in the same order (`ode_ref_common.h`
//! lists them), so that the tests can demand bit-identical results.
//!
//! A dev-dependency of nepso only: its tests and benches `use` these
//! declarations, and the library, the binary and the Python extension never
//! compile the C. The items exist with the `ode` feature (nepso's `biped`
//! turns it on); without it the crate is empty and needs no ODE.
//!
//! Every function is C and `unsafe` to call. In common, each needs ODE
//! initialised first (`nepso::ode::init()`: the programs never call
//! `dInitODE2`/`dCloseODE`, whose counters the Rust side owns), and every
//! pointer valid for the doubles the function reads or writes, as listed.

#[cfg(feature = "ode")]
use std::os::raw::{c_int, c_long, c_longlong};

// libode on the link line after the C archive (see build.rs).
#[cfg(feature = "ode")]
extern crate ode_sys as _;

#[cfg(feature = "ode")]
extern "C" {
    /// A tumbling box dropped on a plane, settling with contacts
    /// (`box_on_plane.c`; Rust twin: `tests/support/scenes.rs`'s
    /// `box_on_plane`). Runs `steps` steps (`quick_iters` 0: `dWorldStep`,
    /// else `dWorldQuickStep` with that many iterations), writes the body's
    /// 13-double state (position, quaternion, linear and angular velocity)
    /// to `out13` and returns the total number of contact joints made.
    ///
    /// # Safety
    /// ODE initialised; `out13` valid for 13 writes.
    pub fn nepso_ref_box_on_plane(quick_iters: c_int, steps: c_int, out13: *mut f64) -> c_long;

    /// A chain of 5 capsule links hanging from a hinge (`hinge_chain.c`;
    /// Rust twin: `hinge_chain`). Writes 5 * 13 body-state doubles, then the
    /// 5 hinge angles, then the 5 hinge rates, to `out`; returns the total
    /// number of contact joints.
    ///
    /// # Safety
    /// ODE initialised; `out` valid for 5 * 15 writes.
    pub fn nepso_ref_hinge_chain(quick_iters: c_int, steps: c_int, out: *mut f64) -> c_long;

    /// An 11-body, 10-hinge two-legged figure under PD control (`legs11.c`;
    /// Rust twin: `legs11`; a biped-sized load, not the paper's robot).
    /// Writes the 11 bodies' 13-double states to `out`; returns the total
    /// number of contact joints.
    ///
    /// # Safety
    /// ODE initialised; `out` valid for 11 * 13 writes.
    pub fn nepso_ref_legs11(quick_iters: c_int, steps: c_int, out: *mut f64) -> c_long;

    /// The biped of Table 1 built from the flat description that
    /// `nepso::biped::model::ModelSpec::to_flat` writes (`biped_ref.c`,
    /// whose header gives the layout of `flat` and `torques`), replaying
    /// `torques` (two doubles per joint and step) with time step `dt`:
    /// records every body's 13-double state after every step into
    /// `out_states`, and returns the total contact count, or -1 on a
    /// malformed description.
    ///
    /// # Safety
    /// ODE initialised; `flat` valid for `flat_len` reads, `torques` for
    /// `steps` * joints * 2 reads, `out_states` for `steps` * bodies * 13
    /// writes.
    pub fn nepso_ref_biped(
        flat: *const f64,
        flat_len: c_long,
        torques: *const f64,
        steps: c_int,
        quick_iters: c_int,
        dt: f64,
        out_states: *mut f64,
    ) -> c_long;

    /// The ODE step floor of a biped episode (`biped_floor.c`, for
    /// `benches/search_floor.rs`): the robot and the replay of
    /// [`nepso_ref_biped`] without recording any state. With `times_ns`
    /// non-null every part of the episode is timed on `CLOCK_MONOTONIC` and
    /// its nanoseconds are added to `times_ns[0..6]` (build, torques,
    /// collision, stepper, `dJointGroupEmpty`, destroy), and `times_ns[6]`
    /// counts the intervals timed. Returns the total contact count, or -1
    /// on a malformed description.
    ///
    /// # Safety
    /// As [`nepso_ref_biped`] for `flat` and `torques`; `times_ns` null or
    /// valid for 7 reads and writes.
    pub fn nepso_floor_biped(
        flat: *const f64,
        flat_len: c_long,
        torques: *const f64,
        steps: c_int,
        quick_iters: c_int,
        dt: f64,
        times_ns: *mut c_longlong,
    ) -> c_long;

    /// The cost of one clock read as it lands in a timed interval of
    /// [`nepso_floor_biped`]: the mean of `n` back-to-back differences, in
    /// nanoseconds.
    ///
    /// # Safety
    /// None beyond being C: it reads the clock only.
    pub fn nepso_floor_clock_ns(n: c_int) -> f64;
}
