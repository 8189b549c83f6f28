//! A batch of candidates evaluated in shared child processes
//! (`BipedProblem::outcomes`, behind `evaluate_batch`) gives every
//! candidate the outcome of its own sandboxed call, bit for bit, whatever
//! the number of threads (and so whatever the split into children).
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)
use nepso::biped::{BipedConfig, BipedProblem, Outcome, Stepper};
use rand::{Rng, SeedableRng};

fn candidates(p: &BipedProblem, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let b = p.bounds_ref();
    let (lo, hi) = (b.lower().to_vec(), b.upper().to_vec());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut xs: Vec<Vec<f64>> = (0..n)
        .map(|_| {
            (0..lo.len())
                .map(|i| rng.random_range(lo[i]..=hi[i]))
                .collect()
        })
        .collect();
    xs.push(lo);
    xs.push(hi);
    // A malformed one, which fails inside the child.
    xs.push(vec![0.5; 3]);
    xs
}

/// Outcomes as JSON text: equal text = equal bits (`float_roundtrip`).
fn text(os: &[Outcome]) -> Vec<String> {
    os.iter()
        .map(|o| serde_json::to_string(o).unwrap())
        .collect()
}

fn check(cfg: BipedConfig, n: usize, seed: u64) {
    assert!(cfg.isolate);
    let p = BipedProblem::new(cfg).unwrap();
    let xs = candidates(&p, n, seed);
    let alone: Vec<Outcome> = xs.iter().map(|x| p.outcome(x)).collect();
    let want = text(&alone);
    for threads in [1, 2, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let got = pool.install(|| p.outcomes(&xs));
        assert_eq!(text(&got), want, "{threads} threads");
    }
    // Not every outcome is a failure: the comparison covers real episodes.
    assert!(alone.iter().any(|o| !o.tag.starts_with("failed")));
}

#[test]
fn default_reading() {
    check(BipedConfig::default(), 10, 1);
}

#[test]
fn early_falls_kv_1() {
    let mut cfg = BipedConfig::default();
    cfg.control.kv = 1.0;
    check(cfg, 30, 2);
}

#[test]
fn quick_step_with_8_iterations() {
    let mut cfg = BipedConfig::default();
    cfg.control.kv = 1.0;
    cfg.sim.stepper = Stepper::Quick;
    cfg.sim.quick_iterations = 8;
    check(cfg, 20, 3);
}

#[test]
fn robust_objective() {
    let mut cfg = BipedConfig::default();
    cfg.control.kv = 1.0;
    cfg.robust.episodes = 3;
    cfg.robust.rel = 0.01;
    cfg.robust.seed = Some(4);
    check(cfg, 8, 4);
}
