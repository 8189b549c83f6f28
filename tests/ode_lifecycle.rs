//! Worlds are built and torn down many times without leaks of state or
//! crashes (teardown order), and a simulation that blows up is stopped by
//! the divergence check before ODE asserts.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

use nepso::ode::{DivergenceLimits, Mass, StepError, World};
use nepso::sandbox::{isolated, SandboxError};

fn full_world() -> World {
    let mut w = World::new().unwrap();
    w.set_gravity([0.0, 0.0, -9.81]).unwrap();
    w.create_plane([0.0, 0.0, 1.0], 0.0).unwrap();
    let mut prev = None;
    for i in 0..4 {
        let b = w.create_body();
        w.set_mass(b, &Mass::box_total(1.0, [0.1, 0.1, 0.3]).unwrap());
        w.set_position(b, [0.0, 0.0, 0.2 + 0.3 * i as f64]).unwrap();
        let g = w.create_capsule(0.05, 0.2).unwrap();
        w.attach_geom(g, Some(b)).unwrap();
        match prev {
            None => {
                w.create_fixed(b, None).unwrap();
            }
            Some(p) => {
                w.create_universal(
                    b,
                    Some(p),
                    [0.0, 0.0, 0.05 + 0.3 * i as f64],
                    [1.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0],
                )
                .unwrap();
            }
        }
        prev = Some(b);
    }
    w
}

#[test]
fn many_worlds_built_stepped_and_dropped() {
    for _ in 0..200 {
        let mut w = full_world();
        for _ in 0..10 {
            w.step(0.001).unwrap();
        }
        assert_eq!(w.body_count(), 4);
        assert_eq!(w.joint_count(), 4);
    }
    // Drop order with a world that never stepped, and an empty world.
    drop(full_world());
    drop(World::new().unwrap());
}

/// A rate-feedback torque far too strong for the link (gain 200 on an
/// effective inertia of 0.01 kg m^2) makes the hinge rate grow by a factor
/// of about 20 per step; the
/// divergence check ends the episode with an error and the process lives
/// (checked in a child so that a failure here cannot take the test
/// binary down).
fn blow_up(limits: DivergenceLimits) -> Result<u64, String> {
    let mut w = World::new().unwrap();
    w.set_divergence_limits(limits).unwrap();
    let b = w.create_body();
    w.set_mass(b, &Mass::point(1.0, [1e-6; 3]).unwrap());
    w.set_position(b, [0.1, 0.0, 0.0]).unwrap();
    let h = w.create_hinge(b, None, [0.0; 3], [0.0, 0.0, 1.0]).unwrap();
    w.set_angular_velocity(b, [0.0, 0.0, 1.0]).unwrap();
    for _ in 0..100_000 {
        let rate = w.hinge_angle_rate(h);
        w.add_hinge_torque(h, 200.0 * rate)
            .map_err(|e| e.to_string())?;
        match w.step(0.001) {
            Ok(()) => {}
            Err(StepError::Diverged { step, .. }) => return Ok(step),
            Err(e) => return Err(e.to_string()),
        }
    }
    Err("never diverged".into())
}

#[test]
fn a_blow_up_is_stopped_by_the_divergence_check() {
    let r: Result<Result<u64, String>, SandboxError> =
        isolated(|| blow_up(DivergenceLimits::default()));
    let step = r.expect("the child survived").expect("divergence reported");
    assert!(step > 1 && step < 100_000, "step {step}");
}

/// Without a useful bound the same blow-up reaches ODE's own assertion
/// inside dWorldStep (ODE-FACTS: `!bSafeNormalize4Fault` in dxNormalize4)
/// before any state is non-finite: this is why the limits exist, and why
/// the sandbox is still needed.
#[test]
fn without_limits_the_blow_up_reaches_an_ode_assertion_and_the_sandbox_contains_it() {
    let huge = DivergenceLimits {
        max_position: f64::MAX,
        max_linear_velocity: f64::MAX,
        max_angular_velocity: f64::MAX,
    };
    let r: Result<Result<u64, String>, SandboxError> = isolated(move || blow_up(huge));
    match r {
        Err(SandboxError::Crashed(why)) => {
            assert!(why.contains("SIGABRT"), "{why}");
            assert!(why.contains("assertion"), "{why}");
        }
        other => panic!("expected an ODE assertion, got {other:?}"),
    }
}
