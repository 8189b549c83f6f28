//! The upper limits of a scenario's size fields, and a check of the memory a
//! run would need against the machine's.
//!
//! Each size field has a documented maximum (the constants below; the table
//! is in `docs/running.md`). Within the maxima, sizes can still multiply into
//! more memory than the machine has (a swarm of a million particles in a
//! hundred thousand dimensions), so [`check`] also estimates the memory of
//! the largest jobs running at once (one per core) and of the records that
//! `curves.csv` is assembled from, and refuses a scenario that would need
//! more than the machine's physical memory. Every error names the field to
//! lower.

use crate::optim::limits::{check_dimension, check_method, over, under};
pub use crate::optim::limits::{
    gib, job_bytes, machine_memory, CURVE_ROW_BYTES, MAX_DIMENSION, MAX_GENERATIONS, MAX_K, MAX_M,
    MAX_SWARM,
};

/// Maximum of `experiment.runs` (this module owns the run count's limits).
pub const MAX_RUNS: usize = 1_000_000;
/// Maximum of the biped's episode length in steps, `biped.sim.t_pre /
/// biped.sim.dt` (checked by [`crate::biped::SimConfig::steps_over`]).
pub const MAX_EPISODE_STEPS: f64 = crate::biped::config::MAX_EPISODE_STEPS;

/// A size out of range: where it is (`table`, `key`) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitError {
    /// The table of the field, e.g. `methods[1]`.
    pub table: String,
    /// The field.
    pub key: &'static str,
    /// What is wrong and what is allowed.
    pub message: String,
}

fn at(table: impl Into<String>, key: &'static str, message: String) -> LimitError {
    LimitError {
        table: table.into(),
        key,
        message,
    }
}

/// What a scenario's sizes are, for [`check`]: the run count, the test
/// function's dimension (`None` for the biped, whose configuration is
/// given), the methods and the options.
#[derive(Debug, Clone, Copy)]
pub struct Sizes<'a> {
    /// `experiment.runs`.
    pub runs: usize,
    /// `problem.dimension` of a test function.
    pub dimension: Option<usize>,
    /// The `[biped]` table.
    pub biped: Option<&'a crate::biped::BipedConfig>,
    /// The methods.
    pub methods: &'a [crate::optim::MethodConfig],
    /// `[interpretation]`.
    pub options: &'a crate::optim::SwarmOptions,
}

/// Check every size field against its limits (each by its owner), then the
/// memory the run would need against the machine's.
pub fn check(sc: Sizes<'_>) -> Result<(), LimitError> {
    let runs = sc.runs;
    if runs == 0 {
        return Err(at("experiment", "runs", under(runs, 1)));
    }
    if runs > MAX_RUNS {
        return Err(at("experiment", "runs", over(runs, MAX_RUNS)));
    }
    let dim = match (sc.dimension, sc.biped) {
        (Some(d), _) => {
            check_dimension(d).map_err(|msg| at("problem", "dimension", msg))?;
            d
        }
        (None, b) => {
            if let Some(msg) = b.and_then(|b| b.sim.steps_over()) {
                return Err(at("biped.sim", "t_pre", msg));
            }
            crate::cpg::params::DIM
        }
    };
    for (i, m) in sc.methods.iter().enumerate() {
        check_method(m).map_err(|(field, msg)| at(format!("methods[{i}]"), field, msg))?;
    }
    let Some(have) = machine_memory() else {
        return Ok(());
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get()) as f64;
    let runs = runs as f64;
    // The largest job, times the jobs that run at once (one per core).
    let mut worst: Option<(usize, f64, &'static str)> = None;
    let mut records = 0.0;
    for (i, m) in sc.methods.iter().enumerate() {
        let asks = sc.options.total_asks(m.generations) as f64;
        records += runs * asks * CURVE_ROW_BYTES;
        let (bytes, field) = job_bytes(m, dim, asks);
        if worst.is_none_or(|w| bytes > w.1) {
            worst = Some((i, bytes, field));
        }
    }
    let jobs_at_once = cores.min(runs * sc.methods.len() as f64);
    if let Some((i, bytes, field)) = worst {
        let need = bytes * jobs_at_once + records;
        if need > have {
            let (table, key) = if records > bytes * jobs_at_once {
                ("experiment".to_string(), "runs")
            } else if field == "dimension" {
                ("problem".to_string(), "dimension")
            } else {
                (format!("methods[{i}]"), field)
            };
            return Err(at(
                table,
                key,
                format!(
                    "the run would need about {} of memory ({} job(s) at once of about {} each, \
                     and {} of curve records for {} runs), more than this machine's {}; lower it",
                    gib(need),
                    jobs_at_once,
                    gib(bytes),
                    gib(records),
                    sc.runs,
                    gib(have)
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::scenario::{LoadedScenario, ScenarioError};
    use std::path::Path;

    const TEXT: &str = "[experiment]\nname = \"x\"\nseed = 1\nruns = 2\n\n[problem]\nkind = \"function\"\nfunction = \"sphere\"\ndimension = 3\n\n[[methods]]\nname = \"a\"\nalgorithm = \"nepso\"\nswarm = 4\ngenerations = 5\nk = 2\nm = 10\n";

    fn err(edit: (&str, &str)) -> ScenarioError {
        LoadedScenario::from_text(Path::new("s.toml"), TEXT.replace(edit.0, edit.1)).unwrap_err()
    }

    #[test]
    fn each_size_field_has_a_minimum_and_a_maximum() {
        assert!(LoadedScenario::from_text(Path::new("s.toml"), TEXT.into()).is_ok());
        for (from, to, field, said) in [
            (
                "runs = 2",
                "runs = 1000001",
                "experiment.runs",
                "1000001 is above the maximum 1000000",
            ),
            (
                "runs = 2",
                "runs = 0",
                "experiment.runs",
                "0 is below the minimum 1",
            ),
            (
                "dimension = 3",
                "dimension = 100000000",
                "problem.dimension",
                "above the maximum",
            ),
            (
                "dimension = 3",
                "dimension = 0",
                "problem.dimension",
                "below the minimum 1",
            ),
            (
                "swarm = 4",
                "swarm = 10000000000",
                "methods[0].swarm",
                "above the maximum",
            ),
            (
                "swarm = 4",
                "swarm = 1",
                "methods[0].swarm",
                "1 is below the minimum 2",
            ),
            (
                "generations = 5",
                "generations = 10000001",
                "methods[0].generations",
                "above the maximum",
            ),
            (
                "generations = 5",
                "generations = 0",
                "methods[0].generations",
                "below the minimum 1",
            ),
            ("k = 2", "k = 100001", "methods[0].k", "above the maximum"),
            ("k = 2", "k = 0", "methods[0].k", "below the minimum 1"),
            (
                "m = 10",
                "m = 10000001",
                "methods[0].m",
                "above the maximum",
            ),
            ("m = 10", "m = 0", "methods[0].m", "below the minimum 1"),
        ] {
            let e = err((from, to));
            assert_eq!(e.field, field, "{e}");
            assert!(e.message.contains(said), "{e}");
            assert!(e.line.is_some(), "{e}");
        }
    }

    #[test]
    fn sizes_within_the_maxima_can_still_need_too_much_memory() {
        let Some(have) = machine_memory() else {
            return;
        };
        assert!(have < 4e12, "this test assumes less than 4 TB of memory");
        // 1e6 particles x 1e5 dimensions x 40 bytes = 4 TB.
        let e2 = LoadedScenario::from_text(
            Path::new("s.toml"),
            TEXT.replace("dimension = 3", "dimension = 100000")
                .replace("swarm = 4", "swarm = 1000000"),
        )
        .unwrap_err();
        assert_eq!(e2.field, "methods[0].swarm", "{e2}");
        assert!(e2.message.contains("of memory"), "{e2}");
        // CMA-ES: the covariance is dimension^2.
        let cma = TEXT
            .replace("algorithm = \"nepso\"", "algorithm = \"cmaes\"")
            .replace("k = 2\nm = 10\n", "")
            .replace("dimension = 3", "dimension = 100000");
        let e = LoadedScenario::from_text(Path::new("s.toml"), cma).unwrap_err();
        assert_eq!(e.field, "problem.dimension", "{e}");
        // Many runs of many generations: the curve records.
        let long = TEXT
            .replace("runs = 2", "runs = 1000000")
            .replace("generations = 5", "generations = 10000000");
        let e = LoadedScenario::from_text(Path::new("s.toml"), long).unwrap_err();
        assert_eq!(e.field, "experiment.runs", "{e}");
    }

    #[test]
    fn long_episodes_are_refused() {
        let text = "[experiment]\nname = \"x\"\nseed = 1\nruns = 1\n\n[problem]\nkind = \"biped\"\n\n[biped.sim]\nt_pre = 1e9\n\n[[methods]]\nname = \"a\"\nalgorithm = \"random\"\nswarm = 4\ngenerations = 5\n";
        let e = LoadedScenario::from_text(Path::new("b.toml"), text.into()).unwrap_err();
        assert_eq!(e.field, "biped.sim.t_pre", "{e}");
        assert!(e.message.contains("steps"), "{e}");
    }
}
