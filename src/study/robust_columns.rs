//! `nepso robustness DIR`: the robustness columns of a CPG search's
//! `best-params.csv`.
//!
//! Each method's best vector is replayed N times with every parameter
//! multiplied by `1 + R N(0, 1)` and clipped to its range
//! ([`crate::biped::robustness`]), each draw scored by the nominal fitness
//! of one episode (also for searches that optimised the robust objective).
//! Three columns are inserted after `branch` (replaced when present):
//! `robust_eq28_r<R>_n<N>`, `robust_walk_r<R>_n<N>` (fractions of the draws
//! in eq. 28, and in eq. 28 with torso_x > 0.5 m) and
//! `robust_median_fitness_r<R>_n<N>`. The draws are seeded by the scenario
//! seed, so the file is byte-identical on any number of threads.

use crate::biped::robustness::{self, PerturbSpec};
use crate::experiment::best_params::{self, BestParams};
use crate::experiment::scenario::LoadedScenario;
use crate::experiment::setup::Experiment;
use crate::experiment::store;
use anyhow::{bail, Context, Result};
use std::path::Path;

/// The column names for a setting.
pub fn column_names(spec: &PerturbSpec) -> [String; 3] {
    let tail = format!("r{}_n{}", spec.rel, spec.n);
    [
        format!("robust_eq28_{tail}"),
        format!("robust_walk_{tail}"),
        format!("robust_median_fitness_{tail}"),
    ]
}

/// The seed of the report's draws for a scenario seed.
pub fn report_seed(scenario_seed: u64) -> u64 {
    crate::seed::splitmix64(scenario_seed ^ crate::seed::fnv1a("robustness-columns"))
}

/// Rewrite `dir/best-params.csv` with the robustness columns (`n` draws at
/// relative size `rel`); returns the new text.
pub fn add_robustness_columns(dir: &Path, n: usize, rel: f64) -> Result<String> {
    // One writer per folder (a `nepso run` still writing `dir` refuses this).
    let _lock = crate::experiment::lock::FolderLock::acquire(dir)?;
    let scen = dir.join("scenario.toml");
    let text = std::fs::read_to_string(&scen)
        .with_context(|| format!("reading {} (a `nepso run` output folder?)", scen.display()))?;
    let loaded = LoadedScenario::from_text(&scen, text)?;
    let exp = Experiment::build(loaded)?;
    let Some(problem) = exp.problem.biped() else {
        bail!("{}: not a biped scenario", dir.display());
    };
    let spec = PerturbSpec {
        n,
        rel,
        seed: report_seed(exp.scenario().experiment.seed),
    };
    let path = dir.join(best_params::FILE);
    let mut file = BestParams::read(&path)?;
    let names = problem.parameter_names();
    if file.names != names {
        bail!(
            "{}: its parameter columns are not this robot's ({} of them, in order)",
            path.display(),
            names.len()
        );
    }
    file.robust_names = Some(column_names(&spec));
    for row in &mut file.rows {
        let s = robustness::replay(problem, &row.params, &spec).summary();
        row.robust = Some([s.eq28_fraction(), s.walk_fraction(), s.median]);
    }
    let out = file.to_csv();
    store::write_atomic(&path, out.as_bytes())?;
    Ok(out)
}
