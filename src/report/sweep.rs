//! `nepso report --sweep DIR...`: Markdown from the CSVs of `nepso sweep`
//! (`readings.csv`, `sweep.csv`, `sensitivity.csv`), for the study page.
//!
//! * the best readings by fit, with each claim (holds or not, and its
//!   paired p-value), printing only the fields that differ between them
//!   (the fields they share are listed once above the table);
//! * for `base` and the best reading: every method's mean beside the
//!   paper's, and the reference method's paired difference to it;
//! * the sensitivity: how far each axis moves the median fit.

use super::format::sig4;
use super::load::CsvTable as Table;
use anyhow::{bail, Result};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

fn num_cell(s: &str) -> String {
    s.parse::<f64>().map(sig4).unwrap_or_else(|_| s.to_string())
}

fn p_cell(s: &str) -> String {
    match s.parse::<f64>() {
        Ok(p) if p < 0.001 => "<0.001".into(),
        Ok(p) => format!("{p:.3}"),
        Err(_) => "–".into(),
    }
}

/// The Markdown of one sweep folder: the `top` best readings.
pub fn sweep_markdown(dir: &Path, top: usize) -> Result<String> {
    let readings = Table::load(&dir.join("readings.csv"))?;
    let (c_rank, c_name, c_fit, c_held) = (
        readings.col("rank")?,
        readings.col("reading")?,
        readings.col("fit")?,
        readings.col("claims_held")?,
    );
    let axes: Vec<usize> = (c_name + 1..c_fit).collect();
    let claims: Vec<(usize, usize)> = (c_held + 1..readings.header.len())
        .step_by(2)
        .map(|i| (i, i + 1))
        .collect();
    let mut shown: Vec<&Vec<String>> = readings.rows.iter().take(top).collect();
    if let Some(b) = readings.rows.iter().find(|r| r[c_name] == "base") {
        if !shown.iter().any(|r| r[c_name] == "base") {
            shown.push(b);
        }
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "#### {}: the {} best readings by fit, and `base`\n",
        dir.display(),
        top
    );
    // Fields every shown non-base reading shares are printed once.
    let non_base: Vec<&&Vec<String>> = shown.iter().filter(|r| r[c_name] != "base").collect();
    let common: Vec<usize> = axes
        .iter()
        .copied()
        .filter(|&a| {
            non_base.len() > 1
                && !non_base[0][a].is_empty()
                && non_base.iter().all(|r| r[a] == non_base[0][a])
        })
        .collect();
    if !common.is_empty() {
        let list: Vec<String> = common
            .iter()
            .map(|&a| format!("`{}={}`", readings.header[a], non_base[0][a]))
            .collect();
        let _ = writeln!(
            s,
            "Common to the readings below (not `base`): {}.\n",
            list.join(", ")
        );
    }
    let varying: Vec<usize> = axes
        .iter()
        .copied()
        .filter(|a| !common.contains(a))
        .collect();
    let mut head = vec!["rank".to_string(), "fit".into(), "claims".into()];
    for &(c, _) in &claims {
        head.push(format!("{} (p)", readings.header[c]));
    }
    head.push("the other fields".into());
    let _ = writeln!(s, "| {} |", head.join(" | "));
    let _ = writeln!(s, "|{}", "---|".repeat(head.len()));
    for r in &shown {
        let mut cells = vec![r[c_rank].clone(), num_cell(&r[c_fit]), r[c_held].clone()];
        for &(c, p) in &claims {
            let mark = if r[c] == "true" { "yes" } else { "no" };
            let pv = p_cell(&r[p]);
            cells.push(if pv == "–" {
                mark.to_string()
            } else {
                format!("{mark} ({pv})")
            });
        }
        let fields: Vec<String> = varying
            .iter()
            .filter(|&&a| !r[a].is_empty())
            .map(|&a| {
                format!(
                    "{}={}",
                    readings.header[a].replace("interpretation.", ""),
                    r[a]
                )
            })
            .collect();
        cells.push(if r[c_name] == "base" {
            "`base`: the scenarios as they are".into()
        } else if fields.is_empty() {
            "–".into()
        } else {
            fields.join(", ")
        });
        let _ = writeln!(s, "| {} |", cells.join(" | "));
    }
    s.push('\n');
    Ok(s)
}

/// Every method's mean under readings `a` and `b` beside the paper's, with
/// the reference method's paired difference (p-value) under each.
pub fn cells_markdown(dir: &Path, a: &str, b: &str) -> Result<String> {
    let t = Table::load(&dir.join("sweep.csv"))?;
    let (cr, cb, cm, cmean, cpaper, cdiff, cp) = (
        t.col("reading")?,
        t.col("base")?,
        t.col("method")?,
        t.col("mean_best")?,
        t.col("paper_value")?,
        t.col("ref_minus_mean")?,
        t.col("ref_minus_p_wilcoxon")?,
    );
    let mut cell: BTreeMap<(String, String, String), &Vec<String>> = BTreeMap::new();
    let mut order: Vec<(String, String)> = Vec::new();
    for r in &t.rows {
        if r[cr] == a || r[cr] == b {
            let k = (r[cb].clone(), r[cm].clone());
            if !order.contains(&k) {
                order.push(k.clone());
            }
            cell.insert((r[cr].clone(), k.0, k.1), r);
        }
    }
    if order.is_empty() {
        bail!("{}: no rows for readings `{a}` or `{b}`", dir.display());
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| function | method | paper | mean, `{}` | ref − method (p) | mean, best reading | ref − method (p) |",
        a
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for (base, method) in &order {
        let get = |r: &str| cell.get(&(r.to_string(), base.clone(), method.clone()));
        let paper = get(a)
            .or(get(b))
            .map(|r| r[cpaper].clone())
            .unwrap_or_default();
        let fmt = |r: Option<&&Vec<String>>| match r {
            Some(r) => (
                num_cell(&r[cmean]),
                if r[cdiff].is_empty() {
                    "(reference)".to_string()
                } else {
                    format!("{} ({})", num_cell(&r[cdiff]), p_cell(&r[cp]))
                },
            ),
            None => ("–".into(), "–".into()),
        };
        let (ma, da) = fmt(get(a));
        let (mb, db) = fmt(get(b));
        let paper = if paper.is_empty() {
            "–".to_string()
        } else {
            num_cell(&paper)
        };
        let _ = writeln!(
            s,
            "| {base} | {method} | {paper} | {ma} | {da} | {mb} | {db} |"
        );
    }
    s.push('\n');
    Ok(s)
}

/// The sensitivity table: axes by the spread of their median fits.
pub fn sensitivity_markdown(dir: &Path) -> Result<String> {
    let t = Table::load(&dir.join("sensitivity.csv"))?;
    let (ca, cv, cn, cmed, cbest, cs) = (
        t.col("axis")?,
        t.col("value")?,
        t.col("readings")?,
        t.col("median_fit")?,
        t.col("best_fit")?,
        t.col("axis_spread")?,
    );
    let mut axes: Vec<(String, f64, Vec<String>)> = Vec::new();
    for r in &t.rows {
        let spread: f64 = r[cs].parse().unwrap_or(f64::NAN);
        let text = format!(
            "{}: {} ({}, best {})",
            r[cv],
            num_cell(&r[cmed]),
            r[cn],
            num_cell(&r[cbest])
        );
        match axes.iter_mut().find(|(a, _, _)| *a == r[ca]) {
            Some((_, _, v)) => v.push(text),
            None => axes.push((r[ca].clone(), spread, vec![text])),
        }
    }
    axes.sort_by(|x, y| y.1.total_cmp(&x.1));
    let mut s = String::from(
        "| axis | spread of median fits | value: median fit (readings, best fit) |\n|---|---|---|\n",
    );
    for (a, spread, vals) in axes {
        let _ = writeln!(s, "| `{a}` | {} | {} |", sig4(spread), vals.join("; "));
    }
    s.push('\n');
    Ok(s)
}

/// `nepso report --sweep`: for each folder, its `top` best readings, the
/// cells of `base` and of the best reading, and (if written) the
/// sensitivity.
pub fn folders_markdown(dirs: &[std::path::PathBuf], top: usize) -> Result<String> {
    let mut text = String::new();
    for d in dirs {
        text.push_str(&sweep_markdown(d, top)?);
        let best = best_reading(d)?;
        text.push_str(&format!(
            "Cells of `base` and the best reading (rank 1) in {}:\n\n",
            d.display()
        ));
        text.push_str(&cells_markdown(d, "base", &best)?);
        if d.join("sensitivity.csv").exists() {
            text.push_str(&format!("Sensitivity in {}:\n\n", d.display()));
            text.push_str(&sensitivity_markdown(d)?);
        }
    }
    Ok(text)
}

/// The reading ranked first in a sweep folder's `readings.csv`.
fn best_reading(dir: &std::path::Path) -> Result<String> {
    let p = dir.join("readings.csv");
    match crate::study::sweep::score::ranked_readings(&p)?
        .into_iter()
        .next()
    {
        Some(r) => Ok(r),
        None => anyhow::bail!("{}: no readings", p.display()),
    }
}
