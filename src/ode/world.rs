//! The owning [`World`]: ODE world, collision space, contact group and the
//! world's own threading implementation, plus every body, geom and joint
//! created through it.

use super::contact::{collide, CollideCtx, SurfaceParams};
use super::error::{check_finite3, check_non_negative, check_positive, invalid, OdeError};
use super::error::{Quantity, StepError};
use super::init::{init, RNG_LOCK};
use ode_sys as sys;
use std::cell::Cell;
use std::os::raw::c_int;

/// Which collision space the world uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpaceKind {
    /// `dSimpleSpaceCreate`: tests every pair, in geom insertion order. The
    /// order of contacts (and so the result) depends only on the order in
    /// which geoms were created: build worlds in the same order to reproduce
    /// them. The default (the scenes here have a handful of geoms).
    #[default]
    Simple,
    /// `dHashSpaceCreate`: a multi-resolution hash grid, also deterministic
    /// for a fixed creation order. Asserts if a geom's bounding box becomes
    /// huge, which the divergence check normally prevents.
    Hash,
}

/// Bounds of the post-step divergence check. A body whose position,
/// linear or angular velocity has a component beyond these (or that is not
/// finite) ends the simulation with [`StepError::Diverged`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DivergenceLimits {
    /// Largest |coordinate| of a body position, m.
    pub max_position: f64,
    /// Largest |component| of a linear velocity, m/s.
    pub max_linear_velocity: f64,
    /// Largest |component| of an angular velocity, rad/s.
    pub max_angular_velocity: f64,
}

impl Default for DivergenceLimits {
    /// 1e4 m, 1e3 m/s, 1e4 rad/s: far beyond any sane robot motion, still
    /// far below where ODE's assertions fire.
    fn default() -> Self {
        DivergenceLimits {
            max_position: 1e4,
            max_linear_velocity: 1e3,
            max_angular_velocity: 1e4,
        }
    }
}

thread_local! {
    static THREAD_DATA: Cell<bool> = const { Cell::new(false) };
}

/// A rigid-body world that owns everything created in it.
///
/// Bodies, geoms and joints are referred to by copyable handles
/// ([`BodyHandle`](super::BodyHandle), [`GeomHandle`](super::GeomHandle),
/// [`HingeHandle`](super::HingeHandle), ...) that are only valid for the
/// world that made them; using a handle with another world panics.
///
/// Dropping the world frees everything in the order ODE requires: the
/// contact group, the space (which destroys its geoms), the joints, the
/// bodies, the world, and then the world's own threading implementation.
///
/// A `World` is `Send` (each has its own threading implementation; see the
/// module docs) but not `Sync`.
pub struct World {
    pub(crate) id: u32,
    pub(crate) world: sys::dWorldID,
    pub(crate) space: sys::dSpaceID,
    pub(crate) contact_group: sys::dJointGroupID,
    threading: sys::dThreadingImplementationID,
    pub(crate) bodies: Vec<sys::dBodyID>,
    /// Per body: ODE's pointers to its position, linear and angular
    /// velocity, read by the divergence check without three calls per body.
    pub(crate) body_state: Vec<[*const sys::dReal; 3]>,
    pub(crate) geoms: Vec<sys::dGeomID>,
    pub(crate) joints: Vec<sys::dJointID>,
    contacts: Vec<sys::dContact>,
    pub(crate) contact_pairs: Vec<(sys::dGeomID, sys::dGeomID, u32)>,
    surface: SurfaceParams,
    limits: DivergenceLimits,
    last_contacts: usize,
    steps: u64,
    quick_iterations: Option<u32>,
    diverged: Option<StepError>,
}

// SAFETY: a World exclusively owns its ODE objects (no handle gives access
// from elsewhere, `World` is not `Sync`), and it has its own threading
// implementation, so stepping it on another thread shares no mutable ODE
// state with other worlds. ODE's one remaining global, the QuickStep RNG, is
// guarded by RNG_LOCK whenever it can be touched (> 8 iterations).
unsafe impl Send for World {}

impl World {
    /// A world with a simple space, zero gravity and ODE's defaults
    /// (ERP 0.2, CFM 1e-5), default contact surface and divergence limits.
    ///
    /// ODE calls made, in order (the C reference programs repeat them):
    /// `dWorldCreate`, `dThreadingAllocateSelfThreadedImplementation`,
    /// `dWorldSetStepThreadingImplementation`, `dSimpleSpaceCreate(0)` (or
    /// `dHashSpaceCreate(0)`), `dJointGroupCreate(0)`.
    pub fn new() -> Result<World, OdeError> {
        World::with_space(SpaceKind::Simple)
    }

    /// A world whose collision space is of the given kind.
    pub fn with_space(kind: SpaceKind) -> Result<World, OdeError> {
        init();
        THREAD_DATA.with(|d| {
            if !d.get() {
                // SAFETY: ODE is initialised; allocating per-thread data is
                // what ODE asks of every thread using it (a no-op in this
                // build).
                unsafe {
                    sys::dAllocateODEDataForThread(sys::dAllocateODEDataFlags_dAllocateMaskAll as _)
                };
                d.set(true);
            }
        });
        let surface = SurfaceParams::default();
        // SAFETY: plain constructors; every result is checked for null below
        // and, once stored in `w`, freed by `Drop` exactly once.
        let mut w = unsafe {
            let world = sys::dWorldCreate();
            World {
                id: super::init::take_world_id(),
                world,
                space: std::ptr::null_mut(),
                contact_group: std::ptr::null_mut(),
                threading: std::ptr::null_mut(),
                bodies: Vec::new(),
                body_state: Vec::new(),
                geoms: Vec::new(),
                joints: Vec::new(),
                contacts: Vec::new(),
                contact_pairs: Vec::new(),
                surface,
                limits: DivergenceLimits::default(),
                last_contacts: 0,
                steps: 0,
                quick_iterations: None,
                diverged: None,
            }
        };
        if w.world.is_null() {
            return Err(OdeError::Allocation("a world".into()));
        }
        // SAFETY: `w.world` is live; the threading implementation is stored
        // in `w` and freed after the world in Drop.
        unsafe {
            w.threading = sys::dThreadingAllocateSelfThreadedImplementation();
            if w.threading.is_null() {
                return Err(OdeError::Allocation("a threading implementation".into()));
            }
            sys::dWorldSetStepThreadingImplementation(
                w.world,
                sys::dThreadingImplementationGetFunctions(w.threading),
                w.threading,
            );
            w.space = match kind {
                SpaceKind::Simple => sys::dSimpleSpaceCreate(std::ptr::null_mut()),
                SpaceKind::Hash => sys::dHashSpaceCreate(std::ptr::null_mut()),
            };
            if w.space.is_null() {
                return Err(OdeError::Allocation("a space".into()));
            }
            w.contact_group = sys::dJointGroupCreate(0);
            if w.contact_group.is_null() {
                return Err(OdeError::Allocation("a joint group".into()));
            }
        }
        w.set_surface(surface)?;
        Ok(w)
    }

    /// Panic unless `handle_world` is this world's id.
    #[inline]
    #[track_caller]
    pub(crate) fn check_owner(&self, handle_world: u32) {
        assert!(
            handle_world == self.id,
            "a handle from another World was used with this World"
        );
    }

    /// Set gravity (m/s², world frame), e.g. `[0.0, 0.0, -9.81]`.
    pub fn set_gravity(&mut self, g: [f64; 3]) -> Result<(), OdeError> {
        let g = check_finite3("gravity", g)?;
        // SAFETY: live world.
        unsafe { sys::dWorldSetGravity(self.world, g[0], g[1], g[2]) };
        Ok(())
    }

    /// Gravity currently set.
    pub fn gravity(&self) -> [f64; 3] {
        let mut g = [0.0; 4];
        // SAFETY: live world; dWorldGetGravity writes 3 (of a dVector3's 4)
        // reals.
        unsafe { sys::dWorldGetGravity(self.world, g.as_mut_ptr()) };
        [g[0], g[1], g[2]]
    }

    /// Global error reduction parameter, in `[0, 1]`.
    pub fn set_erp(&mut self, erp: f64) -> Result<(), OdeError> {
        super::error::check_unit_interval("world ERP", erp)?;
        // SAFETY: live world.
        unsafe { sys::dWorldSetERP(self.world, erp) };
        Ok(())
    }

    /// Global constraint force mixing, finite and >= 0.
    pub fn set_cfm(&mut self, cfm: f64) -> Result<(), OdeError> {
        check_non_negative("world CFM", cfm)?;
        // SAFETY: live world.
        unsafe { sys::dWorldSetCFM(self.world, cfm) };
        Ok(())
    }

    /// The world's ERP.
    pub fn erp(&self) -> f64 {
        // SAFETY: live world.
        unsafe { sys::dWorldGetERP(self.world) }
    }

    /// The world's CFM.
    pub fn cfm(&self) -> f64 {
        // SAFETY: live world.
        unsafe { sys::dWorldGetCFM(self.world) }
    }

    /// Depth (m) to which contacts may sink before being corrected
    /// (`dWorldSetContactSurfaceLayer`), finite and >= 0.
    pub fn set_contact_surface_layer(&mut self, depth: f64) -> Result<(), OdeError> {
        check_non_negative("contact surface layer", depth)?;
        // SAFETY: live world.
        unsafe { sys::dWorldSetContactSurfaceLayer(self.world, depth) };
        Ok(())
    }

    /// Largest velocity (m/s) contacts may use to correct penetration
    /// (`dWorldSetContactMaxCorrectingVel`); `f64::INFINITY` is ODE's default.
    pub fn set_contact_max_correcting_vel(&mut self, v: f64) -> Result<(), OdeError> {
        if v.is_nan() || v < 0.0 {
            return Err(invalid(
                "contact max correcting velocity",
                format!("{v} must be >= 0"),
            ));
        }
        // SAFETY: live world.
        unsafe { sys::dWorldSetContactMaxCorrectingVel(self.world, v) };
        Ok(())
    }

    /// Surface parameters for all future contacts.
    pub fn set_surface(&mut self, s: SurfaceParams) -> Result<(), OdeError> {
        s.validate()?;
        let proto = sys::dContact {
            surface: s.to_ode(),
            ..Default::default()
        };
        self.contacts = vec![proto; s.max_contacts];
        self.surface = s;
        Ok(())
    }

    /// The surface parameters in force.
    pub fn surface(&self) -> SurfaceParams {
        self.surface
    }

    /// Bounds of the post-step divergence check (every field > 0).
    pub fn set_divergence_limits(&mut self, l: DivergenceLimits) -> Result<(), OdeError> {
        check_positive("divergence max_position", l.max_position)?;
        check_positive("divergence max_linear_velocity", l.max_linear_velocity)?;
        check_positive("divergence max_angular_velocity", l.max_angular_velocity)?;
        self.limits = l;
        Ok(())
    }

    /// The divergence limits in force.
    pub fn divergence_limits(&self) -> DivergenceLimits {
        self.limits
    }

    /// Contact joints created by the last step's collision pass.
    #[inline]
    pub fn contact_count(&self) -> usize {
        self.last_contacts
    }

    /// Steps completed.
    #[inline]
    pub fn step_count(&self) -> u64 {
        self.steps
    }

    /// Number of bodies.
    #[inline]
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// One `dWorldStep` (the exact "big matrix" stepper, deterministic): see
    /// [`World::quick_step`] for the sequence of calls.
    #[inline]
    pub fn step(&mut self, dt: f64) -> Result<(), StepError> {
        self.pre_step(dt)?;
        self.collide_now();
        // SAFETY: live world; dt checked finite and > 0.
        let ok = unsafe { sys::dWorldStep(self.world, dt) };
        self.post_step(ok)
    }

    /// One `dWorldQuickStep` with `iterations` SOR iterations (1..=10000).
    ///
    /// Each step: collision (`dSpaceCollide` into the contact group), the
    /// stepper, `dJointGroupEmpty`, then the divergence check of every body.
    /// With more than 8 iterations QuickStep draws from ODE's process-global
    /// RNG; the draw is serialised with a lock, but the result then depends
    /// on what else drew before (see the module docs on determinism).
    #[inline]
    pub fn quick_step(&mut self, dt: f64, iterations: u32) -> Result<(), StepError> {
        self.pre_step(dt)?;
        if iterations == 0 || iterations > 10_000 {
            return Err(StepError::Invalid(invalid(
                "QuickStep iterations",
                format!("{iterations} must lie in 1..=10000"),
            )));
        }
        if self.quick_iterations != Some(iterations) {
            // SAFETY: live world; iterations in range.
            unsafe { sys::dWorldSetQuickStepNumIterations(self.world, iterations as c_int) };
            self.quick_iterations = Some(iterations);
        }
        self.collide_now();
        let ok = if iterations > 8 {
            let _g = RNG_LOCK.lock();
            // SAFETY: live world; the global RNG it draws from is locked.
            unsafe { sys::dWorldQuickStep(self.world, dt) }
        } else {
            // SAFETY: live world; with <= 8 iterations no RNG draw happens.
            unsafe { sys::dWorldQuickStep(self.world, dt) }
        };
        self.post_step(ok)
    }

    #[inline]
    fn pre_step(&self, dt: f64) -> Result<(), StepError> {
        if let Some(e) = &self.diverged {
            return Err(e.clone());
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::Invalid(invalid(
                "time step",
                format!("{dt} must be finite and > 0"),
            )));
        }
        Ok(())
    }

    #[inline]
    fn collide_now(&mut self) {
        self.contact_pairs.clear();
        let mut ctx = CollideCtx {
            world: self.world,
            group: self.contact_group,
            contacts: &mut self.contacts,
            count: 0,
            pairs: &mut self.contact_pairs,
            panic: None,
        };
        collide(self.space, &mut ctx);
        self.last_contacts = ctx.count;
    }

    #[inline]
    fn post_step(&mut self, ok: c_int) -> Result<(), StepError> {
        // SAFETY: live group; its contact joints are no longer needed.
        unsafe { sys::dJointGroupEmpty(self.contact_group) };
        self.steps += 1;
        if ok == 0 {
            self.diverged = Some(StepError::StepperFailed);
            return Err(StepError::StepperFailed);
        }
        match self.check_divergence() {
            Ok(()) => Ok(()),
            Err(e) => {
                self.diverged = Some(e.clone());
                Err(e)
            }
        }
    }

    /// Check every body against the divergence limits (done after every
    /// step; public for callers that set states by hand). The orientation
    /// is not read: ODE integrates and renormalises the quaternion from the
    /// angular velocity, so it stays finite while that is finite and
    /// bounded (saves a call per body per step).
    #[inline]
    pub fn check_divergence(&self) -> Result<(), StepError> {
        let l = &self.limits;
        for (i, ptrs) in self.body_state.iter().enumerate() {
            // SAFETY: the pointers are what dBodyGetPosition/LinearVel/
            // AngularVel returned for a body that is still alive; in ODE
            // they are the addresses of arrays inside the dxBody object
            // (`b->posr.pos`, `b->lvel`, `b->avel` in 0.16's ode/src/body.cpp),
            // which never moves and is freed only by dBodyDestroy in Drop.
            let (p, v, w) = unsafe { (read3(ptrs[0]), read3(ptrs[1]), read3(ptrs[2])) };
            let checks = [
                (Quantity::Position, p, l.max_position),
                (Quantity::LinearVelocity, v, l.max_linear_velocity),
                (Quantity::AngularVelocity, w, l.max_angular_velocity),
            ];
            for (quantity, x, limit) in checks {
                // `!(a <= b)` is also true for NaN.
                if !(x[0].abs() <= limit && x[1].abs() <= limit && x[2].abs() <= limit) {
                    return Err(self.diverged_error(i, quantity, x, limit));
                }
            }
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn diverged_error(
        &self,
        body: usize,
        quantity: Quantity,
        x: [f64; 3],
        limit: f64,
    ) -> StepError {
        StepError::Diverged {
            body,
            quantity,
            value: [x[0], x[1], x[2], 0.0],
            limit,
            step: self.steps,
        }
    }

    /// Has a step failed (the world then refuses further steps)?
    pub fn has_diverged(&self) -> bool {
        self.diverged.is_some()
    }
}

/// Read a `dVector3`'s first three reals.
///
/// # Safety
/// `p` must point to at least three readable `dReal`s.
#[inline]
pub(crate) unsafe fn read3(p: *const sys::dReal) -> [f64; 3] {
    // SAFETY: guaranteed by the caller.
    unsafe { [*p, *p.add(1), *p.add(2)] }
}

/// Read four reals (a quaternion).
///
/// # Safety
/// `p` must point to at least four readable `dReal`s.
#[inline]
pub(crate) unsafe fn read4(p: *const sys::dReal) -> [f64; 4] {
    // SAFETY: guaranteed by the caller.
    unsafe { [*p, *p.add(1), *p.add(2), *p.add(3)] }
}

impl Drop for World {
    fn drop(&mut self) {
        // SAFETY: each pointer is either null (construction failed before
        // it was made) or live and owned by this world alone; the order is
        // the one ODE requires: contact joints, then the space (destroying
        // its geoms), joints, bodies, the world, and last the threading
        // implementation the world referred to.
        unsafe {
            if !self.contact_group.is_null() {
                sys::dJointGroupDestroy(self.contact_group);
            }
            if !self.space.is_null() {
                sys::dSpaceDestroy(self.space);
            }
            for &j in &self.joints {
                sys::dJointDestroy(j);
            }
            for &b in &self.bodies {
                sys::dBodyDestroy(b);
            }
            if !self.world.is_null() {
                sys::dWorldDestroy(self.world);
            }
            if !self.threading.is_null() {
                sys::dThreadingFreeImplementation(self.threading);
            }
        }
    }
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("id", &self.id)
            .field("bodies", &self.bodies.len())
            .field("geoms", &self.geoms.len())
            .field("joints", &self.joints.len())
            .field("steps", &self.steps)
            .field("last_contacts", &self.last_contacts)
            .finish()
    }
}
