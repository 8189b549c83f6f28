//! The Markdown text of a report: one table per folder, then one
//! cross-table per test function (rows = folders, i.e. interpretations).

use super::format::{competition_ranks, opt4, sig4};
use super::load::FolderResult;
use std::fmt::Write as _;

/// What the report treats specially.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// The label of the method whose rank is asked about ("NEPSO best?").
    pub focus: String,
    /// A method "solves" Sphere when its mean best is below this.
    pub solved_threshold: f64,
    /// Test functions for which "solved" is reported (the paper claims it
    /// only for Sphere, whose optimum value is 0).
    pub solved_functions: Vec<String>,
}

impl Default for ReportOptions {
    fn default() -> Self {
        Self {
            focus: "NEPSO".to_string(),
            solved_threshold: 1e-8,
            solved_functions: vec!["sphere".to_string()],
        }
    }
}

/// Ranks by mean best among the paper's methods (context rows: `None`);
/// rank 1 is the smallest mean, or the largest for a maximised problem.
fn paper_ranks(f: &FolderResult) -> Vec<Option<usize>> {
    let rows = &f.rows;
    let idx: Vec<usize> = (0..rows.len()).filter(|&i| !rows[i].is_context()).collect();
    let sign = if f.maximise { -1.0 } else { 1.0 };
    let vals: Vec<f64> = idx.iter().map(|&i| sign * rows[i].mean_best).collect();
    let ranks = competition_ranks(&vals);
    let mut out = vec![None; rows.len()];
    for (k, &i) in idx.iter().enumerate() {
        out[i] = Some(ranks[k]);
    }
    out
}

fn interp_text(f: &FolderResult) -> String {
    if f.interpretation.is_empty() {
        "defaults".to_string()
    } else {
        f.interpretation
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn problem_text(f: &FolderResult) -> String {
    match (&f.function, f.dimension) {
        (Some(fun), Some(d)) => format!("{fun} {d}-D"),
        (Some(fun), None) => fun.clone(),
        _ => "(no test function)".to_string(),
    }
}

fn solved_applies(f: &FolderResult, o: &ReportOptions) -> bool {
    f.function
        .as_ref()
        .is_some_and(|fun| o.solved_functions.iter().any(|s| s == fun))
}

fn focus_rank(f: &FolderResult, o: &ReportOptions) -> Option<(usize, usize)> {
    let ranks = paper_ranks(f);
    let n = f.rows.iter().filter(|r| !r.is_context()).count();
    f.rows
        .iter()
        .position(|r| r.method == o.focus)
        .and_then(|i| ranks[i])
        .map(|r| (r, n))
}

fn solved_by(f: &FolderResult, o: &ReportOptions) -> Vec<String> {
    f.rows
        .iter()
        .filter(|r| r.mean_best < o.solved_threshold)
        .map(|r| r.method.clone())
        .collect()
}

fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// The per-folder section.
fn folder_section(out: &mut String, f: &FolderResult, o: &ReportOptions) {
    let _ = writeln!(out, "### {}\n", f.name);
    if let Some(d) = &f.description {
        let _ = writeln!(out, "{d}\n");
    }
    let _ = writeln!(
        out,
        "Folder `{}`; problem {}; interpretation: {}.\n",
        f.dir.display(),
        problem_text(f),
        interp_text(f)
    );
    let solved = solved_applies(f, o);
    let mut head = String::from(
        "| rank | method | runs | mean best | std | median | min | max | mean time µs | paper value | paper time µs |",
    );
    let mut rule = String::from("|---|---|---|---|---|---|---|---|---|---|---|");
    if solved {
        head.push_str(" solved |");
        rule.push_str("---|");
    }
    if let Some((h, _)) = &f.robust {
        let _ = write!(head, " {h} |");
        rule.push_str("---|");
    }
    let _ = writeln!(out, "{head}\n{rule}");
    let ranks = paper_ranks(f);
    for (r, rank) in f.rows.iter().zip(&ranks) {
        let rank = rank.map_or_else(|| "ctx".to_string(), |k| k.to_string());
        let _ = write!(
            out,
            "| {rank} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.method,
            r.runs,
            sig4(r.mean_best),
            opt4(r.std_best),
            sig4(r.median_best),
            sig4(r.min_best),
            sig4(r.max_best),
            opt4(r.mean_time_us),
            opt4(r.paper_value),
            opt4(r.paper_time_us),
        );
        if solved {
            let _ = write!(out, " {} |", yes_no(r.mean_best < o.solved_threshold));
        }
        if let Some((_, cells)) = &f.robust {
            let c = cells
                .iter()
                .find(|(m, _)| *m == r.method)
                .map_or("–", |(_, c)| c.as_str());
            let _ = write!(out, " {c} |");
        }
        out.push('\n');
    }
    out.push('\n');
    match focus_rank(f, o) {
        Some((k, n)) => {
            let best: Vec<&str> = f
                .rows
                .iter()
                .zip(&ranks)
                .filter(|(_, k)| **k == Some(1))
                .map(|(r, _)| r.method.as_str())
                .collect();
            let _ = writeln!(
                out,
                "- {} best? **{}** (rank {k} of {n} by mean best; first: {})",
                o.focus,
                yes_no(k == 1),
                best.join(", ")
            );
        }
        None => {
            let _ = writeln!(out, "- {} best? – (no row {:?})", o.focus, o.focus);
        }
    }
    if solved {
        let s = solved_by(f, o);
        let _ = writeln!(
            out,
            "- solved (mean best < {}): {}",
            sig4(o.solved_threshold),
            if s.is_empty() {
                "none".to_string()
            } else {
                s.join(", ")
            }
        );
    }
    out.push('\n');
}

/// The cross-table of the folders that share one test function.
fn cross_table(out: &mut String, group: &[&FolderResult], o: &ReportOptions) {
    let mut methods: Vec<String> = Vec::new();
    for f in group {
        for r in &f.rows {
            if !methods.contains(&r.method) {
                methods.push(r.method.clone());
            }
        }
    }
    let solved = group.iter().any(|f| solved_applies(f, o));
    let _ = write!(out, "| folder | interpretation |");
    for m in &methods {
        // Short headers: the context label becomes a star (explained above).
        let _ = write!(out, " {} |", m.replace(" (not in paper)", "*"));
    }
    let _ = write!(out, " {} rank | {} ranks first |", o.focus, o.focus);
    if solved {
        let _ = write!(out, " solved (< {}) |", sig4(o.solved_threshold));
    }
    out.push('\n');
    let cols = methods.len() + 4 + usize::from(solved);
    let _ = writeln!(out, "|{}", "---|".repeat(cols));
    // The paper's row, from the summary's paper_value column (first folder
    // that has one for the method), so it is never typed by hand either.
    let paper: Vec<Option<f64>> = methods
        .iter()
        .map(|m| {
            group
                .iter()
                .flat_map(|f| f.rows.iter())
                .find(|r| &r.method == m && r.paper_value.is_some())
                .and_then(|r| r.paper_value)
        })
        .collect();
    if paper.iter().any(Option::is_some) {
        let _ = write!(out, "| **paper** | (as printed) |");
        for p in &paper {
            let _ = write!(out, " {} |", opt4(*p));
        }
        let _ = write!(out, " – | – |");
        if solved {
            let _ = write!(out, " – |");
        }
        out.push('\n');
    }
    for f in group {
        let ranks = paper_ranks(f);
        let _ = write!(out, "| {} | {} |", f.name, interp_text(f));
        for m in &methods {
            let cell = match f.rows.iter().position(|r| &r.method == m) {
                Some(i) if ranks[i] == Some(1) => format!("**{}**", sig4(f.rows[i].mean_best)),
                Some(i) => sig4(f.rows[i].mean_best),
                None => "–".to_string(),
            };
            let _ = write!(out, " {cell} |");
        }
        match focus_rank(f, o) {
            Some((k, n)) => {
                let _ = write!(out, " {k}/{n} | {} |", yes_no(k == 1));
            }
            None => {
                let _ = write!(out, " – | – |");
            }
        }
        if solved {
            let s = solved_by(f, o);
            let _ = write!(
                out,
                " {} |",
                if s.is_empty() {
                    "none".to_string()
                } else {
                    s.join(", ")
                }
            );
        }
        out.push('\n');
    }
    out.push('\n');
}

/// The whole report: cross-tables first (the summary a reader wants),
/// then the per-folder details.
pub fn render(folders: &[FolderResult], o: &ReportOptions) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<!-- generated by `nepso report`; do not edit by hand -->\n"
    );
    let _ = writeln!(
        out,
        "Numbers: 4 significant digits. Rank: by mean best among the paper's methods \
         (rows labelled \"not in paper\" are context, unranked; equal means share a rank). \
         Bold: the first of each row. A star: not in the paper. Solved: mean best < {} (only for {}).\n",
        sig4(o.solved_threshold),
        o.solved_functions.join(", ")
    );
    // Group by problem, in order of first appearance.
    let mut keys: Vec<String> = Vec::new();
    for f in folders {
        let k = problem_text(f);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let _ = writeln!(out, "## Cross-tables (mean best over runs)\n");
    for k in &keys {
        let group: Vec<&FolderResult> = folders.iter().filter(|f| &problem_text(f) == k).collect();
        let _ = writeln!(out, "### {k}\n");
        cross_table(&mut out, &group, o);
    }
    let _ = writeln!(out, "## Per folder\n");
    for f in folders {
        folder_section(&mut out, f, o);
    }
    out
}
