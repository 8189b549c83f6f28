//! NEPSO's parts: the repository (FIFO order, capacity, no NaN), the kernel
//! smoother of eq. (22) against a direct double loop and in its underflow
//! case, the fast exponential, and e_best by direction (eq. 21).

use nepso::optim::nepso::{exp_nonpositive, KernelBuffers, Repository};
use nepso::optim::options::{Bandwidth, Sampling};
use nepso::optim::problem::{Bounds, Direction, Evaluation, Problem};
use nepso::optim::rules::FixedDraws;
use nepso::optim::{build_solver, run_to_end, Algorithm, InnerState, MethodConfig, SwarmOptions};
use nepso::seed::SearchRng;
use rand::{Rng, SeedableRng};

#[test]
fn repository_is_fifo_with_capacity_m() {
    let mut r = Repository::new(2, 3);
    for i in 1..=5 {
        let v = i as f64;
        assert!(r.push(&[v / 10.0, -v / 10.0], v));
        assert_eq!(r.len(), i.min(3));
    }
    assert!(r.is_full());
    let e = r.entries();
    // The two oldest (1, 2) were overwritten; order is oldest first.
    let values: Vec<f64> = e.iter().map(|x| x.1).collect();
    assert_eq!(values, vec![3.0, 4.0, 5.0]);
    assert_eq!(e[0].0, vec![0.3, -0.3]);
    assert_eq!(e[2].0, vec![0.5, -0.5]);
    // A sixth entry replaces 3.
    r.push(&[0.6, -0.6], 6.0);
    let values: Vec<f64> = r.entries().iter().map(|x| x.1).collect();
    assert_eq!(values, vec![4.0, 5.0, 6.0]);
    // Non-finite values never enter.
    assert!(!r.push(&[0.1, 0.1], f64::NAN));
    assert!(!r.push(&[0.1, 0.1], f64::NEG_INFINITY));
    assert_eq!(r.len(), 3);
}

/// Eq. (22) as printed, with H(u) = exp(-u^2 / 2) / sqrt(2 pi) per
/// dimension (product kernel), h_d from q_d = 1 / (2 h_d^2).
fn direct(entries: &[(Vec<f64>, f64)], x: &[f64], q: &[f64]) -> f64 {
    let mut num = 0.0;
    let mut den = 0.0;
    for (xt, r) in entries {
        let mut w = 1.0;
        for d in 0..x.len() {
            let h = (0.5 / q[d]).sqrt();
            let u = (x[d] - xt[d]) / h;
            w *= (-u * u / 2.0).exp() / (2.0 * std::f64::consts::PI).sqrt();
        }
        num += w * r;
        den += w;
    }
    num / den
}

#[test]
fn kernel_smoother_matches_direct_double_loop() {
    let mut rng = SearchRng::seed_from_u64(9);
    for (dim, cap, n, rule, h) in [
        (1, 5, 5, Bandwidth::Fixed, 0.3),
        (3, 50, 37, Bandwidth::Fixed, 0.2),
        (10, 300, 300, Bandwidth::Fixed, 0.5),
        (10, 300, 450, Bandwidth::Scott, 0.1),
        (4, 40, 33, Bandwidth::Silverman, 0.1),
    ] {
        let mut repo = Repository::new(dim, cap);
        for _ in 0..n {
            let x: Vec<f64> = (0..dim).map(|_| rng.random()).collect();
            repo.push(&x, rng.random::<f64>() * 10.0 - 3.0);
        }
        let mut q = Vec::new();
        repo.kernel_coefficients(rule, h, &mut q);
        let entries = repo.entries();
        for _ in 0..20 {
            let x: Vec<f64> = (0..dim).map(|_| rng.random()).collect();
            let want = direct(&entries, &x, &q);
            let got = repo.estimate(&x, &q).unwrap();
            assert!(
                want.is_finite(),
                "choose cases where the direct loop is defined"
            );
            assert!(
                (got - want).abs() <= 1e-9 * (1.0 + want.abs()),
                "dim {dim}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn kernel_smoother_underflow_degrades_to_nearest_entry() {
    let mut repo = Repository::new(1, 8);
    repo.push(&[0.1], 5.0);
    repo.push(&[0.5], 7.0);
    repo.push(&[0.9], 9.0);
    // h = 1e-6: every raw weight underflows, the printed formula is 0/0.
    let mut q = Vec::new();
    repo.kernel_coefficients(Bandwidth::Fixed, 1e-6, &mut q);
    assert!(direct(&repo.entries(), &[0.62], &q).is_nan());
    assert_eq!(repo.estimate(&[0.62], &q), Some(7.0));
    assert_eq!(repo.estimate(&[0.0], &q), Some(5.0));
    assert_eq!(repo.estimate(&[0.99], &q), Some(9.0));
    // Empty repository: no estimate.
    assert_eq!(Repository::new(1, 2).estimate(&[0.5], &q), None);
}

#[test]
fn fast_exp_matches_libm() {
    let mut worst: f64 = 0.0;
    let mut x = 0.0;
    while x > -708.0 {
        let a = exp_nonpositive(x);
        let b = x.exp();
        worst = worst.max(((a - b) / b).abs());
        x -= 0.0137;
    }
    assert!(worst < 1e-14, "max relative error {worst}");
    assert_eq!(exp_nonpositive(0.0), 1.0);
    assert_eq!(exp_nonpositive(-709.0), 0.0);
    assert_eq!(exp_nonpositive(f64::NEG_INFINITY), 0.0);
}

#[test]
fn e_best_is_arg_min_or_arg_max() {
    let mut repo = Repository::new(1, 8);
    repo.push(&[0.1], 5.0);
    repo.push(&[0.5], 7.0);
    repo.push(&[0.9], 9.0);
    let mut q = Vec::new();
    repo.kernel_coefficients(Bandwidth::Fixed, 1e-3, &mut q);
    let mut base = Vec::new();
    repo.prepare(&q, &mut base);
    let mut buf = KernelBuffers::default();
    let mut best = [0.0];
    // Uniform samples 0.52, 0.12, 0.88: nearest values 7, 5, 9.
    for (dir, want_x, want_v) in [
        (Direction::Minimize, 0.12, 5.0),
        (Direction::Maximize, 0.88, 9.0),
    ] {
        let mut draws = FixedDraws::new(vec![0.52, 0.12, 0.88]);
        let v = repo
            .estimated_best(
                3,
                Sampling::Uniform,
                dir,
                &q,
                &base,
                &mut draws,
                &mut buf,
                &mut best,
            )
            .unwrap();
        assert_eq!(best[0], want_x);
        assert!((v - want_v).abs() < 1e-9);
    }
}

/// Sphere that returns NaN for half the box and +inf for a slice of it.
struct Holes(Bounds);
impl Problem for Holes {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn direction(&self) -> Direction {
        Direction::Minimize
    }
    fn cost(&self, x: &[f64]) -> f64 {
        if x[0] > 0.0 {
            f64::NAN
        } else if x[1] > 0.5 {
            f64::INFINITY
        } else {
            x.iter().map(|v| v * v).sum()
        }
    }
}

#[test]
fn nan_never_enters_the_state() {
    let p = Holes(Bounds::uniform(3, -1.0, 1.0).unwrap());
    for sampling in [
        Sampling::Uniform,
        Sampling::AroundEntries,
        Sampling::BoundingBox,
    ] {
        let o = SwarmOptions {
            sampling,
            bandwidth: Bandwidth::Scott,
            ..SwarmOptions::default()
        };
        let mut m = MethodConfig::table5(Algorithm::Nepso);
        m.m = Some(40);
        let solver = build_solver(&m, &o).unwrap();
        let mut rng = SearchRng::seed_from_u64(4);
        let s = run_to_end(solver.as_ref(), &p, &mut rng, |s| {
            let InnerState::Swarm(sw) = &s.inner else {
                panic!()
            };
            let repo = sw.repository.as_ref().unwrap();
            assert!(repo
                .entries()
                .iter()
                .all(|(x, v)| v.is_finite() && x.iter().all(|c| c.is_finite())));
            assert!(sw.pbest_value.iter().all(|v| !v.is_nan()));
            assert!(sw.positions.iter().all(|v| v.is_finite()));
            let b = s.progress.best.as_ref().unwrap();
            assert!(!b.evaluation.value.is_nan());
        });
        let best = s.progress.best.unwrap().evaluation.value;
        assert!(best.is_finite() && best < 0.5, "{sampling:?}: {best}");
    }
}

#[test]
fn checkpoint_round_trip_continues_identically() {
    let p = nepso::functions::by_name("griewank-paper", 10).unwrap();
    for alg in [
        Algorithm::Nepso,
        Algorithm::Variant1,
        Algorithm::Cmaes,
        Algorithm::Random,
    ] {
        let mut m = MethodConfig::table5(alg);
        m.generations = 12;
        let solver = build_solver(&m, &SwarmOptions::default()).unwrap();
        let mut rng = SearchRng::seed_from_u64(77);
        let mut s = solver.init(p.bounds(), p.direction(), &mut rng);
        for _ in 0..5 {
            let xs = solver.ask(&mut s, &mut rng);
            let ev: Vec<Evaluation> = p.evaluate_batch(&xs);
            solver.tell(&mut s, &ev, &mut rng);
        }
        let json = serde_json::to_string(&(&s, &rng)).unwrap();
        let (mut s2, mut rng2): (nepso::optim::SolverState, SearchRng) =
            serde_json::from_str(&json).unwrap();
        assert_eq!(s, s2, "{alg:?}");
        let finish = |s: &mut nepso::optim::SolverState, rng: &mut SearchRng| {
            while !solver.is_done(s) {
                let xs = solver.ask(s, rng);
                let ev = p.evaluate_batch(&xs);
                solver.tell(s, &ev, rng);
            }
        };
        finish(&mut s, &mut rng);
        finish(&mut s2, &mut rng2);
        assert_eq!(s, s2, "{alg:?}");
    }
}

#[test]
fn every_kernel_copy_equals_the_portable_one_bit_for_bit() {
    let mut rng = SearchRng::seed_from_u64(21);
    for (dim, cap, n) in [(10, 300, 300), (3, 37, 20), (2, 300, 1000)] {
        let mut repo = Repository::new(dim, cap);
        for _ in 0..n {
            let x: Vec<f64> = (0..dim).map(|_| rng.random()).collect();
            repo.push(&x, rng.random::<f64>() * 1e3 - 5e2);
        }
        for h in [0.01, 0.1, 1.0] {
            let mut q = Vec::new();
            repo.kernel_coefficients(Bandwidth::Fixed, h, &mut q);
            let mut base = Vec::new();
            repo.prepare(&q, &mut base);
            let samples: Vec<f64> = (0..10 * dim).map(|_| rng.random()).collect();
            let (mut a, mut b) = (vec![0.0; 10], vec![0.0; 10]);
            let mut scratch = Vec::new();
            repo.estimate_many(&samples, &q, &base, &mut scratch, &mut a);
            repo.estimate_many_portable(&samples, &q, &base, &mut scratch, &mut b);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a), bits(&b), "dim {dim}, h {h}");
            // Every copy this CPU can run, not only the one it dispatches to.
            for (name, c) in repo.estimate_many_every_copy(&samples, &q, &base) {
                assert_eq!(bits(&c), bits(&b), "{name}: dim {dim}, h {h}");
            }
        }
    }
}

/// Always fails: every evaluation is NaN, so every stored value is worst.
struct AllFail(Bounds);
impl Problem for AllFail {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn direction(&self) -> Direction {
        Direction::Maximize
    }
    fn cost(&self, _: &[f64]) -> f64 {
        f64::NAN
    }
}

#[test]
fn checkpoint_with_infinite_worst_values_reads_back() {
    let p = AllFail(Bounds::uniform(2, 0.0, 1.0).unwrap());
    let mut m = MethodConfig::table5(Algorithm::Nepso);
    m.generations = 3;
    let solver = build_solver(&m, &SwarmOptions::default()).unwrap();
    let s = run_to_end(
        solver.as_ref(),
        &p,
        &mut SearchRng::seed_from_u64(1),
        |_| {},
    );
    assert_eq!(
        s.progress.best.as_ref().unwrap().evaluation.value,
        f64::NEG_INFINITY
    );
    let json = serde_json::to_string(&s).unwrap();
    let back: nepso::optim::SolverState = serde_json::from_str(&json).unwrap();
    assert_eq!(back, s);
}

#[test]
fn empty_repository_gives_no_estimate() {
    let repo = Repository::new(2, 4);
    let mut out = [7.0];
    let mut scratch = Vec::new();
    assert!(!repo.estimate_many(&[0.5, 0.5], &[1.0, 1.0], &[], &mut scratch, &mut out));
    assert_eq!(out, [7.0]);
    repo.estimate_many_portable(&[0.5, 0.5], &[1.0, 1.0], &[], &mut scratch, &mut out);
    assert_eq!(out, [7.0]);
}

/// The cached per-slot constants of eq. (22) (`prepare_cached`) equal a
/// fresh `prepare` after every mix of pushes: a few, none, more than the
/// capacity (the ring wraps, slots are written twice), a refused entry, and
/// a change of bandwidth.
#[test]
fn cached_kernel_constants_equal_fresh_ones() {
    let (dim, capacity) = (3, 7);
    let mut repo = Repository::new(dim, capacity);
    let mut rng = SearchRng::seed_from_u64(11);
    let mut q = Vec::new();
    let (mut cached, mut fresh) = (Vec::new(), Vec::new());
    let mut checks = 0;
    for (round, pushes) in [1, 3, 0, 2, 9, 5, 7, 14, 1].into_iter().enumerate() {
        for p in 0..pushes {
            let x: Vec<f64> = (0..dim).map(|_| rng.random::<f64>()).collect();
            // One refused entry: it must not count as written.
            let value = if round == 4 && p == 2 {
                f64::NAN
            } else {
                rng.random()
            };
            repo.push(&x, value);
        }
        let h = if round < 6 { 0.1 } else { 0.25 };
        repo.kernel_coefficients(Bandwidth::Fixed, h, &mut q);
        repo.prepare_cached(&q, &mut cached);
        repo.prepare(&q, &mut fresh);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&cached),
            bits(&fresh),
            "after round {round} ({pushes} pushes)"
        );
        checks += 1;
    }
    assert_eq!(checks, 9);
}
