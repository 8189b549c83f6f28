//! A report to open: one Markdown page (`REPORT.md`) for results folders,
//! with each folder's budget line, its table, its convergence figure and
//! its best gaits (PNG, relative links, so it renders on a code host and in
//! any Markdown viewer), the CPG searches side by side, and the verdicts of
//! the committed full results ([`super::verdicts`]). `nepso reproduce`
//! writes `results/quick/REPORT.md`; `nepso report --page results` writes
//! `results/REPORT.md`.

use super::format::sig4;
use super::load::{load_folder, FolderResult};
use super::verdicts::{verdicts, verdicts_markdown};
use crate::experiment::budget::budget_line;
use crate::experiment::curves;
use crate::experiment::LoadedScenario;
use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// `path` as a link from the folder `base` (`../` where it is not below
/// it), with `/`; both are made absolute first.
fn relative(path: &Path, base: &Path) -> String {
    let abs = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let (path, base) = (abs(path), abs(base));
    let (p, b): (Vec<_>, Vec<_>) = (path.components().collect(), base.components().collect());
    let common = p.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut parts: Vec<String> = vec!["..".to_string(); b.len() - common];
    parts.extend(
        p[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    parts.join("/")
}

/// The budget line of a results folder's scenario, if it has one.
fn folder_budget(dir: &Path) -> Result<Option<String>> {
    let path = dir.join("scenario.toml");
    if !path.is_file() {
        return Ok(None);
    }
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    Ok(budget_line(
        &LoadedScenario::from_text(&path, text)?.scenario,
    ))
}

/// Per method: runs whose final best is in eq. 28, from `curves.csv`.
fn eq28_counts(dir: &Path) -> Result<Vec<(String, usize, usize)>> {
    let path = dir.join(curves::FILE);
    if !path.is_file() {
        return Ok(Vec::new());
    }
    let rows = curves::read(&path)?;
    if rows.first().is_none_or(|r| r.branch.is_none()) {
        return Ok(Vec::new());
    }
    // The last row of each (method, run) is its final best.
    let mut last: Vec<(String, usize, String)> = Vec::new();
    for r in rows {
        let b = r.branch.unwrap_or_default();
        match last
            .iter_mut()
            .find(|(m, run, _)| *m == r.method && *run == r.run)
        {
            Some(e) => e.2 = b,
            None => last.push((r.method, r.run, b)),
        }
    }
    let mut out: Vec<(String, usize, usize)> = Vec::new();
    for (m, _, b) in last {
        match out.iter_mut().find(|(a, _, _)| *a == m) {
            Some(e) => {
                e.1 += usize::from(b == "eq28");
                e.2 += 1;
            }
            None => out.push((m, usize::from(b == "eq28"), 1)),
        }
    }
    Ok(out)
}

/// One folder's section: heading, budget line, table, figure, gaits.
fn section(s: &mut String, f: &FolderResult, page_dir: &Path) -> Result<()> {
    let rel = relative(&f.dir, page_dir);
    let _ = writeln!(s, "## {}\n", f.name);
    if let Some(d) = &f.description {
        let _ = writeln!(s, "{d}. Folder: [{rel}/]({rel}/).\n");
    }
    let budget = folder_budget(&f.dir)?;
    if let Some(b) = &budget {
        let _ = writeln!(s, "> {b}\n");
    }
    let paper = if budget.is_some() { "paper*" } else { "paper" };
    let eq28 = eq28_counts(&f.dir)?;
    let _ = write!(s, "| method | runs | mean best | median | best of runs |");
    if !eq28.is_empty() {
        let _ = write!(s, " in eq. 28 |");
    }
    let _ = writeln!(s, " {paper} |");
    let _ = writeln!(
        s,
        "|---|---|---|---|---|{}---|",
        if eq28.is_empty() { "" } else { "---|" }
    );
    for r in &f.rows {
        let best = if f.maximise { r.max_best } else { r.min_best };
        let _ = write!(
            s,
            "| {} | {} | {} | {} | {} |",
            r.method,
            r.runs,
            sig4(r.mean_best),
            sig4(r.median_best),
            sig4(best)
        );
        if !eq28.is_empty() {
            let c = eq28.iter().find(|(m, _, _)| *m == r.method);
            let _ = write!(
                s,
                " {} |",
                c.map_or("–".into(), |(_, k, n)| format!("{k}/{n}"))
            );
        }
        let _ = writeln!(s, " {} |", r.paper_value.map_or("–".into(), sig4));
    }
    s.push('\n');
    if f.dir.join("convergence.png").is_file() {
        let _ = writeln!(s, "![{} convergence]({rel}/convergence.png)\n", f.name);
    }
    let gaits = f.dir.join("gaits");
    if gaits.is_dir() {
        let mut pngs: Vec<PathBuf> = std::fs::read_dir(&gaits)
            .with_context(|| format!("reading {}", gaits.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.to_string_lossy().ends_with("-gait.png"))
            .collect();
        pngs.sort();
        if !pngs.is_empty() {
            let _ = writeln!(s, "Each method's best gait (side and top view):\n");
            for p in pngs {
                let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
                let name = name.unwrap_or_default();
                let _ = writeln!(s, "![{name}]({})\n", relative(&p, page_dir));
            }
        }
    }
    Ok(())
}

/// The CPG searches side by side: per method, each folder's eq. 28 count
/// and mean, and the paper's value.
fn side_by_side(s: &mut String, biped: &[&FolderResult]) -> Result<()> {
    if biped.len() < 2 {
        return Ok(());
    }
    let _ = writeln!(s, "## The CPG searches side by side\n");
    let _ = write!(s, "| method |");
    for f in biped {
        let _ = write!(s, " {}: in eq. 28, mean |", f.name);
    }
    let _ = writeln!(s, " paper* |");
    let _ = writeln!(s, "|---|{}---|", "---|".repeat(biped.len()));
    let counts: Vec<_> = biped
        .iter()
        .map(|f| eq28_counts(&f.dir))
        .collect::<Result<_>>()?;
    for r in &biped[0].rows {
        let _ = write!(s, "| {} |", r.method);
        for (f, c) in biped.iter().zip(&counts) {
            let row = f.rows.iter().find(|x| x.method == r.method);
            let k = c.iter().find(|(m, _, _)| *m == r.method);
            let _ = write!(
                s,
                " {}, {} |",
                k.map_or("–".into(), |(_, k, n)| format!("{k}/{n}")),
                row.map_or("–".into(), |x| sig4(x.mean_best))
            );
        }
        let _ = writeln!(s, " {} |", r.paper_value.map_or("–".into(), sig4));
    }
    let _ = writeln!(
        s,
        "\n(* the paper's values are at its own budget, Table 10: one search of swarm 50, 50 generations.)\n"
    );
    Ok(())
}

/// The page for `folders`, to be written into `page_dir`; the verdicts come
/// from the committed results under `results`.
pub fn page(
    title: &str,
    intro: &str,
    folders: &[PathBuf],
    page_dir: &Path,
    results: &Path,
) -> Result<String> {
    let mut s = format!("# {title}\n\n{intro}\n\n");
    let loaded: Vec<FolderResult> = folders
        .iter()
        .map(|d| load_folder(d))
        .collect::<Result<_>>()?;
    let _ = writeln!(
        s,
        "## What reproduces\n\nFrom the committed full results (`nepso report --verdicts`), not from the runs below.\n"
    );
    let up = match relative(results, page_dir) {
        r if r.is_empty() => String::new(),
        r => format!("{r}/"),
    };
    s.push_str(&verdicts_markdown(&verdicts(results)?, &up));
    s.push('\n');
    for f in &loaded {
        section(&mut s, f, page_dir)?;
    }
    let biped: Vec<&FolderResult> = loaded.iter().filter(|f| f.maximise).collect();
    side_by_side(&mut s, &biped)?;
    Ok(s)
}

/// The results folders under `root` that `nepso run` or `nepso merge`
/// wrote (a `summary.csv` beside its `scenario.toml`: other tools' summaries,
/// such as the BBOB one, have other columns), sorted, except the
/// per-reading folders of sweeps (below a `readings/` folder).
pub fn find_folders(root: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        if d.file_name().is_some_and(|n| n == "readings") {
            continue;
        }
        if d.join("summary.csv").is_file() && d.join("scenario.toml").is_file() {
            out.push(d.clone());
        }
        for e in std::fs::read_dir(&d).with_context(|| format!("reading {}", d.display()))? {
            let p = e?.path();
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// The Markdown links of `page` (`](target)`), for checking them.
pub fn links(page: &str) -> Vec<String> {
    page.split("](")
        .skip(1)
        .filter_map(|rest| rest.split(')').next())
        .map(String::from)
        .collect()
}

/// Write `results/REPORT.md` for every results folder under `results`;
/// returns its path.
pub fn write_page(results: &std::path::Path) -> Result<PathBuf> {
    let folders = find_folders(results)?;
    let text = page(
        "The committed results",
        "Every output folder of `nepso run` or `nepso merge` in the project, written by `nepso report --page`: \
         its budget against the paper's, its table, its convergence figure and its best gaits. \
         The studies behind the verdicts are in docs/study-numerical.md and docs/study-cpg.md.",
        &folders,
        results,
        results,
    )?;
    let path = results.join("REPORT.md");
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    Ok(path)
}
