//! The upper limits of a run's sizes, checked in one place for every way a
//! run is built: a scenario (`nepso run`, `nepso check`, sweeps), the
//! library's [`super::build_solver`] and [`super::session::Session`], and
//! so the Python package, which builds its runs through `Session`.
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

/// The first size of `m` above its maximum, as (field, message).
pub fn method_over(m: &MethodConfig) -> Option<(&'static str, String)> {
    if m.swarm > MAX_SWARM {
        return Some(("swarm", over(m.swarm, MAX_SWARM)));
    }
    if m.generations > MAX_GENERATIONS {
        return Some(("generations", over(m.generations, MAX_GENERATIONS)));
    }
    if let Some(k) = m.k.filter(|&k| k > MAX_K) {
        return Some(("k", over(k, MAX_K)));
    }
    if let Some(cap) = m.m.filter(|&c| c > MAX_M) {
        return Some(("m", over(cap, MAX_M)));
    }
    None
}

/// The message when `dim` is above [`MAX_DIMENSION`].
pub fn dimension_over(dim: usize) -> Option<String> {
    (dim > MAX_DIMENSION).then(|| over(dim, MAX_DIMENSION))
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
    fn each_size_is_named_with_its_maximum() {
        let base = MethodConfig::table5(Algorithm::Nepso);
        assert_eq!(method_over(&base), None);
        type Edit = fn(&mut MethodConfig);
        let cases: [(Edit, &str); 4] = [
            (|m| m.swarm = MAX_SWARM + 1, "swarm"),
            (|m| m.generations = MAX_GENERATIONS + 1, "generations"),
            (|m| m.k = Some(MAX_K + 1), "k"),
            (|m| m.m = Some(MAX_M + 1), "m"),
        ];
        for (edit, field) in cases {
            let mut m = base.clone();
            edit(&mut m);
            let (f, msg) = method_over(&m).unwrap();
            assert_eq!(f, field);
            assert!(msg.contains("is above the maximum"), "{msg}");
        }
        // At the maximum is allowed.
        let mut m = base.clone();
        m.swarm = MAX_SWARM;
        assert_eq!(method_over(&m), None);
        assert!(dimension_over(MAX_DIMENSION).is_none());
        assert!(dimension_over(MAX_DIMENSION + 1)
            .unwrap()
            .starts_with("100001 is above the maximum 100000"));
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
