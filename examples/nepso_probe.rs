//! Probe (not a result of record): run one method many times for `perf`.
//! `cargo run --release --example nepso_probe -- ALGORITHM RUNS`
//! It runs the literal profile, the configuration of the `optimisers`
//! benchmark it is profiled against.
use nepso::functions::by_name;
use nepso::optim::{build_solver, run_to_end, Algorithm, MethodConfig, SwarmOptions};
fn main() {
    let mut a = std::env::args().skip(1);
    let alg: Algorithm =
        serde_json::from_str(&format!("\"{}\"", a.next().unwrap_or("nepso".into()))).unwrap();
    let runs: u64 = a.next().map(|s| s.parse().unwrap()).unwrap_or(200);
    let m = MethodConfig::table5(alg);
    let solver = build_solver(&m, &SwarmOptions::default()).unwrap();
    let f = by_name("griewank-paper", 10).unwrap();
    let t = std::time::Instant::now();
    let mut sink = 0.0;
    for r in 0..runs {
        let mut rng = nepso::seed::run_rng(7, "bench", r);
        let s = run_to_end(solver.as_ref(), f.as_ref(), &mut rng, |_| {});
        sink += s.progress.best.unwrap().evaluation.value;
    }
    println!(
        "{alg:?}: {:.1} us/run ({sink})",
        t.elapsed().as_secs_f64() * 1e6 / runs as f64
    );
}
