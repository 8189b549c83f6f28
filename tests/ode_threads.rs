//! Separate worlds step on separate threads with results bit-identical to
//! single-threaded runs; which stepper settings are deterministic.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

use crate::support::scenes::{box_on_plane, hinge_chain, SceneResult, Stepper};
use std::sync::Mutex;

/// Tests that set ODE's global RNG seed must not interleave.
static SEED_LOCK: Mutex<()> = Mutex::new(());

fn bits(r: &SceneResult) -> Vec<u64> {
    r.states
        .iter()
        .flatten()
        .chain(&r.joints)
        .map(|x| x.to_bits())
        .collect()
}

fn run(job: usize) -> SceneResult {
    let steps = 1500 + 100 * job;
    match job % 4 {
        0 => hinge_chain(Stepper::Step, steps),
        1 => box_on_plane(Stepper::Step, steps),
        2 => hinge_chain(Stepper::Quick(8), steps),
        _ => box_on_plane(Stepper::Quick(4), steps),
    }
    .unwrap()
}

#[test]
fn concurrent_worlds_match_single_threaded_runs() {
    let jobs = 8;
    let sequential: Vec<Vec<u64>> = (0..jobs).map(|j| bits(&run(j))).collect();
    let concurrent: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..jobs).map(|j| s.spawn(move || bits(&run(j)))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, concurrent);
}

#[test]
fn a_world_can_move_between_threads() {
    use nepso::ode::{Mass, World};
    let mut w = World::new().unwrap();
    w.set_gravity([0.0, 0.0, -9.81]).unwrap();
    let b = w.create_body();
    w.set_mass(b, &Mass::sphere_total(1.0, 0.1).unwrap());
    let w = std::thread::spawn(move || {
        for _ in 0..100 {
            w.step(0.01).unwrap();
        }
        w
    })
    .join()
    .unwrap();
    assert!(w.position(b)[2] < -4.0);
}

/// QuickStep with <= 8 iterations never draws from ODE's global RNG: the
/// result does not depend on the seed and the seed is left unchanged.
#[test]
fn quick_step_with_at_most_8_iterations_ignores_the_global_seed() {
    let _g = SEED_LOCK.lock().unwrap();
    for iters in [1, 4, 8] {
        nepso::ode::set_rand_seed(1);
        let a = bits(&hinge_chain(Stepper::Quick(iters), 1500).unwrap());
        assert_eq!(nepso::ode::rand_seed(), 1, "{iters} iterations drew");
        nepso::ode::set_rand_seed(987_654_321);
        let b = bits(&hinge_chain(Stepper::Quick(iters), 1500).unwrap());
        assert_eq!(nepso::ode::rand_seed(), 987_654_321);
        assert_eq!(a, b, "{iters} iterations depend on the seed");
    }
}

/// With more than 8 iterations QuickStep draws: results depend on the
/// global seed (reproducible only when the seed is set first).
#[test]
fn quick_step_with_more_iterations_depends_on_the_global_seed() {
    let _g = SEED_LOCK.lock().unwrap();
    nepso::ode::set_rand_seed(1);
    let a = bits(&hinge_chain(Stepper::Quick(20), 1500).unwrap());
    assert_ne!(nepso::ode::rand_seed(), 1, "20 iterations did not draw");
    nepso::ode::set_rand_seed(1);
    let a2 = bits(&hinge_chain(Stepper::Quick(20), 1500).unwrap());
    nepso::ode::set_rand_seed(2);
    let b = bits(&hinge_chain(Stepper::Quick(20), 1500).unwrap());
    assert_eq!(a, a2, "same seed, same result");
    assert_ne!(a, b, "a different seed changed nothing");
}

/// dWorldStep draws no random numbers either.
#[test]
fn world_step_ignores_the_global_seed() {
    let _g = SEED_LOCK.lock().unwrap();
    nepso::ode::set_rand_seed(5);
    let a = bits(&box_on_plane(Stepper::Step, 1500).unwrap());
    assert_eq!(nepso::ode::rand_seed(), 5);
    nepso::ode::set_rand_seed(6);
    let b = bits(&box_on_plane(Stepper::Step, 1500).unwrap());
    assert_eq!(a, b);
}
