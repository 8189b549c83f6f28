//! Safe wrapper over the `ode-sys` bindings of the Open Dynamics Engine
//! (Debian's libode 0.16, double precision, internal assertions on).
//!
//! # Ownership
//! One owning [`World`] holds the ODE world, its collision space, its
//! contact joint group and its own threading implementation, plus every
//! body, geom and joint made through it. Callers get copyable typed handles
//! ([`BodyHandle`], [`GeomHandle`], [`HingeHandle`], [`UniversalHandle`],
//! [`FixedHandle`]) and pass them back to the world's methods, rapier style;
//! no raw pointer leaves this module and there is no `Rc<RefCell<_>>`.
//! Dropping the world frees, in ODE's order: the contact group, the space
//! (and with it the geoms), the joints, the bodies, the world, and finally
//! the world's threading implementation.
//!
//! # ODE never ends the process
//! ODE answers bad input and blow-ups with assertions that `abort()`. This
//! wrapper therefore
//! * validates every argument before ODE sees it (non-finite numbers,
//!   mass <= 0, inertia not positive definite, zero-length axes, box sides
//!   <= 0, zero quaternions, ...) and returns [`OdeError`] saying what was
//!   wrong;
//! * checks every body after every step ([`DivergenceLimits`]) and returns
//!   [`StepError::Diverged`] before ODE reaches an assertion; a diverged
//!   world refuses to step again;
//! * routes ODE's message/debug/error text into Rust ([`take_messages`]),
//!   never printed raw;
//! * for what still gets through, [`crate::sandbox`] runs an evaluation in a
//!   forked child process.
//!
//! # Threads
//! ODE is initialised once ([`init`], a `std::sync::Once`; never closed).
//! Each world gets its own `dThreadingAllocateSelfThreadedImplementation`
//! (ODE's shared default one uses fake mutexes and aborts when two threads
//! step two worlds), so [`World`] is `Send`: separate worlds can step on
//! separate threads with results bit-identical to single-threaded runs.
//! The collision callback catches Rust panics and re-raises them after
//! `dSpaceCollide` returns.
//!
//! # Determinism
//! * [`World::step`] (`dWorldStep`) draws no random numbers: the same build,
//!   the same calls in the same order give bit-identical states, on any
//!   thread.
//! * [`World::quick_step`] with **8 or fewer** iterations is equally
//!   deterministic. With more, QuickStep reorders constraints using ODE's one
//!   process-global RNG ([`set_rand_seed`]); results then depend on
//!   everything that drew from it before, so they are only reproducible in a
//!   single-threaded process that sets the seed first.
//! * Collision order follows geom creation order in both space kinds
//!   ([`SpaceKind`]): build a world in the same order to reproduce it.
//!
//! # Example: a box falling on a plane
//! ```
//! use nepso::ode::{Mass, World};
//!
//! let mut w = World::new()?;
//! w.set_gravity([0.0, 0.0, -9.81])?;
//! w.create_plane([0.0, 0.0, 1.0], 0.0)?;
//! let body = w.create_body();
//! w.set_mass(body, &Mass::box_total(1.0, [0.2, 0.2, 0.2])?);
//! w.set_position(body, [0.0, 0.0, 1.0])?;
//! let geom = w.create_box([0.2, 0.2, 0.2])?;
//! w.attach_geom(geom, Some(body))?;
//! for _ in 0..2000 {
//!     w.step(0.001)?;
//! }
//! let z = w.position(body)[2];
//! assert!((z - 0.1).abs() < 0.01, "resting on the plane, z = {z}");
//! assert!(w.contact_count() > 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod body;
mod contact;
mod error;
mod geom;
mod init;
mod joint;
mod world;

pub use body::{Axis, BodyHandle, Mass, Rotation};
pub use contact::{SurfaceParams, MAX_CONTACTS_PER_PAIR};
pub use error::{OdeError, Quantity, StepError};
pub use geom::GeomHandle;
#[cfg(any(test, feature = "test-hooks"))]
pub use init::emit_test_message;
pub(crate) use init::{after_fork_in_child, set_fatal_text_fd, EvaluationState};
pub use init::{
    init, rand_seed, set_rand_seed, take_messages, MessageKind, OdeMessage, MESSAGES_KEPT,
};
pub use joint::{
    FixedHandle, HingeHandle, JointHandle, JointParam, UniversalAxis, UniversalHandle,
};
pub use world::{DivergenceLimits, SpaceKind, World};
