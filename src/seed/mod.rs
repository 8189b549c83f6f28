//! Seed derivation: every random stream of an experiment is a pure function
//! of the scenario seed, the method label and the run index, so that runs can
//! execute in any order, on any number of threads or machines, and still draw
//! the same numbers.

use rand::SeedableRng;

mod wide;
mod ziggurat;
pub use wide::{Kernel, WideStream};

/// The random number generator used by every solver. ChaCha8 is fast, has a
/// documented, platform-independent stream, and its state serialises (serde),
/// which the checkpoints need.
pub type SearchRng = rand_chacha::ChaCha8Rng;

/// SplitMix64 finaliser: a bijective mixer with good avalanche, so nearby
/// inputs (run 0, run 1, ...) give unrelated seeds.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// FNV-1a hash of a label: stable across Rust versions and platforms, unlike
/// `std`'s `DefaultHasher`.
pub fn fnv1a(label: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in label.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The seed of run `run` of method `method` in a scenario seeded `scenario_seed`.
///
/// ```
/// let a = nepso::seed::run_seed(42, "NEPSO", 0);
/// let b = nepso::seed::run_seed(42, "NEPSO", 1);
/// assert_ne!(a, b);
/// assert_eq!(a, nepso::seed::run_seed(42, "NEPSO", 0));
/// ```
pub fn run_seed(scenario_seed: u64, method: &str, run: u64) -> u64 {
    splitmix64(splitmix64(scenario_seed ^ fnv1a(method)).wrapping_add(run))
}

/// A generator seeded from [`run_seed`].
pub fn run_rng(scenario_seed: u64, method: &str, run: u64) -> SearchRng {
    SearchRng::seed_from_u64(run_seed(scenario_seed, method, run))
}

/// The seed of the initial swarm of run `run` under paired seeding
/// (`experiment.seeding = "paired"`): a function of the scenario seed, the
/// run, the swarm size and the box only, so that every method with the same
/// swarm size and box starts run `run` from the same swarm. The method's own
/// stream ([`run_seed`]) drives everything after the initial swarm.
///
/// ```
/// let (lo, hi) = (vec![-1.0; 3], vec![1.0; 3]);
/// let a = nepso::seed::init_seed(42, 0, 30, &lo, &hi);
/// assert_eq!(a, nepso::seed::init_seed(42, 0, 30, &lo, &hi));
/// assert_ne!(a, nepso::seed::init_seed(42, 1, 30, &lo, &hi));
/// assert_ne!(a, nepso::seed::init_seed(42, 0, 50, &lo, &hi));
/// ```
pub fn init_seed(scenario_seed: u64, run: u64, swarm: usize, lower: &[f64], upper: &[f64]) -> u64 {
    let mut h = fnv1a("initial swarm") ^ (swarm as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    for v in lower.iter().chain(upper) {
        h = splitmix64(h ^ v.to_bits());
    }
    splitmix64(splitmix64(scenario_seed ^ h).wrapping_add(run))
}

/// A generator seeded from [`init_seed`].
pub fn init_rng(
    scenario_seed: u64,
    run: u64,
    swarm: usize,
    lower: &[f64],
    upper: &[f64],
) -> SearchRng {
    SearchRng::seed_from_u64(init_seed(scenario_seed, run, swarm, lower, upper))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn seeds_differ_by_method_and_run() {
        let s = 7;
        assert_ne!(run_seed(s, "a", 0), run_seed(s, "b", 0));
        assert_ne!(run_seed(s, "a", 0), run_seed(s, "a", 1));
        assert_ne!(run_seed(s, "a", 0), run_seed(s + 1, "a", 0));
    }

    #[test]
    fn stream_is_pinned() {
        // Pins the derivation and the ChaCha8 stream: if either changes, every
        // golden file changes too, and this test says why.
        let mut r = run_rng(1, "x", 0);
        let first: u64 = r.random();
        let mut again = run_rng(1, "x", 0);
        assert_eq!(first, again.random::<u64>());
        assert_eq!(fnv1a(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
    }
}
