//! Rigid bodies: handles, mass distributions and the body state API.

use super::error::{check_finite3, check_positive, invalid, OdeError};
use super::world::{read3, read4, World};
use ode_sys as sys;

/// A body in one [`World`] (copyable; valid as long as its world lives).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BodyHandle {
    pub(crate) world: u32,
    pub(crate) index: u32,
}

impl BodyHandle {
    /// Position of the body in its world's creation order (0-based).
    pub fn index(self) -> usize {
        self.index as usize
    }
}

/// Axis of a capsule's (or cylinder's) length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Along x.
    X,
    /// Along y.
    Y,
    /// Along z (ODE's capsule geom axis).
    Z,
}

/// A validated mass distribution with its centre at the body origin (ODE
/// asserts otherwise). Built by ODE's own `dMassSet*` functions so that
/// Rust and C arrive at the same bits.
#[derive(Debug, Clone, Copy)]
pub struct Mass {
    pub(crate) m: sys::dMass,
}

impl Mass {
    /// A solid box of total mass `total` and side lengths `lengths`
    /// (`dMassSetBoxTotal`).
    pub fn box_total(total: f64, lengths: [f64; 3]) -> Result<Mass, OdeError> {
        check_positive("mass", total)?;
        check_lengths("box mass lengths", lengths)?;
        let mut m = sys::dMass::default();
        // SAFETY: `m` is a valid dMass to write.
        unsafe { sys::dMassSetBoxTotal(&mut m, total, lengths[0], lengths[1], lengths[2]) };
        Mass::checked(m)
    }

    /// A solid sphere (`dMassSetSphereTotal`).
    pub fn sphere_total(total: f64, radius: f64) -> Result<Mass, OdeError> {
        check_positive("mass", total)?;
        check_positive("sphere mass radius", radius)?;
        let mut m = sys::dMass::default();
        // SAFETY: `m` is a valid dMass to write.
        unsafe { sys::dMassSetSphereTotal(&mut m, total, radius) };
        Mass::checked(m)
    }

    /// A solid capsule of cylinder length `length` (without the caps) along
    /// `axis` (`dMassSetCapsuleTotal`).
    pub fn capsule_total(
        total: f64,
        axis: Axis,
        radius: f64,
        length: f64,
    ) -> Result<Mass, OdeError> {
        check_positive("mass", total)?;
        check_positive("capsule mass radius", radius)?;
        check_positive("capsule mass length", length)?;
        let dir = match axis {
            Axis::X => 1,
            Axis::Y => 2,
            Axis::Z => 3,
        };
        let mut m = sys::dMass::default();
        // SAFETY: `m` is a valid dMass to write; dir is 1, 2 or 3.
        unsafe { sys::dMassSetCapsuleTotal(&mut m, total, dir, radius, length) };
        Mass::checked(m)
    }

    /// A point-like mass with a small but sane diagonal inertia
    /// `[ixx, iyy, izz]` (each > 0, kg·m²), since ODE rejects a zero inertia.
    pub fn point(total: f64, inertia: [f64; 3]) -> Result<Mass, OdeError> {
        check_positive("mass", total)?;
        Mass::with_inertia(
            total,
            [
                [inertia[0], 0.0, 0.0],
                [0.0, inertia[1], 0.0],
                [0.0, 0.0, inertia[2]],
            ],
        )
    }

    /// A mass with a full inertia tensor about the body origin (symmetric,
    /// positive definite; `dMassSetParameters`).
    pub fn with_inertia(total: f64, i: [[f64; 3]; 3]) -> Result<Mass, OdeError> {
        check_positive("mass", total)?;
        for r in i {
            check_finite3("inertia", r)?;
        }
        let sym = (i[0][1] - i[1][0]).abs() <= 1e-12 * (1.0 + i[0][1].abs())
            && (i[0][2] - i[2][0]).abs() <= 1e-12 * (1.0 + i[0][2].abs())
            && (i[1][2] - i[2][1]).abs() <= 1e-12 * (1.0 + i[1][2].abs());
        if !sym {
            return Err(invalid("inertia", format!("{i:?} is not symmetric")));
        }
        // Sylvester's criterion: leading principal minors > 0.
        let m1 = i[0][0];
        let m2 = i[0][0] * i[1][1] - i[0][1] * i[1][0];
        let m3 = i[0][0] * (i[1][1] * i[2][2] - i[1][2] * i[2][1])
            - i[0][1] * (i[1][0] * i[2][2] - i[1][2] * i[2][0])
            + i[0][2] * (i[1][0] * i[2][1] - i[1][1] * i[2][0]);
        if !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0) {
            return Err(invalid(
                "inertia",
                format!("{i:?} is not positive definite (leading minors {m1}, {m2}, {m3})"),
            ));
        }
        let mut m = sys::dMass::default();
        // SAFETY: `m` is a valid dMass to write.
        unsafe {
            sys::dMassSetParameters(
                &mut m, total, 0.0, 0.0, 0.0, i[0][0], i[1][1], i[2][2], i[0][1], i[0][2], i[1][2],
            )
        };
        Mass::checked(m)
    }

    fn checked(m: sys::dMass) -> Result<Mass, OdeError> {
        // SAFETY: `m` is a fully initialised dMass; dMassCheck only reads it
        // (it reports through dMessage, which our handler captures).
        if unsafe { sys::dMassCheck(&m) } == 0 {
            return Err(invalid(
                "mass",
                "ODE's dMassCheck rejected it (mass <= 0 or inertia not positive definite)",
            ));
        }
        Ok(Mass { m })
    }

    /// Total mass, kg.
    pub fn total(&self) -> f64 {
        self.m.mass
    }

    /// Inertia tensor about the body origin.
    pub fn inertia(&self) -> [[f64; 3]; 3] {
        let i = &self.m.I;
        [[i[0], i[1], i[2]], [i[4], i[5], i[6]], [i[8], i[9], i[10]]]
    }
}

fn check_lengths(what: &str, l: [f64; 3]) -> Result<(), OdeError> {
    if l.iter().all(|x| x.is_finite() && *x > 0.0) {
        Ok(())
    } else {
        Err(invalid(
            what,
            format!("{l:?}: every length must be finite and > 0"),
        ))
    }
}

/// A rotation matrix: rows of a proper orthonormal 3×3 matrix.
pub type Rotation = [[f64; 3]; 3];

/// Check that `r` is a proper rotation (orthonormal within 1e-6, det > 0).
pub(crate) fn check_rotation(r: &Rotation) -> Result<(), OdeError> {
    for row in r {
        check_finite3("rotation", *row)?;
    }
    for a in 0..3 {
        for b in 0..3 {
            let dot: f64 = (0..3).map(|k| r[a][k] * r[b][k]).sum();
            let want = if a == b { 1.0 } else { 0.0 };
            if (dot - want).abs() > 1e-6 {
                return Err(invalid("rotation", format!("{r:?} is not orthonormal")));
            }
        }
    }
    let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    if det <= 0.0 {
        return Err(invalid("rotation", format!("{r:?} has det {det} <= 0")));
    }
    Ok(())
}

/// ODE's 3×4 row-major `dMatrix3` from a rotation.
pub(crate) fn to_dmatrix3(r: &Rotation) -> sys::dMatrix3 {
    [
        r[0][0], r[0][1], r[0][2], 0.0, r[1][0], r[1][1], r[1][2], 0.0, r[2][0], r[2][1], r[2][2],
        0.0,
    ]
}

/// A rotation from ODE's 3×4 row-major matrix.
///
/// # Safety
/// `p` must point to 12 readable reals.
pub(crate) unsafe fn from_dmatrix3(p: *const sys::dReal) -> Rotation {
    // SAFETY: guaranteed by the caller.
    let m = unsafe { std::slice::from_raw_parts(p, 12) };
    [[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]]
}

/// A quaternion `[w, x, y, z]` that ODE can normalise: finite and with
/// squared norm >= 1e-12 (ODE asserts on a zero quaternion).
pub(crate) fn check_quaternion(q: [f64; 4]) -> Result<(), OdeError> {
    if !q.iter().all(|c| c.is_finite()) {
        return Err(invalid(
            "quaternion",
            format!("{q:?} has a non-finite component"),
        ));
    }
    let n2: f64 = q.iter().map(|c| c * c).sum();
    if n2 < 1e-12 {
        return Err(invalid(
            "quaternion",
            format!("{q:?} is (near) zero; it must have norm >= 1e-6"),
        ));
    }
    Ok(())
}

impl World {
    #[inline]
    #[track_caller]
    pub(crate) fn body_ptr(&self, h: BodyHandle) -> sys::dBodyID {
        self.check_owner(h.world);
        self.bodies[h.index as usize]
    }

    /// Create a body at the origin with ODE's default mass (1 kg, unit
    /// sphere inertia) (`dBodyCreate`).
    pub fn create_body(&mut self) -> BodyHandle {
        // SAFETY: live world; the body is destroyed in Drop (before the
        // world).
        let b = unsafe { sys::dBodyCreate(self.world) };
        // SAFETY: live body; the getters only return addresses inside it.
        let ptrs = unsafe {
            [
                sys::dBodyGetPosition(b),
                sys::dBodyGetLinearVel(b),
                sys::dBodyGetAngularVel(b),
            ]
        };
        self.bodies.push(b);
        self.body_state.push(ptrs);
        BodyHandle {
            world: self.id,
            index: (self.bodies.len() - 1) as u32,
        }
    }

    /// All bodies in creation order.
    pub fn bodies(&self) -> impl Iterator<Item = BodyHandle> + '_ {
        (0..self.bodies.len() as u32).map(|index| BodyHandle {
            world: self.id,
            index,
        })
    }

    /// Set the body's mass distribution (`dBodySetMass`).
    pub fn set_mass(&mut self, h: BodyHandle, m: &Mass) {
        let b = self.body_ptr(h);
        // SAFETY: live body; `m` passed ODE's own dMassCheck when built.
        unsafe { sys::dBodySetMass(b, &m.m) };
    }

    /// The body's mass distribution.
    pub fn mass(&self, h: BodyHandle) -> Mass {
        let b = self.body_ptr(h);
        let mut m = sys::dMass::default();
        // SAFETY: live body, `m` writable.
        unsafe { sys::dBodyGetMass(b, &mut m) };
        Mass { m }
    }

    /// Set the body's position (world frame).
    #[inline]
    pub fn set_position(&mut self, h: BodyHandle, p: [f64; 3]) -> Result<(), OdeError> {
        let p = check_finite3("body position", p)?;
        let b = self.body_ptr(h);
        // SAFETY: live body.
        unsafe { sys::dBodySetPosition(b, p[0], p[1], p[2]) };
        Ok(())
    }

    /// The body's position.
    #[inline]
    pub fn position(&self, h: BodyHandle) -> [f64; 3] {
        let b = self.body_ptr(h);
        // SAFETY: live body; points to its 3-real position.
        unsafe { read3(sys::dBodyGetPosition(b)) }
    }

    /// Set the orientation from a rotation matrix (`dBodySetRotation`).
    pub fn set_rotation(&mut self, h: BodyHandle, r: &Rotation) -> Result<(), OdeError> {
        check_rotation(r)?;
        let b = self.body_ptr(h);
        let m = to_dmatrix3(r);
        // SAFETY: live body; `m` is a 12-real dMatrix3.
        unsafe { sys::dBodySetRotation(b, m.as_ptr()) };
        Ok(())
    }

    /// The body's rotation matrix.
    #[inline]
    pub fn rotation(&self, h: BodyHandle) -> Rotation {
        let b = self.body_ptr(h);
        // SAFETY: live body; dBodyGetRotation points to a 12-real dMatrix3.
        unsafe { from_dmatrix3(sys::dBodyGetRotation(b)) }
    }

    /// Set the orientation from a quaternion `[w, x, y, z]` (ODE normalises
    /// it; a zero quaternion is rejected here, ODE would abort).
    pub fn set_quaternion(&mut self, h: BodyHandle, q: [f64; 4]) -> Result<(), OdeError> {
        check_quaternion(q)?;
        let b = self.body_ptr(h);
        // SAFETY: live body; `q` has 4 reals with a non-zero norm.
        unsafe { sys::dBodySetQuaternion(b, q.as_ptr()) };
        Ok(())
    }

    /// The body's orientation quaternion `[w, x, y, z]`.
    #[inline]
    pub fn quaternion(&self, h: BodyHandle) -> [f64; 4] {
        let b = self.body_ptr(h);
        // SAFETY: live body; points to its 4-real quaternion.
        unsafe { read4(sys::dBodyGetQuaternion(b)) }
    }

    /// Set the linear velocity.
    #[inline]
    pub fn set_linear_velocity(&mut self, h: BodyHandle, v: [f64; 3]) -> Result<(), OdeError> {
        let v = check_finite3("linear velocity", v)?;
        let b = self.body_ptr(h);
        // SAFETY: live body.
        unsafe { sys::dBodySetLinearVel(b, v[0], v[1], v[2]) };
        Ok(())
    }

    /// The linear velocity.
    #[inline]
    pub fn linear_velocity(&self, h: BodyHandle) -> [f64; 3] {
        let b = self.body_ptr(h);
        // SAFETY: live body; points to 3 reals.
        unsafe { read3(sys::dBodyGetLinearVel(b)) }
    }

    /// Set the angular velocity (world frame).
    #[inline]
    pub fn set_angular_velocity(&mut self, h: BodyHandle, w: [f64; 3]) -> Result<(), OdeError> {
        let w = check_finite3("angular velocity", w)?;
        let b = self.body_ptr(h);
        // SAFETY: live body.
        unsafe { sys::dBodySetAngularVel(b, w[0], w[1], w[2]) };
        Ok(())
    }

    /// The angular velocity (world frame).
    #[inline]
    pub fn angular_velocity(&self, h: BodyHandle) -> [f64; 3] {
        let b = self.body_ptr(h);
        // SAFETY: live body; points to 3 reals.
        unsafe { read3(sys::dBodyGetAngularVel(b)) }
    }

    /// Add a force (world frame, at the centre of mass) for the next step.
    #[inline]
    pub fn add_force(&mut self, h: BodyHandle, f: [f64; 3]) -> Result<(), OdeError> {
        let f = check_finite3("force", f)?;
        let b = self.body_ptr(h);
        // SAFETY: live body.
        unsafe { sys::dBodyAddForce(b, f[0], f[1], f[2]) };
        Ok(())
    }

    /// Add a force (world frame) applied at a world point.
    #[inline]
    pub fn add_force_at_position(
        &mut self,
        h: BodyHandle,
        f: [f64; 3],
        p: [f64; 3],
    ) -> Result<(), OdeError> {
        let f = check_finite3("force", f)?;
        let p = check_finite3("force position", p)?;
        let b = self.body_ptr(h);
        // SAFETY: live body.
        unsafe { sys::dBodyAddForceAtPos(b, f[0], f[1], f[2], p[0], p[1], p[2]) };
        Ok(())
    }

    /// Add a torque (world frame) for the next step.
    #[inline]
    pub fn add_torque(&mut self, h: BodyHandle, t: [f64; 3]) -> Result<(), OdeError> {
        let t = check_finite3("torque", t)?;
        let b = self.body_ptr(h);
        // SAFETY: live body.
        unsafe { sys::dBodyAddTorque(b, t[0], t[1], t[2]) };
        Ok(())
    }

    /// The force accumulated for the next step.
    pub fn force(&self, h: BodyHandle) -> [f64; 3] {
        let b = self.body_ptr(h);
        // SAFETY: live body; points to 3 reals.
        unsafe { read3(sys::dBodyGetForce(b)) }
    }

    /// The torque accumulated for the next step.
    pub fn torque(&self, h: BodyHandle) -> [f64; 3] {
        let b = self.body_ptr(h);
        // SAFETY: live body; points to 3 reals.
        unsafe { read3(sys::dBodyGetTorque(b)) }
    }

    /// World coordinates of a point given in the body frame.
    #[inline]
    pub fn body_point_to_world(&self, h: BodyHandle, p: [f64; 3]) -> Result<[f64; 3], OdeError> {
        let p = check_finite3("body point", p)?;
        let b = self.body_ptr(h);
        let mut out = [0.0; 4];
        // SAFETY: live body; `out` is a writable dVector3.
        unsafe { sys::dBodyGetRelPointPos(b, p[0], p[1], p[2], out.as_mut_ptr()) };
        Ok([out[0], out[1], out[2]])
    }

    /// World-frame velocity of a point given in the body frame.
    #[inline]
    pub fn body_point_velocity(&self, h: BodyHandle, p: [f64; 3]) -> Result<[f64; 3], OdeError> {
        let p = check_finite3("body point", p)?;
        let b = self.body_ptr(h);
        let mut out = [0.0; 4];
        // SAFETY: live body; `out` is a writable dVector3.
        unsafe { sys::dBodyGetRelPointVel(b, p[0], p[1], p[2], out.as_mut_ptr()) };
        Ok([out[0], out[1], out[2]])
    }

    /// Whether gravity acts on the body (default true).
    pub fn set_gravity_mode(&mut self, h: BodyHandle, on: bool) {
        let b = self.body_ptr(h);
        // SAFETY: live body.
        unsafe { sys::dBodySetGravityMode(b, on as i32) };
    }

    /// The full state of one body: position, quaternion, linear and angular
    /// velocity (13 reals), e.g. for bit-exact comparisons.
    #[inline]
    pub fn body_state(&self, h: BodyHandle) -> [f64; 13] {
        let p = self.position(h);
        let q = self.quaternion(h);
        let v = self.linear_velocity(h);
        let w = self.angular_velocity(h);
        [
            p[0], p[1], p[2], q[0], q[1], q[2], q[3], v[0], v[1], v[2], w[0], w[1], w[2],
        ]
    }
}
