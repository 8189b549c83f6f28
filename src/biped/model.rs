//! The robot of Section 2.1 / Table 1 as a flat description (bodies, geoms,
//! joints) and its construction in an ODE world.
//!
//! Frame: y vertical (gravity along −y), x forward, z lateral with the
//! right leg at +z (x × y = z). Standing pose: legs straight, soles flat on
//! the ground plane y = 0.
//!
//! The flat [`ModelSpec`] is what both the Rust builder here and the C
//! reference (`csrc/biped_ref.c`) consume, in the same order, so that the
//! parity test compares the same calls.

use crate::ode::{
    BodyHandle, HingeHandle, Mass, OdeError, SurfaceParams, UniversalAxis, UniversalHandle, World,
};
use serde::{Deserialize, Serialize};

/// Table 1 and the readings that complete it (see
/// `docs/interpretations/biped.md`, `model.*`). Lengths in metres, masses
/// in kilograms, angles in radians.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelConfig {
    /// l1: ankle axis height above the sole's bottom (first "l1" row, 45.4 mm).
    pub l1: f64,
    /// l2: shank, knee to ankle (second "l1" row, 116.1 mm).
    pub l2: f64,
    /// l3: thigh, hip to knee (99.7 mm).
    pub l3: f64,
    /// l4: HALF the lateral hip spacing (66.75 mm).
    pub l4: f64,
    /// f_f: sole length in front of the ankle (the unlabelled 51.23 mm).
    pub foot_front: f64,
    /// f_b: sole length behind the ankle (42.03 mm).
    pub foot_back: f64,
    /// f_s1: sole width on the inner side of the ankle (40.4 mm).
    pub sole_inner: f64,
    /// f_s2: sole width on the outer side of the ankle (52.4 mm).
    pub sole_outer: f64,
    /// Sole plate thickness (not in Table 1).
    pub sole_thickness: f64,
    /// m1: foot (at the sole's centre).
    pub m_foot: f64,
    /// m2: shank (at its middle).
    pub m_shank: f64,
    /// m3: thigh (at its middle).
    pub m_thigh: f64,
    /// m4: waist / torso.
    pub m_waist: f64,
    /// Height of the waist's centre above the hip axis (not in Table 1).
    pub torso_above_hip: f64,
    /// Radius of the solid sphere whose inertia (2/5 m r²) each point mass
    /// gets, since ODE needs a positive-definite inertia.
    pub inertia_radius: f64,
    /// Joint stops `[lo, hi]` per group in the mirrored convention
    /// (positive roll = abduction, positive pitch = forward / toes up,
    /// knee flexion negative): hip roll, hip pitch, knee, ankle roll,
    /// ankle pitch.
    pub limits: [[f64; 2]; 5],
}

impl Default for ModelConfig {
    fn default() -> Self {
        ModelConfig {
            l1: 0.0454,
            l2: 0.1161,
            l3: 0.0997,
            l4: 0.06675,
            foot_front: 0.05123,
            foot_back: 0.04203,
            sole_inner: 0.0404,
            sole_outer: 0.0524,
            sole_thickness: 0.01,
            m_foot: 0.13,
            m_shank: 0.42,
            m_thigh: 0.75,
            m_waist: 1.36,
            torso_above_hip: 0.02,
            inertia_radius: 0.02,
            limits: [
                [-0.6, 0.6],
                [-1.6, 1.6],
                [-2.4, 0.0],
                [-0.6, 0.6],
                [-1.2, 1.2],
            ],
        }
    }
}

/// A body: point mass with a diagonal inertia at a world position
/// (identity orientation).
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec {
    /// Name (for CSVs).
    pub name: &'static str,
    /// Mass (kg).
    pub mass: f64,
    /// Diagonal inertia (kg m²).
    pub inertia: [f64; 3],
    /// Initial position.
    pub pos: [f64; 3],
}

/// A collision geometry.
#[derive(Debug, Clone, PartialEq)]
pub enum GeomSpec {
    /// The static ground plane `n · p = d`.
    Plane {
        /// Normal.
        normal: [f64; 3],
        /// Offset.
        d: f64,
    },
    /// A box attached to a body, centred at the body's origin.
    Box {
        /// The body index.
        body: usize,
        /// Side lengths.
        lengths: [f64; 3],
    },
}

/// A joint between a child (ODE body 1) and a parent (ODE body 2).
#[derive(Debug, Clone, PartialEq)]
pub enum JointSpec {
    /// A hinge.
    Hinge {
        /// Child body.
        child: usize,
        /// Parent body.
        parent: usize,
        /// World anchor.
        anchor: [f64; 3],
        /// World axis.
        axis: [f64; 3],
        /// Stops.
        stops: [f64; 2],
    },
    /// A universal joint: axis 1 fixed to the child, axis 2 to the parent.
    Universal {
        /// Child body.
        child: usize,
        /// Parent body.
        parent: usize,
        /// World anchor.
        anchor: [f64; 3],
        /// Axis 1 (child).
        axis1: [f64; 3],
        /// Axis 2 (parent).
        axis2: [f64; 3],
        /// Stops of axis 1.
        stops1: [f64; 2],
        /// Stops of axis 2.
        stops2: [f64; 2],
    },
}

/// Where each of the ten actuated DOFs (in [`crate::cpg::JOINTS`] order)
/// lives: joint index and axis (0 = hinge or universal axis 1, 1 = axis 2).
pub const DOF_MAP: [(usize, usize); 10] = [
    (0, 1), // l hip roll: hip universal, axis 2 (waist)
    (0, 0), // l hip pitch: axis 1 (thigh)
    (1, 0), // l knee hinge
    (2, 0), // l ankle roll: ankle universal, axis 1 (foot)
    (2, 1), // l ankle pitch: axis 2 (shank)
    (3, 1),
    (3, 0),
    (4, 0),
    (5, 0),
    (5, 1),
];

/// The ten DOF torques regrouped per joint (hinge: first entry; universal:
/// axis 1, axis 2), joints in [`ModelSpec::joints`] order.
pub fn joint_torques(t: &[f64; 10]) -> [[f64; 2]; 6] {
    let mut per_joint = [[0.0f64; 2]; 6];
    for (k, &(j, ax)) in DOF_MAP.iter().enumerate() {
        per_joint[j][ax] = t[k];
    }
    per_joint
}

/// Body indices.
pub mod body {
    /// Waist / torso.
    pub const WAIST: usize = 0;
    /// Left thigh, shank, foot.
    pub const L_THIGH: usize = 1;
    /// Left shank.
    pub const L_SHANK: usize = 2;
    /// Left foot.
    pub const L_FOOT: usize = 3;
    /// Right thigh.
    pub const R_THIGH: usize = 4;
    /// Right shank.
    pub const R_SHANK: usize = 5;
    /// Right foot.
    pub const R_FOOT: usize = 6;
}

/// The whole robot as data.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelSpec {
    /// Bodies in creation order.
    pub bodies: Vec<BodySpec>,
    /// Geoms in creation order (plane first).
    pub geoms: Vec<GeomSpec>,
    /// Joints in creation order: per leg (left, then right) hip, knee, ankle.
    pub joints: Vec<JointSpec>,
}

impl ModelSpec {
    /// The flat description `csrc/biped_ref.c` reads (layout documented
    /// there), world settings first.
    pub fn to_flat(&self, ws: &WorldSettings) -> Vec<f64> {
        let mut f = vec![
            ws.gravity,
            ws.erp,
            ws.cfm,
            ws.surface.mu,
            ws.surface.soft_erp.unwrap_or(ws.erp),
            ws.surface.soft_cfm.unwrap_or(ws.cfm),
            ws.surface.max_contacts as f64,
            self.bodies.len() as f64,
        ];
        for b in &self.bodies {
            f.push(b.mass);
            f.extend(b.inertia);
            f.extend(b.pos);
        }
        f.push(self.geoms.len() as f64);
        for g in &self.geoms {
            match g {
                GeomSpec::Plane { normal, d } => {
                    f.push(0.0);
                    f.extend(normal);
                    f.push(*d);
                }
                GeomSpec::Box { body, lengths } => {
                    f.push(1.0);
                    f.push(*body as f64);
                    f.extend(lengths);
                }
            }
        }
        f.push(self.joints.len() as f64);
        for j in &self.joints {
            match j {
                JointSpec::Hinge {
                    child,
                    parent,
                    anchor,
                    axis,
                    stops,
                } => {
                    f.extend([0.0, *child as f64, *parent as f64]);
                    f.extend(anchor);
                    f.extend(axis);
                    f.extend(stops);
                }
                JointSpec::Universal {
                    child,
                    parent,
                    anchor,
                    axis1,
                    axis2,
                    stops1,
                    stops2,
                } => {
                    f.extend([1.0, *child as f64, *parent as f64]);
                    f.extend(anchor);
                    f.extend(axis1);
                    f.extend(axis2);
                    f.extend(stops1);
                    f.extend(stops2);
                }
            }
        }
        f
    }
}

impl ModelConfig {
    /// Hip axis height in the standing pose.
    pub fn hip_height(&self) -> f64 {
        self.l1 + self.l2 + self.l3
    }

    /// Waist centre height in the standing pose.
    pub fn torso_height(&self) -> f64 {
        self.hip_height() + self.torso_above_hip
    }

    /// Sum of the link masses (Table 1: 2 (m1 + m2 + m3) + m4).
    pub fn total_mass(&self) -> f64 {
        2.0 * (self.m_foot + self.m_shank + self.m_thigh) + self.m_waist
    }

    /// Check every value; the error names the field.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let pos = [
            ("l1", self.l1),
            ("l2", self.l2),
            ("l3", self.l3),
            ("l4", self.l4),
            ("foot_front", self.foot_front),
            ("foot_back", self.foot_back),
            ("sole_inner", self.sole_inner),
            ("sole_outer", self.sole_outer),
            ("sole_thickness", self.sole_thickness),
            ("m_foot", self.m_foot),
            ("m_shank", self.m_shank),
            ("m_thigh", self.m_thigh),
            ("m_waist", self.m_waist),
            ("inertia_radius", self.inertia_radius),
        ];
        for (n, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err((format!("model.{n}"), format!("{v} must be finite and > 0")));
            }
        }
        if !self.torso_above_hip.is_finite() {
            return Err(("model.torso_above_hip".into(), "must be finite".into()));
        }
        if self.sole_thickness >= self.l1 {
            return Err((
                "model.sole_thickness".into(),
                format!("{} must be < l1 = {}", self.sole_thickness, self.l1),
            ));
        }
        for (g, [lo, hi]) in self.limits.iter().enumerate() {
            let pi = std::f64::consts::PI;
            if !(lo.is_finite() && hi.is_finite() && lo <= hi && *lo >= -pi && *hi <= pi) {
                return Err((
                    format!("model.limits[{g}]"),
                    format!("[{lo}, {hi}] must satisfy -pi <= lo <= hi <= pi"),
                ));
            }
        }
        Ok(())
    }

    fn inertia(&self, m: f64) -> [f64; 3] {
        let i = 0.4 * m * self.inertia_radius * self.inertia_radius;
        [i, i, i]
    }

    /// The flat description of the standing robot.
    pub fn spec(&self) -> ModelSpec {
        let hip_y = self.hip_height();
        let mut bodies = vec![BodySpec {
            name: "waist",
            mass: self.m_waist,
            inertia: self.inertia(self.m_waist),
            pos: [0.0, self.torso_height(), 0.0],
        }];
        let mut geoms = vec![GeomSpec::Plane {
            normal: [0.0, 1.0, 0.0],
            d: 0.0,
        }];
        let mut joints = Vec::new();
        let names = [
            ["l_thigh", "l_shank", "l_foot"],
            ["r_thigh", "r_shank", "r_foot"],
        ];
        let [hr, hp, kn, ar, ap] = self.limits;
        for (leg, s) in [(0usize, -1.0f64), (1, 1.0)] {
            let z = s * self.l4;
            let base = bodies.len();
            bodies.push(BodySpec {
                name: names[leg][0],
                mass: self.m_thigh,
                inertia: self.inertia(self.m_thigh),
                pos: [0.0, self.l1 + self.l2 + self.l3 / 2.0, z],
            });
            bodies.push(BodySpec {
                name: names[leg][1],
                mass: self.m_shank,
                inertia: self.inertia(self.m_shank),
                pos: [0.0, self.l1 + self.l2 / 2.0, z],
            });
            bodies.push(BodySpec {
                name: names[leg][2],
                mass: self.m_foot,
                inertia: self.inertia(self.m_foot),
                pos: [
                    (self.foot_front - self.foot_back) / 2.0,
                    self.sole_thickness / 2.0,
                    z + s * (self.sole_outer - self.sole_inner) / 2.0,
                ],
            });
            geoms.push(GeomSpec::Box {
                body: base + 2,
                lengths: [
                    self.foot_front + self.foot_back,
                    self.sole_thickness,
                    self.sole_inner + self.sole_outer,
                ],
            });
            // Roll axis mirrored so that positive roll is abduction on
            // both sides: left leg (−z) about +x, right leg about −x.
            let roll = [-s, 0.0, 0.0];
            let pitch = [0.0, 0.0, 1.0];
            joints.push(JointSpec::Universal {
                child: base,
                parent: body::WAIST,
                anchor: [0.0, hip_y, z],
                axis1: pitch,
                axis2: roll,
                stops1: hp,
                stops2: hr,
            });
            joints.push(JointSpec::Hinge {
                child: base + 1,
                parent: base,
                anchor: [0.0, self.l1 + self.l2, z],
                axis: pitch,
                stops: kn,
            });
            joints.push(JointSpec::Universal {
                child: base + 2,
                parent: base + 1,
                anchor: [0.0, self.l1, z],
                axis1: roll,
                axis2: pitch,
                stops1: ar,
                stops2: ap,
            });
        }
        ModelSpec {
            bodies,
            geoms,
            joints,
        }
    }
}

/// A joint handle of the built robot.
#[derive(Debug, Clone, Copy)]
pub enum JointRef {
    /// A hinge.
    Hinge(HingeHandle),
    /// A universal joint.
    Universal(UniversalHandle),
}

/// World-level settings used by the builder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldSettings {
    /// Gravity magnitude (along −y).
    pub gravity: f64,
    /// World ERP.
    pub erp: f64,
    /// World CFM.
    pub cfm: f64,
    /// Contact surface.
    pub surface: SurfaceParams,
}

/// The robot in a world.
pub struct Robot {
    /// The world owning everything.
    pub world: World,
    /// Body handles in [`ModelSpec::bodies`] order.
    pub bodies: Vec<BodyHandle>,
    /// Joint handles in [`ModelSpec::joints`] order.
    pub joints: Vec<JointRef>,
}

impl Robot {
    /// Build `spec` in a fresh world, in the spec's order: world settings,
    /// bodies (mass, position), geoms (plane, boxes attached), joints (create,
    /// stops).
    pub fn build(spec: &ModelSpec, ws: &WorldSettings) -> Result<Robot, OdeError> {
        let mut world = World::new()?;
        world.set_gravity([0.0, -ws.gravity, 0.0])?;
        world.set_erp(ws.erp)?;
        world.set_cfm(ws.cfm)?;
        world.set_surface(ws.surface)?;
        let mut bodies = Vec::with_capacity(spec.bodies.len());
        for b in &spec.bodies {
            let h = world.create_body();
            world.set_mass(h, &Mass::point(b.mass, b.inertia)?);
            world.set_position(h, b.pos)?;
            bodies.push(h);
        }
        for g in &spec.geoms {
            match g {
                GeomSpec::Plane { normal, d } => {
                    world.create_plane(*normal, *d)?;
                }
                GeomSpec::Box { body, lengths } => {
                    let gh = world.create_box(*lengths)?;
                    world.attach_geom(gh, Some(bodies[*body]))?;
                }
            }
        }
        let mut joints = Vec::with_capacity(spec.joints.len());
        for j in &spec.joints {
            match j {
                JointSpec::Hinge {
                    child,
                    parent,
                    anchor,
                    axis,
                    stops,
                } => {
                    let h = world.create_hinge(
                        bodies[*child],
                        Some(bodies[*parent]),
                        *anchor,
                        *axis,
                    )?;
                    world.set_hinge_stops(h, stops[0], stops[1])?;
                    joints.push(JointRef::Hinge(h));
                }
                JointSpec::Universal {
                    child,
                    parent,
                    anchor,
                    axis1,
                    axis2,
                    stops1,
                    stops2,
                } => {
                    let h = world.create_universal(
                        bodies[*child],
                        Some(bodies[*parent]),
                        *anchor,
                        *axis1,
                        *axis2,
                    )?;
                    world.set_universal_stops(h, UniversalAxis::First, stops1[0], stops1[1])?;
                    world.set_universal_stops(h, UniversalAxis::Second, stops2[0], stops2[1])?;
                    joints.push(JointRef::Universal(h));
                }
            }
        }
        Ok(Robot {
            world,
            bodies,
            joints,
        })
    }

    /// Angles and rates of the ten DOFs in [`crate::cpg::JOINTS`] order.
    pub fn dof_state(&self) -> ([f64; 10], [f64; 10]) {
        let mut a = [0.0; 10];
        let mut r = [0.0; 10];
        for (k, &(j, ax)) in DOF_MAP.iter().enumerate() {
            match self.joints[j] {
                JointRef::Hinge(h) => {
                    a[k] = self.world.hinge_angle(h);
                    r[k] = self.world.hinge_angle_rate(h);
                }
                JointRef::Universal(h) => {
                    let axis = if ax == 0 {
                        UniversalAxis::First
                    } else {
                        UniversalAxis::Second
                    };
                    a[k] = self.world.universal_angle(h, axis);
                    r[k] = self.world.universal_angle_rate(h, axis);
                }
            }
        }
        (a, r)
    }

    /// Add the ten DOF torques for the next step, joint by joint in
    /// [`ModelSpec::joints`] order (the C reference does the same).
    pub fn apply_torques(&mut self, t: &[f64; 10]) -> Result<(), OdeError> {
        self.apply_joint_torques(&joint_torques(t))
    }

    /// Add per-joint torques (hinge: first entry; universal: axis 1, axis 2).
    pub fn apply_joint_torques(&mut self, per_joint: &[[f64; 2]; 6]) -> Result<(), OdeError> {
        for (j, jr) in self.joints.iter().enumerate() {
            match *jr {
                JointRef::Hinge(h) => self.world.add_hinge_torque(h, per_joint[j][0])?,
                JointRef::Universal(h) => {
                    self.world
                        .add_universal_torques(h, per_joint[j][0], per_joint[j][1])?
                }
            }
        }
        Ok(())
    }

    /// Anchor of joint `j` in world coordinates.
    pub fn anchor(&self, j: usize) -> [f64; 3] {
        match self.joints[j] {
            JointRef::Hinge(h) => self.world.hinge_anchor(h),
            JointRef::Universal(h) => self.world.universal_anchor(h),
        }
    }

    /// The largest joint error (m): over all joints, the distance between
    /// the anchor as seen from the first body and as seen from the second.
    /// A few micrometres while the joints hold; centimetres to metres when
    /// a coarse step lets the links come apart (docs/study-cpg.md).
    pub fn joint_separation(&self) -> f64 {
        self.joints
            .iter()
            .map(|&j| {
                let (a, b) = match j {
                    JointRef::Hinge(h) => (self.world.hinge_anchor(h), self.world.hinge_anchor2(h)),
                    JointRef::Universal(h) => (
                        self.world.universal_anchor(h),
                        self.world.universal_anchor2(h),
                    ),
                };
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max)
    }
}
