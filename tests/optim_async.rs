//! The asynchronous update (`update = "asynchronous"`) against a hand
//! computation, its ask/tell contract, and paired seeding.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::experiment::seeding::start_job;
use nepso::experiment::Seeding;
use nepso::optim::config::Algorithm;
use nepso::optim::options::{UpdateOrder, VelocityClamp};
use nepso::optim::problem::{Bounds, Direction};
use nepso::optim::rules::FixedDraws;
use nepso::optim::rules::Rule;
use nepso::optim::swarm::{SwarmSolver, SwarmState};
use nepso::optim::{build_solver, InnerState, MethodConfig, Problem, SwarmOptions};

fn options(update: UpdateOrder) -> SwarmOptions {
    SwarmOptions {
        velocity_clamp: VelocityClamp::None,
        update,
        ..SwarmOptions::default()
    }
}

/// f(x) = -(x0 + x1), minimised: further up and right is better.
fn f(x: &[f64]) -> f64 {
    -(x[0] + x[1])
}

fn pos(s: &SwarmState, i: usize) -> Vec<f64> {
    s.position(i).to_vec()
}

/// Two particles, two dimensions, variant 3, `v = s1 (pbest - x) +
/// s2 (gbest - x)`, with every |randn| fixed at 2, box [0, 10]^2. Initial swarm: the
/// uniform draws 0.1, 0.2, 0.3, 0.4 give x0 = (1, 2), x1 = (3, 4); f = -3, -7,
/// so particle 1 is the gbest.
///
/// Asynchronous second sweep, by hand:
/// * particle 0: v = 2 (0, 0) + 2 ((3, 4) - (1, 2)) = (4, 4), x0 = (5, 6),
///   f = -11: pbest0 = (5, 6) and, at once, gbest = particle 0;
/// * particle 1: v = 2 (0, 0) + 2 ((5, 6) - (3, 4)) = (4, 4), x1 = (7, 8).
///
/// Synchronous: particle 1 moves from the old gbest, itself: v = 0, x1 = (3, 4).
#[test]
fn asynchronous_update_by_hand() {
    let bounds = Bounds::uniform(2, 0.0, 10.0).unwrap();
    for (update, want_x1) in [
        (UpdateOrder::Asynchronous, vec![7.0, 8.0]),
        (UpdateOrder::Synchronous, vec![3.0, 4.0]),
    ] {
        let solver = SwarmSolver::new(Rule::Variant3, 2, 5, options(update));
        let mut init = FixedDraws::new(vec![0.1, 0.2, 0.3, 0.4]);
        let mut s = solver.init_swarm(&bounds, Direction::Minimize, &mut init);
        assert_eq!(pos(&s, 0), vec![1.0, 2.0]);
        assert_eq!(pos(&s, 1), vec![3.0, 4.0]);
        let mut draws = FixedDraws::new(vec![2.0]);
        match update {
            UpdateOrder::Asynchronous => {
                let v = f(&pos(&s, 0));
                SwarmSolver::absorb_one(&mut s, 0, v);
                let v = f(&pos(&s, 1));
                SwarmSolver::absorb_one(&mut s, 1, v);
                assert_eq!(s.gbest, 1);
                s.asked = 1;
                s.cursor = 0;
                solver.step_one(&mut s, &mut draws);
                assert_eq!(pos(&s, 0), vec![5.0, 6.0]);
                let v = f(&pos(&s, 0));
                SwarmSolver::absorb_one(&mut s, 0, v);
                assert_eq!(s.gbest, 0, "the gbest moves before particle 1 does");
                assert_eq!(s.pbest_of(0), &[5.0, 6.0]);
                s.cursor = 1;
                solver.step_one(&mut s, &mut draws);
            }
            UpdateOrder::Synchronous => {
                let v: Vec<f64> = (0..2).map(|i| f(&pos(&s, i))).collect();
                SwarmSolver::absorb(&mut s, &v);
                solver.step(&mut s, &mut draws);
                assert_eq!(pos(&s, 0), vec![5.0, 6.0]);
            }
        }
        assert_eq!(pos(&s, 1), want_x1, "{update:?}");
    }
}

use crate::support::sphere::Sphere;

/// Under `asynchronous` an ask returns one position, a generation is N
/// ask/tell pairs, and the budget is the same number of evaluations.
#[test]
fn asynchronous_contract() {
    let problem = Sphere(Bounds::uniform(3, -5.0, 5.0).unwrap());
    let o = options(UpdateOrder::Asynchronous);
    for a in [Algorithm::Canonical, Algorithm::Variant1, Algorithm::Nepso] {
        let mut m = MethodConfig::table5(a);
        m.swarm = 6;
        m.generations = 4;
        let solver = build_solver(&m, &o).unwrap();
        let mut rng = nepso::seed::run_rng(1, "x", 0);
        let mut state = solver.init(problem.bounds(), problem.direction(), &mut rng);
        let mut asks = 0;
        while !solver.is_done(&state) {
            let xs = solver.ask(&mut state, &mut rng);
            assert_eq!(xs.len(), 1);
            asks += 1;
            let e = problem.evaluate_batch(&xs);
            solver.tell(&mut state, &e, &mut rng);
            assert_eq!(state.progress.generation, asks / 6);
        }
        assert_eq!(asks, 24);
        assert_eq!(state.progress.evaluations, 24);
        let best = state.progress.best.unwrap().evaluation.value;
        assert!(best.is_finite() && best >= 0.0);
    }
}

/// A state serialised mid-sweep (the checkpoint bytes) and resumed gives the
/// run an uninterrupted state gives, with the per-swarm e_best of NEPSO kept
/// in the state.
#[test]
fn asynchronous_state_resumes_mid_sweep() {
    let problem = Sphere(Bounds::uniform(4, -5.0, 5.0).unwrap());
    let o = options(UpdateOrder::Asynchronous);
    let mut m = MethodConfig::table5(Algorithm::Nepso);
    m.swarm = 5;
    m.generations = 8;
    m.m = Some(12);
    let solver = build_solver(&m, &o).unwrap();
    let run = |cut: Option<usize>| {
        let mut rng = nepso::seed::run_rng(9, "NEPSO", 2);
        let mut state = solver.init(problem.bounds(), problem.direction(), &mut rng);
        let mut k = 0;
        while !solver.is_done(&state) {
            if Some(k) == cut {
                let mut bytes = Vec::new();
                ciborium::into_writer(&(&state, &rng), &mut bytes).unwrap();
                (state, rng) = ciborium::from_reader(bytes.as_slice()).unwrap();
            }
            let xs = solver.ask(&mut state, &mut rng);
            let e = problem.evaluate_batch(&xs);
            solver.tell(&mut state, &e, &mut rng);
            k += 1;
        }
        state
    };
    let whole = run(None);
    for cut in [3, 7, 13, 22] {
        assert_eq!(run(Some(cut)), whole, "resumed after ask/tell {cut}");
    }
    let InnerState::Swarm(s) = &whole.inner else {
        panic!("a swarm state")
    };
    assert_eq!(s.cursor, 0);
}

/// A mid-sweep checkpoint written before particle 0 pre-drew the sweep's
/// factors (no `factors` in the plan, the generator only past the factors
/// of the particles already moved) resumes to the same run: the particles
/// left draw their own, the same numbers. Canonical PSO: every factor is
/// one `next_u64`, so the old generator position is known exactly.
#[test]
fn a_mid_sweep_checkpoint_without_predrawn_factors_resumes_the_same() {
    let problem = Sphere(Bounds::uniform(4, -5.0, 5.0).unwrap());
    let o = options(UpdateOrder::Asynchronous);
    let mut m = MethodConfig::table5(Algorithm::Canonical);
    m.swarm = 5;
    m.generations = 6;
    let solver = build_solver(&m, &o).unwrap();
    let run = |cut: Option<usize>| {
        let mut rng = nepso::seed::run_rng(4, "PSO", 1);
        let mut state = solver.init(problem.bounds(), problem.direction(), &mut rng);
        let mut k = 0;
        while !solver.is_done(&state) {
            if Some(k) == cut {
                let InnerState::Swarm(s) = &mut state.inner else {
                    panic!("a swarm state")
                };
                let plan = s.sweep.as_mut().expect("mid-sweep");
                let f = plan.factors.take().expect("factors pre-drawn");
                // Two words per factor draw, for the particles not yet moved.
                let unused = (f.u1.len() + f.u2.len()) / s.n * (s.n - s.cursor);
                let back = rng.get_word_pos() - 2 * unused as u128;
                rng.set_word_pos(back);
            }
            let xs = solver.ask(&mut state, &mut rng);
            let e = problem.evaluate_batch(&xs);
            solver.tell(&mut state, &e, &mut rng);
            k += 1;
        }
        (state, rng.get_word_pos())
    };
    let whole = run(None);
    // Mid-sweep cuts (5 particles per sweep; the first sweep draws nothing).
    for cut in [6, 8, 12, 19] {
        assert_eq!(run(Some(cut)), whole, "resumed after ask/tell {cut}");
    }
}

/// Paired seeding: run r of every method with the same swarm size and box
/// starts from the same swarm; another run starts elsewhere. Independent
/// seeding gives each method its own.
#[test]
fn paired_seeding_shares_initial_swarms() {
    let problem = Sphere(Bounds::uniform(3, -5.0, 5.0).unwrap());
    let o = SwarmOptions::default();
    let start = |a: Algorithm, seeding: Seeding, run: usize| {
        let m = MethodConfig::table5(a);
        let solver = build_solver(&m, &o).unwrap();
        let (state, _) = start_job(solver.as_ref(), &problem, &m, seeding, 77, run);
        match state.inner {
            InnerState::Swarm(s) => s.positions,
            _ => unreachable!(),
        }
    };
    let methods = [
        Algorithm::Canonical,
        Algorithm::Variant1,
        Algorithm::Variant2,
        Algorithm::Variant3,
        Algorithm::Nepso,
    ];
    let first = start(methods[0], Seeding::Paired, 0);
    for a in methods {
        assert_eq!(start(a, Seeding::Paired, 0), first, "{a:?}");
    }
    assert_ne!(start(Algorithm::Nepso, Seeding::Paired, 1), first);
    assert_ne!(
        start(Algorithm::Canonical, Seeding::Independent, 0),
        start(Algorithm::Nepso, Seeding::Independent, 0)
    );
}
