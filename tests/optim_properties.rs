//! Properties: whatever the rule, parameters and bound handling, positions
//! stay inside the box and nothing becomes NaN.

use nepso::optim::options::{
    BoundHandling, EBest, NepsoRule, Sampling, SwarmOptions, VelocityClamp,
};
use nepso::optim::problem::{Bounds, Direction};
use nepso::optim::rules::Rule;
use nepso::optim::swarm::SwarmSolver;
use nepso::seed::SearchRng;
use proptest::prelude::*;
use rand::SeedableRng;

fn rule_strategy() -> impl Strategy<Value = Rule> {
    prop_oneof![
        (0.0..4.0f64, 0.0..4.0f64).prop_map(|(c1, c2)| Rule::Canonical { c1, c2 }),
        (0.0..4.0f64, 0.0..4.0f64, 0.0..3.0f64).prop_map(|(c1, c2, alpha)| Rule::Variant1 {
            c1,
            c2,
            alpha
        }),
        (0.0..4.0f64, 0.0..4.0f64).prop_map(|(c1, c2)| Rule::Variant2 { c1, c2 }),
        Just(Rule::Variant3),
        (1..12usize, 1..60usize).prop_map(|(k, m)| Rule::Nepso { k, m }),
    ]
}

fn bounds_strategy() -> impl Strategy<Value = BoundHandling> {
    prop_oneof![
        Just(BoundHandling::Clip),
        Just(BoundHandling::ClipZeroVelocity),
        Just(BoundHandling::Reflect),
        Just(BoundHandling::Random),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn positions_stay_in_the_box(
        rule in rule_strategy(),
        bounds in bounds_strategy(),
        clamp in prop_oneof![Just(VelocityClamp::None), (0.01..2.0f64).prop_map(VelocityClamp::Fraction)],
        per_particle in any::<bool>(),
        sampling in prop_oneof![Just(Sampling::Uniform), Just(Sampling::AroundEntries), Just(Sampling::BoundingBox), Just(Sampling::Entries)],
        plus in any::<bool>(),
        dim in 1..6usize,
        n in 2..12usize,
        seed in any::<u64>(),
        lo in -50.0..0.0f64,
        width in 0.001..100.0f64,
    ) {
        let o = SwarmOptions {
            bounds,
            velocity_clamp: clamp,
            e_best: if per_particle { EBest::PerParticle } else { EBest::PerSwarm },
            sampling,
            nepso_rule: if plus { NepsoRule::Eq17PlusEbest } else { NepsoRule::Eq18 },
            ..SwarmOptions::default()
        };
        let solver = SwarmSolver::new(rule, n, 100, o);
        let b = Bounds::uniform(dim, lo, lo + width).unwrap();
        let mut rng = SearchRng::seed_from_u64(seed);
        let mut s = solver.init_swarm(&b, Direction::Minimize, &mut rng);
        for _ in 0..30 {
            // A rugged cost so that bests keep moving.
            let values: Vec<f64> = s
                .positions
                .chunks(dim)
                .map(|x| x.iter().map(|v| (v * 7.3).sin() * v * v).sum())
                .collect();
            SwarmSolver::absorb(&mut s, &values);
            solver.step(&mut s, &mut rng);
            prop_assert!(s.positions.chunks(dim).all(|x| b.contains(x)), "{:?}", s.positions);
            prop_assert!(s.velocities.iter().all(|v| v.is_finite()));
        }
    }
}
