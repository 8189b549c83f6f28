//! Search throughput: evaluations per second of a CPG parameter search run
//! through the experiment runner (checkpoints and all), with 1 and with 2
//! worker threads, and the speed-up of 2 over 1 (target >= 1.8).
//!
//! `cargo bench --bench search` (add `-- --quick` for a shorter search).
//! The machine must be otherwise idle for the ratio to mean anything.

use nepso::experiment::{self, Experiment, LoadedScenario, RunOptions, Selection};
use std::path::Path;
use std::time::Instant;

fn scenario(generations: usize, t_pre: f64) -> String {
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
}
