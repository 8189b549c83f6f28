//! Collision geometry: planes, boxes, spheres and capsules in the world's
//! space, static or attached to a body, with category/collide bits.

use super::body::{check_rotation, to_dmatrix3, BodyHandle, Rotation};
use super::error::{check_axis, check_finite, check_finite3, check_positive, OdeError};
use super::world::{read3, World};
use ode_sys as sys;

/// A geom in one [`World`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct GeomHandle {
    pub(crate) world: u32,
    pub(crate) index: u32,
}

impl GeomHandle {
    /// Position in the world's geom creation order.
    pub fn index(self) -> usize {
        self.index as usize
    }
}

impl World {
    #[inline]
    #[track_caller]
    pub(crate) fn geom_ptr(&self, h: GeomHandle) -> sys::dGeomID {
        self.check_owner(h.world);
        self.geoms[h.index as usize]
    }

    fn push_geom(&mut self, g: sys::dGeomID) -> Result<GeomHandle, OdeError> {
        if g.is_null() {
            return Err(OdeError::Allocation("a geom".into()));
        }
        self.geoms.push(g);
        Ok(GeomHandle {
            world: self.id,
            index: (self.geoms.len() - 1) as u32,
        })
    }

    /// A static plane `n · x = d` (`dCreatePlane`; ODE normalises `n`).
    /// Planes are not placeable: they cannot be attached to bodies.
    pub fn create_plane(&mut self, normal: [f64; 3], d: f64) -> Result<GeomHandle, OdeError> {
        let n = check_axis("plane normal", normal)?;
        let d = check_finite("plane offset", d)?;
        // SAFETY: live space; the geom is destroyed with the space.
        let g = unsafe { sys::dCreatePlane(self.space, n[0], n[1], n[2], d) };
        self.push_geom(g)
    }

    /// A box with side lengths `lengths` (`dCreateBox`), static until
    /// attached.
    pub fn create_box(&mut self, lengths: [f64; 3]) -> Result<GeomHandle, OdeError> {
        if !lengths.iter().all(|x| x.is_finite() && *x > 0.0) {
            return Err(super::error::invalid(
                "box lengths",
                format!("{lengths:?}: every length must be finite and > 0"),
            ));
        }
        // SAFETY: live space; lengths > 0.
        let g = unsafe { sys::dCreateBox(self.space, lengths[0], lengths[1], lengths[2]) };
        self.push_geom(g)
    }

    /// A sphere (`dCreateSphere`).
    pub fn create_sphere(&mut self, radius: f64) -> Result<GeomHandle, OdeError> {
        check_positive("sphere radius", radius)?;
        // SAFETY: live space; radius > 0.
        let g = unsafe { sys::dCreateSphere(self.space, radius) };
        self.push_geom(g)
    }

    /// A capsule along its local z axis, cylinder length `length` without
    /// the caps (`dCreateCapsule`).
    pub fn create_capsule(&mut self, radius: f64, length: f64) -> Result<GeomHandle, OdeError> {
        check_positive("capsule radius", radius)?;
        check_positive("capsule length", length)?;
        // SAFETY: live space; sizes > 0.
        let g = unsafe { sys::dCreateCapsule(self.space, radius, length) };
        self.push_geom(g)
    }

    fn is_plane(&self, g: sys::dGeomID) -> bool {
        // SAFETY: live geom.
        unsafe { sys::dGeomGetClass(g) == sys::dPlaneClass as i32 }
    }

    /// Attach the geom to a body (`dGeomSetBody`), or detach it with `None`.
    /// Planes cannot be attached.
    pub fn attach_geom(&mut self, g: GeomHandle, body: Option<BodyHandle>) -> Result<(), OdeError> {
        let gp = self.geom_ptr(g);
        if self.is_plane(gp) {
            return Err(OdeError::InvalidOperation(
                "a plane is not placeable and cannot be attached to a body".into(),
            ));
        }
        let bp = match body {
            Some(b) => self.body_ptr(b),
            None => std::ptr::null_mut(),
        };
        // SAFETY: live geom and (null or live) body of this world.
        unsafe { sys::dGeomSetBody(gp, bp) };
        Ok(())
    }

    fn placeable(&self, g: GeomHandle, what: &str) -> Result<sys::dGeomID, OdeError> {
        let gp = self.geom_ptr(g);
        if self.is_plane(gp) {
            return Err(OdeError::InvalidOperation(format!(
                "{what}: a plane is not placeable"
            )));
        }
        Ok(gp)
    }

    /// Set a geom's position (for an attached geom this moves its body).
    pub fn set_geom_position(&mut self, g: GeomHandle, p: [f64; 3]) -> Result<(), OdeError> {
        let p = check_finite3("geom position", p)?;
        let gp = self.placeable(g, "set_geom_position")?;
        // SAFETY: live placeable geom.
        unsafe { sys::dGeomSetPosition(gp, p[0], p[1], p[2]) };
        Ok(())
    }

    /// A placeable geom's world position.
    pub fn geom_position(&self, g: GeomHandle) -> Result<[f64; 3], OdeError> {
        let gp = self.placeable(g, "geom_position")?;
        // SAFETY: live placeable geom; points to 3 reals.
        Ok(unsafe { read3(sys::dGeomGetPosition(gp)) })
    }

    /// Set a geom's rotation (for an attached geom this rotates its body).
    pub fn set_geom_rotation(&mut self, g: GeomHandle, r: &Rotation) -> Result<(), OdeError> {
        check_rotation(r)?;
        let gp = self.placeable(g, "set_geom_rotation")?;
        let m = to_dmatrix3(r);
        // SAFETY: live placeable geom; `m` is a 12-real dMatrix3.
        unsafe { sys::dGeomSetRotation(gp, m.as_ptr()) };
        Ok(())
    }

    /// Offset an attached geom from its body's origin, in the body frame
    /// (`dGeomSetOffsetPosition`).
    pub fn set_geom_offset_position(&mut self, g: GeomHandle, p: [f64; 3]) -> Result<(), OdeError> {
        let p = check_finite3("geom offset", p)?;
        let gp = self.placeable(g, "set_geom_offset_position")?;
        // SAFETY: live geom.
        if unsafe { sys::dGeomGetBody(gp) }.is_null() {
            return Err(OdeError::InvalidOperation(
                "a geom offset needs the geom attached to a body first".into(),
            ));
        }
        // SAFETY: live placeable geom attached to a body.
        unsafe { sys::dGeomSetOffsetPosition(gp, p[0], p[1], p[2]) };
        Ok(())
    }

    /// Rotate an attached geom relative to its body (`dGeomSetOffsetRotation`).
    pub fn set_geom_offset_rotation(
        &mut self,
        g: GeomHandle,
        r: &Rotation,
    ) -> Result<(), OdeError> {
        check_rotation(r)?;
        let gp = self.placeable(g, "set_geom_offset_rotation")?;
        // SAFETY: live geom.
        if unsafe { sys::dGeomGetBody(gp) }.is_null() {
            return Err(OdeError::InvalidOperation(
                "a geom offset needs the geom attached to a body first".into(),
            ));
        }
        let m = to_dmatrix3(r);
        // SAFETY: live placeable geom attached to a body; 12-real matrix.
        unsafe { sys::dGeomSetOffsetRotation(gp, m.as_ptr()) };
        Ok(())
    }

    /// Category bits: what this geom *is* (default all ones). Two geoms
    /// collide when `a.category & b.collide != 0 || b.category & a.collide != 0`.
    pub fn set_category_bits(&mut self, g: GeomHandle, bits: u64) {
        let gp = self.geom_ptr(g);
        // SAFETY: live geom.
        unsafe { sys::dGeomSetCategoryBits(gp, bits as std::os::raw::c_ulong) };
    }

    /// Collide bits: what this geom *hits* (default all ones).
    pub fn set_collide_bits(&mut self, g: GeomHandle, bits: u64) {
        let gp = self.geom_ptr(g);
        // SAFETY: live geom.
        unsafe { sys::dGeomSetCollideBits(gp, bits as std::os::raw::c_ulong) };
    }

    /// The geom's category bits.
    pub fn category_bits(&self, g: GeomHandle) -> u64 {
        // SAFETY: live geom.
        unsafe { sys::dGeomGetCategoryBits(self.geom_ptr(g)) as u64 }
    }

    /// The geom's collide bits.
    pub fn collide_bits(&self, g: GeomHandle) -> u64 {
        // SAFETY: live geom.
        unsafe { sys::dGeomGetCollideBits(self.geom_ptr(g)) as u64 }
    }

    /// The body the geom is attached to, if any.
    pub fn geom_body(&self, g: GeomHandle) -> Option<BodyHandle> {
        // SAFETY: live geom.
        let b = unsafe { sys::dGeomGetBody(self.geom_ptr(g)) };
        self.bodies
            .iter()
            .position(|&x| x == b && !b.is_null())
            .map(|i| BodyHandle {
                world: self.id,
                index: i as u32,
            })
    }

    /// Number of geoms.
    pub fn geom_count(&self) -> usize {
        self.geoms.len()
    }

    fn geom_handle_of(&self, g: sys::dGeomID) -> Option<GeomHandle> {
        self.geoms.iter().position(|&x| x == g).map(|i| GeomHandle {
            world: self.id,
            index: i as u32,
        })
    }

    /// Contact joints the last step created that involve geom `g` (e.g.
    /// "is this foot on the ground?").
    pub fn contacts_of(&self, g: GeomHandle) -> usize {
        let gp = self.geom_ptr(g);
        self.contact_pairs
            .iter()
            .filter(|(a, b, _)| *a == gp || *b == gp)
            .map(|(_, _, n)| *n as usize)
            .sum()
    }

    /// The geom pairs that touched in the last step, with their number of
    /// contact joints, in collision order.
    pub fn contact_pairs(&self) -> Vec<(GeomHandle, GeomHandle, usize)> {
        self.contact_pairs
            .iter()
            .filter_map(|&(a, b, n)| {
                Some((self.geom_handle_of(a)?, self.geom_handle_of(b)?, n as usize))
            })
            .collect()
    }
}
