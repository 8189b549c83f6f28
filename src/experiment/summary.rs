//! `summary.csv`, the one owner of its format: per method of a scenario,
//! the statistics of its runs' final best values beside the paper's.
//!
//! ```text
//! method,runs,mean_best,std_best,median_best,min_best,max_best,mean_time_us[,paper_value,paper_time_us]
//! ```
//!
//! Written by `nepso run` and `nepso merge` ([`super::outputs`]); read by
//! the reports ([`crate::report::load`]). Empty cells are `None`.

use super::csv_text::field as csv_field;
use crate::optim::Direction;
use anyhow::{anyhow, bail, Context, Result};
use std::fmt::Write as _;
use std::path::Path;

/// The file's name in a results folder.
pub(crate) const FILE: &str = "summary.csv";

/// One method's line of `summary.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// Method label.
    pub method: String,
    /// Number of runs.
    pub runs: usize,
    /// Mean of the runs' final best values.
    pub mean_best: f64,
    /// Sample standard deviation (n - 1); `None` for a single run.
    pub std_best: Option<f64>,
    /// Median.
    pub median_best: f64,
    /// Smallest.
    pub min_best: f64,
    /// Largest.
    pub max_best: f64,
    /// Mean wall-clock time per run (µs), when timing is on.
    pub mean_time_us: Option<f64>,
    /// The paper's value, when the scenario gives one.
    pub paper_value: Option<f64>,
    /// The paper's time per run (µs), when given.
    pub paper_time_us: Option<f64>,
}

/// The summary of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Scenario name.
    pub name: String,
    /// Where the paper's values come from.
    pub paper_source: Option<String>,
    /// Whether lower or higher values are better.
    pub direction: Direction,
    /// One row per method.
    pub rows: Vec<SummaryRow>,
    /// The scenario's budget against the paper's, when it is not the
    /// paper's (`super::budget::budget_line`).
    pub budget: Option<String>,
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// The file's text.
pub(crate) fn summary_csv(summary: &Summary) -> String {
    let with_paper = summary.paper_source.is_some();
    let mut s =
        String::from("method,runs,mean_best,std_best,median_best,min_best,max_best,mean_time_us");
    s.push_str(if with_paper {
        ",paper_value,paper_time_us\n"
    } else {
        "\n"
    });
    for r in &summary.rows {
        let _ = write!(
            s,
            "{},{},{},{},{},{},{},{}",
            csv_field(&r.method),
            r.runs,
            r.mean_best,
            opt(r.std_best),
            r.median_best,
            r.min_best,
            r.max_best,
            opt(r.mean_time_us)
        );
        if with_paper {
            let _ = write!(s, ",{},{}", opt(r.paper_value), opt(r.paper_time_us));
        }
        s.push('\n');
    }
    s
}

fn cell(rec: &csv::StringRecord, idx: Option<usize>) -> Option<&str> {
    idx.and_then(|i| rec.get(i))
        .map(str::trim)
        .filter(|s| !s.is_empty())
}

fn num(file: &Path, line: usize, col: &str, s: Option<&str>) -> Result<Option<f64>> {
    match s {
        None => Ok(None),
        Some(t) => t.parse::<f64>().map(Some).map_err(|_| {
            anyhow!(
                "{}: line {line}: column {col}: not a number: {t:?}",
                file.display()
            )
        }),
    }
}

/// Parse the text of a `summary.csv` (`file` only names it in errors).
pub(crate) fn parse(file: &Path, text: &str) -> Result<Vec<SummaryRow>> {
    let mut rd = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let headers = rd
        .headers()
        .with_context(|| format!("{}: reading the header", file.display()))?
        .clone();
    let col = |name: &str| headers.iter().position(|h| h.trim() == name);
    let required = [
        "method",
        "runs",
        "mean_best",
        "median_best",
        "min_best",
        "max_best",
    ];
    for r in required {
        if col(r).is_none() {
            bail!(
                "{}: missing column {r:?} (header: {:?})",
                file.display(),
                headers
            );
        }
    }
    let mut rows = Vec::new();
    for (i, rec) in rd.records().enumerate() {
        let line = i + 2;
        let rec = rec.with_context(|| format!("{}: line {line}", file.display()))?;
        let need = |name: &str| -> Result<f64> {
            num(file, line, name, cell(&rec, col(name)))?
                .ok_or_else(|| anyhow!("{}: line {line}: column {name} is empty", file.display()))
        };
        let opt = |name: &str| num(file, line, name, cell(&rec, col(name)));
        let method = cell(&rec, col("method"))
            .ok_or_else(|| anyhow!("{}: line {line}: empty method", file.display()))?
            .to_string();
        let runs = cell(&rec, col("runs"))
            .and_then(|s| s.parse::<usize>().ok())
            .ok_or_else(|| anyhow!("{}: line {line}: runs is not a count", file.display()))?;
        rows.push(SummaryRow {
            method,
            runs,
            mean_best: need("mean_best")?,
            std_best: opt("std_best")?,
            median_best: need("median_best")?,
            min_best: need("min_best")?,
            max_best: need("max_best")?,
            mean_time_us: opt("mean_time_us")?,
            paper_value: opt("paper_value")?,
            paper_time_us: opt("paper_time_us")?,
        });
    }
    if rows.is_empty() {
        bail!("{}: no method rows", file.display());
    }
    Ok(rows)
}
