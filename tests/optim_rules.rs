//! Each velocity rule, one step against a hand computation with a fixed
//! random stream; the swarm core's local best, moves and bound handling.

use nepso::optim::config::Algorithm;
use nepso::optim::options::{BoundHandling, RandomDraw, SwarmOptions, VelocityClamp};
use nepso::optim::problem::{Bounds, Direction};
use nepso::optim::rules::Rule;
use nepso::optim::rules::{FixedDraws, Update};
use nepso::optim::swarm::{clamp_velocity, handle_bound, SwarmSolver};

const X: [f64; 2] = [1.0, 2.0];
const P: [f64; 2] = [2.0, 0.0];
const L: [f64; 2] = [0.0, 4.0];

#[test]
fn canonical_eq13_per_dimension() {
    // Draws 0.25, 0.5 | 0.75, 0.1 with c1 = c2 = 2:
    // d0: phi1 = 0.5, phi2 = 1.0: 0.5 + 0.5 (2 - 1) + 1.0 (0 - 1) = 0.0
    // d1: phi1 = 1.5, phi2 = 0.2: -1 + 1.5 (0 - 2) + 0.2 (4 - 2) = -3.6
    let mut v = [0.5, -1.0];
    let mut r = FixedDraws::new(vec![0.25, 0.5, 0.75, 0.1]);
    Update::canonical(2.0, 2.0, RandomDraw::PerDimension).apply(&mut v, &X, &P, &L, &mut r);
    assert!(
        (v[0] - 0.0).abs() < 1e-15 && (v[1] + 3.6).abs() < 1e-15,
        "{v:?}"
    );
}

#[test]
fn canonical_eq13_per_particle() {
    // One pair 0.25, 0.5 -> phi1 = 0.5, phi2 = 1.0 for both components:
    // d0: 0.5 + 0.5 (1) + 1.0 (-1) = 0; d1: -1 + 0.5 (-2) + 1.0 (2) = 0
    let mut v = [0.5, -1.0];
    let mut r = FixedDraws::new(vec![0.25, 0.5, 0.75, 0.1]);
    Update::canonical(2.0, 2.0, RandomDraw::PerParticle).apply(&mut v, &X, &P, &L, &mut r);
    assert_eq!(v, [0.0, 0.0]);
}

#[test]
fn variant1_eq15_inertia() {
    // alpha = 0.5, same draws as eq. (13):
    // d0: 0.25 + 0.5 - 1 = -0.25; d1: -0.5 - 3 + 0.4 = -3.1
    let mut v = [0.5, -1.0];
    let mut r = FixedDraws::new(vec![0.25, 0.5, 0.75, 0.1]);
    Update::variant1(2.0, 2.0, 0.5, RandomDraw::PerDimension).apply(&mut v, &X, &P, &L, &mut r);
    assert!(
        (v[0] + 0.25).abs() < 1e-15 && (v[1] + 3.1).abs() < 1e-15,
        "{v:?}"
    );
}

#[test]
fn variant2_eq16_is_eq13_with_gbest() {
    // Same arithmetic as eq. (13); the core passes gbest as the second attractor.
    let mut v = [0.5, -1.0];
    let mut r = FixedDraws::new(vec![0.25, 0.5, 0.75, 0.1]);
    Update::variant2(2.0, 2.0, RandomDraw::PerDimension).apply(&mut v, &X, &P, &L, &mut r);
    assert!((v[0] - 0.0).abs() < 1e-15 && (v[1] + 3.6).abs() < 1e-15);
}

#[test]
fn variant3_eq17_ignores_old_velocity() {
    // |randn| = 0.5, 2 | 1, 0.25; a = pbest (2, 0), b = gbest (0, 4):
    // d0: 0.5 (2 - 1) + 2 (0 - 1) = -1.5; d1: 1 (0 - 2) + 0.25 (4 - 2) = -1.5
    let mut v = [100.0, -100.0];
    let mut r = FixedDraws::new(vec![0.5, 2.0, 1.0, 0.25]);
    Update::gaussian(RandomDraw::PerDimension).apply(&mut v, &X, &P, &L, &mut r);
    assert_eq!(v, [-1.5, -1.5]);
}

#[test]
fn nepso_eq18() {
    // a = gbest (0, 4), b = e_best (3, 3):
    // d0: 0.5 (0 - 1) + 2 (3 - 1) = 3.5; d1: 1 (4 - 2) + 0.25 (3 - 2) = 2.25
    let mut v = [100.0, -100.0];
    let mut r = FixedDraws::new(vec![0.5, 2.0, 1.0, 0.25]);
    Update::nepso(RandomDraw::PerDimension).apply(&mut v, &X, &L, &[3.0, 3.0], &mut r);
    assert_eq!(v, [3.5, 2.25]);
}

fn no_clamp() -> SwarmOptions {
    SwarmOptions {
        velocity_clamp: VelocityClamp::None,
        ..SwarmOptions::default()
    }
}

#[test]
fn swarm_core_step_with_ring_local_best() {
    // 3 particles in [-10, 10]: uniform draws 0.5, 0.55, 0.6 place them at
    // 0, 1, 2. Costs 3, 1, 2: particle 1 is the local best of all three
    // (ring of radius 1). c1 = c2 = 1, all draws 0.5, zero velocities:
    // v0 = 0.5 (0 - 0) + 0.5 (1 - 0) = 0.5 -> x0 = 0.5
    // v1 = 0 -> x1 = 1;  v2 = 0.5 (0) + 0.5 (1 - 2) = -0.5 -> x2 = 1.5
    let solver = SwarmSolver::new(Rule::Canonical { c1: 1.0, c2: 1.0 }, 3, 10, no_clamp());
    let b = Bounds::uniform(1, -10.0, 10.0).unwrap();
    let mut s = solver.init_swarm(
        &b,
        Direction::Minimize,
        &mut FixedDraws::new(vec![0.5, 0.55, 0.6]),
    );
    for (x, e) in s.positions.iter().zip([0.0, 1.0, 2.0]) {
        assert!((x - e).abs() < 1e-12);
    }
    SwarmSolver::absorb(&mut s, &[3.0, 1.0, 2.0]);
    assert_eq!(s.gbest, 1);
    assert_eq!(
        [s.ring_best(0, 1), s.ring_best(1, 1), s.ring_best(2, 1)],
        [1, 1, 1]
    );
    solver.step(&mut s, &mut FixedDraws::new(vec![0.5]));
    let want = [0.5, 1.0, 1.5];
    for (x, e) in s.positions.iter().zip(want) {
        assert!((x - e).abs() < 1e-12, "{:?}", s.positions);
    }
    assert!((s.velocities[0] - 0.5).abs() < 1e-12 && (s.velocities[2] + 0.5).abs() < 1e-12);
}

#[test]
fn maximisation_flips_the_bests() {
    let solver = SwarmSolver::new(Rule::Variant3, 3, 10, no_clamp());
    let b = Bounds::uniform(1, -10.0, 10.0).unwrap();
    let mut s = solver.init_swarm(
        &b,
        Direction::Maximize,
        &mut FixedDraws::new(vec![0.5, 0.55, 0.6]),
    );
    SwarmSolver::absorb(&mut s, &[3.0, 1.0, f64::NAN]);
    assert_eq!(s.gbest, 0);
    // NaN became the worst value for maximisation, never NaN.
    assert_eq!(s.pbest_value[2], f64::NEG_INFINITY);
}

#[test]
fn velocity_clamp_is_a_fraction_of_the_width() {
    assert_eq!(
        clamp_velocity(30.0, VelocityClamp::Fraction(0.5), 20.0),
        10.0
    );
    assert_eq!(
        clamp_velocity(-30.0, VelocityClamp::Fraction(0.5), 20.0),
        -10.0
    );
    assert_eq!(clamp_velocity(-30.0, VelocityClamp::None, 20.0), -30.0);
}

#[test]
fn bound_handling_modes() {
    let mut r = FixedDraws::new(vec![0.25]);
    let (mut x, mut v) = (12.0, 5.0);
    handle_bound(BoundHandling::Clip, &mut x, &mut v, -10.0, 10.0, &mut r);
    assert_eq!((x, v), (10.0, 5.0));
    let (mut x, mut v) = (-12.0, -5.0);
    handle_bound(
        BoundHandling::ClipZeroVelocity,
        &mut x,
        &mut v,
        -10.0,
        10.0,
        &mut r,
    );
    assert_eq!((x, v), (-10.0, 0.0));
    // 12 mirrors at 10 to 8.
    let (mut x, mut v) = (12.0, 5.0);
    handle_bound(BoundHandling::Reflect, &mut x, &mut v, -10.0, 10.0, &mut r);
    assert_eq!((x, v), (8.0, -5.0));
    // 33 mirrors at 10 to -13, then at -10 to -7.
    let (mut x, mut v) = (33.0, 45.0);
    handle_bound(BoundHandling::Reflect, &mut x, &mut v, -10.0, 10.0, &mut r);
    assert!((x + 7.0).abs() < 1e-12, "{x}");
    // Random: -10 + 0.25 * 20 = -5.
    let (mut x, mut v) = (33.0, 45.0);
    handle_bound(BoundHandling::Random, &mut x, &mut v, -10.0, 10.0, &mut r);
    assert_eq!((x, v), (-5.0, 45.0));
    // Non-finite inputs never leave a NaN behind.
    let (mut x, mut v) = (f64::NAN, f64::INFINITY);
    handle_bound(BoundHandling::Reflect, &mut x, &mut v, -10.0, 10.0, &mut r);
    assert!(x.is_finite() && v.is_finite());
    let (mut x, mut v) = (f64::INFINITY, 1.0);
    handle_bound(BoundHandling::Reflect, &mut x, &mut v, -10.0, 10.0, &mut r);
    assert_eq!(x, 10.0);
}

#[test]
fn table5_builds_every_algorithm() {
    for a in [Algorithm::Canonical, Algorithm::Variant1, Algorithm::Nepso] {
        let m = nepso::optim::MethodConfig::table5(a);
        assert!(nepso::optim::build_solver(&m, &SwarmOptions::default()).is_ok());
    }
}

#[test]
fn nepso_eq17_plus_ebest_adds_a_third_term() {
    // Eq. (17) with |randn| = 0.5, 2 | 1, 0.25 gives (-1.5, -1.5) (see
    // variant3_eq17_ignores_old_velocity); then |randn| = 2 | 4 times
    // (e_best - X) with e_best = (3, 3): (-1.5 + 2 * 2, -1.5 + 4 * 1) = (2.5, 2.5)
    let mut v = [100.0, -100.0];
    let u = Update::gaussian(RandomDraw::PerDimension);
    u.apply(
        &mut v,
        &X,
        &P,
        &L,
        &mut FixedDraws::new(vec![0.5, 2.0, 1.0, 0.25]),
    );
    u.add_term(
        &mut v,
        &X,
        &[3.0, 3.0],
        &mut FixedDraws::new(vec![2.0, 4.0]),
    );
    assert_eq!(v, [2.5, 2.5]);
}

#[test]
fn default_clamp_keeps_the_centre_off_the_wall_to_wall_lattice() {
    // With `clip`, a particle on the wall of [-100, 100] moving at exactly
    // Vmax = f * 200 visits 100 - k * 200 f. For f = 0.5 that is 0, the
    // optimum of Sphere/Griewank/Rastrigin: an artefact the default avoids.
    let mut r = FixedDraws::new(vec![0.5]);
    let walk = |f: f64, r: &mut FixedDraws| {
        let (mut x, mut hit) = (100.0, false);
        for _ in 0..20 {
            let mut v = clamp_velocity(-1e9, VelocityClamp::Fraction(f), 200.0);
            x += v;
            handle_bound(BoundHandling::Clip, &mut x, &mut v, -100.0, 100.0, r);
            hit |= x == 0.0;
        }
        hit
    };
    assert!(walk(0.5, &mut r), "0.5 lands on the centre (the artefact)");
    let VelocityClamp::Fraction(f) = SwarmOptions::default().velocity_clamp else {
        panic!("the default has a clamp");
    };
    assert!(
        !walk(f, &mut r),
        "the default clamp {f} must not land on the centre"
    );
}

/// `ring_best` against the rule it documents, written out plainly: itself
/// first, then offsets -1, +1, -2, +2, ..., a later one only when strictly
/// better. Values from {0, 1, 2, worst} so that ties are common; every
/// radius up to past n/2, odd and even n, both directions.
#[test]
fn ring_best_follows_its_documented_order_on_ties() {
    use rand::{Rng, SeedableRng};
    let mut rng = nepso::seed::SearchRng::seed_from_u64(5);
    let mut checked = 0;
    for direction in [Direction::Minimize, Direction::Maximize] {
        for n in 1..=9 {
            let solver = SwarmSolver::new(Rule::Canonical { c1: 1.0, c2: 1.0 }, n, 10, no_clamp());
            let b = Bounds::uniform(1, -1.0, 1.0).unwrap();
            let mut s = solver.init_swarm(&b, direction, &mut FixedDraws::new(vec![0.5]));
            for _ in 0..20 {
                s.pbest_value = (0..n)
                    .map(|_| match rng.random_range(0..4) {
                        3 => direction.worst(),
                        k => k as f64,
                    })
                    .collect();
                for radius in 0..=n {
                    for i in 0..n {
                        let mut want = i;
                        for r in 1..=radius.min(n / 2) {
                            for j in [(i + n - r) % n, (i + r) % n] {
                                if direction.better(s.pbest_value[j], s.pbest_value[want]) {
                                    want = j;
                                }
                            }
                        }
                        assert_eq!(
                            s.ring_best(i, radius),
                            want,
                            "{direction:?} n {n} r {radius} i {i}"
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 1000);
}
