//! The time limit of `sandbox::set_timeout` applies to each item of
//! `isolated_batch` (own test binary: the limit is process-wide).
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

use nepso::sandbox::{isolated, isolated_batch, set_timeout, SandboxError};
use std::time::Duration;

#[test]
fn a_hung_item_is_killed_and_the_rest_still_run() {
    set_timeout(Some(Duration::from_millis(400)));
    // The first three items take longer together than the limit, but each
    // is well within it: the limit counts per item, not per child.
    let work = |k: &u32| -> u32 {
        match k {
            1 => loop {
                std::thread::sleep(Duration::from_millis(50));
            },
            _ => {
                std::thread::sleep(Duration::from_millis(150));
                *k
            }
        }
    };
    let r = isolated_batch(&[0u32, 2, 5, 1, 3, 4], work);
    assert_eq!(r[..3], [Ok(0), Ok(2), Ok(5)]);
    match &r[3] {
        Err(SandboxError::Crashed(why)) => assert!(why.contains("timed out"), "{why}"),
        other => panic!("expected a timeout, got {other:?}"),
    }
    assert_eq!(r[4..], [Ok(3), Ok(4)]);
    // The same text as one call with its own child.
    assert_eq!(r[3], isolated(|| work(&1)));
}

#[test]
fn a_hung_vector_kills_its_worker_and_the_rest_still_run() {
    // Both tests set the same limit, so their order does not matter.
    set_timeout(Some(Duration::from_millis(400)));
    let work = |x: &[f64]| -> u32 {
        if x[0] == 1.0 {
            loop {
                std::thread::sleep(Duration::from_millis(50));
            }
        }
        std::thread::sleep(Duration::from_millis(150));
        x[0] as u32
    };
    let xs: Vec<Vec<f64>> = [0.0, 2.0, 5.0, 1.0, 3.0].iter().map(|&v| vec![v]).collect();
    let r = nepso::sandbox::Workers::new().run(&xs, work);
    assert_eq!(r[..3], [Ok(0), Ok(2), Ok(5)]);
    assert_eq!(r[3], isolated(|| work(&[1.0])));
    assert!(matches!(&r[3], Err(SandboxError::Crashed(why)) if why.contains("timed out")));
    assert_eq!(r[4], Ok(3));
}
