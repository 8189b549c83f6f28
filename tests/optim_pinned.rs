//! Every solver's output pinned bit for bit: for each algorithm and option
//! combination, a small seeded run is hashed (every asked position, the
//! best-so-far value after every tell, the final best position, and the
//! next number of the random stream, which pins how many draws were made).
//!
//! The hashes were produced by the code at commit 2d7b50a, before the swarm
//! core was reorganised for speed (docs/performance.md). A speed change must leave
//! every one of them unchanged; a deliberate change of an algorithm has to
//! re-record them (`NEPSO_PIN_PRINT=1 cargo test --release --test
//! optim_pinned -- --nocapture` prints the table) and say why.

use nepso::optim::options::{
    Bandwidth, BoundHandling, EBest, InitialSwarm, InitialVelocity, NepsoRule, RandomDraw,
    Sampling, Topology, UpdateOrder, VelocityClamp, WhenFull,
};
use nepso::optim::problem::{Bounds, Direction, Problem};
use nepso::optim::{build_solver, Algorithm, MethodConfig, Profile, SwarmOptions};
use nepso::seed::SearchRng;
use rand::{Rng, SeedableRng};

/// FNV-1a over 64-bit words.
struct Hash(u64);

impl Hash {
    fn new() -> Self {
        Hash(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn f(&mut self, x: f64) {
        self.word(x.to_bits());
    }
}

/// A shifted Griewank-like function in either direction (maximise: its
/// negative), cheap and multimodal, so every branch of the bests is used.
struct Shifted {
    bounds: Bounds,
    direction: Direction,
}

impl Problem for Shifted {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn direction(&self) -> Direction {
        self.direction
    }
    fn cost(&self, x: &[f64]) -> f64 {
        let mut s = 0.0;
        let mut p = 1.0;
        for (d, &v) in x.iter().enumerate() {
            let y = v - 0.37 * (d as f64 + 1.0);
            s += y * y / 40.0;
            p *= (y / ((d + 1) as f64).sqrt()).cos();
        }
        let c = 1.0 + s - p;
        match self.direction {
            Direction::Minimize => c,
            Direction::Maximize => -c,
        }
    }
}

/// One pinned case: a label, the method and the options.
struct Case {
    label: String,
    method: MethodConfig,
    options: SwarmOptions,
    direction: Direction,
}

/// A named change of the options.
type Variant = (&'static str, fn(&mut SwarmOptions));

fn small(alg: Algorithm, profile: Profile) -> MethodConfig {
    let mut m = MethodConfig::paper(alg, profile);
    m.swarm = 12;
    m.generations = 30;
    if alg == Algorithm::Nepso {
        // A small repository fills within the run (when_full matters).
        m.k = Some(6);
        m.m = Some(90);
    }
    m
}

/// NEPSO's options, one at a time (on both profiles).
fn nepso_variants() -> Vec<Variant> {
    vec![
        ("e_best per particle", |o| o.e_best = EBest::PerParticle),
        ("sampling around_entries", |o| {
            o.sampling = Sampling::AroundEntries
        }),
        ("sampling bounding_box", |o| {
            o.sampling = Sampling::BoundingBox
        }),
        ("sampling entries", |o| o.sampling = Sampling::Entries),
        ("bandwidth scott", |o| o.bandwidth = Bandwidth::Scott),
        ("bandwidth silverman", |o| {
            o.bandwidth = Bandwidth::Silverman
        }),
        ("bandwidth fixed 0.03", |o| o.bandwidth_h = 0.03),
        ("when_full switch", |o| o.when_full = WhenFull::SwitchEq17),
        ("when_full keep", |o| o.when_full = WhenFull::KeepEq18),
        ("rule eq18", |o| o.nepso_rule = NepsoRule::Eq18),
        ("rule eq17+ebest", |o| {
            o.nepso_rule = NepsoRule::Eq17PlusEbest
        }),
        ("draw per particle", |o| {
            o.random_draw = RandomDraw::PerParticle
        }),
        ("synchronous", |o| o.update = UpdateOrder::Synchronous),
        ("asynchronous", |o| o.update = UpdateOrder::Asynchronous),
        ("async e_best per particle", |o| {
            o.update = UpdateOrder::Asynchronous;
            o.e_best = EBest::PerParticle;
        }),
        ("sync e_best per particle around", |o| {
            o.update = UpdateOrder::Synchronous;
            o.e_best = EBest::PerParticle;
            o.sampling = Sampling::AroundEntries;
        }),
    ]
}

/// The core's options (on every swarm rule).
fn core_variants() -> Vec<Variant> {
    vec![
        ("bounds clip", |o| o.bounds = BoundHandling::Clip),
        ("bounds clip_zero_velocity", |o| {
            o.bounds = BoundHandling::ClipZeroVelocity
        }),
        ("bounds reflect", |o| o.bounds = BoundHandling::Reflect),
        ("bounds random", |o| o.bounds = BoundHandling::Random),
        ("clamp none", |o| o.velocity_clamp = VelocityClamp::None),
        ("clamp 1.0", |o| {
            o.velocity_clamp = VelocityClamp::Fraction(1.0)
        }),
        ("topology global", |o| o.topology = Topology::Global),
        ("ring radius 3", |o| o.ring_radius = 3),
        ("draw per particle", |o| {
            o.random_draw = RandomDraw::PerParticle
        }),
        ("initial velocity uniform", |o| {
            o.initial_velocity = InitialVelocity::Uniform
        }),
        ("initial swarm extra", |o| {
            o.initial_swarm = InitialSwarm::Extra
        }),
        ("asynchronous", |o| o.update = UpdateOrder::Asynchronous),
        ("synchronous", |o| o.update = UpdateOrder::Synchronous),
    ]
}

fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    let mut add = |label: String, method: MethodConfig, options: SwarmOptions, dir| {
        out.push(Case {
            label,
            method,
            options,
            direction: dir,
        })
    };
    // Every algorithm under both profiles, both directions.
    for profile in Profile::ALL {
        for alg in Algorithm::ALL {
            for dir in [Direction::Minimize, Direction::Maximize] {
                add(
                    format!("{profile} {alg:?} {dir:?}"),
                    small(alg, profile),
                    profile.options(),
                    dir,
                );
            }
        }
    }
    let (nepso_variants, core_variants) = (nepso_variants(), core_variants());
    for profile in Profile::ALL {
        for (name, f) in &nepso_variants {
            let mut o = profile.options();
            f(&mut o);
            add(
                format!("{profile} NEPSO {name}"),
                small(Algorithm::Nepso, profile),
                o,
                Direction::Minimize,
            );
        }
        for alg in &Algorithm::ALL[..5] {
            for (name, f) in &core_variants {
                let mut o = profile.options();
                f(&mut o);
                add(
                    format!("{profile} {alg:?} {name}"),
                    small(*alg, profile),
                    o,
                    Direction::Minimize,
                );
            }
        }
    }
    out
}

/// Run one case and hash everything it produced.
fn run(case: &Case, seed: u64) -> (u64, f64) {
    let problem = Shifted {
        bounds: Bounds::new(
            vec![-4.0, -3.0, -5.0, -2.0, -6.0],
            vec![4.0, 5.0, 3.0, 6.0, 2.0],
        )
        .unwrap(),
        direction: case.direction,
    };
    let solver = build_solver(&case.method, &case.options).expect("valid case");
    let mut rng = SearchRng::seed_from_u64(seed);
    let mut h = Hash::new();
    let mut state = solver.init(problem.bounds(), problem.direction(), &mut rng);
    while !solver.is_done(&state) {
        let xs = solver.ask(&mut state, &mut rng);
        for x in &xs {
            for &v in x {
                h.f(v);
            }
        }
        let evals = problem.evaluate_batch(&xs);
        solver.tell(&mut state, &evals, &mut rng);
        let best = state.progress.best.as_ref().expect("something evaluated");
        h.f(best.evaluation.value);
        h.word(state.progress.generation as u64);
        h.word(state.progress.evaluations as u64);
    }
    let best = state.progress.best.expect("something evaluated");
    for &v in &best.position {
        h.f(v);
    }
    h.word(rng.random::<u64>());
    (h.0, best.evaluation.value)
}

/// (label, hash, best value bits) recorded from the code at commit 2d7b50a.
const PINNED: &[(&str, u64, u64)] = &[
    (
        "literal Canonical Minimize",
        0x33a4ad2e162e42b4,
        0x3fa1504678a1c110,
    ),
    (
        "literal Canonical Maximize",
        0x2bf38b8c005a95b4,
        0xbfa1504678a1c110,
    ),
    (
        "literal Variant1 Minimize",
        0xb43d52ea14e26ee7,
        0x3fb56b05951a5b78,
    ),
    (
        "literal Variant1 Maximize",
        0x52e7645364f997e7,
        0xbfb56b05951a5b78,
    ),
    (
        "literal Variant2 Minimize",
        0x1dbd5a81d852eb96,
        0x3fac65f9fb64aaa0,
    ),
    (
        "literal Variant2 Maximize",
        0xcd6ef31ff4d43296,
        0xbfac65f9fb64aaa0,
    ),
    (
        "literal Variant3 Minimize",
        0x0d9662f0ae5a75ca,
        0x3fab13ac4d880aa0,
    ),
    (
        "literal Variant3 Maximize",
        0x1bfa168efa6340ca,
        0xbfab13ac4d880aa0,
    ),
    (
        "literal Nepso Minimize",
        0x74998a023599e3a5,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal Nepso Maximize",
        0x9a2d55bab3cdaea5,
        0xbfa40e72cb81f9d0,
    ),
    (
        "literal Cmaes Minimize",
        0x0b0a6302049ef5bf,
        0x3f7308f3f7140700,
    ),
    (
        "literal Cmaes Maximize",
        0xc2c0081499c19fbf,
        0xbf7308f3f7140700,
    ),
    (
        "literal Random Minimize",
        0x6f898cc2b0398a37,
        0x3fe444be8d3d4ac9,
    ),
    (
        "literal Random Maximize",
        0xed2e85f3900cf837,
        0xbfe444be8d3d4ac9,
    ),
    (
        "paper-fit Canonical Minimize",
        0x926597d5ca4a4430,
        0x3fcd0412e5016a3c,
    ),
    (
        "paper-fit Canonical Maximize",
        0x00cc1c00da6c5430,
        0xbfcd0412e5016a3c,
    ),
    (
        "paper-fit Variant1 Minimize",
        0x87a1d7972d56e009,
        0x3f8e8240b0dd2fc0,
    ),
    (
        "paper-fit Variant1 Maximize",
        0xbb12f0a24b8c9409,
        0xbf8e8240b0dd2fc0,
    ),
    (
        "paper-fit Variant2 Minimize",
        0x1ce1316548488942,
        0x3fd50bbc783fc1a2,
    ),
    (
        "paper-fit Variant2 Maximize",
        0x57cef69243587342,
        0xbfd50bbc783fc1a2,
    ),
    (
        "paper-fit Variant3 Minimize",
        0x9c78a23fbbca4666,
        0x3f1e13c74a3d0000,
    ),
    (
        "paper-fit Variant3 Maximize",
        0xe08fc34d1c742d66,
        0xbf1e13c74a3d0000,
    ),
    (
        "paper-fit Nepso Minimize",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit Nepso Maximize",
        0xd9a959ef7e38b68d,
        0xbea0dcb633e00000,
    ),
    (
        "paper-fit Cmaes Minimize",
        0x29419dcb0b1171e9,
        0x3f72296a3fc3db80,
    ),
    (
        "paper-fit Cmaes Maximize",
        0xbd01886ea85aeb69,
        0xbf72296a3fc3db80,
    ),
    (
        "paper-fit Random Minimize",
        0xf8b3628494e62881,
        0x3fe444be8d3d4ac9,
    ),
    (
        "paper-fit Random Maximize",
        0x5947f3d6c5908001,
        0xbfe444be8d3d4ac9,
    ),
    (
        "literal NEPSO e_best per particle",
        0xe5dc0d85b1ff6b81,
        0x3fc5efac820ba71c,
    ),
    (
        "literal NEPSO sampling around_entries",
        0x4f85ad135a46f0bb,
        0x3f9c3333a1cfc320,
    ),
    (
        "literal NEPSO sampling bounding_box",
        0xdeda47668c0fd84c,
        0x3fa7452c9ef68ab0,
    ),
    (
        "literal NEPSO sampling entries",
        0xdb4ea9b7d7839207,
        0x3f71bd9de2d16e00,
    ),
    (
        "literal NEPSO bandwidth scott",
        0xa6920290ed7c99b9,
        0x3fb4fd7c6d833238,
    ),
    (
        "literal NEPSO bandwidth silverman",
        0xa6920290ed7c99b9,
        0x3fb4fd7c6d833238,
    ),
    (
        "literal NEPSO bandwidth fixed 0.03",
        0x80091200b2e6d628,
        0x3fd10d913d5c8cf2,
    ),
    (
        "literal NEPSO when_full switch",
        0x8574820e9160c3af,
        0x3f6cd7e450d45100,
    ),
    (
        "literal NEPSO when_full keep",
        0x74998a023599e3a5,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal NEPSO rule eq18",
        0x74998a023599e3a5,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal NEPSO rule eq17+ebest",
        0xce135ecf024cefe2,
        0x3fc2e365f9c5d468,
    ),
    (
        "literal NEPSO draw per particle",
        0x5caba492e6d585f6,
        0x3fb0d263d314b380,
    ),
    (
        "literal NEPSO synchronous",
        0x74998a023599e3a5,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal NEPSO asynchronous",
        0x9f23d95bf98d1b9f,
        0x3fb4faaaef62a9e8,
    ),
    (
        "literal NEPSO async e_best per particle",
        0x26210025322eae7a,
        0x3fb9d373fa038250,
    ),
    (
        "literal NEPSO sync e_best per particle around",
        0x1694f10d383ebcd0,
        0x3f7adac020023a80,
    ),
    (
        "literal Canonical bounds clip",
        0x33a4ad2e162e42b4,
        0x3fa1504678a1c110,
    ),
    (
        "literal Canonical bounds clip_zero_velocity",
        0x727ce731dd46b7c2,
        0x3f96373170fa3fa0,
    ),
    (
        "literal Canonical bounds reflect",
        0x32989195abbd06cd,
        0x3fc01cfc95a523cc,
    ),
    (
        "literal Canonical bounds random",
        0x1da83a943a788fa1,
        0x3faed49985ae4db0,
    ),
    (
        "literal Canonical clamp none",
        0xcd5c758898ce7fdf,
        0x3fca58057cf3fc28,
    ),
    (
        "literal Canonical clamp 1.0",
        0xdf1304877a1940d1,
        0x3fca58057cf3fc28,
    ),
    (
        "literal Canonical topology global",
        0x1dbd5a81d852eb96,
        0x3fac65f9fb64aaa0,
    ),
    (
        "literal Canonical ring radius 3",
        0x3caee8e6161b36a2,
        0x3fa5364a4bd96000,
    ),
    (
        "literal Canonical draw per particle",
        0xd706ccff31a4c9d0,
        0x3fb2083774341500,
    ),
    (
        "literal Canonical initial velocity uniform",
        0x22c7bdf18d600e61,
        0x3fb5cabef83b9480,
    ),
    (
        "literal Canonical initial swarm extra",
        0x2694aec3055246bb,
        0x3fa1504678a1c110,
    ),
    (
        "literal Canonical asynchronous",
        0xcfd1551cdbec9ab5,
        0x3fb1611ae05e9a50,
    ),
    (
        "literal Canonical synchronous",
        0x33a4ad2e162e42b4,
        0x3fa1504678a1c110,
    ),
    (
        "literal Variant1 bounds clip",
        0xb43d52ea14e26ee7,
        0x3fb56b05951a5b78,
    ),
    (
        "literal Variant1 bounds clip_zero_velocity",
        0xab28353551c30cc0,
        0x3fcfd0bb4140a398,
    ),
    (
        "literal Variant1 bounds reflect",
        0xfe51d298fee37137,
        0x3fce6aff2e5aefcc,
    ),
    (
        "literal Variant1 bounds random",
        0xabb69e48eb7dc317,
        0x3fcfec9e9ef4e7f4,
    ),
    (
        "literal Variant1 clamp none",
        0x1c7d16d56dd1fd50,
        0x3fdba4aa5370bedc,
    ),
    (
        "literal Variant1 clamp 1.0",
        0xbe57536c983b5dec,
        0x3fdba4aa5370bedc,
    ),
    (
        "literal Variant1 topology global",
        0x4a85fb89eab1fb57,
        0x3fbb1e20023b4f60,
    ),
    (
        "literal Variant1 ring radius 3",
        0xdf3b47b0994a046d,
        0x3fc1efd336e7e89c,
    ),
    (
        "literal Variant1 draw per particle",
        0xab63a15d01952f2c,
        0x3f99e31cb5aa0cc0,
    ),
    (
        "literal Variant1 initial velocity uniform",
        0x58ecdb93d054332e,
        0x3fb841ad43264e50,
    ),
    (
        "literal Variant1 initial swarm extra",
        0x60065efefd8db12a,
        0x3fb56b05951a5b78,
    ),
    (
        "literal Variant1 asynchronous",
        0x24f7622165f7fba2,
        0x3fcc7dd0cc43c8a8,
    ),
    (
        "literal Variant1 synchronous",
        0xb43d52ea14e26ee7,
        0x3fb56b05951a5b78,
    ),
    (
        "literal Variant2 bounds clip",
        0x1dbd5a81d852eb96,
        0x3fac65f9fb64aaa0,
    ),
    (
        "literal Variant2 bounds clip_zero_velocity",
        0x109d92eb66776af2,
        0x3fa87965650a0320,
    ),
    (
        "literal Variant2 bounds reflect",
        0xf86f081482ebd707,
        0x3f9f562e8c071b80,
    ),
    (
        "literal Variant2 bounds random",
        0x009d9c15e5b2196d,
        0x3fb0495efeaa20f0,
    ),
    (
        "literal Variant2 clamp none",
        0x09b7b64a1771a93c,
        0x3f82ac104a57ccc0,
    ),
    (
        "literal Variant2 clamp 1.0",
        0x8ff4808e9f5dc222,
        0x3f82ac104a57ccc0,
    ),
    (
        "literal Variant2 topology global",
        0x1dbd5a81d852eb96,
        0x3fac65f9fb64aaa0,
    ),
    (
        "literal Variant2 ring radius 3",
        0x1dbd5a81d852eb96,
        0x3fac65f9fb64aaa0,
    ),
    (
        "literal Variant2 draw per particle",
        0x76d3702deb806e0b,
        0x3f75aae568804500,
    ),
    (
        "literal Variant2 initial velocity uniform",
        0x015253e58b645672,
        0x3f9b05c8c1137dc0,
    ),
    (
        "literal Variant2 initial swarm extra",
        0x9f8a2de3c4f56526,
        0x3fac65f9fb64aaa0,
    ),
    (
        "literal Variant2 asynchronous",
        0x96ec4aead0952e19,
        0x3f94d826da648ae0,
    ),
    (
        "literal Variant2 synchronous",
        0x1dbd5a81d852eb96,
        0x3fac65f9fb64aaa0,
    ),
    (
        "literal Variant3 bounds clip",
        0x0d9662f0ae5a75ca,
        0x3fab13ac4d880aa0,
    ),
    (
        "literal Variant3 bounds clip_zero_velocity",
        0x0d9662f0ae5a75ca,
        0x3fab13ac4d880aa0,
    ),
    (
        "literal Variant3 bounds reflect",
        0x0d9662f0ae5a75ca,
        0x3fab13ac4d880aa0,
    ),
    (
        "literal Variant3 bounds random",
        0x0d9662f0ae5a75ca,
        0x3fab13ac4d880aa0,
    ),
    (
        "literal Variant3 clamp none",
        0x9c60ba790512696d,
        0x3f3820614d392800,
    ),
    (
        "literal Variant3 clamp 1.0",
        0x9c60ba790512696d,
        0x3f3820614d392800,
    ),
    (
        "literal Variant3 topology global",
        0x0d9662f0ae5a75ca,
        0x3fab13ac4d880aa0,
    ),
    (
        "literal Variant3 ring radius 3",
        0x0d9662f0ae5a75ca,
        0x3fab13ac4d880aa0,
    ),
    (
        "literal Variant3 draw per particle",
        0xc7d50a95ce9f3489,
        0x3fda7b90087a37ca,
    ),
    (
        "literal Variant3 initial velocity uniform",
        0x0e98cec7c2925347,
        0x3f6583950c885800,
    ),
    (
        "literal Variant3 initial swarm extra",
        0xf627fd4901eb35a0,
        0x3fab0be609a33d00,
    ),
    (
        "literal Variant3 asynchronous",
        0x282bfe5ca0e35e6a,
        0x3f00f5ef55acc000,
    ),
    (
        "literal Variant3 synchronous",
        0x0d9662f0ae5a75ca,
        0x3fab13ac4d880aa0,
    ),
    (
        "literal Nepso bounds clip",
        0x74998a023599e3a5,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal Nepso bounds clip_zero_velocity",
        0x74998a023599e3a5,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal Nepso bounds reflect",
        0x24340eb807f924ad,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal Nepso bounds random",
        0x71b2c223346655fe,
        0x3fc6a93375b44b14,
    ),
    (
        "literal Nepso clamp none",
        0x41617cd343527b7e,
        0x3fbc9603db547008,
    ),
    (
        "literal Nepso clamp 1.0",
        0x41617cd343527b7e,
        0x3fbc9603db547008,
    ),
    (
        "literal Nepso topology global",
        0x74998a023599e3a5,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal Nepso ring radius 3",
        0x74998a023599e3a5,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal Nepso draw per particle",
        0x5caba492e6d585f6,
        0x3fb0d263d314b380,
    ),
    (
        "literal Nepso initial velocity uniform",
        0x6f435cdabb7f0eb6,
        0x3fb82245b7b35368,
    ),
    (
        "literal Nepso initial swarm extra",
        0xb39c87da8cabcbc9,
        0x3fa40e72cb81f9d0,
    ),
    (
        "literal Nepso asynchronous",
        0x9f23d95bf98d1b9f,
        0x3fb4faaaef62a9e8,
    ),
    (
        "literal Nepso synchronous",
        0x74998a023599e3a5,
        0x3fa40e72cb81f9d0,
    ),
    (
        "paper-fit NEPSO e_best per particle",
        0x1cea1edcb9e412ce,
        0x3efbdb6d01230000,
    ),
    (
        "paper-fit NEPSO sampling around_entries",
        0xb617263f667cad39,
        0x3eb55ebfdbb80000,
    ),
    (
        "paper-fit NEPSO sampling bounding_box",
        0x9de19c925fdfc7c7,
        0x3f4354418674bc00,
    ),
    (
        "paper-fit NEPSO sampling entries",
        0x68bb373f695368ec,
        0x3ee53a074d420000,
    ),
    (
        "paper-fit NEPSO bandwidth scott",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit NEPSO bandwidth silverman",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit NEPSO bandwidth fixed 0.03",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit NEPSO when_full switch",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit NEPSO when_full keep",
        0x5eb5d67a2cfe33e5,
        0x3fca852446d70094,
    ),
    (
        "paper-fit NEPSO rule eq18",
        0xe909a90207b287b4,
        0x3f0009c5f468c000,
    ),
    (
        "paper-fit NEPSO rule eq17+ebest",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit NEPSO draw per particle",
        0x59c6da2faa01fc88,
        0x3fbad40202d393d8,
    ),
    (
        "paper-fit NEPSO synchronous",
        0xbabbebaa4f7c1ef1,
        0x3f35996d319bc800,
    ),
    (
        "paper-fit NEPSO asynchronous",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit NEPSO async e_best per particle",
        0x1cea1edcb9e412ce,
        0x3efbdb6d01230000,
    ),
    (
        "paper-fit NEPSO sync e_best per particle around",
        0xb6d2d46464e52a1a,
        0x3f24f1a8f3bc6000,
    ),
    (
        "paper-fit Canonical bounds clip",
        0x61608eb1e5491237,
        0x3fd49c9b82bb7644,
    ),
    (
        "paper-fit Canonical bounds clip_zero_velocity",
        0x65bc472a38061621,
        0x3fbd8eae0bae0330,
    ),
    (
        "paper-fit Canonical bounds reflect",
        0x926597d5ca4a4430,
        0x3fcd0412e5016a3c,
    ),
    (
        "paper-fit Canonical bounds random",
        0x4f7aa0426dd65203,
        0x3fd83beaadf1465c,
    ),
    (
        "paper-fit Canonical clamp none",
        0xf673cbcbb2624f83,
        0x3fc7482ab9fe7da0,
    ),
    (
        "paper-fit Canonical clamp 1.0",
        0x324098f48aea7aaf,
        0x3feec0ae3ea4723a,
    ),
    (
        "paper-fit Canonical topology global",
        0x1ce1316548488942,
        0x3fd50bbc783fc1a2,
    ),
    (
        "paper-fit Canonical ring radius 3",
        0x0df885c2cf430acd,
        0x3fcec19e8f2e0d1c,
    ),
    (
        "paper-fit Canonical draw per particle",
        0xc3b3cc798fb9cbaa,
        0x3fcf3526da00438c,
    ),
    (
        "paper-fit Canonical initial velocity uniform",
        0x926597d5ca4a4430,
        0x3fcd0412e5016a3c,
    ),
    (
        "paper-fit Canonical initial swarm extra",
        0x926597d5ca4a4430,
        0x3fcd0412e5016a3c,
    ),
    (
        "paper-fit Canonical asynchronous",
        0x926597d5ca4a4430,
        0x3fcd0412e5016a3c,
    ),
    (
        "paper-fit Canonical synchronous",
        0xe44c808c56ff8022,
        0x3fd47555ae4523bc,
    ),
    (
        "paper-fit Variant1 bounds clip",
        0xefe554a317fec23b,
        0x3f81327b339cba40,
    ),
    (
        "paper-fit Variant1 bounds clip_zero_velocity",
        0xad3faab9b227edd0,
        0x3f7186f0f80f3d00,
    ),
    (
        "paper-fit Variant1 bounds reflect",
        0x87a1d7972d56e009,
        0x3f8e8240b0dd2fc0,
    ),
    (
        "paper-fit Variant1 bounds random",
        0x1c0de4e16111b8fc,
        0x3fa23b10be3a7c00,
    ),
    (
        "paper-fit Variant1 clamp none",
        0x573bb80d6cc82604,
        0x3f8c7ec0c4509d40,
    ),
    (
        "paper-fit Variant1 clamp 1.0",
        0x40af6a6d011e5ffe,
        0x3f8fa3b7e4285cc0,
    ),
    (
        "paper-fit Variant1 topology global",
        0xf4e56d9e70ca0358,
        0x3f83f7edf9a0df00,
    ),
    (
        "paper-fit Variant1 ring radius 3",
        0xd9376505a7bc12d7,
        0x3f6d05f916b08600,
    ),
    (
        "paper-fit Variant1 draw per particle",
        0x5130bd3f8eba440d,
        0x3f56379b63924c00,
    ),
    (
        "paper-fit Variant1 initial velocity uniform",
        0x87a1d7972d56e009,
        0x3f8e8240b0dd2fc0,
    ),
    (
        "paper-fit Variant1 initial swarm extra",
        0x87a1d7972d56e009,
        0x3f8e8240b0dd2fc0,
    ),
    (
        "paper-fit Variant1 asynchronous",
        0x87a1d7972d56e009,
        0x3f8e8240b0dd2fc0,
    ),
    (
        "paper-fit Variant1 synchronous",
        0xd4e688c41a13a08b,
        0x3f6e645caeb9f800,
    ),
    (
        "paper-fit Variant2 bounds clip",
        0x3100b4090ca7af34,
        0x3fbc8efaa7bb7570,
    ),
    (
        "paper-fit Variant2 bounds clip_zero_velocity",
        0xef7291339d74c6a3,
        0x3fbe14aa193fa6e0,
    ),
    (
        "paper-fit Variant2 bounds reflect",
        0x1ce1316548488942,
        0x3fd50bbc783fc1a2,
    ),
    (
        "paper-fit Variant2 bounds random",
        0x4dbf1b9798b6688a,
        0x3fd2719fe8e2b55e,
    ),
    (
        "paper-fit Variant2 clamp none",
        0xae68646d47928614,
        0x3fde8be1329fefc8,
    ),
    (
        "paper-fit Variant2 clamp 1.0",
        0xf966c1c081a15816,
        0x3feeb84dd51582d0,
    ),
    (
        "paper-fit Variant2 topology global",
        0x1ce1316548488942,
        0x3fd50bbc783fc1a2,
    ),
    (
        "paper-fit Variant2 ring radius 3",
        0x1ce1316548488942,
        0x3fd50bbc783fc1a2,
    ),
    (
        "paper-fit Variant2 draw per particle",
        0x2e7bb18e7c00e1bb,
        0x3fb51236304f34d0,
    ),
    (
        "paper-fit Variant2 initial velocity uniform",
        0x1ce1316548488942,
        0x3fd50bbc783fc1a2,
    ),
    (
        "paper-fit Variant2 initial swarm extra",
        0x1ce1316548488942,
        0x3fd50bbc783fc1a2,
    ),
    (
        "paper-fit Variant2 asynchronous",
        0x1ce1316548488942,
        0x3fd50bbc783fc1a2,
    ),
    (
        "paper-fit Variant2 synchronous",
        0x5e2e8c907afd2a6e,
        0x3fb2c5b54d50d788,
    ),
    (
        "paper-fit Variant3 bounds clip",
        0x03d791a06c29c0d3,
        0x3ee3ee1de4f40000,
    ),
    (
        "paper-fit Variant3 bounds clip_zero_velocity",
        0x03d791a06c29c0d3,
        0x3ee3ee1de4f40000,
    ),
    (
        "paper-fit Variant3 bounds reflect",
        0x9c78a23fbbca4666,
        0x3f1e13c74a3d0000,
    ),
    (
        "paper-fit Variant3 bounds random",
        0x09ee4a053b83764c,
        0x3f152b1f01ab2000,
    ),
    (
        "paper-fit Variant3 clamp none",
        0xd9d44b130914cb59,
        0x3edc9ebe76000000,
    ),
    (
        "paper-fit Variant3 clamp 1.0",
        0xbc16c65a642424c6,
        0x3f0d0f125a8dc000,
    ),
    (
        "paper-fit Variant3 topology global",
        0x9c78a23fbbca4666,
        0x3f1e13c74a3d0000,
    ),
    (
        "paper-fit Variant3 ring radius 3",
        0x9c78a23fbbca4666,
        0x3f1e13c74a3d0000,
    ),
    (
        "paper-fit Variant3 draw per particle",
        0x6b6dfbcdf7484d0b,
        0x3fcd308e41a571e4,
    ),
    (
        "paper-fit Variant3 initial velocity uniform",
        0x9c78a23fbbca4666,
        0x3f1e13c74a3d0000,
    ),
    (
        "paper-fit Variant3 initial swarm extra",
        0x9c78a23fbbca4666,
        0x3f1e13c74a3d0000,
    ),
    (
        "paper-fit Variant3 asynchronous",
        0x9c78a23fbbca4666,
        0x3f1e13c74a3d0000,
    ),
    (
        "paper-fit Variant3 synchronous",
        0x10023b5f42fde697,
        0x3f530d6c4dcd1c00,
    ),
    (
        "paper-fit Nepso bounds clip",
        0x1692ce499b07b281,
        0x3ef578e303308000,
    ),
    (
        "paper-fit Nepso bounds clip_zero_velocity",
        0x1692ce499b07b281,
        0x3ef578e303308000,
    ),
    (
        "paper-fit Nepso bounds reflect",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit Nepso bounds random",
        0xff31c39b5304df17,
        0x3ebcfdbfc0d80000,
    ),
    (
        "paper-fit Nepso clamp none",
        0x46e7f11d5372bcd3,
        0x3f5b153b02063200,
    ),
    (
        "paper-fit Nepso clamp 1.0",
        0x1bc09290b75b4bc6,
        0x3f83661acb357540,
    ),
    (
        "paper-fit Nepso topology global",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit Nepso ring radius 3",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit Nepso draw per particle",
        0x59c6da2faa01fc88,
        0x3fbad40202d393d8,
    ),
    (
        "paper-fit Nepso initial velocity uniform",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit Nepso initial swarm extra",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit Nepso asynchronous",
        0xb62e2fc1dfe8948d,
        0x3ea0dcb633e00000,
    ),
    (
        "paper-fit Nepso synchronous",
        0xbabbebaa4f7c1ef1,
        0x3f35996d319bc800,
    ),
];

#[test]
fn every_solver_is_pinned_bit_for_bit() {
    let cases = cases();
    if std::env::var_os("NEPSO_PIN_PRINT").is_some() {
        for c in &cases {
            let (h, v) = run(c, 20_251_216);
            println!("    ({:?}, {:#018x}, {:#018x}),", c.label, h, v.to_bits());
        }
    }
    assert_eq!(
        cases.len(),
        PINNED.len(),
        "the case list and the pinned table differ in length"
    );
    let mut wrong = Vec::new();
    for (c, &(label, hash, value)) in cases.iter().zip(PINNED) {
        assert_eq!(c.label, label, "case order changed");
        let (h, v) = run(c, 20_251_216);
        if h != hash || v.to_bits() != value {
            wrong.push(format!(
                "{label}: hash {h:#018x} (pinned {hash:#018x}), best {v} (pinned {})",
                f64::from_bits(value)
            ));
        }
    }
    assert!(wrong.is_empty(), "changed outputs:\n{}", wrong.join("\n"));
}

/// The hash sees a change: a different seed gives a different hash on
/// every case (so the table pins something).
#[test]
fn the_hash_depends_on_the_run() {
    for c in cases().iter().take(8) {
        assert_ne!(run(c, 1).0, run(c, 2).0, "{}", c.label);
    }
}
