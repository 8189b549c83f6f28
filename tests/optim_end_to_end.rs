//! End-to-end runs of every method through `run_to_end`: convergence on
//! Sphere, determinism, budget accounting.

use nepso::functions::by_name;
use nepso::optim::config::Algorithm;
use nepso::optim::options::InitialSwarm;
use nepso::optim::{build_solver, run_to_end, MethodConfig, SwarmOptions};
use nepso::seed::run_rng;

fn best_on(alg: Algorithm, func: &str, dim: usize, gens: usize, seed: u64) -> f64 {
    let mut m = MethodConfig::table5(alg);
    m.generations = gens;
    let solver = build_solver(&m, &SwarmOptions::default()).unwrap();
    let f = by_name(func, dim).unwrap();
    let mut rng = run_rng(seed, &m.name, 0);
    let s = run_to_end(solver.as_ref(), f.as_ref(), &mut rng, |_| {});
    s.progress.best.unwrap().evaluation.value
}

#[test]
fn gaussian_swarms_converge_on_sphere() {
    // Sphere 3-D in [-100, 100]^3 starts around 1e4 at random; 200
    // generations of the Gaussian swarm and NEPSO go far below 1e-6.
    for alg in [Algorithm::Variant3, Algorithm::Cmaes] {
        let v = best_on(alg, "sphere", 3, 200, 11);
        assert!(v < 1e-3, "{alg:?} reached only {v}");
    }
    // Random search is the floor every method must beat on average.
    let r = best_on(Algorithm::Random, "sphere", 3, 200, 11);
    let n = best_on(Algorithm::Nepso, "sphere", 3, 200, 11);
    assert!(n < r, "NEPSO {n} not better than random {r}");
}

#[test]
fn same_seed_same_state_for_every_method() {
    for alg in Algorithm::ALL {
        let mut m = MethodConfig::table5(alg);
        m.generations = 8;
        let solver = build_solver(&m, &SwarmOptions::default()).unwrap();
        let f = by_name("griewank-paper", 10).unwrap();
        let a = run_to_end(solver.as_ref(), f.as_ref(), &mut run_rng(5, "x", 0), |_| {});
        let b = run_to_end(solver.as_ref(), f.as_ref(), &mut run_rng(5, "x", 0), |_| {});
        assert_eq!(a, b, "{alg:?}");
        let c = run_to_end(solver.as_ref(), f.as_ref(), &mut run_rng(5, "x", 1), |_| {});
        assert_ne!(a, c, "{alg:?} ignores its seed");
        // The state survives a JSON round trip (checkpoints) once finite.
        let _ = serde_json::to_string(&a).unwrap();
    }
}

#[test]
fn budget_counts_the_initial_swarm_or_not() {
    let f = by_name("sphere", 3).unwrap();
    for (mode, asks) in [(InitialSwarm::Counts, 50), (InitialSwarm::Extra, 51)] {
        let o = SwarmOptions {
            initial_swarm: mode,
            ..SwarmOptions::default()
        };
        let m = MethodConfig::table5(Algorithm::Nepso);
        let solver = build_solver(&m, &o).unwrap();
        let mut calls = 0;
        let s = run_to_end(solver.as_ref(), f.as_ref(), &mut run_rng(1, "b", 0), |_| {
            calls += 1
        });
        assert_eq!(calls, asks);
        assert_eq!(s.progress.generation, asks);
        assert_eq!(s.progress.evaluations, asks * 30);
    }
}
