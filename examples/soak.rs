//! The soak (`make soak`): many biped evaluations through the
//! persistent sandbox workers of one `BipedProblem` (as a search makes
//! them: `outcomes` of a batch, one generation after another), with fresh
//! uniform random candidates in every batch.
//!
//! It prints the parent's resident memory and the workers' combined
//! resident memory (every child that holds a worker's command socket,
//! between calls, when the workers sit idle in the pool) at 0, N/100, N/10
//! and N evaluations, and the count of non-finite fitness values. The
//! promise: from N/10 on, each of the two memories stays within 5 MB of
//! its value at N/10 (checked after every batch, not only at the printed
//! points), and no fitness value is non-finite. It exits with status 1 if
//! the promise is broken.
//!
//! ```text
//! cargo run --release --example soak -- [--evals 100000] [--batch 1000]
//!     [--t-pre 10] [--threads 1] [--seed 1]
//! ```
//!
//! `--estimate` runs N/100 evaluations only and prints the projected time
//! of N.

#[path = "../tests/support/procs.rs"]
mod procs;

use nepso::biped::{BipedConfig, BipedProblem};
use rand::{Rng, SeedableRng};
use std::time::Instant;

/// The promise's bound on growth from N/10 on, in bytes.
const FLAT_BYTES: u64 = 5 * 1024 * 1024;

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn mb(b: u64) -> f64 {
    b as f64 / (1024.0 * 1024.0)
}

/// (parent RSS, workers' combined RSS, worker count).
fn memory() -> (u64, u64, usize) {
    let w = procs::workers();
    let combined = w.iter().map(|&p| procs::rss_bytes(p)).sum();
    (procs::rss_bytes(procs::self_pid()), combined, w.len())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let evals: usize = arg(&args, "--evals", 100_000);
    let batch: usize = arg(&args, "--batch", 1000).max(1);
    let t_pre: f64 = arg(&args, "--t-pre", 10.0);
    let threads: usize = arg(&args, "--threads", 1);
    let seed: u64 = arg(&args, "--seed", 1);
    let estimate = args.iter().any(|a| a == "--estimate");
    let points = [0, evals / 100, evals / 10, evals];
    let stop = if estimate { points[1] } else { evals };

    let mut cfg = BipedConfig::default();
    cfg.sim.t_pre = t_pre;
    cfg.isolate = true;
    let problem = BipedProblem::new(cfg).expect("the default robot builds");
    let b = problem.bounds_ref();
    let (lo, hi) = (b.lower().to_vec(), b.upper().to_vec());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");

    println!(
        "soak (Rust): {evals} evaluations of uniform random candidates, default robot, \
         T_pre {t_pre} s, batches of {batch}, {threads} thread(s), persistent sandbox workers"
    );
    println!(
        "{:>12} {:>10} {:>12} {:>8} {:>14} {:>11} {:>9}",
        "evaluations", "time s", "parent MB", "workers", "workers MB", "non-finite", "failed"
    );
    let row = |n: usize, secs: f64, nonfinite: usize, failed: usize| {
        let (parent, workers, count) = memory();
        println!(
            "{n:>12} {secs:>10.1} {:>12.2} {count:>8} {:>14.2} {nonfinite:>11} {failed:>9}",
            mb(parent),
            mb(workers)
        );
        (parent, workers)
    };
    let t0 = Instant::now();
    let (mut done, mut nonfinite, mut failed) = (0usize, 0usize, 0usize);
    let mut tags: std::collections::BTreeMap<String, usize> = Default::default();
    row(0, 0.0, 0, 0);
    let mut at_tenth: Option<(u64, u64)> = None;
    let (mut worst_parent, mut worst_workers) = (0u64, 0u64);
    let mut xs: Vec<Vec<f64>> = Vec::with_capacity(batch);
    while done < stop {
        // Up to the next printed point, so that every point falls on a
        // batch boundary.
        let next = points.iter().copied().find(|&p| p > done).unwrap_or(stop);
        let n = batch.min(next - done);
        xs.clear();
        xs.extend((0..n).map(|_| {
            (0..lo.len())
                .map(|i| rng.random_range(lo[i]..=hi[i]))
                .collect::<Vec<f64>>()
        }));
        let outs = pool.install(|| problem.outcomes(&xs));
        for o in &outs {
            if !o.value.is_finite() {
                nonfinite += 1;
            }
            if o.tag.starts_with("failed") {
                failed += 1;
            }
            *tags.entry(o.tag.clone()).or_default() += 1;
        }
        done += n;
        let secs = t0.elapsed().as_secs_f64();
        if points.contains(&done) {
            let m = row(done, secs, nonfinite, failed);
            if done == points[1] && done < evals {
                println!(
                    "{:>12} projected time of {evals} evaluations: {:.0} s ({:.1} min)",
                    "",
                    secs * evals as f64 / done as f64,
                    secs * evals as f64 / done as f64 / 60.0
                );
            }
            if done == points[2] {
                at_tenth = Some(m);
            }
        }
        if let Some((p0, w0)) = at_tenth {
            let (p, w, _) = memory();
            worst_parent = worst_parent.max(p.abs_diff(p0));
            worst_workers = worst_workers.max(w.abs_diff(w0));
        }
    }
    println!("tags: {tags:?}");
    if estimate {
        return;
    }
    println!(
        "largest change from {} evaluations on (after every batch): parent {:.2} MB, \
         workers {:.2} MB (promise: <= {:.0} MB each); non-finite fitness values: {nonfinite} \
         (promise: 0)",
        points[2],
        mb(worst_parent),
        mb(worst_workers),
        mb(FLAT_BYTES)
    );
    let kept = worst_parent <= FLAT_BYTES && worst_workers <= FLAT_BYTES && nonfinite == 0;
    println!(
        "soak (Rust): {}",
        if kept {
            "promise kept"
        } else {
            "PROMISE BROKEN"
        }
    );
    if !kept {
        std::process::exit(1);
    }
}
