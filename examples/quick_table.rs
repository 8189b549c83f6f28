//! Quick sanity run (NOT a committed result): the paper's four functions
//! with Table 5 settings, mean best over a few seeds per method.
//!
//! `cargo run --release --example quick_table -- [runs] [key=value ...]`
//! where `key=value` are `[interpretation]` fields in TOML syntax, e.g.
//! `sampling='"around_entries"'` or `profile='"literal"'`. The profile is
//! the default one, paper-fit, unless one is named.

use nepso::functions::{by_name, default_dim};
use nepso::optim::config::Algorithm;
use nepso::optim::{build_solver, run_to_end, InterpretationSpec, MethodConfig, Profile};
use nepso::seed::run_rng;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let runs: u64 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(10);
    let toml_text: String = args.map(|a| format!("{a}\n")).collect();
    let spec: InterpretationSpec = toml::from_str(&toml_text)?;
    let (profile, options) = spec.resolve(Profile::default());
    println!("runs = {runs}, profile = {profile}, options = {options:?}");
    let algs = Algorithm::ALL;
    for func in ["rosenbrock-paper", "sphere", "griewank-paper", "rastrigin"] {
        let f = by_name(func, default_dim(func)?)?;
        println!("\n{func}");
        for alg in algs {
            let m = MethodConfig::paper(alg, profile);
            let solver = build_solver(&m, &options)?;
            let mut sum = 0.0;
            // Bests that are exactly 0.0: on these functions that means a
            // particle sat exactly on the optimum (see the velocity_clamp
            // notes in docs/interpretations/optim.md).
            let mut exact = 0;
            let t = std::time::Instant::now();
            for r in 0..runs {
                let mut rng = run_rng(2024, &m.name, r);
                let s = run_to_end(solver.as_ref(), f.as_ref(), &mut rng, |_| {});
                let v = s.progress.best.expect("evaluated").evaluation.value;
                sum += v;
                exact += usize::from(v == 0.0);
            }
            let us = t.elapsed().as_secs_f64() * 1e6 / runs as f64;
            println!(
                "  {:<30} mean best {:>14.8}  exact 0: {:>3}  {:>9.1} us/run",
                m.name,
                sum / runs as f64,
                exact,
                us
            );
        }
    }
    Ok(())
}
