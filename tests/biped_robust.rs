//! Random parameter vectors from the box and its corners evaluate without
//! a crash, each to a finite fitness or the documented failure fitness.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)
use nepso::biped::{BipedConfig, BipedProblem};
use nepso::cpg::Tau1Range;
use nepso::optim::Problem;
use rand::{Rng, SeedableRng};

fn check(tau1: Tau1Range, n_random: usize, n_corners: usize, seed: u64) {
    let cfg = BipedConfig {
        isolate: false,
        tau1_range: tau1,
        ..Default::default()
    };
    let failure = cfg.fitness.failure_fitness;
    let p = BipedProblem::new(cfg).unwrap();
    let (lo, hi) = (p.bounds().lower().to_vec(), p.bounds().upper().to_vec());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut xs: Vec<Vec<f64>> = (0..n_random)
        .map(|_| {
            (0..lo.len())
                .map(|i| rng.random_range(lo[i]..=hi[i]))
                .collect()
        })
        .collect();
    xs.push(lo.clone());
    xs.push(hi.clone());
    for _ in 0..n_corners {
        xs.push(
            (0..lo.len())
                .map(|i| if rng.random::<bool>() { lo[i] } else { hi[i] })
                .collect(),
        );
    }
    let evs = p.evaluate_batch(&xs);
    assert_eq!(evs.len(), xs.len());
    for (x, e) in xs.iter().zip(&evs) {
        let tag = e.tag.as_deref().unwrap_or("");
        assert!(e.value.is_finite(), "{x:?}: {e:?}");
        if tag.starts_with("failed") {
            assert_eq!(e.value, failure, "{e:?}");
        } else {
            assert!(tag == "eq27" || tag == "eq28", "{e:?}");
            assert!(e.value > failure, "{e:?}");
        }
    }
    // Same batch again: identical values (deterministic, any thread count).
    let again = p.evaluate_batch(&xs[..20]);
    for (a, b) in again.iter().zip(&evs) {
        assert_eq!(a.value.to_bits(), b.value.to_bits());
    }
}

#[test]
fn random_vectors_and_corners_paper_range() {
    check(Tau1Range::Paper, 150, 40, 11);
}

#[test]
fn random_vectors_and_corners_narrow_range() {
    check(Tau1Range::Narrow, 150, 40, 12);
}

#[test]
fn isolated_evaluation_matches_in_process() {
    // The default configuration forks a child per evaluation; the result
    // must be the same bits as in-process.
    let iso = BipedProblem::new(BipedConfig::default()).unwrap();
    let inp = BipedProblem::new(BipedConfig {
        isolate: false,
        ..Default::default()
    })
    .unwrap();
    let (lo, hi) = (iso.bounds().lower().to_vec(), iso.bounds().upper().to_vec());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let xs: Vec<Vec<f64>> = (0..12)
        .map(|_| {
            (0..lo.len())
                .map(|i| rng.random_range(lo[i]..=hi[i]))
                .collect()
        })
        .collect();
    let a = iso.evaluate_batch(&xs);
    let b = inp.evaluate_batch(&xs);
    for (a, b) in a.iter().zip(&b) {
        assert_eq!(a.value.to_bits(), b.value.to_bits(), "{a:?} vs {b:?}");
        assert_eq!(a.tag, b.tag);
    }
}
