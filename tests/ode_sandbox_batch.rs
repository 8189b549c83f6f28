//! `sandbox::isolated_batch`: the results of one `isolated` call per item,
//! from far fewer child processes.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)

use crate::support::ode_abort;

use nepso::sandbox::{isolated, isolated_batch, SandboxError, Workers};

/// What an item asks the child to do.
#[derive(Clone, Copy, Debug)]
enum Job {
    Value(u32),
    Panic,
    OdeAbort,
    Exit(i32),
    ExitZero,
    NotFinite,
}

fn run(job: &Job) -> f64 {
    match *job {
        Job::Value(k) => k as f64 * 0.1,
        Job::Panic => panic!("item panics"),
        Job::OdeAbort => ode_abort::trigger_ode_assertion(),
        Job::Exit(c) => std::process::exit(c),
        Job::ExitZero => std::process::exit(0),
        Job::NotFinite => f64::NAN,
    }
}

fn one_by_one<I, T, F>(items: &[I], f: F) -> Vec<Result<T, SandboxError>>
where
    T: serde::Serialize + serde::de::DeserializeOwned,
    F: Fn(&I) -> T,
{
    items.iter().map(|i| isolated(|| f(i))).collect()
}

fn same(a: &[Result<f64, SandboxError>], b: &[Result<f64, SandboxError>]) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        match (x, y) {
            (Ok(x), Ok(y)) => assert_eq!(x.to_bits(), y.to_bits(), "item {k}"),
            _ => assert_eq!(x, y, "item {k}"),
        }
    }
}

#[test]
fn every_kind_of_ending_gives_the_result_of_one_call_per_item() {
    use Job::*;
    let jobs = [
        Value(1),
        Value(2),
        OdeAbort,
        Value(3),
        Panic,
        Value(4),
        Exit(3),
        NotFinite,
        Value(5),
        ExitZero,
        Value(6),
        OdeAbort,
        OdeAbort,
        Value(7),
    ];
    let batch = isolated_batch(&jobs, run);
    same(&batch, &one_by_one(&jobs, run));
    // And the errors are the documented ones, ODE's text included.
    assert!(
        matches!(&batch[2], Err(SandboxError::Crashed(m)) if m.contains("bSafeNormalize4Fault"))
    );
    assert!(matches!(&batch[4], Err(SandboxError::Panicked(m)) if m.contains("item panics")));
    assert!(matches!(&batch[6], Err(SandboxError::Crashed(m)) if m.contains("status 3")));
    assert!(matches!(&batch[7], Err(SandboxError::Protocol(_))));
    assert!(matches!(&batch[9], Err(SandboxError::Crashed(m)) if m.contains("without sending")));
    assert_eq!(
        batch[13].as_ref().unwrap().to_bits(),
        (7.0f64 * 0.1).to_bits()
    );
}

#[test]
fn items_share_a_child_until_one_ends_it() {
    // SAFETY: getpid has no preconditions.
    let pid = |job: &Job| -> i32 {
        let p = unsafe { libc::getpid() };
        run(job);
        p
    };
    use Job::*;
    let jobs = [Value(0), Value(1), Value(2), OdeAbort, Value(3), Value(4)];
    let r = isolated_batch(&jobs, pid);
    let p: Vec<Option<i32>> = r.iter().map(|r| r.as_ref().ok().copied()).collect();
    assert_eq!(p[0], p[1]);
    assert_eq!(p[1], p[2]);
    assert!(p[3].is_none());
    assert_eq!(p[4], p[5]);
    assert_ne!(p[2], p[4], "a fresh child after the crash");
    // SAFETY: as above.
    assert_ne!(p[0], Some(unsafe { libc::getpid() }), "not in this process");
}

#[test]
fn the_wrappers_process_state_is_restored_before_each_item() {
    // Each item reads ODE's global seed, the kept messages and the next
    // world id, then changes all three: every item must see the values of
    // the fork, as a child of its own would.
    nepso::ode::set_rand_seed(12345);
    let _ = nepso::ode::take_messages();
    let probe = |k: &u64| -> (u64, usize, bool) {
        let seed = nepso::ode::rand_seed();
        let kept = nepso::ode::take_messages().len();
        nepso::ode::emit_test_message(1, "a message of an earlier item");
        nepso::ode::set_rand_seed(*k + 1000);
        let a = format!("{:?}", nepso::ode::World::new().unwrap().create_body());
        (seed, kept, a.is_empty())
    };
    let items: Vec<u64> = (0..5).collect();
    let batch: Vec<_> = isolated_batch(&items, probe)
        .into_iter()
        .map(Result::unwrap)
        .collect();
    let alone: Vec<_> = one_by_one(&items, probe)
        .into_iter()
        .map(Result::unwrap)
        .collect();
    assert_eq!(batch, alone);
    assert!(batch
        .iter()
        .all(|&(seed, kept, _)| seed == 12345 && kept == 0));
    // The world id shows in a handle's debug text: the same in each item.
    let ids: Vec<String> = isolated_batch(&items, |_| {
        format!("{:?}", nepso::ode::World::new().unwrap().create_body())
    })
    .into_iter()
    .map(Result::unwrap)
    .collect();
    assert!(ids.windows(2).all(|w| w[0] == w[1]), "{ids:?}");
}

#[test]
fn empty_and_single_batches() {
    let none: Vec<Result<f64, _>> = isolated_batch(&[] as &[Job], run);
    assert!(none.is_empty());
    same(
        &isolated_batch(&[Job::OdeAbort], run),
        &one_by_one(&[Job::OdeAbort], run),
    );
}

#[test]
fn large_results_in_a_batch_do_not_deadlock() {
    let r = isolated_batch(&[3u32, 1, 2], |&n| -> Vec<f64> {
        (0..n * 100_000).map(|i| i as f64).collect()
    });
    let lens: Vec<usize> = r.into_iter().map(|v| v.unwrap().len()).collect();
    assert_eq!(lens, vec![300_000, 100_000, 200_000]);
}

#[test]
fn concurrent_batches_from_threads() {
    std::thread::scope(|s| {
        let hs: Vec<_> = (0..4u32)
            .map(|i| {
                s.spawn(move || {
                    let jobs: Vec<Job> = (0..6)
                        .map(|k| {
                            if k == 2 {
                                Job::OdeAbort
                            } else {
                                Job::Value(i * 100 + k)
                            }
                        })
                        .collect();
                    (isolated_batch(&jobs, run), one_by_one(&jobs, run))
                })
            })
            .collect();
        for h in hs {
            let (a, b) = h.join().unwrap();
            same(&a, &b);
        }
    });
}

/// A job as a parameter vector, for `Workers`.
fn as_vector(job: &Job) -> Vec<f64> {
    match *job {
        Job::Value(k) => vec![0.0, k as f64],
        Job::Panic => vec![1.0],
        Job::OdeAbort => vec![2.0],
        Job::Exit(c) => vec![3.0, c as f64],
        Job::ExitZero => vec![4.0],
        Job::NotFinite => vec![5.0],
    }
}

fn run_vector(x: &[f64]) -> f64 {
    let job = match x[0] as u32 {
        0 => Job::Value(x[1] as u32),
        1 => Job::Panic,
        2 => Job::OdeAbort,
        3 => Job::Exit(x[1] as i32),
        4 => Job::ExitZero,
        _ => Job::NotFinite,
    };
    run(&job)
}

#[test]
fn workers_give_the_result_of_one_call_per_vector() {
    use Job::*;
    let jobs = [
        Value(1),
        OdeAbort,
        Value(3),
        Panic,
        Value(4),
        Exit(3),
        NotFinite,
        ExitZero,
        Value(6),
        OdeAbort,
        OdeAbort,
        Value(7),
    ];
    let xs: Vec<Vec<f64>> = jobs.iter().map(as_vector).collect();
    let w = Workers::new();
    let want = one_by_one(&jobs, run);
    // Twice: the second call reuses the workers the first left.
    same(&w.run(&xs, run_vector), &want);
    same(&w.run(&xs, run_vector), &want);
    // Bits of the vector arrive exactly (another function: other workers).
    let odd = vec![vec![0.1 + 0.2, -0.0, 5e-324, f64::MAX]];
    let back = Workers::new().run(&odd, |x: &[f64]| x.to_vec());
    let back = back[0].as_ref().unwrap();
    assert!(back
        .iter()
        .zip(&odd[0])
        .all(|(a, b)| a.to_bits() == b.to_bits()));
}

#[test]
fn a_worker_outlives_the_call_and_a_dead_one_is_replaced() {
    // SAFETY (both closures): getpid has no preconditions.
    let pid = |_: &[f64]| -> i32 { unsafe { libc::getpid() } };
    let w = Workers::new();
    let xs = vec![vec![0.0]; 3];
    let first: Vec<i32> = w.run(&xs, pid).into_iter().map(Result::unwrap).collect();
    let again: Vec<i32> = w.run(&xs, pid).into_iter().map(Result::unwrap).collect();
    assert!(
        first.iter().chain(&again).all(|&p| p == first[0]),
        "{first:?} {again:?}"
    );
    // SAFETY: as above.
    assert_ne!(first[0], unsafe { libc::getpid() });
    // Kill the idle worker behind the pool's back: the next call still
    // gives every vector its result, from a new worker.
    // SAFETY: the pid is that worker's, a child of this process not yet
    // reaped (the pool reaps it).
    unsafe { libc::kill(first[0], libc::SIGKILL) };
    std::thread::sleep(std::time::Duration::from_millis(50));
    let after: Vec<i32> = w.run(&xs, pid).into_iter().map(Result::unwrap).collect();
    assert!(
        after.iter().all(|&p| p == after[0] && p != first[0]),
        "{after:?}"
    );
}

#[test]
fn workers_restore_the_wrappers_process_state_before_each_vector() {
    nepso::ode::set_rand_seed(777);
    let probe = |x: &[f64]| -> (u64, usize) {
        let seed = nepso::ode::rand_seed();
        let kept = nepso::ode::take_messages().len();
        nepso::ode::emit_test_message(1, "a message of an earlier vector");
        nepso::ode::set_rand_seed(x[0] as u64);
        (seed, kept)
    };
    let xs: Vec<Vec<f64>> = (0..4).map(|k| vec![k as f64]).collect();
    let w = Workers::new();
    for r in w.run(&xs, probe).into_iter().chain(w.run(&xs, probe)) {
        assert_eq!(r.unwrap(), (777, 0));
    }
}

#[test]
fn workers_from_threads() {
    let w = Workers::new();
    std::thread::scope(|s| {
        let hs: Vec<_> = (0..4u32)
            .map(|i| {
                let w = &w;
                s.spawn(move || {
                    let jobs: Vec<Job> = (0..6)
                        .map(|k| {
                            if k == 2 {
                                Job::OdeAbort
                            } else {
                                Job::Value(i * 100 + k)
                            }
                        })
                        .collect();
                    let xs: Vec<Vec<f64>> = jobs.iter().map(as_vector).collect();
                    (w.run(&xs, run_vector), one_by_one(&jobs, run))
                })
            })
            .collect();
        for h in hs {
            let (a, b) = h.join().unwrap();
            same(&a, &b);
        }
    });
}

#[test]
fn workers_with_large_vectors_and_results_do_not_deadlock() {
    // Vectors larger than the bytes kept in flight, results larger than a
    // pipe's buffer, and many small ones after them.
    let mut xs: Vec<Vec<f64>> = (0..4).map(|k| vec![k as f64 + 0.5; 40_000]).collect();
    xs.extend((0..200).map(|k| vec![k as f64]));
    let back = Workers::new().run(&xs, |x: &[f64]| x.to_vec());
    assert_eq!(back.len(), xs.len());
    for (b, x) in back.into_iter().zip(&xs) {
        assert_eq!(&b.unwrap(), x);
    }
}
