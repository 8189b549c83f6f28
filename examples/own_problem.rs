//! NEPSO on a problem of your own: implement `Problem`, pick a method, run.
//!
//! `cargo run --release --example own_problem`

use nepso::optim::{
    build_solver, run_to_end, Algorithm, Bounds, Direction, MethodConfig, Problem, Profile,
};
use nepso::seed::run_rng;

/// A shifted sphere in 5 dimensions: the optimum is at x_i = 1.
struct ShiftedSphere {
    bounds: Bounds,
}

impl Problem for ShiftedSphere {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn direction(&self) -> Direction {
        Direction::Minimize
    }
    fn cost(&self, x: &[f64]) -> f64 {
        x.iter().map(|v| (v - 1.0) * (v - 1.0)).sum()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let problem = ShiftedSphere {
        bounds: Bounds::uniform(5, -10.0, 10.0)?,
    };
    // Table 5's NEPSO settings (swarm 30, 50 generations, K = 10, M = 300)
    // under the default profile, paper-fit (the reading that reproduces
    // the paper's tables best); `Profile::Literal` is the paper as printed.
    let profile = Profile::default();
    let method = MethodConfig::paper(Algorithm::Nepso, profile);
    let solver = build_solver(&method, &profile.options())?;
    let mut rng = run_rng(1, &method.name, 0);
    let state = run_to_end(solver.as_ref(), &problem, &mut rng, |s| {
        if let Some(best) = &s.progress.best {
            if s.progress.generation % 10 == 0 {
                println!(
                    "generation {:>3}: best {:.6e}",
                    s.progress.generation, best.evaluation.value
                );
            }
        }
    });
    let best = state.progress.best.expect("at least one generation ran");
    println!(
        "best {:.6e} at {:?} after {} evaluations",
        best.evaluation.value, best.position, state.progress.evaluations
    );
    Ok(())
}
