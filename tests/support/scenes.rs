//! Reference scenes, built through the wrapper exactly as the C programs in
//! `csrc/` build them through ODE's C API (same calls, same order), so the
//! parity tests can demand bit-identical results and the benchmark can
//! compare like with like. A test fixture, not the library's API: the tests
//! and benches include it with `#[path] mod`; each uses a part of it.
#![allow(dead_code)]

use nepso::ode::{Mass, StepError, SurfaceParams, World};

/// Which stepper a scene uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stepper {
    /// `dWorldStep`.
    Step,
    /// `dWorldQuickStep` with this many iterations.
    Quick(u32),
}

impl Stepper {
    /// The C programs' encoding: 0 for `dWorldStep`, else the iterations.
    pub fn c_code(self) -> i32 {
        match self {
            Stepper::Step => 0,
            Stepper::Quick(n) => n as i32,
        }
    }

    #[inline]
    fn advance(self, w: &mut World, dt: f64) -> Result<(), StepError> {
        match self {
            Stepper::Step => w.step(dt),
            Stepper::Quick(n) => w.quick_step(dt, n),
        }
    }
}

/// What a scene run ends with.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneResult {
    /// Each body's state (position, quaternion, linear and angular
    /// velocity), in creation order.
    pub states: Vec<[f64; 13]>,
    /// Hinge angles then hinge rates (empty for scenes without joints).
    pub joints: Vec<f64>,
    /// Contact joints created over the whole run.
    pub contacts: u64,
}

/// Time step of both scenes, s.
pub const DT: f64 = 0.001;

/// A tumbling 0.2×0.3×0.1 m, 1 kg box dropped from 0.4 m onto a plane
/// (bouncy, friction 0.8), run for `steps` steps. C twin:
/// `nepso_ref_box_on_plane` in `csrc/box_on_plane.c`.
pub fn box_on_plane(stepper: Stepper, steps: usize) -> Result<SceneResult, StepError> {
    let mut w = World::new().map_err(StepError::Invalid)?;
    w.set_surface(SurfaceParams {
        mu: 0.8,
        soft_erp: Some(0.2),
        soft_cfm: Some(1e-4),
        bounce: Some((0.2, 0.1)),
        max_contacts: 4,
    })
    .map_err(StepError::Invalid)?;
    let b = (|| {
        w.set_gravity([0.0, 0.0, -9.81])?;
        w.set_erp(0.2)?;
        w.set_cfm(1e-5)?;
        w.create_plane([0.0, 0.0, 1.0], 0.0)?;
        let b = w.create_body();
        w.set_mass(b, &Mass::box_total(1.0, [0.2, 0.3, 0.1])?);
        w.set_position(b, [0.0, 0.0, 0.4])?;
        w.set_quaternion(b, [0.9, 0.3, 0.2, 0.1])?;
        w.set_linear_velocity(b, [0.3, 0.0, 0.0])?;
        w.set_angular_velocity(b, [1.0, -2.0, 0.5])?;
        let g = w.create_box([0.2, 0.3, 0.1])?;
        w.attach_geom(g, Some(b))?;
        Ok(b)
    })()
    .map_err(StepError::Invalid)?;
    let mut contacts = 0u64;
    for _ in 0..steps {
        stepper.advance(&mut w, DT)?;
        contacts += w.contact_count() as u64;
    }
    Ok(SceneResult {
        states: vec![w.body_state(b)],
        joints: Vec::new(),
        contacts,
    })
}

/// Links in [`hinge_chain`].
pub const CHAIN_LINKS: usize = 5;

/// The torque added to hinge `j` at step `k` (a triangle wave, ±1 N·m,
/// exact arithmetic so that C reproduces it bit for bit).
#[inline]
pub fn chain_torque(k: usize, j: usize) -> f64 {
    let phase = ((k + 37 * j) % 400) as f64 / 400.0;
    let d = (phase - 0.5).abs();
    4.0 * d - 1.0
}

/// Five 0.5 kg capsule links hanging from a hinge to the world at 1.5 m (the chain just reaches the ground),
/// hinge axes alternating y/x, stops ±0.5 rad (stop ERP 0.3, CFM 1e-4) on
/// the inner joints, a motor (0.5 rad/s, 0.3 N·m) on the top joint and
/// [`chain_torque`] added to every joint each step; non-adjacent links can
/// collide. C twin: `nepso_ref_hinge_chain` in `csrc/hinge_chain.c`.
pub fn hinge_chain(stepper: Stepper, steps: usize) -> Result<SceneResult, StepError> {
    let mut w = World::new().map_err(StepError::Invalid)?;
    w.set_surface(SurfaceParams {
        mu: 0.5,
        soft_erp: Some(0.2),
        soft_cfm: Some(1e-5),
        bounce: None,
        max_contacts: 4,
    })
    .map_err(StepError::Invalid)?;
    let (bodies, hinges) = (|| {
        w.set_gravity([0.0, 0.0, -9.81])?;
        w.set_erp(0.2)?;
        w.set_cfm(1e-5)?;
        w.create_plane([0.0, 0.0, 1.0], 0.0)?;
        let mut bodies = Vec::with_capacity(CHAIN_LINKS);
        for i in 0..CHAIN_LINKS {
            let b = w.create_body();
            w.set_mass(b, &Mass::box_total(0.5, [0.05, 0.05, 0.3])?);
            w.set_position(b, [0.0, 0.0, 1.5 - 0.15 - 0.3 * i as f64])?;
            let g = w.create_capsule(0.03, 0.24)?;
            w.attach_geom(g, Some(b))?;
            bodies.push(b);
        }
        w.set_angular_velocity(bodies[0], [0.0, 2.0, 0.0])?;
        let mut hinges = Vec::with_capacity(CHAIN_LINKS);
        for i in 0..CHAIN_LINKS {
            let axis = if i % 2 == 0 {
                [0.0, 1.0, 0.0]
            } else {
                [1.0, 0.0, 0.0]
            };
            let parent = if i == 0 { None } else { Some(bodies[i - 1]) };
            let h = w.create_hinge(bodies[i], parent, [0.0, 0.0, 1.5 - 0.3 * i as f64], axis)?;
            if i > 0 {
                w.set_hinge_stops(h, -0.5, 0.5)?;
                w.set_hinge_stop_erp_cfm(h, 0.3, 1e-4)?;
            }
            hinges.push(h);
        }
        w.set_hinge_motor(hinges[0], 0.5, 0.3)?;
        Ok((bodies, hinges))
    })()
    .map_err(StepError::Invalid)?;
    let mut contacts = 0u64;
    for k in 0..steps {
        for (j, &h) in hinges.iter().enumerate() {
            w.add_hinge_torque(h, chain_torque(k, j))
                .map_err(StepError::Invalid)?;
        }
        stepper.advance(&mut w, DT)?;
        contacts += w.contact_count() as u64;
    }
    let mut joints: Vec<f64> = hinges.iter().map(|&h| w.hinge_angle(h)).collect();
    joints.extend(hinges.iter().map(|&h| w.hinge_angle_rate(h)));
    Ok(SceneResult {
        states: bodies.iter().map(|&b| w.body_state(b)).collect(),
        joints,
        contacts,
    })
}

/// Bodies in [`legs11`].
pub const LEGS11_BODIES: usize = 11;

/// An 11-body, 10-hinge two-legged figure: a 10 kg torso and, per leg, a
/// point-like hip-roll link, thigh, shank, point-like ankle link and box
/// foot; hinge stops ±1.2 rad; PD torques (kp 50, kd 2) toward
/// `0.3 * chain_torque(k, j)`; only feet and torso collide, and only with
/// the ground (category/collide bits). A biped-sized load for the parity
/// benchmark, not the paper's robot. C twin: `nepso_ref_legs11` in
/// `csrc/legs11.c`.
pub fn legs11(stepper: Stepper, steps: usize) -> Result<SceneResult, StepError> {
    use nepso::ode::{BodyHandle, HingeHandle, OdeError};
    const GROUND: u64 = 1;
    const ROBOT: u64 = 2;
    let mut w = World::new().map_err(StepError::Invalid)?;
    w.set_surface(SurfaceParams {
        mu: 1.0,
        soft_erp: Some(0.2),
        soft_cfm: Some(1e-5),
        bounce: None,
        max_contacts: 4,
    })
    .map_err(StepError::Invalid)?;
    let hinges = (|| -> Result<Vec<HingeHandle>, OdeError> {
        w.set_gravity([0.0, 0.0, -9.81])?;
        w.set_erp(0.2)?;
        w.set_cfm(1e-5)?;
        let ground = w.create_plane([0.0, 0.0, 1.0], 0.0)?;
        w.set_category_bits(ground, GROUND);
        w.set_collide_bits(ground, ROBOT);
        let body = |w: &mut World, mass: f64, dims: Option<[f64; 3]>, p: [f64; 3]| {
            let b = w.create_body();
            let m = match dims {
                Some(d) => Mass::box_total(mass, d)?,
                None => Mass::point(mass, [1e-3; 3])?,
            };
            w.set_mass(b, &m);
            w.set_position(b, p)?;
            Ok::<BodyHandle, OdeError>(b)
        };
        let geom = |w: &mut World, b: BodyHandle, d: [f64; 3]| {
            let g = w.create_box(d)?;
            w.attach_geom(g, Some(b))?;
            w.set_category_bits(g, ROBOT);
            w.set_collide_bits(g, GROUND);
            Ok::<(), OdeError>(())
        };
        let hinge = |w: &mut World, b1, b2, p: [f64; 3], ax: [f64; 3]| {
            let h = w.create_hinge(b1, Some(b2), p, ax)?;
            w.set_hinge_stops(h, -1.2, 1.2)?;
            Ok::<HingeHandle, OdeError>(h)
        };
        let (x, y) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        let torso = body(&mut w, 10.0, Some([0.3, 0.2, 0.4]), [0.0, 0.0, 1.08])?;
        geom(&mut w, torso, [0.3, 0.2, 0.4])?;
        let mut hinges = Vec::with_capacity(10);
        for side in 0..2 {
            let s = if side == 0 { 0.1 } else { -0.1 };
            let hip = body(&mut w, 0.5, None, [0.0, s, 0.88])?;
            let thigh = body(&mut w, 3.0, Some([0.05, 0.05, 0.4]), [0.0, s, 0.68])?;
            let shank = body(&mut w, 2.0, Some([0.05, 0.05, 0.4]), [0.0, s, 0.28])?;
            let ankle = body(&mut w, 0.2, None, [0.0, s, 0.08])?;
            let foot = body(&mut w, 1.0, Some([0.2, 0.1, 0.05]), [0.0, s, 0.025])?;
            geom(&mut w, foot, [0.2, 0.1, 0.05])?;
            hinges.push(hinge(&mut w, torso, hip, [0.0, s, 0.88], x)?);
            hinges.push(hinge(&mut w, hip, thigh, [0.0, s, 0.88], y)?);
            hinges.push(hinge(&mut w, thigh, shank, [0.0, s, 0.48], y)?);
            hinges.push(hinge(&mut w, shank, ankle, [0.0, s, 0.08], y)?);
            hinges.push(hinge(&mut w, ankle, foot, [0.0, s, 0.08], x)?);
        }
        Ok(hinges)
    })()
    .map_err(StepError::Invalid)?;
    const KP: f64 = 50.0;
    const KD: f64 = 2.0;
    let mut contacts = 0u64;
    for k in 0..steps {
        for (j, &h) in hinges.iter().enumerate() {
            let target = 0.3 * chain_torque(k, j);
            let a = w.hinge_angle(h);
            let r = w.hinge_angle_rate(h);
            w.add_hinge_torque(h, KP * (target - a) - KD * r)
                .map_err(StepError::Invalid)?;
        }
        stepper.advance(&mut w, DT)?;
        contacts += w.contact_count() as u64;
    }
    Ok(SceneResult {
        states: w.bodies().map(|b| w.body_state(b)).collect(),
        joints: Vec::new(),
        contacts,
    })
}
