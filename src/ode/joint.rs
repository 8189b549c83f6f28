//! Joints: hinge, universal and fixed, with stops, motors and added torques.

use super::body::BodyHandle;
use super::error::{check_axis, check_finite, check_finite3, invalid, OdeError};
use super::world::World;
use ode_sys as sys;
use std::os::raw::c_int;

/// Any joint in one [`World`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct JointHandle {
    pub(crate) world: u32,
    pub(crate) index: u32,
}

macro_rules! typed_joint {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub struct $name(pub(crate) JointHandle);

        impl $name {
            /// The untyped handle.
            pub fn joint(self) -> JointHandle {
                self.0
            }
        }
    };
}

typed_joint!(
    /// A hinge (one rotational degree of freedom).
    HingeHandle
);
typed_joint!(
    /// A universal joint (two rotational degrees of freedom).
    UniversalHandle
);
typed_joint!(
    /// A fixed joint.
    FixedHandle
);

/// A limit/motor parameter of a joint axis (ODE's `dParam*`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointParam {
    /// Low stop angle (rad, `>= -pi` for hinges; `-inf` = none).
    LoStop,
    /// High stop angle (rad, `<= pi` for hinges; `+inf` = none).
    HiStop,
    /// Motor target velocity (rad/s).
    Vel,
    /// Largest motor torque (>= 0; 0 switches the motor off).
    FMax,
    /// Fudge factor in `[0, 1]`.
    FudgeFactor,
    /// Bounciness of the stops in `[0, 1]`.
    Bounce,
    /// CFM when not at a stop (>= 0).
    Cfm,
    /// ERP of the stops in `[0, 1]`.
    StopErp,
    /// CFM of the stops (>= 0).
    StopCfm,
}

impl JointParam {
    fn code(self) -> c_int {
        (match self {
            JointParam::LoStop => sys::dParamLoStop,
            JointParam::HiStop => sys::dParamHiStop,
            JointParam::Vel => sys::dParamVel,
            JointParam::FMax => sys::dParamFMax,
            JointParam::FudgeFactor => sys::dParamFudgeFactor,
            JointParam::Bounce => sys::dParamBounce,
            JointParam::Cfm => sys::dParamCFM,
            JointParam::StopErp => sys::dParamStopERP,
            JointParam::StopCfm => sys::dParamStopCFM,
        }) as c_int
    }

    fn validate(self, v: f64) -> Result<f64, OdeError> {
        let name = format!("joint parameter {self:?}");
        match self {
            JointParam::LoStop | JointParam::HiStop => {
                if v.is_nan() {
                    return Err(invalid(&name, "NaN is not a stop angle"));
                }
            }
            JointParam::Vel => {
                check_finite(&name, v)?;
            }
            JointParam::FMax | JointParam::Cfm | JointParam::StopCfm => {
                super::error::check_non_negative(&name, v)?;
            }
            JointParam::FudgeFactor | JointParam::Bounce | JointParam::StopErp => {
                super::error::check_unit_interval(&name, v)?;
            }
        }
        Ok(v)
    }
}

/// Which axis of a universal joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UniversalAxis {
    /// The first axis (fixed to body 1).
    First,
    /// The second axis (fixed to body 2).
    Second,
}

impl World {
    #[inline]
    #[track_caller]
    fn joint_ptr(&self, h: JointHandle) -> sys::dJointID {
        self.check_owner(h.world);
        self.joints[h.index as usize]
    }

    fn bodies_for_joint(
        &self,
        b1: BodyHandle,
        b2: Option<BodyHandle>,
    ) -> Result<(sys::dBodyID, sys::dBodyID), OdeError> {
        if Some(b1) == b2 {
            return Err(OdeError::InvalidOperation(
                "a joint cannot attach a body to itself".into(),
            ));
        }
        let p1 = self.body_ptr(b1);
        let p2 = match b2 {
            Some(b) => self.body_ptr(b),
            None => std::ptr::null_mut(),
        };
        Ok((p1, p2))
    }

    fn push_joint(&mut self, j: sys::dJointID) -> Result<JointHandle, OdeError> {
        if j.is_null() {
            return Err(OdeError::Allocation("a joint".into()));
        }
        self.joints.push(j);
        Ok(JointHandle {
            world: self.id,
            index: (self.joints.len() - 1) as u32,
        })
    }

    /// A hinge between `b1` and `b2` (`None`: the static environment), with
    /// world anchor and axis. ODE calls, in order: `dJointCreateHinge(w, 0)`,
    /// `dJointAttach`, `dJointSetHingeAnchor`, `dJointSetHingeAxis`.
    pub fn create_hinge(
        &mut self,
        b1: BodyHandle,
        b2: Option<BodyHandle>,
        anchor: [f64; 3],
        axis: [f64; 3],
    ) -> Result<HingeHandle, OdeError> {
        let anchor = check_finite3("hinge anchor", anchor)?;
        let axis = check_axis("hinge axis", axis)?;
        let (p1, p2) = self.bodies_for_joint(b1, b2)?;
        // SAFETY: live world and bodies; the joint is destroyed in Drop.
        let j = unsafe { sys::dJointCreateHinge(self.world, std::ptr::null_mut()) };
        let h = self.push_joint(j)?;
        // SAFETY: live joint and bodies of this world; inputs validated.
        unsafe {
            sys::dJointAttach(j, p1, p2);
            sys::dJointSetHingeAnchor(j, anchor[0], anchor[1], anchor[2]);
            sys::dJointSetHingeAxis(j, axis[0], axis[1], axis[2]);
        }
        Ok(HingeHandle(h))
    }

    /// A universal joint with world anchor and two axes that must not be
    /// parallel. ODE calls: `dJointCreateUniversal`, `dJointAttach`,
    /// `dJointSetUniversalAnchor`, `dJointSetUniversalAxis1`, `...Axis2`.
    pub fn create_universal(
        &mut self,
        b1: BodyHandle,
        b2: Option<BodyHandle>,
        anchor: [f64; 3],
        axis1: [f64; 3],
        axis2: [f64; 3],
    ) -> Result<UniversalHandle, OdeError> {
        let anchor = check_finite3("universal anchor", anchor)?;
        let a = check_axis("universal axis 1", axis1)?;
        let b = check_axis("universal axis 2", axis2)?;
        let c = [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ];
        let na = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let nb = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
        let nc = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        if nc <= 1e-6 * na * nb {
            return Err(invalid(
                "universal axes",
                format!("{a:?} and {b:?} are (nearly) parallel"),
            ));
        }
        let (p1, p2) = self.bodies_for_joint(b1, b2)?;
        // SAFETY: live world; the joint is destroyed in Drop.
        let j = unsafe { sys::dJointCreateUniversal(self.world, std::ptr::null_mut()) };
        let h = self.push_joint(j)?;
        // SAFETY: live joint and bodies; inputs validated.
        unsafe {
            sys::dJointAttach(j, p1, p2);
            sys::dJointSetUniversalAnchor(j, anchor[0], anchor[1], anchor[2]);
            sys::dJointSetUniversalAxis1(j, a[0], a[1], a[2]);
            sys::dJointSetUniversalAxis2(j, b[0], b[1], b[2]);
        }
        Ok(UniversalHandle(h))
    }

    /// A fixed joint holding the bodies' current relative pose
    /// (`dJointCreateFixed`, `dJointAttach`, `dJointSetFixed`).
    pub fn create_fixed(
        &mut self,
        b1: BodyHandle,
        b2: Option<BodyHandle>,
    ) -> Result<FixedHandle, OdeError> {
        let (p1, p2) = self.bodies_for_joint(b1, b2)?;
        // SAFETY: live world; the joint is destroyed in Drop.
        let j = unsafe { sys::dJointCreateFixed(self.world, std::ptr::null_mut()) };
        let h = self.push_joint(j)?;
        // SAFETY: live joint and bodies.
        unsafe {
            sys::dJointAttach(j, p1, p2);
            sys::dJointSetFixed(j);
        }
        Ok(FixedHandle(h))
    }

    /// Number of joints (contact joints excluded).
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    // ---- hinge ----

    /// Hinge angle (rad, in `(-pi, pi]`, 0 at creation).
    #[inline]
    pub fn hinge_angle(&self, h: HingeHandle) -> f64 {
        // SAFETY: live hinge joint.
        unsafe { sys::dJointGetHingeAngle(self.joint_ptr(h.0)) }
    }

    /// Hinge angular rate (rad/s).
    #[inline]
    pub fn hinge_angle_rate(&self, h: HingeHandle) -> f64 {
        // SAFETY: live hinge joint.
        unsafe { sys::dJointGetHingeAngleRate(self.joint_ptr(h.0)) }
    }

    /// Hinge anchor in world coordinates (as seen from body 1).
    pub fn hinge_anchor(&self, h: HingeHandle) -> [f64; 3] {
        let mut a = [0.0; 4];
        // SAFETY: live hinge joint; `a` is a writable dVector3.
        unsafe { sys::dJointGetHingeAnchor(self.joint_ptr(h.0), a.as_mut_ptr()) };
        [a[0], a[1], a[2]]
    }

    /// Hinge anchor in world coordinates as seen from body 2. It equals
    /// [`World::hinge_anchor`] while the joint holds; the gap between the
    /// two is the joint's error.
    pub fn hinge_anchor2(&self, h: HingeHandle) -> [f64; 3] {
        let mut a = [0.0; 4];
        // SAFETY: live hinge joint; `a` is a writable dVector3.
        unsafe { sys::dJointGetHingeAnchor2(self.joint_ptr(h.0), a.as_mut_ptr()) };
        [a[0], a[1], a[2]]
    }

    /// Hinge axis in world coordinates.
    pub fn hinge_axis(&self, h: HingeHandle) -> [f64; 3] {
        let mut a = [0.0; 4];
        // SAFETY: live hinge joint; `a` is a writable dVector3.
        unsafe { sys::dJointGetHingeAxis(self.joint_ptr(h.0), a.as_mut_ptr()) };
        [a[0], a[1], a[2]]
    }

    /// Add a torque about the hinge axis (equal and opposite on the bodies)
    /// for the next step (`dJointAddHingeTorque`).
    #[inline]
    pub fn add_hinge_torque(&mut self, h: HingeHandle, torque: f64) -> Result<(), OdeError> {
        let t = check_finite("hinge torque", torque)?;
        // SAFETY: live hinge joint.
        unsafe { sys::dJointAddHingeTorque(self.joint_ptr(h.0), t) };
        Ok(())
    }

    /// Set a hinge parameter (`dJointSetHingeParam`).
    pub fn set_hinge_param(
        &mut self,
        h: HingeHandle,
        p: JointParam,
        value: f64,
    ) -> Result<(), OdeError> {
        let v = p.validate(value)?;
        // SAFETY: live hinge joint; value validated for this parameter.
        unsafe { sys::dJointSetHingeParam(self.joint_ptr(h.0), p.code(), v) };
        Ok(())
    }

    /// A hinge parameter.
    pub fn hinge_param(&self, h: HingeHandle, p: JointParam) -> f64 {
        // SAFETY: live hinge joint.
        unsafe { sys::dJointGetHingeParam(self.joint_ptr(h.0), p.code()) }
    }

    /// Set both stops (`lo <= hi`, within `[-pi, pi]`; infinities = no stop).
    /// Calls `dJointSetHingeParam(LoStop)` then `(HiStop)`.
    pub fn set_hinge_stops(&mut self, h: HingeHandle, lo: f64, hi: f64) -> Result<(), OdeError> {
        check_stops(lo, hi)?;
        self.set_hinge_param(h, JointParam::LoStop, lo)?;
        self.set_hinge_param(h, JointParam::HiStop, hi)
    }

    /// Motor: target velocity and largest torque
    /// (`dParamVel` then `dParamFMax`).
    pub fn set_hinge_motor(&mut self, h: HingeHandle, vel: f64, fmax: f64) -> Result<(), OdeError> {
        JointParam::FMax.validate(fmax)?;
        self.set_hinge_param(h, JointParam::Vel, vel)?;
        self.set_hinge_param(h, JointParam::FMax, fmax)
    }

    /// ERP and CFM of the stops (`dParamStopERP` then `dParamStopCFM`).
    pub fn set_hinge_stop_erp_cfm(
        &mut self,
        h: HingeHandle,
        erp: f64,
        cfm: f64,
    ) -> Result<(), OdeError> {
        JointParam::StopCfm.validate(cfm)?;
        self.set_hinge_param(h, JointParam::StopErp, erp)?;
        self.set_hinge_param(h, JointParam::StopCfm, cfm)
    }

    // ---- universal ----

    /// Angle about the given universal axis (rad).
    #[inline]
    pub fn universal_angle(&self, h: UniversalHandle, axis: UniversalAxis) -> f64 {
        let j = self.joint_ptr(h.0);
        // SAFETY: live universal joint.
        unsafe {
            match axis {
                UniversalAxis::First => sys::dJointGetUniversalAngle1(j),
                UniversalAxis::Second => sys::dJointGetUniversalAngle2(j),
            }
        }
    }

    /// Rate about the given universal axis (rad/s).
    #[inline]
    pub fn universal_angle_rate(&self, h: UniversalHandle, axis: UniversalAxis) -> f64 {
        let j = self.joint_ptr(h.0);
        // SAFETY: live universal joint.
        unsafe {
            match axis {
                UniversalAxis::First => sys::dJointGetUniversalAngle1Rate(j),
                UniversalAxis::Second => sys::dJointGetUniversalAngle2Rate(j),
            }
        }
    }

    /// The given universal axis in world coordinates.
    pub fn universal_axis(&self, h: UniversalHandle, axis: UniversalAxis) -> [f64; 3] {
        let j = self.joint_ptr(h.0);
        let mut a = [0.0; 4];
        // SAFETY: live universal joint; `a` is a writable dVector3.
        unsafe {
            match axis {
                UniversalAxis::First => sys::dJointGetUniversalAxis1(j, a.as_mut_ptr()),
                UniversalAxis::Second => sys::dJointGetUniversalAxis2(j, a.as_mut_ptr()),
            }
        }
        [a[0], a[1], a[2]]
    }

    /// Universal anchor in world coordinates (as seen from body 1).
    pub fn universal_anchor(&self, h: UniversalHandle) -> [f64; 3] {
        let mut a = [0.0; 4];
        // SAFETY: live universal joint; `a` is a writable dVector3.
        unsafe { sys::dJointGetUniversalAnchor(self.joint_ptr(h.0), a.as_mut_ptr()) };
        [a[0], a[1], a[2]]
    }

    /// Universal anchor in world coordinates as seen from body 2 (equal to
    /// [`World::universal_anchor`] while the joint holds).
    pub fn universal_anchor2(&self, h: UniversalHandle) -> [f64; 3] {
        let mut a = [0.0; 4];
        // SAFETY: live universal joint; `a` is a writable dVector3.
        unsafe { sys::dJointGetUniversalAnchor2(self.joint_ptr(h.0), a.as_mut_ptr()) };
        [a[0], a[1], a[2]]
    }

    /// Add torques about both axes for the next step
    /// (`dJointAddUniversalTorques`).
    #[inline]
    pub fn add_universal_torques(
        &mut self,
        h: UniversalHandle,
        torque1: f64,
        torque2: f64,
    ) -> Result<(), OdeError> {
        let t1 = check_finite("universal torque 1", torque1)?;
        let t2 = check_finite("universal torque 2", torque2)?;
        // SAFETY: live universal joint.
        unsafe { sys::dJointAddUniversalTorques(self.joint_ptr(h.0), t1, t2) };
        Ok(())
    }

    /// Set a parameter of one universal axis (`dJointSetUniversalParam`
    /// with `dParamX` or `dParamX2`).
    pub fn set_universal_param(
        &mut self,
        h: UniversalHandle,
        axis: UniversalAxis,
        p: JointParam,
        value: f64,
    ) -> Result<(), OdeError> {
        let v = p.validate(value)?;
        let code = p.code() + universal_offset(axis);
        // SAFETY: live universal joint; value validated.
        unsafe { sys::dJointSetUniversalParam(self.joint_ptr(h.0), code, v) };
        Ok(())
    }

    /// A parameter of one universal axis.
    pub fn universal_param(&self, h: UniversalHandle, axis: UniversalAxis, p: JointParam) -> f64 {
        let code = p.code() + universal_offset(axis);
        // SAFETY: live universal joint.
        unsafe { sys::dJointGetUniversalParam(self.joint_ptr(h.0), code) }
    }

    /// Set both stops of one universal axis (`lo <= hi`, within `[-pi, pi]`).
    pub fn set_universal_stops(
        &mut self,
        h: UniversalHandle,
        axis: UniversalAxis,
        lo: f64,
        hi: f64,
    ) -> Result<(), OdeError> {
        check_stops(lo, hi)?;
        self.set_universal_param(h, axis, JointParam::LoStop, lo)?;
        self.set_universal_param(h, axis, JointParam::HiStop, hi)
    }

    /// The bodies a joint connects (`None` for the static environment).
    pub fn joint_bodies(&self, h: JointHandle) -> (Option<BodyHandle>, Option<BodyHandle>) {
        let j = self.joint_ptr(h);
        let find = |b: sys::dBodyID| {
            self.bodies
                .iter()
                .position(|&x| !b.is_null() && x == b)
                .map(|i| BodyHandle {
                    world: self.id,
                    index: i as u32,
                })
        };
        // SAFETY: live joint; indices 0 and 1 are its two bodies.
        unsafe {
            (
                find(sys::dJointGetBody(j, 0)),
                find(sys::dJointGetBody(j, 1)),
            )
        }
    }
}

fn universal_offset(axis: UniversalAxis) -> c_int {
    match axis {
        UniversalAxis::First => 0,
        UniversalAxis::Second => sys::dParamGroup2 as c_int,
    }
}

fn check_stops(lo: f64, hi: f64) -> Result<(), OdeError> {
    let pi = std::f64::consts::PI;
    if lo.is_nan() || hi.is_nan() || lo > hi {
        return Err(invalid(
            "joint stops",
            format!("lo {lo}, hi {hi}: need lo <= hi, no NaN"),
        ));
    }
    if (lo.is_finite() && lo < -pi) || (hi.is_finite() && hi > pi) {
        return Err(invalid(
            "joint stops",
            format!("lo {lo}, hi {hi}: finite stops must lie in [-pi, pi] (ODE ignores others)"),
        ));
    }
    Ok(())
}
