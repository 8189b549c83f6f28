//! The robustness replay and the robust objective.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)
use nepso::biped::robustness::{self, multipliers, perturb, PerturbSpec};
use nepso::biped::{Aggregate, BipedConfig, BipedProblem};
use nepso::optim::Problem;

fn walker() -> Vec<f64> {
    // The committed walker gait, read through the CLI's parser.
    let f = nepso::experiment::param_file::read_params(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/gaits/walker-es-seed3.toml"
    )))
    .unwrap();
    let p = BipedProblem::new(BipedConfig::default()).unwrap();
    nepso::experiment::param_file::to_vector(p.space(), &f.named).unwrap()
}

fn config(t_pre: f64) -> BipedConfig {
    let mut c = BipedConfig {
        tau1_range: nepso::cpg::Tau1Range::Narrow,
        ..Default::default()
    };
    c.sim.t_pre = t_pre;
    c
}

#[test]
fn replay_is_deterministic_and_equals_single_evaluations() {
    let p = BipedProblem::new(config(1.5)).unwrap(); // sandboxed, as the CLI
    let x = walker();
    let spec = PerturbSpec {
        n: 6,
        rel: 0.05,
        seed: 11,
    };
    let a = robustness::replay(&p, &x, &spec);
    let b = robustness::replay(&p, &x, &spec);
    assert_eq!(a, b);
    assert_eq!(a.params.len(), 6);
    for (k, (v, o)) in a.params.iter().zip(&a.outcomes).enumerate() {
        let m = multipliers(11, k, x.len(), 0.05);
        assert_eq!(v, &perturb(&x, p.bounds(), &m));
        assert_ne!(v, &x);
        let single = p.outcome_in_process(v, None);
        assert_eq!(o.value.to_bits(), single.value.to_bits(), "draw {k}");
        assert_eq!(o.tag, single.tag);
    }
    let s = a.summary();
    assert_eq!(s.n, 6);
    assert!(s.min <= s.median && s.median <= s.max);
    assert_eq!(
        s.eq28,
        a.outcomes.iter().filter(|o| o.tag == "eq28").count()
    );
}

#[test]
fn robust_objective_is_the_mean_or_quantile_of_common_perturbed_episodes() {
    let mut c = config(1.0);
    c.isolate = false;
    c.robust.episodes = 3;
    c.robust.rel = 0.05;
    c.robust.seed = Some(4);
    let robust = BipedProblem::new(c.clone()).unwrap();
    let mut nominal_cfg = c.clone();
    nominal_cfg.robust.episodes = 0;
    let nominal = BipedProblem::new(nominal_cfg).unwrap();
    let x = walker();
    // By hand: the three episodes at the common multipliers of seed 4.
    let vals: Vec<f64> = (0..3)
        .map(|k| {
            let v = perturb(&x, nominal.bounds(), &multipliers(4, k, x.len(), 0.05));
            nominal.outcome_in_process(&v, None).value
        })
        .collect();
    let mean = (vals[0] + vals[1] + vals[2]) / 3.0;
    let e = robust.evaluate(&x);
    assert_eq!(e.value.to_bits(), mean.to_bits(), "{vals:?}");
    assert_ne!(e.value, nominal.evaluate(&x).value);
    // The same draws for every candidate: a second candidate uses the same
    // multipliers (checked through its value).
    let y: Vec<f64> = x.iter().map(|v| v * 0.999).collect();
    let by_hand: f64 = (0..3)
        .map(|k| {
            let v = perturb(&y, nominal.bounds(), &multipliers(4, k, y.len(), 0.05));
            nominal.outcome_in_process(&v, None).value
        })
        .sum::<f64>()
        / 3.0;
    assert_eq!(robust.evaluate(&y).value.to_bits(), by_hand.to_bits());
    // Quantile 0: the worst episode.
    let mut q = c;
    q.robust.aggregate = Aggregate::Quantile;
    q.robust.quantile = 0.0;
    let worst = vals.iter().cloned().fold(f64::INFINITY, f64::min);
    assert_eq!(
        BipedProblem::new(q).unwrap().evaluate(&x).value.to_bits(),
        worst.to_bits()
    );
}

#[test]
fn the_number_of_copies_has_a_maximum_and_progress_sees_every_copy() {
    let spec = |n, rel| PerturbSpec { n, rel, seed: 1 };
    assert_eq!(spec(robustness::MAX_COPIES, 0.01).check(), Ok(()));
    let (field, msg) = spec(robustness::MAX_COPIES + 1, 0.01).check().unwrap_err();
    assert_eq!(field, "n");
    assert!(msg.contains("above the maximum 10000"), "{msg}");
    assert_eq!(spec(0, 0.01).check().unwrap_err().0, "n");
    let (field, msg) = spec(5, f64::NAN).check().unwrap_err();
    assert_eq!(field, "rel");
    assert!(msg.contains("not finite"), "{msg}");
    assert_eq!(spec(5, 1.5).check().unwrap_err().0, "rel");
    // The robust objective's episodes share the maximum.
    let mut c = BipedConfig::default();
    c.robust.episodes = robustness::MAX_COPIES + 1;
    let e = BipedProblem::new(c).err().unwrap().to_string();
    assert!(
        e.contains("robust.episodes") && e.contains("above the maximum"),
        "{e}"
    );

    let mut c = config(0.5);
    c.isolate = false;
    let p = BipedProblem::new(c).unwrap();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let s = spec(5, 0.05);
    let with = robustness::replay_with(&p, &walker(), &s, &|| {
        done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    });
    assert_eq!(done.into_inner(), 5);
    assert_eq!(with, robustness::replay(&p, &walker(), &s));
}
