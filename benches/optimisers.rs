//! Time per run of each method on Griewank-10D (eq. 25, the paper's Table 8
//! problem), 30 particles x 50 generations, measured side by side in one
//! process: the methods are interleaved, each round times a batch of runs
//! per method, and the medians over rounds are printed. A run is timed
//! whole (no clock inside); its evaluations are timed apart by replaying
//! the positions it asked for, so "without f()" is the whole run less the
//! replay. The speed study's ratios (docs/performance.md) follow, each from this one run: the
//! canonical PSO's swarm time / its evaluation time, NEPSO / canonical PSO
//! (the paper's is 19864.479 / 5599.437 = 3.55), e_best per particle / per
//! swarm, and asynchronous / synchronous NEPSO (one ask per particle).
//!
//! Then the sweep's throughput: readings per second of a small sweep on
//! Tables 6-9.
//!
//! `cargo bench --bench optimisers [-- rounds batch]`

use nepso::functions::by_name;
use nepso::optim::config::Algorithm;
use nepso::optim::options::{EBest, UpdateOrder};
use nepso::optim::{build_solver, MethodConfig, Problem, Solver, SwarmOptions};
use nepso::seed::run_rng;
use std::hint::black_box;

#[path = "support/cpu.rs"]
mod cpu;

/// One run: (total CPU seconds, of which in `evaluate_batch`, best value).
/// With `split` the evaluations are timed apart; that costs two
/// `clock_gettime` syscalls per ask, which is visible for a solver that asks
/// once per particle (asynchronous), so whole-run ratios use `split = false`
/// (the second value is then 0).
fn timed_run(
    solver: &dyn Solver,
    problem: &dyn Problem,
    seed: u64,
    split: bool,
) -> (f64, f64, f64) {
    let start = cpu::thread_cpu_seconds();
    let mut eval = 0.0;
    let mut rng = run_rng(7, "bench", seed);
    let mut state = solver.init(problem.bounds(), problem.direction(), &mut rng);
    let (mut xs, mut evals) = (Vec::new(), Vec::new());
    while !solver.is_done(&state) {
        solver.ask_into(&mut state, &mut rng, &mut xs);
        if split {
            let t = cpu::thread_cpu_seconds();
            problem.evaluate_rows(&xs, &mut evals);
            eval += cpu::thread_cpu_seconds() - t;
        } else {
            problem.evaluate_rows(&xs, &mut evals);
        }
        solver.tell(&mut state, &evals, &mut rng);
    }
    let best = state.progress.best.map_or(0.0, |b| b.evaluation.value);
    (cpu::thread_cpu_seconds() - start, eval, best)
}

/// Every ask of one run (seeded as in [`timed_run`]), for the replay.
fn record_asks(solver: &dyn Solver, problem: &dyn Problem, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = run_rng(7, "bench", seed);
    let mut state = solver.init(problem.bounds(), problem.direction(), &mut rng);
    let (mut asks, mut evals) = (Vec::new(), Vec::new());
    while !solver.is_done(&state) {
        let mut xs = Vec::new();
        solver.ask_into(&mut state, &mut rng, &mut xs);
        problem.evaluate_rows(&xs, &mut evals);
        asks.push(xs);
        solver.tell(&mut state, &evals, &mut rng);
    }
    asks
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The methods the benchmark times: Table 5's seven, then NEPSO with e_best
/// per particle and NEPSO with the asynchronous update.
fn bench_methods() -> Vec<(String, Box<dyn Solver>)> {
    let default = SwarmOptions::default();
    let per_particle = SwarmOptions {
        e_best: EBest::PerParticle,
        ..SwarmOptions::default()
    };
    let mut methods: Vec<(String, Box<dyn Solver>)> = Vec::new();
    for alg in Algorithm::ALL {
        let m = MethodConfig::table5(alg);
        methods.push((
            m.name.clone(),
            build_solver(&m, &default).expect("table 5 is valid"),
        ));
    }
    let nepso = MethodConfig::table5(Algorithm::Nepso);
    methods.push((
        "NEPSO (e_best per particle)".into(),
        build_solver(&nepso, &per_particle).expect("valid"),
    ));
    let asynchronous = SwarmOptions {
        update: UpdateOrder::Asynchronous,
        ..SwarmOptions::default()
    };
    methods.push((
        "NEPSO (asynchronous)".into(),
        build_solver(&nepso, &asynchronous).expect("valid"),
    ));

    methods
}

fn main() {
    let mut args = std::env::args().skip(1).filter(|a| !a.starts_with('-'));
    let rounds: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(15);
    let batch: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(20);
    let problem = by_name("griewank-paper", 10).expect("griewank-paper exists");

    let methods = bench_methods();

    // The positions every run asks for, recorded once outside the timing:
    // replaying their evaluations times f() alone, with no clock inside a
    // run (`split` costs two syscalls per ask, which is charged to the
    // solver and is large for the asynchronous update).
    let recorded: Vec<Vec<Vec<Vec<f64>>>> = methods
        .iter()
        .map(|(_, solver)| {
            (0..batch)
                .map(|r| record_asks(solver.as_ref(), problem.as_ref(), r))
                .collect()
        })
        .collect();

    let mut total: Vec<Vec<f64>> = vec![Vec::new(); methods.len()];
    let mut own: Vec<Vec<f64>> = vec![Vec::new(); methods.len()];
    // Whole-run times without the per-ask clock, and the replayed f() time.
    let mut whole: Vec<Vec<f64>> = vec![Vec::new(); methods.len()];
    let mut replay: Vec<Vec<f64>> = vec![Vec::new(); methods.len()];
    let mut sink = 0.0;
    for round in 0..=rounds {
        for (j, (_, solver)) in methods.iter().enumerate() {
            let (mut t, mut e, mut w) = (0.0, 0.0, 0.0);
            for r in 0..batch {
                let (tt, te, best) = timed_run(solver.as_ref(), problem.as_ref(), r, true);
                t += tt;
                e += te;
                sink += best;
                let (tw, _, best) = timed_run(solver.as_ref(), problem.as_ref(), r, false);
                w += tw;
                sink += best;
            }
            let start = cpu::thread_cpu_seconds();
            let mut evals = Vec::new();
            for asks in &recorded[j] {
                for xs in asks {
                    problem.evaluate_rows(xs, &mut evals);
                    sink += evals[0].value;
                }
            }
            let f = cpu::thread_cpu_seconds() - start;
            // Round 0 warms caches and the allocator; it is not recorded.
            if round > 0 {
                total[j].push(t * 1e6 / batch as f64);
                own[j].push((t - e) * 1e6 / batch as f64);
                whole[j].push(w * 1e6 / batch as f64);
                replay[j].push(f * 1e6 / batch as f64);
            }
        }
    }
    black_box(sink);

    report(
        &methods,
        &mut whole,
        &mut replay,
        &mut total,
        &mut own,
        rounds,
        batch,
    );
    copy_gains(problem.as_ref(), rounds, batch);
    #[cfg(feature = "cli")]
    sweep_throughput();
}

/// The table of medians and the speed study's ratios (docs/performance.md).
fn report(
    methods: &[(String, Box<dyn Solver>)],
    whole: &mut [Vec<f64>],
    replay: &mut [Vec<f64>],
    total: &mut [Vec<f64>],
    own: &mut [Vec<f64>],
    rounds: usize,
    batch: u64,
) {
    println!(
        "Griewank-10D (eq. 25), 30 particles x 50 generations; thread CPU time, median of {rounds} rounds x {batch} runs"
    );
    println!(
        "  {:<32} {:>10} {:>10} {:>10}   {:>10} {:>10}",
        "method", "us/run", "f() us", "w/o f()", "clocked", "w/o f()"
    );
    // Medians of (whole run, replayed f(), whole - f(), clocked run, clocked
    // run - clocked f()).
    let mut med = Vec::new();
    for (j, (name, _)) in methods.iter().enumerate() {
        let m = median(&mut whole[j]);
        let f = median(&mut replay[j]);
        let ct = median(&mut total[j]);
        let co = median(&mut own[j]);
        med.push((m, f, m - f));
        println!(
            "  {name:<32} {m:>10.1} {f:>10.1} {:>10.1}   {ct:>10.1} {co:>10.1}",
            m - f
        );
    }
    println!(
        "  (us/run: whole run, no clock inside; f(): the run's evaluations replayed; \
         clocked: a clock around every evaluate_batch, as before the speed study)"
    );
    let (canon, nep, particle, asynchronous) = (med[0], med[4], med[7], med[8]);
    println!("ratios (one run of this benchmark; targets of docs/performance.md):");
    println!(
        "  canonical PSO, swarm / f():                   {:.2}  (target <= 0.2)",
        canon.2 / canon.1
    );
    println!(
        "  NEPSO / canonical PSO per run:                {:.2}  (target <= 1.5; paper 3.55)",
        nep.0 / canon.0
    );
    println!(
        "  NEPSO / canonical PSO without evaluations:    {:.2}  (target <= 2.0)",
        nep.2 / canon.2
    );
    println!(
        "  NEPSO e_best per particle / per swarm:        {:.2}  (target <= 4)",
        particle.0 / nep.0
    );
    println!(
        "  NEPSO asynchronous / synchronous per run:     {:.2}  (target <= 1.2)",
        asynchronous.0 / nep.0
    );
}

/// What each hand-written vector copy (`nepso::simd`) gains: the run of the
/// method it serves with the copy on and off, interleaved round by round
/// (a copy switched off falls back to the next one, as if it were deleted),
/// the gain as a share of the run with it off. The AVX2 copies that an
/// AVX-512 CPU does not use are measured as on an AVX2 CPU: with their
/// AVX-512 sibling switched off. A copy the CPU cannot run is reported as
/// such.
fn copy_gains(problem: &dyn Problem, rounds: usize, batch: u64) {
    use nepso::simd::{enabled, set_enabled, VectorCopy};
    let nepso = MethodConfig::table5(Algorithm::Nepso);
    let canonical = MethodConfig::table5(Algorithm::Canonical);
    let default = SwarmOptions::default();
    type Case<'a> = (
        VectorCopy,
        Option<VectorCopy>,
        &'a str,
        &'a MethodConfig,
        &'a SwarmOptions,
    );
    let (c, n) = ("canonical PSO", "NEPSO");
    let cases: [Case; 4] = [
        (VectorCopy::ChachaAvx512, None, c, &canonical, &default),
        (
            VectorCopy::ChachaAvx2,
            Some(VectorCopy::ChachaAvx512),
            c,
            &canonical,
            &default,
        ),
        (VectorCopy::KernelAvx512, None, n, &nepso, &default),
        (
            VectorCopy::KernelAvx2,
            Some(VectorCopy::KernelAvx512),
            n,
            &nepso,
            &default,
        ),
    ];
    println!("vector copies: gain of a run with the copy on, against off (median of {rounds} interleaved rounds x {batch} runs)");
    let mut sink = 0.0;
    for (copy, sibling_off, label, method, options) in cases {
        if let Some(s) = sibling_off {
            set_enabled(s, false);
        }
        let solver = build_solver(method, options).expect("table 5 is valid");
        // Whether the copy runs here at all: off and on must differ in the
        // path taken, which the CPU decides (a copy needs its features).
        let (mut on, mut off) = (Vec::new(), Vec::new());
        for round in 0..=rounds {
            for state in [true, false] {
                set_enabled(copy, state);
                let mut t = 0.0;
                for r in 0..batch {
                    let (tt, _, best) = timed_run(solver.as_ref(), problem, r, false);
                    t += tt;
                    sink += best;
                }
                if round > 0 {
                    let us = t * 1e6 / batch as f64;
                    if state {
                        on.push(us);
                    } else {
                        off.push(us);
                    }
                }
            }
        }
        set_enabled(copy, true);
        if let Some(s) = sibling_off {
            set_enabled(s, true);
        }
        debug_assert!(enabled(copy));
        let (a, b) = (median(&mut on), median(&mut off));
        println!(
            "  {:<16} {:<20} on {a:>8.1} us  off {b:>8.1} us  gain {:>5.1} %{}",
            copy.name(),
            label,
            100.0 * (b - a) / b,
            if runs_here(copy) {
                ""
            } else {
                "  (this CPU cannot run it)"
            }
        );
    }
    black_box(sink);
}

/// Whether this CPU has the features of `copy` (else on and off take the
/// same path, and the gain is noise).
fn runs_here(copy: nepso::simd::VectorCopy) -> bool {
    use nepso::simd::VectorCopy::*;
    #[cfg(target_arch = "x86_64")]
    {
        let avx2 = std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
        let avx512 = std::is_x86_feature_detected!("avx512f");
        let dq = avx512
            && std::is_x86_feature_detected!("avx512vl")
            && std::is_x86_feature_detected!("avx512dq");
        match copy {
            ChachaAvx512 => dq,
            ChachaAvx2 => avx2,
            KernelAvx512 => avx512 && avx2,
            KernelAvx2 => avx2,
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = copy;
        false
    }
}

#[cfg(feature = "cli")]
/// Readings per second of `nepso sweep` on a small sweep of the four table
/// scenarios (wall time, all cores; distinct jobs are what costs).
fn sweep_throughput() {
    use nepso::study::sweep::{run_sweep, Sweep, SweepOptions};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = format!(
        "[sweep]\nseed = 1\nruns = 20\nalgorithms = [\"canonical\", \"variant1\", \"variant2\", \"variant3\", \"nepso\"]\n[sweep.bases]\nrosenbrock = \"{0}/scenarios/table6-rosenbrock.toml\"\nsphere = \"{0}/scenarios/table7-sphere.toml\"\ngriewank = \"{0}/scenarios/table8-griewank.toml\"\nrastrigin = \"{0}/scenarios/table9-rastrigin.toml\"\n[sweep.axes]\n\"interpretation.update\" = [\"synchronous\", \"asynchronous\"]\n\"interpretation.velocity_clamp\" = [0.2, 0.5, 1.0, \"none\"]\n\"interpretation.when_full\" = [\"keep_eq18\", \"switch_eq17\"]\n\"methods.variant1.alpha\" = [1.66, 0.66]\n",
        root.display()
    );
    let sweep = Sweep::from_text(&root.join("bench-sweep.toml"), &text).expect("a valid sweep");
    let res = run_sweep(&sweep, &SweepOptions::default()).expect("the sweep runs");
    println!(
        "sweep: {} readings x 4 functions x 5 methods x 20 runs ({} distinct jobs, {} runs) in {:.2} s wall: {:.1} readings/s, {:.0} runs/s",
        res.readings.len(),
        res.distinct_jobs,
        res.runs_executed,
        res.seconds,
        res.readings.len() as f64 / res.seconds,
        res.runs_executed as f64 / res.seconds
    );
}
