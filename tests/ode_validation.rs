//! Bad input to the ODE wrapper gets a Rust error naming the problem, never
//! an ODE assertion (which would abort this test process).
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

use nepso::ode::{
    take_messages, JointParam, Mass, MessageKind, OdeError, StepError, SurfaceParams,
    UniversalAxis, World,
};

fn what(e: OdeError) -> String {
    e.to_string()
}

#[test]
fn bad_masses_are_rejected() {
    assert!(what(Mass::box_total(0.0, [1.0; 3]).unwrap_err()).contains("mass"));
    assert!(what(Mass::box_total(-1.0, [1.0; 3]).unwrap_err()).contains("mass"));
    assert!(what(Mass::box_total(f64::NAN, [1.0; 3]).unwrap_err()).contains("mass"));
    assert!(what(Mass::box_total(1.0, [1.0, 0.0, 1.0]).unwrap_err()).contains("box mass lengths"));
    assert!(what(Mass::sphere_total(1.0, -0.1).unwrap_err()).contains("radius"));
    assert!(what(Mass::point(1.0, [1e-4, 0.0, 1e-4]).unwrap_err()).contains("positive definite"));
    let not_pd = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(what(Mass::with_inertia(1.0, not_pd).unwrap_err()).contains("positive definite"));
    let asym = [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(what(Mass::with_inertia(1.0, asym).unwrap_err()).contains("symmetric"));
    let m = Mass::point(2.0, [1e-4; 3]).unwrap();
    assert_eq!(m.total(), 2.0);
}

#[test]
fn bad_body_state_is_rejected() {
    let mut w = World::new().unwrap();
    let b = w.create_body();
    assert!(what(w.set_position(b, [0.0, f64::NAN, 0.0]).unwrap_err()).contains("position"));
    assert!(what(
        w.set_linear_velocity(b, [f64::INFINITY, 0.0, 0.0])
            .unwrap_err()
    )
    .contains("linear velocity"));
    assert!(what(w.add_force(b, [0.0, 0.0, f64::NAN]).unwrap_err()).contains("force"));
    assert!(what(w.add_torque(b, [f64::NAN; 3]).unwrap_err()).contains("torque"));
    assert!(what(w.set_quaternion(b, [0.0; 4]).unwrap_err()).contains("zero"));
    let skew = [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(what(w.set_rotation(b, &skew).unwrap_err()).contains("orthonormal"));
    let mirror = [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(what(w.set_rotation(b, &mirror).unwrap_err()).contains("det"));
    // The state is untouched by rejected calls.
    assert_eq!(w.position(b), [0.0; 3]);
    assert_eq!(w.quaternion(b), [1.0, 0.0, 0.0, 0.0]);
}

#[test]
fn bad_geoms_are_rejected() {
    let mut w = World::new().unwrap();
    assert!(what(w.create_box([0.1, -0.1, 0.1]).unwrap_err()).contains("box lengths"));
    assert!(what(w.create_sphere(0.0).unwrap_err()).contains("sphere radius"));
    assert!(what(w.create_capsule(0.1, f64::NAN).unwrap_err()).contains("capsule length"));
    assert!(what(w.create_plane([0.0; 3], 0.0).unwrap_err()).contains("plane normal"));
    let plane = w.create_plane([0.0, 0.0, 1.0], 0.0).unwrap();
    let b = w.create_body();
    assert!(matches!(
        w.attach_geom(plane, Some(b)),
        Err(OdeError::InvalidOperation(_))
    ));
    let g = w.create_sphere(0.1).unwrap();
    assert!(matches!(
        w.set_geom_offset_position(g, [0.0, 0.0, 0.1]),
        Err(OdeError::InvalidOperation(_))
    ));
    assert_eq!(w.geom_count(), 2);
}

#[test]
fn bad_joints_are_rejected() {
    let mut w = World::new().unwrap();
    let a = w.create_body();
    let b = w.create_body();
    assert!(
        what(w.create_hinge(a, Some(b), [0.0; 3], [0.0; 3]).unwrap_err()).contains("hinge axis")
    );
    assert!(matches!(
        w.create_hinge(a, Some(a), [0.0; 3], [0.0, 0.0, 1.0]),
        Err(OdeError::InvalidOperation(_))
    ));
    assert!(what(
        w.create_universal(a, Some(b), [0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0])
            .unwrap_err()
    )
    .contains("parallel"));
    let h = w
        .create_hinge(a, Some(b), [0.0; 3], [0.0, 0.0, 1.0])
        .unwrap();
    assert!(w.set_hinge_stops(h, 1.0, -1.0).is_err());
    assert!(w.set_hinge_stops(h, -4.0, 1.0).is_err());
    assert!(w.set_hinge_param(h, JointParam::FMax, -1.0).is_err());
    assert!(w.set_hinge_param(h, JointParam::StopErp, 1.5).is_err());
    assert!(w.add_hinge_torque(h, f64::NAN).is_err());
    w.set_hinge_stops(h, -0.5, 0.5).unwrap();
    assert_eq!(w.hinge_param(h, JointParam::LoStop), -0.5);
    assert_eq!(w.hinge_param(h, JointParam::HiStop), 0.5);
    let u = w
        .create_universal(a, None, [0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
        .unwrap();
    w.set_universal_stops(u, UniversalAxis::Second, -0.3, 0.2)
        .unwrap();
    assert_eq!(
        w.universal_param(u, UniversalAxis::Second, JointParam::LoStop),
        -0.3
    );
    assert_eq!(
        w.universal_param(u, UniversalAxis::First, JointParam::LoStop),
        f64::NEG_INFINITY
    );
}

#[test]
fn bad_world_settings_are_rejected() {
    let mut w = World::new().unwrap();
    assert!(w.set_gravity([0.0, 0.0, f64::NAN]).is_err());
    assert!(w.set_erp(1.5).is_err());
    assert!(w.set_cfm(-1.0).is_err());
    let bad = SurfaceParams {
        mu: -1.0,
        ..SurfaceParams::default()
    };
    assert!(what(w.set_surface(bad).unwrap_err()).contains("mu"));
    let bad = SurfaceParams {
        max_contacts: 0,
        ..SurfaceParams::default()
    };
    assert!(what(w.set_surface(bad).unwrap_err()).contains("max contacts"));
    assert!(matches!(w.step(0.0), Err(StepError::Invalid(_))));
    assert!(matches!(w.step(f64::NAN), Err(StepError::Invalid(_))));
    assert!(matches!(w.quick_step(0.001, 0), Err(StepError::Invalid(_))));
    assert_eq!(w.step_count(), 0);
}

#[test]
fn divergence_is_caught_before_ode_asserts() {
    let mut w = World::new().unwrap();
    let b = w.create_body();
    w.set_linear_velocity(b, [2000.0, 0.0, 0.0]).unwrap();
    match w.step(0.001) {
        Err(StepError::Diverged { body, quantity, .. }) => {
            assert_eq!(body, 0);
            assert_eq!(quantity, nepso::ode::Quantity::LinearVelocity);
        }
        other => panic!("expected divergence, got {other:?}"),
    }
    // A diverged world refuses to step again.
    assert!(matches!(w.step(0.001), Err(StepError::Diverged { .. })));
    assert!(w.has_diverged());
}

#[test]
fn ode_messages_are_captured_not_printed() {
    let _ = take_messages();
    nepso::ode::emit_test_message(7, "hello from ODE's dMessage");
    let msgs = take_messages();
    assert_eq!(msgs.len(), 1);
    assert_eq!(msgs[0].kind, MessageKind::Message);
    assert_eq!(msgs[0].code, 7);
    assert_eq!(msgs[0].text, "hello from ODE's dMessage");
    assert!(take_messages().is_empty());
}

#[test]
#[should_panic(expected = "another World")]
fn handle_from_another_world_panics() {
    let mut a = World::new().unwrap();
    let b = World::new().unwrap();
    let h = a.create_body();
    let _ = b.position(h);
}
