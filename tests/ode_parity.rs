//! Parity with ODE's C API: each reference scene runs through the Rust
//! wrapper and through the C program in `csrc/` (the same ODE calls in the
//! same order), and the final body states must be bit-identical.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

use crate::support::scenes::{
    box_on_plane, hinge_chain, legs11, SceneResult, Stepper, CHAIN_LINKS, LEGS11_BODIES,
};

use nepso_csrc::{nepso_ref_box_on_plane, nepso_ref_hinge_chain, nepso_ref_legs11};

fn c_legs11(stepper: Stepper, steps: usize) -> SceneResult {
    nepso::ode::init();
    let mut out = vec![0.0f64; 13 * LEGS11_BODIES];
    // SAFETY: `out` has the 13 * 11 doubles the C program writes.
    let contacts = unsafe { nepso_ref_legs11(stepper.c_code(), steps as i32, out.as_mut_ptr()) };
    SceneResult {
        states: out.chunks(13).map(|c| c.try_into().unwrap()).collect(),
        joints: Vec::new(),
        contacts: contacts as u64,
    }
}

fn c_box(stepper: Stepper, steps: usize) -> SceneResult {
    nepso::ode::init();
    let mut out = [0.0f64; 13];
    // SAFETY: `out` has the 13 doubles the C program writes; ODE is
    // initialised.
    let contacts =
        unsafe { nepso_ref_box_on_plane(stepper.c_code(), steps as i32, out.as_mut_ptr()) };
    SceneResult {
        states: vec![out],
        joints: Vec::new(),
        contacts: contacts as u64,
    }
}

fn c_chain(stepper: Stepper, steps: usize) -> SceneResult {
    nepso::ode::init();
    let mut out = vec![0.0f64; 15 * CHAIN_LINKS];
    // SAFETY: `out` has the 15 * LINKS doubles the C program writes.
    let contacts =
        unsafe { nepso_ref_hinge_chain(stepper.c_code(), steps as i32, out.as_mut_ptr()) };
    SceneResult {
        states: out[..13 * CHAIN_LINKS]
            .chunks(13)
            .map(|c| c.try_into().unwrap())
            .collect(),
        joints: out[13 * CHAIN_LINKS..].to_vec(),
        contacts: contacts as u64,
    }
}

fn assert_bit_identical(rust: &SceneResult, c: &SceneResult) {
    assert_eq!(rust.contacts, c.contacts, "contact counts differ");
    assert_eq!(rust.states.len(), c.states.len());
    for (i, (r, c)) in rust.states.iter().zip(&c.states).enumerate() {
        for k in 0..13 {
            assert_eq!(
                r[k].to_bits(),
                c[k].to_bits(),
                "body {i} component {k}: rust {} vs c {}",
                r[k],
                c[k]
            );
        }
    }
    assert_eq!(rust.joints.len(), c.joints.len());
    for (k, (r, c)) in rust.joints.iter().zip(&c.joints).enumerate() {
        assert_eq!(r.to_bits(), c.to_bits(), "joint value {k}: {r} vs {c}");
    }
}

const STEPS: usize = 4000;

#[test]
fn box_on_plane_world_step_is_bit_identical_to_c() {
    let r = box_on_plane(Stepper::Step, STEPS).unwrap();
    let c = c_box(Stepper::Step, STEPS);
    assert_bit_identical(&r, &c);
    // The scene really exercised contacts and came to rest on the plane.
    assert!(r.contacts > 1000, "contacts {}", r.contacts);
    let z = r.states[0][2];
    assert!(z > 0.04 && z < 0.16, "z = {z}");
}

#[test]
fn box_on_plane_quick_step_is_bit_identical_to_c() {
    for iters in [8, 20] {
        let _guard = SEED_LOCK.lock().unwrap();
        nepso::ode::set_rand_seed(12345);
        let r = box_on_plane(Stepper::Quick(iters), STEPS).unwrap();
        nepso::ode::set_rand_seed(12345);
        let c = c_box(Stepper::Quick(iters), STEPS);
        assert_bit_identical(&r, &c);
    }
}

#[test]
fn hinge_chain_world_step_is_bit_identical_to_c() {
    let r = hinge_chain(Stepper::Step, STEPS).unwrap();
    let c = c_chain(Stepper::Step, STEPS);
    assert_bit_identical(&r, &c);
    // The chain moved and the stops were reached (|angle| near 0.8).
    let max_inner = r.joints[1..CHAIN_LINKS]
        .iter()
        .fold(0.0f64, |m, a| m.max(a.abs()));
    assert!(
        max_inner > 0.05,
        "inner angles {:?}",
        &r.joints[..CHAIN_LINKS]
    );
    // The bottom link brushes the ground.
    assert!(r.contacts > 0);
}

#[test]
fn the_comparison_detects_a_one_step_difference() {
    let r = hinge_chain(Stepper::Step, 1000).unwrap();
    let c = c_chain(Stepper::Step, 999);
    let same = r
        .states
        .iter()
        .flatten()
        .zip(c.states.iter().flatten())
        .all(|(a, b)| a.to_bits() == b.to_bits());
    assert!(!same);
}

#[test]
fn hinge_chain_quick_step_is_bit_identical_to_c() {
    for iters in [8, 20] {
        let _guard = SEED_LOCK.lock().unwrap();
        nepso::ode::set_rand_seed(777);
        let r = hinge_chain(Stepper::Quick(iters), STEPS).unwrap();
        nepso::ode::set_rand_seed(777);
        let c = c_chain(Stepper::Quick(iters), STEPS);
        assert_bit_identical(&r, &c);
    }
}

#[test]
fn legs11_is_bit_identical_to_c_with_both_steppers() {
    for stepper in [Stepper::Step, Stepper::Quick(8)] {
        let r = legs11(stepper, 3000).unwrap();
        let c = c_legs11(stepper, 3000);
        assert_bit_identical(&r, &c);
        assert!(r.contacts > 100, "feet touched the ground: {}", r.contacts);
    }
}

/// QuickStep with > 8 iterations draws from ODE's global RNG: the tests
/// that use it must not interleave.
static SEED_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
