//! `curves.csv`, the one owner of its format: one row per (method, run,
//! generation) with the best value so far (and, for the biped, its
//! fitness branch).
//!
//! ```text
//! method,run,generation,evaluations,best_fitness[,branch]
//! ```
//!
//! Written by `nepso run` and `nepso merge` ([`super::outputs`]); read by
//! the report page ([`crate::report::page`]).

use super::csv_text::field as csv_field;
use super::store::RunRecord;
use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::path::Path;

/// The file's name in a results folder.
pub(crate) const FILE: &str = "curves.csv";

/// `curves.csv`: one row per (method, run, generation), best so far.
pub(crate) fn curves_csv(records: &[RunRecord], with_branch: bool) -> String {
    let mut s = String::from("method,run,generation,evaluations,best_fitness");
    s.push_str(if with_branch { ",branch\n" } else { "\n" });
    for r in records {
        let m = csv_field(&r.method);
        for row in &r.curve {
            // `{}` of f64 is the shortest string that parses back to the same
            // value: byte-stable and lossless.
            let _ = write!(
                s,
                "{m},{},{},{},{}",
                r.run, row.generation, row.evaluations, row.best_fitness
            );
            if with_branch {
                s.push(',');
                s.push_str(&csv_field(row.branch.as_deref().unwrap_or("")));
            }
            s.push('\n');
        }
    }
    s
}

/// One row of the file.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CurvesRow {
    /// The method's label.
    pub method: String,
    /// The run.
    pub run: usize,
    /// Generations completed.
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Best value so far.
    pub best_fitness: f64,
    /// The best's branch, when the file has the column.
    pub branch: Option<String>,
}

/// Read the file at `path`.
pub(crate) fn read(path: &Path) -> Result<Vec<CurvesRow>> {
    let mut rd =
        csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    let header: Vec<String> = rd.headers()?.iter().map(String::from).collect();
    let with_branch = match header.len() {
        5 => false,
        6 => true,
        _ => anyhow::bail!(
            "{}: not a curves.csv: {} columns (method, run, generation, evaluations, \
             best_fitness and perhaps branch)",
            path.display(),
            header.len()
        ),
    };
    let mut rows = Vec::new();
    for (i, rec) in rd.records().enumerate() {
        let line = i + 2;
        let rec = rec.with_context(|| format!("{}: line {line}", path.display()))?;
        let bad = |col: &str| format!("{}: line {line}, column `{col}`", path.display());
        rows.push(CurvesRow {
            method: rec[0].to_string(),
            run: rec[1].parse().with_context(|| bad("run"))?,
            generation: rec[2].parse().with_context(|| bad("generation"))?,
            evaluations: rec[3].parse().with_context(|| bad("evaluations"))?,
            best_fitness: rec[4].parse().with_context(|| bad("best_fitness"))?,
            branch: with_branch.then(|| rec[5].to_string()),
        });
    }
    Ok(rows)
}
