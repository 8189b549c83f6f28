//! A loop for a profiler (perf, callgrind): many runs of one method on
//! Griewank-10D (eq. 25), Table 5's 30 particles x 50 generations, under
//! the literal options, as in `benches/optimisers.rs`; it prints the time
//! per run and the mean best.
//!
//! ```text
//! cargo build --release --example perf_loop
//! perf record -g target/release/examples/perf_loop nepso 2000
//! valgrind --tool=callgrind target/release/examples/perf_loop canonical 200
//! ```
//!
//! Methods: any algorithm name of a scenario (`canonical`, `variant1`,
//! `variant2`, `variant3`, `nepso`, `cmaes`, `random`), and `nepso-particle`
//! (e_best per particle) or `nepso-async` (asynchronous update). A third
//! argument names another 10-D function (default `griewank-paper`); a cheap
//! one such as `sphere` leaves mostly the solver's own time to compare.

use nepso::functions::by_name;
use nepso::optim::config::Algorithm;
use nepso::optim::options::{EBest, UpdateOrder};
use nepso::optim::{build_solver, MethodConfig, SwarmOptions};
use nepso::seed::run_rng;

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "nepso".into());
    let runs: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let (alg, options) = match which.as_str() {
        "nepso-particle" => (
            Algorithm::Nepso,
            SwarmOptions {
                e_best: EBest::PerParticle,
                ..SwarmOptions::default()
            },
        ),
        "nepso-async" => (
            Algorithm::Nepso,
            SwarmOptions {
                update: UpdateOrder::Asynchronous,
                ..SwarmOptions::default()
            },
        ),
        other => match Algorithm::from_name(other) {
            Some(a) => (a, SwarmOptions::default()),
            None => {
                eprintln!(
                    "unknown method {other}; use {}, nepso-particle or nepso-async",
                    Algorithm::NAMES
                );
                std::process::exit(2);
            }
        },
    };
    let function = args.next().unwrap_or_else(|| "griewank-paper".into());
    let problem = by_name(&function, 10).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let solver = build_solver(&MethodConfig::table5(alg), &options).expect("table 5 is valid");
    let mut sum = 0.0;
    let t = std::time::Instant::now();
    let (mut xs, mut evals) = (Vec::new(), Vec::new());
    for r in 0..runs {
        let mut rng = run_rng(7, "bench", r);
        let mut state = solver.init(problem.bounds(), problem.direction(), &mut rng);
        while !solver.is_done(&state) {
            solver.ask_into(&mut state, &mut rng, &mut xs);
            problem.evaluate_rows(&xs, &mut evals);
            solver.tell(&mut state, &evals, &mut rng);
        }
        sum += state.progress.best.map_or(0.0, |b| b.evaluation.value);
    }
    println!(
        "{which}: {runs} runs, {:.1} us per run, mean best {}",
        t.elapsed().as_secs_f64() * 1e6 / runs as f64,
        sum / runs as f64
    );
}
