//! A loop for a profiler: many runs of one method on Griewank-10D (eq. 25),
//! 30 particles x 50 generations, as in `benches/optimisers.rs`.
//!
//! ```text
//! cargo build --release --example profile_optimiser
//! perf record -g target/release/examples/profile_optimiser nepso 2000
//! valgrind --tool=callgrind target/release/examples/profile_optimiser canonical 200
//! ```
//!
//! Methods: `canonical`, `nepso` (e_best per swarm), `nepso-particle`
//! (e_best per particle), `nepso-async` (asynchronous update). A third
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
        "canonical" => (Algorithm::Canonical, SwarmOptions::default()),
        "nepso" => (Algorithm::Nepso, SwarmOptions::default()),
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
        other => {
            eprintln!("unknown method {other}; use canonical, nepso, nepso-particle, nepso-async");
            std::process::exit(2);
        }
    };
    let function = args.next().unwrap_or_else(|| "griewank-paper".into());
    let problem = by_name(&function, 10).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let solver = build_solver(&MethodConfig::table5(alg), &options).expect("table 5 is valid");
    let mut sum = 0.0;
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
    println!("{which}: {runs} runs, mean best {}", sum / runs as f64);
}
