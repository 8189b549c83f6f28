//! Crash isolation: a real ODE assertion inside `sandbox::isolated` kills
//! only the child; the caller gets `SandboxError::Crashed` naming it.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

use crate::support::ode_abort;

use nepso::ode::{Mass, World};
use nepso::sandbox::{isolated, run_in_process, SandboxError};

#[test]
fn a_real_ode_assertion_becomes_a_crashed_error() {
    let r: Result<u32, SandboxError> = isolated(|| ode_abort::trigger_ode_assertion());
    match r {
        Err(SandboxError::Crashed(why)) => {
            assert!(why.contains("SIGABRT"), "{why}");
            assert!(why.contains("bSafeNormalize4Fault"), "{why}");
            assert!(why.contains("dxNormalize4"), "{why}");
        }
        other => panic!("expected Crashed, got {other:?}"),
    }
    // The caller is alive and ODE still works here.
    let mut w = World::new().unwrap();
    let b = w.create_body();
    w.set_gravity([0.0, 0.0, -9.81]).unwrap();
    w.step(0.01).unwrap();
    assert!(w.position(b)[2] < 0.0);
}

#[test]
fn many_crashes_in_a_row_are_all_contained() {
    for _ in 0..5 {
        let r: Result<(), _> = isolated(|| ode_abort::trigger_ode_assertion());
        assert!(matches!(r, Err(SandboxError::Crashed(_))));
    }
}

#[test]
fn a_value_comes_back_bit_exactly() {
    let values = vec![
        0.1 + 0.2,
        -0.0,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        std::f64::consts::PI,
        1.0 / 3.0,
        -123456.789e-300,
    ];
    let sent = values.clone();
    let back: Vec<f64> = isolated(move || sent).unwrap();
    assert_eq!(back.len(), values.len());
    for (a, b) in back.iter().zip(&values) {
        assert_eq!(a.to_bits(), b.to_bits(), "{a} vs {b}");
    }
}

#[test]
fn a_simulation_result_matches_the_in_process_one_bit_exactly() {
    fn fall() -> [f64; 13] {
        let mut w = World::new().unwrap();
        w.set_gravity([0.0, 0.0, -9.81]).unwrap();
        w.create_plane([0.0, 0.0, 1.0], 0.0).unwrap();
        let b = w.create_body();
        w.set_mass(b, &Mass::box_total(1.0, [0.2, 0.3, 0.1]).unwrap());
        w.set_position(b, [0.0, 0.0, 0.4]).unwrap();
        w.set_quaternion(b, [0.9, 0.3, 0.2, 0.1]).unwrap();
        let g = w.create_box([0.2, 0.3, 0.1]).unwrap();
        w.attach_geom(g, Some(b)).unwrap();
        for _ in 0..500 {
            w.step(0.001).unwrap();
        }
        w.body_state(b)
    }
    let here = fall();
    let there: Vec<f64> = isolated(|| fall().to_vec()).unwrap();
    for (a, b) in here.iter().zip(&there) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
}

#[test]
fn a_panic_in_the_child_becomes_an_error() {
    let r: Result<u8, _> = isolated(|| panic!("candidate 17 is bad"));
    match r {
        Err(SandboxError::Panicked(m)) => {
            assert!(m.contains("candidate 17 is bad"), "{m}");
            // The message carries the panic's location.
            assert!(m.contains("ode_crash.rs"), "{m}");
        }
        other => panic!("expected Panicked, got {other:?}"),
    }
    let r: Result<u8, _> = run_in_process(|| panic!("in process too"));
    assert!(matches!(r, Err(SandboxError::Panicked(m)) if m.contains("in process too")));
}

#[test]
fn exit_with_a_status_becomes_crashed() {
    let r: Result<u8, _> = isolated(|| std::process::exit(3));
    match r {
        Err(SandboxError::Crashed(m)) => assert!(m.contains("status 3"), "{m}"),
        other => panic!("expected Crashed, got {other:?}"),
    }
}

#[test]
fn a_non_finite_result_is_a_protocol_error_not_a_wrong_number() {
    let r: Result<f64, _> = isolated(|| f64::NAN);
    assert!(matches!(r, Err(SandboxError::Protocol(_))), "{r:?}");
}

#[test]
fn large_results_do_not_deadlock() {
    let v: Vec<f64> = isolated(|| (0..200_000).map(|i| i as f64 * 0.5).collect()).unwrap();
    assert_eq!(v.len(), 200_000);
    assert_eq!(v[199_999], 99_999.5);
}

#[test]
fn concurrent_isolated_calls_from_threads() {
    std::thread::scope(|s| {
        let hs: Vec<_> = (0..4)
            .map(|i| {
                s.spawn(move || {
                    (0..5)
                        .map(|k| isolated(move || i * 100 + k).unwrap())
                        .collect::<Vec<i32>>()
                })
            })
            .collect();
        for (i, h) in hs.into_iter().enumerate() {
            let got = h.join().unwrap();
            let want: Vec<i32> = (0..5).map(|k| i as i32 * 100 + k).collect();
            assert_eq!(got, want);
        }
    });
}
