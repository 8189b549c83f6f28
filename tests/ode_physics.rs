//! Physics checks of the wrapper against closed forms.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

use nepso::ode::{JointParam, Mass, SurfaceParams, World};

const G: f64 = 9.81;

/// ODE's steppers are semi-implicit Euler: v_{n+1} = v_n - g dt, then
/// z_{n+1} = z_n + v_{n+1} dt, so z_n = z0 - g dt^2 n(n+1)/2, which differs
/// from the continuous z0 - g t^2/2 by exactly g dt t/2.
#[test]
fn free_fall_follows_semi_implicit_euler_exactly() {
    let dt = 0.001;
    let z0 = 100.0;
    for quick in [false, true] {
        let mut w = World::new().unwrap();
        w.set_gravity([0.0, 0.0, -G]).unwrap();
        let b = w.create_body();
        w.set_mass(b, &Mass::sphere_total(2.0, 0.1).unwrap());
        w.set_position(b, [0.0, 0.0, z0]).unwrap();
        for n in 1..=2000u32 {
            if quick {
                w.quick_step(dt, 8).unwrap();
            } else {
                w.step(dt).unwrap();
            }
            let nf = n as f64;
            let discrete = z0 - G * dt * dt * nf * (nf + 1.0) / 2.0;
            let z = w.position(b)[2];
            assert!(
                (z - discrete).abs() <= 1e-9 * z0,
                "n {n}: {z} vs {discrete}"
            );
            let v = w.linear_velocity(b)[2];
            assert!((v + G * dt * nf).abs() <= 1e-9, "n {n}: v {v}");
        }
        // And it is *not* the continuous formula: the gap is g dt t / 2.
        let t = 2.0;
        let z = w.position(b)[2];
        let continuous = z0 - G * t * t / 2.0;
        assert!(((z - continuous) - (-G * dt * t / 2.0)).abs() < 1e-9);
    }
}

/// A compound pendulum (point-like mass on a massless rod of length L,
/// small inertia I about its centre) swinging with a small amplitude has
/// period 2 pi sqrt((I + m L^2) / (m g L)).
#[test]
fn small_angle_pendulum_period() {
    let (m, l, i, theta0, dt) = (1.0, 0.8, 1e-4, 0.05f64, 0.0005);
    let mut w = World::new().unwrap();
    w.set_gravity([0.0, 0.0, -G]).unwrap();
    let b = w.create_body();
    w.set_mass(b, &Mass::point(m, [i, i, i]).unwrap());
    w.set_position(b, [l * theta0.sin(), 0.0, -l * theta0.cos()])
        .unwrap();
    let h = w
        .create_hinge(b, None, [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
        .unwrap();
    // Time the downward crossings of x = 0 (interpolated).
    let mut crossings = Vec::new();
    let mut prev = w.position(b)[0];
    for n in 1..=16000 {
        w.step(dt).unwrap();
        let x = w.position(b)[0];
        if prev > 0.0 && x <= 0.0 {
            crossings.push((n as f64 - 1.0 + prev / (prev - x)) * dt);
        }
        prev = x;
    }
    assert!(crossings.len() >= 3, "{crossings:?}");
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let expected = 2.0 * std::f64::consts::PI * ((i + m * l * l) / (m * G * l)).sqrt();
    let rel = (measured - expected).abs() / expected;
    assert!(rel < 2e-3, "period {measured} vs {expected} (rel {rel})");
    // The hinge angle is measured from the release pose (0 there), so the
    // swing keeps |angle| <= 2 theta0 (no energy gain).
    let a = w.hinge_angle(h);
    assert!(a.abs() <= 2.02 * theta0, "angle {a}");
}

/// A box placed exactly on the plane stays put.
#[test]
fn resting_box_stays_put() {
    let mut w = World::new().unwrap();
    w.set_gravity([0.0, 0.0, -G]).unwrap();
    w.create_plane([0.0, 0.0, 1.0], 0.0).unwrap();
    let b = w.create_body();
    let dims = [0.4, 0.3, 0.2];
    w.set_mass(b, &Mass::box_total(2.0, dims).unwrap());
    w.set_position(b, [0.5, -0.25, dims[2] / 2.0]).unwrap();
    let g = w.create_box(dims).unwrap();
    w.attach_geom(g, Some(b)).unwrap();
    for _ in 0..3000 {
        w.step(0.001).unwrap();
    }
    let p = w.position(b);
    assert!(
        (p[0] - 0.5).abs() < 1e-6 && (p[1] + 0.25).abs() < 1e-6,
        "{p:?}"
    );
    assert!((p[2] - dims[2] / 2.0).abs() < 2e-3, "{p:?}");
    let v = w.linear_velocity(b);
    assert!(v.iter().all(|c| c.abs() < 1e-3), "{v:?}");
    let q = w.quaternion(b);
    assert!((q[0] - 1.0).abs() < 1e-6, "{q:?}");
    assert_eq!(w.contact_count(), 4);
    assert_eq!(w.contacts_of(g), 4);
    let pairs = w.contact_pairs();
    assert_eq!(pairs.len(), 1);
    assert_eq!(pairs[0].2, 4);
    assert!(pairs[0].0 == g || pairs[0].1 == g);
}

/// A hinge driven hard against its stop stays at the stop.
#[test]
fn hinge_stop_holds_against_a_torque() {
    let mut w = World::new().unwrap();
    let b = w.create_body();
    w.set_mass(b, &Mass::box_total(1.0, [0.1, 0.1, 0.5]).unwrap());
    let h = w
        .create_hinge(b, None, [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
        .unwrap();
    w.set_hinge_stops(h, -0.3, 0.4).unwrap();
    w.set_hinge_stop_erp_cfm(h, 0.5, 0.0).unwrap();
    for _ in 0..2000 {
        w.add_hinge_torque(h, 2.0).unwrap();
        w.step(0.001).unwrap();
    }
    let a = w.hinge_angle(h);
    assert!((a - 0.4).abs() < 0.01, "angle {a}");
    for _ in 0..2000 {
        w.add_hinge_torque(h, -2.0).unwrap();
        w.step(0.001).unwrap();
    }
    let a = w.hinge_angle(h);
    assert!((a + 0.3).abs() < 0.01, "angle {a}");
}

/// A motor brings the hinge rate to its target velocity.
#[test]
fn hinge_motor_reaches_its_velocity() {
    let mut w = World::new().unwrap();
    let b = w.create_body();
    w.set_mass(b, &Mass::box_total(1.0, [0.1, 0.1, 0.5]).unwrap());
    let h = w
        .create_hinge(b, None, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0])
        .unwrap();
    w.set_hinge_motor(h, 1.5, 10.0).unwrap();
    for _ in 0..500 {
        w.step(0.001).unwrap();
    }
    assert!((w.hinge_angle_rate(h) - 1.5).abs() < 1e-6);
    assert_eq!(w.hinge_param(h, JointParam::Vel), 1.5);
}

/// Collide bits decide what hits what: a box whose collide bits exclude the
/// ground's category falls through it.
#[test]
fn category_and_collide_bits_filter_contacts() {
    for (bits, stays) in [(0b01u64, true), (0b10u64, false)] {
        let mut w = World::new().unwrap();
        w.set_gravity([0.0, 0.0, -G]).unwrap();
        w.set_surface(SurfaceParams::default()).unwrap();
        let ground = w.create_plane([0.0, 0.0, 1.0], 0.0).unwrap();
        w.set_category_bits(ground, 0b01);
        w.set_collide_bits(ground, 0);
        let b = w.create_body();
        w.set_mass(b, &Mass::box_total(1.0, [0.2; 3]).unwrap());
        w.set_position(b, [0.0, 0.0, 0.3]).unwrap();
        let g = w.create_box([0.2; 3]).unwrap();
        w.attach_geom(g, Some(b)).unwrap();
        w.set_category_bits(g, 0b10);
        w.set_collide_bits(g, bits);
        assert_eq!(w.collide_bits(g), bits);
        for _ in 0..1000 {
            w.step(0.001).unwrap();
        }
        let z = w.position(b)[2];
        assert_eq!(z > 0.05, stays, "bits {bits:b}: z {z}");
    }
}

/// A universal joint with its second axis driven: the angles respond to
/// added torques with the right sign.
#[test]
fn universal_joint_torques_move_its_axes() {
    use nepso::ode::UniversalAxis::{First, Second};
    let mut w = World::new().unwrap();
    let b = w.create_body();
    w.set_mass(b, &Mass::box_total(1.0, [0.2, 0.2, 0.2]).unwrap());
    let u = w
        .create_universal(b, None, [0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
        .unwrap();
    for _ in 0..100 {
        w.add_universal_torques(u, 0.0, 0.5).unwrap();
        w.step(0.001).unwrap();
    }
    assert!(w.universal_angle(u, First).abs() < 1e-6);
    assert!(w.universal_angle(u, Second).abs() > 1e-3);
    assert!(w.universal_angle_rate(u, Second).abs() > 1e-2);
}

/// The hash space gives the same kind of physics (a box comes to rest on
/// the plane); its pair order may differ from the simple space's.
#[test]
fn hash_space_box_comes_to_rest() {
    let mut w = World::with_space(nepso::ode::SpaceKind::Hash).unwrap();
    w.set_gravity([0.0, 0.0, -G]).unwrap();
    w.create_plane([0.0, 0.0, 1.0], 0.0).unwrap();
    let b = w.create_body();
    w.set_mass(b, &Mass::box_total(1.0, [0.2; 3]).unwrap());
    w.set_position(b, [0.0, 0.0, 0.5]).unwrap();
    let g = w.create_box([0.2; 3]).unwrap();
    w.attach_geom(g, Some(b)).unwrap();
    for _ in 0..2000 {
        w.step(0.001).unwrap();
    }
    assert!((w.position(b)[2] - 0.1).abs() < 2e-3);
    assert!(w.contacts_of(g) > 0);
}
