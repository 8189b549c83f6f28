//! The persistent sandbox workers of a biped batch
//! (`BipedProblem::outcomes`, behind `Problem::evaluate_batch` and
//! `evaluate_rows`) under faults from outside, while the call runs:
//!
//! * worker children SIGKILLed: every candidate's outcome is that of an
//!   undisturbed call, bit for bit (the vector a worker died on runs again
//!   alone in a fresh child, a new worker takes the rest);
//! * a worker SIGSTOPped past the time limit: the sandbox kills it, the
//!   candidate it held gets the failure fitness with the tag
//!   `failed:crashed` ("timed out after N ms and was killed"), and every
//!   other candidate's outcome is the undisturbed one.
//!
//! That is the promise written in docs/running.md ("Sandbox workers under
//! faults").
//! Each test checks that its fault landed: the killed pids are gone and
//! new workers took their place; the stopped worker was really stopped and
//! is gone after the call.
//!
//! Its own test binary: the second test sets the sandbox's process-wide
//! time limit, and both look at every child of the process (a test running
//! beside them in the same binary would add workers of its own). The two
//! tests take a lock, so they do not overlap either.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

#[path = "support/procs.rs"]
mod procs;

use nepso::biped::{BipedConfig, BipedProblem, Outcome};
use nepso::sandbox::{set_timeout, DEFAULT_TIMEOUT_MS};
use rand::{Rng, SeedableRng};
use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

static SERIAL: Mutex<()> = Mutex::new(());

/// The default robot, isolated, with 2 s episodes: random candidates fall
/// within about 0.5 s, so an episode takes milliseconds.
fn problem() -> BipedProblem {
    let mut cfg = BipedConfig::default();
    cfg.sim.t_pre = 2.0;
    assert!(cfg.isolate);
    BipedProblem::new(cfg).unwrap()
}

/// `n` uniform random candidates in the box.
fn candidates(p: &BipedProblem, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let b = p.bounds_ref();
    let (lo, hi) = (b.lower(), b.upper());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            (0..lo.len())
                .map(|i| rng.random_range(lo[i]..=hi[i]))
                .collect()
        })
        .collect()
}

/// Outcomes as JSON text: equal text = equal bits (`float_roundtrip`).
fn text(os: &[Outcome]) -> Vec<String> {
    os.iter()
        .map(|o| serde_json::to_string(o).unwrap())
        .collect()
}

/// The undisturbed outcomes, from a problem of their own (dropped, and its
/// workers with it, before the disturbed call starts).
fn undisturbed(xs: &[Vec<f64>]) -> Vec<String> {
    let p = problem();
    let t = Instant::now();
    let out = text(&p.outcomes(xs));
    eprintln!(
        "undisturbed call: {} candidates in {:.2} s",
        xs.len(),
        t.elapsed().as_secs_f64()
    );
    out
}

/// A worker seen in two looks 5 ms apart (so not a one-off child caught
/// between its fork and the closing of the other calls' descriptors).
fn stable_worker(skip: &BTreeSet<i32>) -> Option<i32> {
    let first = procs::workers();
    std::thread::sleep(Duration::from_millis(5));
    let second = procs::workers();
    first
        .intersection(&second)
        .copied()
        .find(|p| !skip.contains(p))
}

/// Wait until `f` holds or `done` is set, for at most `limit`.
fn wait_for(done: &AtomicBool, limit: Duration, mut f: impl FnMut() -> bool) -> bool {
    let t = Instant::now();
    while t.elapsed() < limit {
        if f() {
            return true;
        }
        if done.load(Ordering::SeqCst) {
            return f();
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    false
}

#[test]
fn sigkilled_workers_change_no_outcome() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    set_timeout(Some(Duration::from_millis(DEFAULT_TIMEOUT_MS)));
    let seed = 33;
    let xs = candidates(&problem(), 600, seed);
    let want = undisturbed(&xs);
    assert!(want.iter().any(|o| o.contains("\"eq2")), "real episodes");

    let p = problem();
    let done = AtomicBool::new(false);
    const KILLS: usize = 6;
    let (got, killed, seen) = std::thread::scope(|s| {
        let call = s.spawn(|| {
            let r = p.outcomes(&xs);
            done.store(true, Ordering::SeqCst);
            r
        });
        let mut killed: Vec<i32> = Vec::new();
        let mut seen: BTreeSet<i32> = BTreeSet::new();
        while !done.load(Ordering::SeqCst) && killed.len() < KILLS {
            let skip: BTreeSet<i32> = killed.iter().copied().collect();
            let Some(pid) = stable_worker(&skip) else {
                continue;
            };
            seen.extend(procs::workers());
            if !procs::signal_worker(pid, libc::SIGKILL) {
                continue;
            }
            killed.push(pid);
            // A new worker before the next kill, so that no kill hits the
            // one-off child that re-runs the vector the worker died on.
            let before = procs::workers();
            wait_for(&done, Duration::from_secs(30), || {
                let now = procs::workers();
                seen.extend(now.iter().copied());
                now.iter()
                    .any(|w| !before.contains(w) && !killed.contains(w))
            });
            std::thread::sleep(Duration::from_millis(20));
        }
        (call.join().unwrap(), killed, seen)
    });
    eprintln!("killed {killed:?}; workers seen {seen:?}");
    assert!(
        killed.len() >= 3,
        "only {} kills landed while the call ran: make the batch longer",
        killed.len()
    );
    // The kills landed: those workers are gone (killed, reaped by the
    // sandbox), and others took their place.
    for pid in &killed {
        assert!(!procs::is_live_child(*pid), "worker {pid} survived");
    }
    assert!(
        seen.len() > killed.len(),
        "no replacement workers: {seen:?}"
    );
    let got = text(&got);
    assert_eq!(got.len(), want.len());
    for (k, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(g, w, "candidate {k}");
    }
}

#[test]
fn a_sigstopped_worker_costs_its_candidate_only() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    // Far above any episode of this batch (milliseconds each), far below
    // the default 10 minutes.
    const LIMIT_MS: u64 = 1500;
    set_timeout(Some(Duration::from_millis(LIMIT_MS)));
    let xs = candidates(&problem(), 400, 34);
    let want = undisturbed(&xs);
    assert!(want.iter().all(|o| !o.contains("timed out")));

    let p = problem();
    let done = AtomicBool::new(false);
    let (got, stopped, elapsed) = std::thread::scope(|s| {
        let call = s.spawn(|| {
            let t = Instant::now();
            let r = p.outcomes(&xs);
            done.store(true, Ordering::SeqCst);
            (r, t.elapsed())
        });
        // Stop the first worker as soon as it is seen: its chunk of the
        // batch has many candidates left.
        let mut pid = None;
        wait_for(&done, Duration::from_secs(30), || {
            pid =
                stable_worker(&BTreeSet::new()).filter(|&w| procs::signal_worker(w, libc::SIGSTOP));
            pid.is_some()
        });
        let pid = pid.expect("a worker stopped while the call runs");
        let stopped_seen = wait_for(&done, Duration::from_secs(5), || {
            procs::state(pid) == Some('T')
        });
        let (r, elapsed) = call.join().unwrap();
        assert!(stopped_seen, "worker {pid} never showed as stopped");
        (r, pid, elapsed)
    });
    set_timeout(Some(Duration::from_millis(DEFAULT_TIMEOUT_MS)));
    // The stopped worker was killed and reaped by the sandbox.
    assert!(
        !procs::is_live_child(stopped),
        "the stopped worker {stopped} is still there"
    );
    assert!(elapsed >= Duration::from_millis(LIMIT_MS), "{elapsed:?}");
    let got_text = text(&got);
    let differ: Vec<usize> = (0..xs.len()).filter(|&k| got_text[k] != want[k]).collect();
    assert_eq!(differ.len(), 1, "candidates that differ: {differ:?}");
    let o = &got[differ[0]];
    assert_eq!(o.tag, "failed:crashed");
    assert_eq!(
        o.value.to_bits(),
        BipedConfig::default().fitness.failure_fitness.to_bits()
    );
    assert!(o.measurements.is_none());
    let why = o.error.as_deref().unwrap_or_default();
    assert!(
        why.contains(&format!("timed out after {LIMIT_MS} ms and was killed")),
        "{why}"
    );
    eprintln!(
        "worker {stopped} stopped; candidate {} timed out; call took {:.2} s",
        differ[0],
        elapsed.as_secs_f64()
    );
}
