//! The limits of a run's sizes (a method's swarm, generations, K and M, and
//! the dimension), owned here and checked by one function each for every
//! way a run is built: a scenario (`nepso run`, `nepso check`, sweeps;
//! `experiment::limits` calls these), the library's
//! [`super::build_solver`] and [`super::session::Session`], and so the
//! Python package, which builds its runs through `Session`. The messages
//! are the same words whichever way the run came
//! (`tests/limits_entry_points.rs`, `python/tests/test_limits.py`).
//!
//! Each size has a documented maximum (the table is in `docs/running.md`),
//! so that a typo such as `swarm = 10**12` is refused with the field named
//! instead of ending the process in a failed allocation (Rust aborts on
//! one; a Python interpreter cannot catch that). Within the maxima, sizes can
//! still multiply into more memory than the machine has, so
//! [`memory_over`] compares an estimate of one job with the machine's
//! physical memory; the scenario check (`experiment::limits`) adds the jobs
//! that run at once and the curve records.

use super::config::{Algorithm, MethodConfig};

/// Minimum of a method's `swarm` (a swarm needs a neighbour).
pub const MIN_SWARM: usize = 2;
/// Maximum of a method's `swarm`.
pub const MAX_SWARM: usize = 1_000_000;
/// Maximum of a method's `generations`.
pub const MAX_GENERATIONS: usize = 10_000_000;
/// Maximum of the dimension (a scenario's `problem.dimension`, the length
/// of a session's box).
pub const MAX_DIMENSION: usize = 100_000;
/// Maximum of NEPSO's sampling number `k`.
pub const MAX_K: usize = 100_000;
/// Maximum of NEPSO's repository size `m`.
pub const MAX_M: usize = 10_000_000;

/// Bytes held per `curves.csv` row while the outputs are assembled.
pub const CURVE_ROW_BYTES: f64 = 80.0;

/// The message for a size `v` above its maximum `max`: the same words for
/// every caller, which names the field itself.
pub fn over(v: usize, max: usize) -> String {
    format!("{v} is above the maximum {max} (see the limits in docs/running.md)")
}

/// The message for a size `v` below its minimum `min`.
pub fn under(v: usize, min: usize) -> String {
    format!("{v} is below the minimum {min} (see the limits in docs/running.md)")
}

/// `v` within `[min, max]`, else its message.
fn within(v: usize, min: usize, max: usize) -> Result<(), String> {
    if v < min {
        Err(under(v, min))
    } else if v > max {
        Err(over(v, max))
    } else {
        Ok(())
    }
}

/// One limit: the field, its range, and who checks it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limit {
    /// The field, as a method or a scenario names it.
    pub field: &'static str,
    /// The smallest value allowed.
    pub min: usize,
    /// The largest value allowed.
    pub max: usize,
}

/// The limits this module owns, for the docs and the tests that walk them.
pub const LIMITS: [Limit; 5] = [
    Limit {
        field: "swarm",
        min: MIN_SWARM,
        max: MAX_SWARM,
    },
    Limit {
        field: "generations",
        min: 1,
        max: MAX_GENERATIONS,
    },
    Limit {
        field: "k",
        min: 1,
        max: MAX_K,
    },
    Limit {
        field: "m",
        min: 1,
        max: MAX_M,
    },
    Limit {
        field: "dimension",
        min: 1,
        max: MAX_DIMENSION,
    },
];

/// The limit of `field`.
fn limit(field: &str) -> Limit {
    *LIMITS
        .iter()
        .find(|l| l.field == field)
        .expect("every checked field has a limit")
}

/// The sizes of method `m` against their limits: the first one out of
/// range, as (field, message). The one check of a method's sizes.
pub fn check_method(m: &MethodConfig) -> Result<(), (&'static str, String)> {
    let mut sizes = vec![("swarm", m.swarm), ("generations", m.generations)];
    sizes.extend(m.k.map(|k| ("k", k)));
    sizes.extend(m.m.map(|c| ("m", c)));
    for (field, v) in sizes {
        let l = limit(field);
        within(v, l.min, l.max).map_err(|msg| (field, msg))?;
    }
    Ok(())
}

/// The dimension against its limits. The one check of a dimension.
pub fn check_dimension(dim: usize) -> Result<(), String> {
    let l = limit("dimension");
    within(dim, l.min, l.max)
}

/// The bytes one job of `m` holds in `dim` dimensions over `asks`
/// generations, and the field that contributes most (`swarm`, `m`,
/// `dimension` or `generations`).
pub fn job_bytes(m: &MethodConfig, dim: usize, asks: f64) -> (f64, &'static str) {
    let (n, d) = (m.swarm as f64, dim as f64);
    let curve = asks * CURVE_ROW_BYTES;
    // Positions, velocities, personal bests, neighbourhood bests and the
    // batch handed to the problem: about five swarm-sized matrices.
    let swarm = 8.0 * 5.0 * n * d;
    let mut parts = vec![(swarm, "swarm"), (curve, "generations")];
    match m.algorithm {
        Algorithm::Nepso => {
            let k = m.k.unwrap_or(0) as f64;
            let cap = m.m.unwrap_or(0) as f64;
            parts.push((8.0 * (cap * (d + 1.0) + k * d), "m"));
        }
        // The covariance, its eigenvectors, the update and a scratch copy.
        Algorithm::Cmaes => parts.push((8.0 * 4.0 * d * d, "dimension")),
        _ => {}
    }
    let total = parts.iter().map(|p| p.0).sum();
    let field = parts
        .iter()
        .fold((0.0, "swarm"), |a, p| if p.0 > a.0 { *p } else { a })
        .1;
    (total, field)
}

/// When one job of `m` in `dim` dimensions over `asks` generations would
/// need more than the machine's physical memory: (the field to lower,
/// message). `None` when it fits or the memory cannot be read.
pub fn memory_over(m: &MethodConfig, dim: usize, asks: usize) -> Option<(&'static str, String)> {
    let have = machine_memory()?;
    let (bytes, field) = job_bytes(m, dim, asks as f64);
    (bytes > have).then(|| {
        (
            field,
            format!(
                "the run would need about {} of memory, more than this machine's {}; lower it",
                gib(bytes),
                gib(have)
            ),
        )
    })
}

/// The machine's physical memory in bytes (`MemTotal` of /proc/meminfo),
/// if it can be read. Read once per process: every `Session` checks it,
/// and reading the file cost tens of µs per Python `Optimizer`.
pub fn machine_memory() -> Option<f64> {
    static MEMORY: std::sync::OnceLock<Option<f64>> = std::sync::OnceLock::new();
    *MEMORY.get_or_init(|| {
        let text = std::fs::read_to_string("/proc/meminfo").ok()?;
        let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
        let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kib * 1024.0)
    })
}

/// Bytes as GiB with one decimal.
pub fn gib(bytes: f64) -> String {
    format!("{:.1} GiB", bytes / (1u64 << 30) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_size_is_named_with_its_range() {
        let base = MethodConfig::table5(Algorithm::Nepso);
        assert_eq!(check_method(&base), Ok(()));
        type Edit = fn(&mut MethodConfig, usize);
        let edits: [(Edit, &str); 4] = [
            (|m, v| m.swarm = v, "swarm"),
            (|m, v| m.generations = v, "generations"),
            (|m, v| m.k = Some(v), "k"),
            (|m, v| m.m = Some(v), "m"),
        ];
        for (edit, field) in edits {
            let l = limit(field);
            for (v, words) in [
                (l.max + 1, "is above the maximum"),
                (l.min - 1, "is below the minimum"),
            ] {
                let mut m = base.clone();
                edit(&mut m, v);
                let (f, msg) = check_method(&m).unwrap_err();
                assert_eq!(f, field);
                assert!(msg.contains(words), "{msg}");
            }
            // At either end is allowed.
            for v in [l.min, l.max] {
                let mut m = base.clone();
                edit(&mut m, v);
                assert_eq!(check_method(&m), Ok(()), "{field} = {v}");
            }
        }
        assert_eq!(check_dimension(MAX_DIMENSION), Ok(()));
        assert!(check_dimension(MAX_DIMENSION + 1)
            .unwrap_err()
            .starts_with("100001 is above the maximum 100000"));
        assert!(check_dimension(0)
            .unwrap_err()
            .starts_with("0 is below the minimum 1"));
    }

    #[test]
    fn a_job_larger_than_the_machine_is_refused() {
        let Some(have) = machine_memory() else {
            return;
        };
        assert!(have < 4e12, "this test assumes less than 4 TB of memory");
        let mut m = MethodConfig::table5(Algorithm::Canonical);
        assert_eq!(memory_over(&m, 10, 50), None);
        m.swarm = MAX_SWARM;
        // 1e6 particles x 1e5 dimensions x 40 bytes = 4 TB.
        let (field, msg) = memory_over(&m, MAX_DIMENSION, 50).unwrap();
        assert_eq!(field, "swarm");
        assert!(msg.contains("of memory"), "{msg}");
    }
}
