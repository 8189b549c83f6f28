//! Collision detection: the surface parameters of contacts and the near
//! callback handed to `dSpaceCollide`.
//!
//! The callback mirrors ODE's demos: geoms on the same body, or on two
//! bodies already connected by a (non-contact) joint, do not collide; for
//! every other pair `dCollide` fills up to `max_contacts` contact points and
//! each becomes a contact joint in the world's contact group, which the step
//! empties afterwards. Category/collide bits are tested by ODE itself before
//! the callback is called.

use super::error::{check_non_negative, check_unit_interval, invalid, OdeError};
use ode_sys as sys;
use std::any::Any;
use std::os::raw::{c_int, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Surface parameters of every contact the world creates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceParams {
    /// Coulomb friction coefficient (`f64::INFINITY` allowed: no slip).
    pub mu: f64,
    /// Contact ERP (`dContactSoftERP`), or `None` for the world's ERP.
    pub soft_erp: Option<f64>,
    /// Contact CFM (`dContactSoftCFM`), or `None` for the world's CFM.
    pub soft_cfm: Option<f64>,
    /// Restitution `(bounce in [0,1], minimum incoming speed)`
    /// (`dContactBounce`), or `None` for no bounce.
    pub bounce: Option<(f64, f64)>,
    /// Contact points per colliding geom pair (1..=64).
    pub max_contacts: usize,
}

impl Default for SurfaceParams {
    /// `mu = 1`, soft ERP 0.2, soft CFM 1e-5, no bounce, 4 contacts per pair.
    fn default() -> Self {
        SurfaceParams {
            mu: 1.0,
            soft_erp: Some(0.2),
            soft_cfm: Some(1e-5),
            bounce: None,
            max_contacts: 4,
        }
    }
}

/// Largest accepted [`SurfaceParams::max_contacts`].
pub const MAX_CONTACTS_PER_PAIR: usize = 64;

impl SurfaceParams {
    /// Check every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), OdeError> {
        if self.mu.is_nan() || self.mu < 0.0 {
            return Err(invalid(
                "friction mu",
                format!("{} must be >= 0 (infinity allowed)", self.mu),
            ));
        }
        if let Some(e) = self.soft_erp {
            check_unit_interval("contact soft ERP", e)?;
        }
        if let Some(c) = self.soft_cfm {
            check_non_negative("contact soft CFM", c)?;
        }
        if let Some((b, v)) = self.bounce {
            check_unit_interval("contact bounce", b)?;
            check_non_negative("contact bounce velocity", v)?;
        }
        if self.max_contacts == 0 || self.max_contacts > MAX_CONTACTS_PER_PAIR {
            return Err(invalid(
                "max contacts per pair",
                format!(
                    "{} must lie in 1..={MAX_CONTACTS_PER_PAIR}",
                    self.max_contacts
                ),
            ));
        }
        Ok(())
    }

    /// The `dSurfaceParameters` ODE gets (mode bits from the options set).
    pub(crate) fn to_ode(self) -> sys::dSurfaceParameters {
        let mut s = sys::dSurfaceParameters {
            mu: self.mu,
            ..Default::default()
        };
        let mut mode = 0u32;
        if let Some(e) = self.soft_erp {
            mode |= sys::dContactSoftERP;
            s.soft_erp = e;
        }
        if let Some(c) = self.soft_cfm {
            mode |= sys::dContactSoftCFM;
            s.soft_cfm = c;
        }
        if let Some((b, v)) = self.bounce {
            mode |= sys::dContactBounce;
            s.bounce = b;
            s.bounce_vel = v;
        }
        s.mode = mode as c_int;
        s
    }
}

/// What the near callback needs, passed through `dSpaceCollide`'s `void*`.
pub(crate) struct CollideCtx<'a> {
    pub world: sys::dWorldID,
    pub group: sys::dJointGroupID,
    /// Preallocated contacts with the surface already filled in; `dCollide`
    /// writes only their `geom` part.
    pub contacts: &'a mut [sys::dContact],
    /// Contact joints created so far in this collision pass.
    pub count: usize,
    /// Colliding geom pairs of this pass with their contact counts (cleared
    /// by the caller; reuses its capacity, so no allocation per step).
    pub pairs: &'a mut Vec<(sys::dGeomID, sys::dGeomID, u32)>,
    /// A panic caught inside the callback, re-raised after `dSpaceCollide`.
    pub panic: Option<Box<dyn Any + Send + 'static>>,
}

/// Run collision detection on `space`: contact joints go into `ctx.group`.
/// A panic inside the callback is re-raised here, after ODE has returned.
#[inline]
pub(crate) fn collide(space: sys::dSpaceID, ctx: &mut CollideCtx<'_>) {
    // SAFETY: `space` is a live space owned by the calling world; `ctx`
    // outlives the call and is only accessed through the pointer by
    // `near_callback` while dSpaceCollide runs on this thread.
    unsafe {
        sys::dSpaceCollide(
            space,
            (ctx as *mut CollideCtx<'_>).cast::<c_void>(),
            Some(near_callback),
        )
    };
    if let Some(p) = ctx.panic.take() {
        std::panic::resume_unwind(p);
    }
}

unsafe extern "C" fn near_callback(data: *mut c_void, o1: sys::dGeomID, o2: sys::dGeomID) {
    // SAFETY: `data` is the `CollideCtx` passed by `collide`, exclusively
    // ours for the duration of dSpaceCollide.
    let ctx = unsafe { &mut *data.cast::<CollideCtx<'_>>() };
    if ctx.panic.is_some() {
        return;
    }
    // Never unwind through ODE's C frames.
    if let Err(p) = catch_unwind(AssertUnwindSafe(|| near(ctx, o1, o2))) {
        ctx.panic = Some(p);
    }
}

#[inline]
fn near(ctx: &mut CollideCtx<'_>, o1: sys::dGeomID, o2: sys::dGeomID) {
    // SAFETY: o1/o2 are live geoms handed to us by dSpaceCollide; the world
    // and group are live; `contacts` has `len` elements of stride
    // size_of::<dContact>(), as dCollide's `skip` argument says.
    unsafe {
        let b1 = sys::dGeomGetBody(o1);
        let b2 = sys::dGeomGetBody(o2);
        if !b1.is_null() && b1 == b2 {
            return;
        }
        if !b1.is_null()
            && !b2.is_null()
            && sys::dAreConnectedExcluding(b1, b2, sys::dJointType_dJointTypeContact as c_int) != 0
        {
            return;
        }
        let n = sys::dCollide(
            o1,
            o2,
            ctx.contacts.len() as c_int,
            &mut ctx.contacts[0].geom,
            std::mem::size_of::<sys::dContact>() as c_int,
        );
        let n = (n.max(0) as usize).min(ctx.contacts.len());
        for c in &ctx.contacts[..n] {
            let j = sys::dJointCreateContact(ctx.world, ctx.group, c);
            sys::dJointAttach(j, b1, b2);
        }
        ctx.count += n;
        if n > 0 {
            ctx.pairs.push((o1, o2, n as u32));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::{Mass, World};

    /// A panic inside the near callback does not unwind through ODE: it is
    /// caught, dSpaceCollide finishes, and the panic is re-raised after.
    #[test]
    fn a_panic_in_the_near_callback_is_re_raised_after_ode_returns() {
        let mut w = World::new().unwrap();
        for _ in 0..2 {
            let b = w.create_body();
            w.set_mass(b, &Mass::sphere_total(1.0, 0.1).unwrap());
            let g = w.create_sphere(0.1).unwrap();
            w.attach_geom(g, Some(b)).unwrap();
        }
        // An empty contact buffer makes `near` index out of bounds: a panic
        // on the Rust side of the callback.
        let mut empty: [sys::dContact; 0] = [];
        let mut pairs = Vec::new();
        let mut ctx = CollideCtx {
            world: w.world,
            group: w.contact_group,
            contacts: &mut empty,
            count: 0,
            pairs: &mut pairs,
            panic: None,
        };
        let space = w.space;
        let r = std::panic::catch_unwind(AssertUnwindSafe(|| collide(space, &mut ctx)));
        let msg = crate::sandbox::panic_text(r.unwrap_err().as_ref());
        assert!(msg.contains("index out of bounds"), "{msg}");
        // ODE is fine afterwards: the world still steps and collides.
        w.step(0.001).unwrap();
        assert!(w.contact_count() > 0);
    }
}
