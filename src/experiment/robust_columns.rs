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

use super::scenario::LoadedScenario;
use super::setup::Experiment;
use super::store;
use crate::biped::robustness::{self, PerturbSpec};
use anyhow::{bail, Context, Result};
use std::fmt::Write;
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
    let path = dir.join("best-params.csv");
    let csv_text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(csv_text.as_bytes());
    let header: Vec<String> = rd.headers()?.iter().map(str::to_string).collect();
    let names = problem.parameter_names();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .with_context(|| format!("{}: no column `{n}`", path.display()))
        })
        .collect::<Result<_>>()?;
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !header[i].starts_with("robust_"))
        .collect();
    let branch = keep
        .iter()
        .position(|&i| header[i] == "branch")
        .context("no `branch` column")?;
    let cols = column_names(&spec);
    let mut out = String::new();
    let mut head: Vec<String> = keep.iter().map(|&i| header[i].clone()).collect();
    for (k, c) in cols.iter().enumerate() {
        head.insert(branch + 1 + k, c.clone());
    }
    out.push_str(&head.join(","));
    out.push('\n');
    for rec in rd.records() {
        let rec = rec?;
        let x: Vec<f64> = idx
            .iter()
            .map(|&i| rec[i].parse::<f64>().context("a parameter value"))
            .collect::<Result<_>>()?;
        let s = robustness::replay(problem, &x, &spec).summary();
        let mut row: Vec<String> = keep.iter().map(|&i| rec[i].to_string()).collect();
        let added = [
            format!("{}", s.eq28_fraction()),
            format!("{}", s.walk_fraction()),
            format!("{:?}", s.median),
        ];
        for (k, v) in added.into_iter().enumerate() {
            row.insert(branch + 1 + k, v);
        }
        // Method labels may hold commas: quote as the writer does.
        let row: Vec<String> = row
            .into_iter()
            .map(|f| {
                if f.contains(',') || f.contains('"') {
                    format!("\"{}\"", f.replace('"', "\"\""))
                } else {
                    f
                }
            })
            .collect();
        let _ = write!(out, "{}", row.join(","));
        out.push('\n');
    }
    store::write_atomic(&path, out.as_bytes())?;
    Ok(out)
}

/// Whether the `best-params.csv` at `path` holds robustness columns over
/// exactly the rows of `fresh` (a `best-params.csv` without them). A resumed
/// `nepso run` then keeps the file: the columns are a function of those
/// rows and the scenario seed, and rewriting it would lose them.
pub fn holds_robustness_of(path: &Path, fresh: &str) -> bool {
    let Ok(old) = std::fs::read_to_string(path) else {
        return false;
    };
    let (Some(old), Some(fresh)) = (base_cells(&old), base_cells(fresh)) else {
        return false;
    };
    old.1 && old.0 == fresh.0
}

/// The cells of a CSV without its `robust_*` columns, and whether it had any.
fn base_cells(text: &str) -> Option<(Vec<Vec<String>>, bool)> {
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(text.as_bytes());
    let rows: Vec<csv::StringRecord> = rd.records().collect::<Result<_, _>>().ok()?;
    let header = rows.first()?;
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !header[i].starts_with("robust_"))
        .collect();
    let had = keep.len() < header.len();
    let cells = rows
        .iter()
        .map(|r| {
            keep.iter()
                .map(|&i| r.get(i).unwrap_or("").to_string())
                .collect()
        })
        .collect();
    Some((cells, had))
}
