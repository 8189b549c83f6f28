//! The swarm step has several copies that must give the same bits: `step`
//! (draw as you go) and `step_drawn_first` (every factor drawn before any
//! particle moves), each from the generator itself or from `WideStream`
//! (its words sixteen blocks at a time, portable, AVX2 or AVX-512). The pinned
//! hashes of `optim_pinned.rs` only see the copy this CPU runs; this test
//! compares every copy with every other one on any CPU: positions,
//! velocities and the generator's position after each step.

use nepso::optim::options::{
    BoundHandling, EBest, NepsoRule, RandomDraw, Topology, VelocityClamp, WhenFull,
};
use nepso::optim::rules::Rule;
use nepso::optim::swarm::{SwarmSolver, SwarmState};
use nepso::optim::{Bounds, Direction, SwarmOptions};
use nepso::seed::{Kernel, SearchRng, WideStream};
use rand::SeedableRng;

/// Which copy of the step.
#[derive(Debug, Clone, Copy)]
enum Path {
    Step,
    DrawnFirst,
    WideDrawnFirst(Kernel),
    WideStep(Kernel),
}

fn paths() -> Vec<Path> {
    let mut p = vec![Path::Step, Path::DrawnFirst];
    for k in WideStream::kernels() {
        p.extend([Path::WideDrawnFirst(k), Path::WideStep(k)]);
    }
    p
}

/// A few generations of `solver` on a shifted sphere: (positions,
/// velocities, generator word position) after every step, as bits.
fn trace(solver: &SwarmSolver, path: Path) -> Vec<(Vec<u64>, Vec<u64>, u128)> {
    let dim = 7;
    let bounds = Bounds::new(vec![-5.0; dim], vec![5.0; dim]).unwrap();
    let mut rng = SearchRng::seed_from_u64(2024);
    let mut s: SwarmState = solver.init_swarm(&bounds, Direction::Minimize, &mut rng);
    let values = |s: &SwarmState| -> Vec<f64> {
        (0..s.n)
            .map(|i| s.position(i).iter().map(|x| (x - 1.5) * (x - 1.5)).sum())
            .collect()
    };
    let v0 = values(&s);
    SwarmSolver::absorb(&mut s, &v0);
    let mut out = Vec::new();
    for _ in 0..8 {
        match path {
            Path::Step => solver.step(&mut s, &mut rng),
            Path::DrawnFirst => solver.step_drawn_first(&mut s, &mut rng),
            Path::WideDrawnFirst(k) => {
                solver.step_drawn_first(&mut s, &mut WideStream::with_kernel(&mut rng, k))
            }
            Path::WideStep(k) => solver.step(&mut s, &mut WideStream::with_kernel(&mut rng, k)),
        }
        let v = values(&s);
        SwarmSolver::absorb(&mut s, &v);
        out.push((
            s.positions.iter().map(|x| x.to_bits()).collect(),
            s.velocities.iter().map(|x| x.to_bits()).collect(),
            rng.get_word_pos(),
        ));
    }
    out
}

#[test]
fn every_copy_of_the_step_gives_the_same_bits() {
    let rules = [
        Rule::Canonical { c1: 2.0, c2: 2.0 },
        Rule::Variant1 {
            c1: 2.0,
            c2: 2.0,
            alpha: 0.7,
        },
        Rule::Variant2 { c1: 1.5, c2: 2.5 },
        Rule::Variant3,
        Rule::Nepso { k: 6, m: 25 },
    ];
    let bounds = [
        BoundHandling::Clip,
        BoundHandling::ClipZeroVelocity,
        BoundHandling::Reflect,
        BoundHandling::Random,
    ];
    let mut cases = 0;
    for rule in rules {
        for bound in bounds {
            for draw in [RandomDraw::PerDimension, RandomDraw::PerParticle] {
                // Without a velocity clamp too: the flat move's other loop.
                for (e_best, nepso_rule, topology, velocity_clamp) in [
                    (
                        EBest::PerSwarm,
                        NepsoRule::Eq18,
                        Topology::Ring,
                        VelocityClamp::Fraction(0.2),
                    ),
                    (
                        EBest::PerParticle,
                        NepsoRule::Eq18,
                        Topology::Global,
                        VelocityClamp::None,
                    ),
                    (
                        EBest::PerSwarm,
                        NepsoRule::Eq17PlusEbest,
                        Topology::Ring,
                        VelocityClamp::None,
                    ),
                    (
                        EBest::PerSwarm,
                        NepsoRule::Eq18,
                        Topology::Global,
                        VelocityClamp::None,
                    ),
                ] {
                    let options = SwarmOptions {
                        bounds: bound,
                        random_draw: draw,
                        e_best,
                        nepso_rule,
                        topology,
                        velocity_clamp,
                        when_full: WhenFull::KeepEq18,
                        ..SwarmOptions::default()
                    };
                    // 17 particles x 7 dimensions: a step's draws straddle
                    // the stream's refills at varying offsets.
                    let solver = SwarmSolver::new(rule, 17, 9, options);
                    let reference = trace(&solver, Path::Step);
                    for path in paths() {
                        let got = trace(&solver, path);
                        // Name the first step that differs, not the whole trace.
                        let first = got.iter().zip(&reference).position(|(a, b)| a != b);
                        assert!(
                            first.is_none(),
                            "{rule:?}, {bound:?}, {draw:?}, {e_best:?}, {nepso_rule:?}, \
                             {velocity_clamp:?}: {path:?} \
                             differs from `step` after step {}",
                            first.unwrap_or(0) + 1
                        );
                    }
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 5 * 4 * 2 * 4);
}
