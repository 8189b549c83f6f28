//! A child that hangs is killed at the sandbox's time limit (own test
//! binary: the limit is process-wide).
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

use nepso::sandbox::{isolated, set_timeout, SandboxError};
use std::time::{Duration, Instant};

#[test]
fn a_hung_child_is_killed_at_the_time_limit() {
    set_timeout(Some(Duration::from_millis(300)));
    let t = Instant::now();
    let r: Result<u8, _> = isolated(|| loop {
        std::thread::sleep(Duration::from_millis(50));
    });
    match r {
        Err(SandboxError::Crashed(why)) => assert!(why.contains("timed out"), "{why}"),
        other => panic!("expected a timeout, got {other:?}"),
    }
    assert!(t.elapsed() < Duration::from_secs(20));
    // A quick closure is unaffected.
    assert_eq!(isolated(|| 7u8).unwrap(), 7);
    set_timeout(None);
    assert_eq!(isolated(|| 8u8).unwrap(), 8);
}
