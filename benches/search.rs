//! Search throughput: evaluations per second of a CPG parameter search run
//! through the experiment runner (checkpoints and all), with 1 and with 2
//! worker threads, and the speed-up of 2 over 1 (target >= 1.8).
//!
//! Then the share of the crash sandbox in a search: the same search with
//! `[biped] isolate = true` and `false`, interleaved on one thread, under
//! the reading where the robot falls early (`[biped.control] kv = 1.0`,
//! most episodes 0.1-0.5 s; target: sandbox overhead / search time <= 0.05)
//! and under the default reading.
//!
//! `cargo bench --bench search` (add `-- --quick` for a shorter search).
//! The machine must be otherwise idle for the speed-up to mean anything;
//! the sandbox share is a ratio of interleaved runs.

use nepso::experiment::{self, Experiment, LoadedScenario, RunOptions, Selection};
use std::path::Path;
use std::time::Instant;

fn scenario(generations: usize, t_pre: f64) -> String {
    scenario_with(generations, t_pre, "")
}

/// The bench's search with extra `[biped]` lines (`isolate`, the reading).
fn scenario_with(generations: usize, t_pre: f64, biped: &str) -> String {
    format!(
        r#"
[experiment]
name = "bench-search"
seed = 1
runs = 4
timing = false

[problem]
kind = "biped"

[biped]
{biped}

[biped.sim]
t_pre = {t_pre}

[interpretation]

[[methods]]
name = "NEPSO"
algorithm = "nepso"
swarm = 20
generations = {generations}
k = 10
m = 100

[[methods]]
name = "PSO Variant 3"
algorithm = "variant3"
swarm = 20
generations = {generations}
"#
    )
}

/// Run the search with `threads` workers; (seconds, evaluations, curves.csv).
fn measure(text: &str, threads: usize) -> (f64, usize, String) {
    let loaded = LoadedScenario::from_text(Path::new("bench.toml"), text.to_string()).unwrap();
    let exp = Experiment::build(loaded).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        out: tmp.path().join("out"),
        threads: Some(threads),
        resume: false,
        force: false,
        selection: Selection::All,
        quiet: true,
        timing: false,
        generation_delay: None,
        trace: false,
        checkpoint_interval: Default::default(),
    };
    let t0 = Instant::now();
    experiment::run(&exp, &opts).unwrap();
    let secs = t0.elapsed().as_secs_f64();
    let curves = std::fs::read_to_string(opts.out.join("curves.csv")).unwrap();
    // Evaluations: the last row of each job, summed.
    let mut evals = 0;
    let mut last: Option<(String, usize)> = None;
    for line in curves.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let key = format!("{},{}", f[0], f[1]);
        let e: usize = f[3].parse().unwrap();
        if let Some((k, prev)) = &last {
            if *k != key {
                evals += prev;
            }
        }
        last = Some((key, e));
    }
    evals += last.map(|(_, e)| e).unwrap_or(0);
    (secs, evals, curves)
}

/// CPU time (s) of this process and of its waited-for children (the
/// sandbox's evaluation processes) so far.
fn cpu_with_children() -> f64 {
    let secs = |who| {
        // SAFETY: an all-zero rusage is a valid value for getrusage to fill.
        let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
        // SAFETY: `ru` is a valid rusage to write.
        unsafe { libc::getrusage(who, &mut ru) };
        let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
        t(ru.ru_utime) + t(ru.ru_stime)
    };
    secs(libc::RUSAGE_SELF) + secs(libc::RUSAGE_CHILDREN)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// The sandbox's share of a search under one reading: the search with and
/// without isolation on one thread, `reps` times each in alternating order;
/// prints the medians and returns (wall share, CPU share).
fn sandbox_share(label: &str, reading: &str, gens: usize, t_pre: f64, reps: usize) -> (f64, f64) {
    let iso = scenario_with(gens, t_pre, &format!("isolate = true\n{reading}"));
    let here = scenario_with(gens, t_pre, &format!("isolate = false\n{reading}"));
    let (mut w_iso, mut w_here, mut c_iso, mut c_here) = (vec![], vec![], vec![], vec![]);
    let mut evals = 0;
    let mut reference: Option<String> = None;
    for rep in 0..reps {
        for &isolated in if rep % 2 == 0 {
            &[true, false]
        } else {
            &[false, true]
        } {
            let c0 = cpu_with_children();
            let (t, e, curves) = measure(if isolated { &iso } else { &here }, 1);
            let c = cpu_with_children() - c0;
            evals = e;
            if isolated {
                w_iso.push(t);
                c_iso.push(c);
            } else {
                w_here.push(t);
                c_here.push(c);
            }
            match &reference {
                None => reference = Some(curves),
                Some(r) => assert_eq!(*r, curves, "isolation must not change curves.csv"),
            }
        }
    }
    let (wi, wh, ci, ch) = (
        median(&mut w_iso),
        median(&mut w_here),
        median(&mut c_iso),
        median(&mut c_here),
    );
    println!(
        "  {label}: {evals} evaluations; wall {wi:.3} s isolated, {wh:.3} s in-process; \
         CPU (with children) {ci:.3} s, {ch:.3} s; per evaluation {:.1} us wall, {:.1} us CPU",
        (wi - wh) / evals as f64 * 1e6,
        (ci - ch) / evals as f64 * 1e6
    );
    ((wi - wh) / wi, (ci - ch) / ci)
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let (gens, t_pre) = if quick { (4, 3.0) } else { (8, 10.0) };
    let text = scenario(gens, t_pre);
    // Warm-up (page cache, lazy statics).
    let _ = measure(&scenario(1, 0.5), 2);
    let (t1, e1, c1) = measure(&text, 1);
    let (t2, e2, c2) = measure(&text, 2);
    assert_eq!(c1, c2, "1 and 2 threads must give the same curves.csv");
    assert_eq!(e1, e2);
    println!("search: biped CPG search, 2 methods x 4 runs x {gens} generations x 20 particles, T_pre {t_pre} s");
    println!(
        "  1 thread : {t1:8.3} s  {e1} evaluations  {:8.1} evaluations/s",
        e1 as f64 / t1
    );
    println!(
        "  2 threads: {t2:8.3} s  {e2} evaluations  {:8.1} evaluations/s",
        e2 as f64 / t2
    );
    println!(
        "  speed-up 2 threads / 1 thread: {:.2} (target >= 1.8)",
        t1 / t2
    );
    println!("  curves.csv identical for 1 and 2 threads: yes");

    let reps = if quick { 3 } else { 5 };
    println!(
        "sandbox share: the same search (1 thread) with isolate = true / false, \
         {reps} interleaved repetitions, medians"
    );
    let (w_kv, c_kv) = sandbox_share("kv = 1.0", "[biped.control]\nkv = 1.0", gens, t_pre, reps);
    let (w_def, c_def) = sandbox_share("default ", "", gens, t_pre, reps);
    println!(
        "  sandbox overhead / search time, kv = 1.0: {w_kv:.4} wall, {c_kv:.4} CPU (target <= 0.05)"
    );
    println!("  sandbox overhead / search time, default : {w_def:.4} wall, {c_def:.4} CPU");
}
