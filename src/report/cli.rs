//! `nepso report DIR... [--out FILE]`.

use super::{load_folder, render, ReportOptions};
use anyhow::{Context, Result};
use std::path::PathBuf;

/// Arguments of `nepso report`.
#[derive(Debug, Clone, clap::Args)]
pub struct ReportArgs {
    /// Results folders (each with a summary.csv written by `nepso run`).
    #[arg(required_unless_present_any = ["verdicts", "page"])]
    pub dirs: Vec<PathBuf>,
    /// Print "what reproduces": each claim of the paper, the committed
    /// result that tests it and the verdict, from the CSVs under this
    /// results folder.
    #[arg(long, value_name = "RESULTS", num_args = 0..=1, default_missing_value = "results")]
    pub verdicts: Option<PathBuf>,
    /// Write `RESULTS/REPORT.md`: every results folder under RESULTS (its
    /// budget, table, convergence figure and best gaits) and the verdicts.
    #[arg(long, value_name = "RESULTS", num_args = 0..=1, default_missing_value = "results")]
    pub page: Option<PathBuf>,
    /// Write the Markdown here instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Mean best below which a method counts as having solved Sphere.
    #[arg(long, default_value_t = 1e-8)]
    pub solved_threshold: f64,
    /// The folders are `nepso sweep` outputs: print their best readings,
    /// the cells of `base` and the best reading, and the sensitivity.
    #[arg(long)]
    pub sweep: bool,
    /// With --sweep: how many readings to list.
    #[arg(long, default_value_t = 20)]
    pub top: usize,
    /// The folders are biped `nepso run` outputs: replay every run's final
    /// best and print, per method, the runs in eq. 28 and the walks (the
    /// screens' walk score: eq. 28 with torso_x + S_max of at least
    /// `nepso::study::sweep::table11::WALK_METRES`), with one-sided
    /// Fisher tests of the walk counts between every two rows.
    #[arg(long, conflicts_with = "sweep")]
    pub walks: bool,
}

/// Run `nepso report`.
pub fn report(args: &ReportArgs) -> Result<()> {
    if let Some(results) = &args.verdicts {
        let v = super::verdicts::verdicts(results)?;
        return write_out(args, &super::verdicts::verdicts_markdown(&v, ""));
    }
    if let Some(results) = &args.page {
        let path = write_page(results)?;
        eprintln!("wrote {}", path.display());
        return Ok(());
    }
    if args.walks {
        let mut rows = Vec::new();
        for d in &args.dirs {
            rows.extend(crate::study::walks::folder_walks(d)?);
        }
        return write_out(args, &crate::report::walks::walks_markdown(&rows));
    }
    if args.sweep {
        let mut text = String::new();
        for d in &args.dirs {
            text.push_str(&super::sweep::sweep_markdown(d, args.top)?);
            let best = best_reading(d)?;
            text.push_str(&format!(
                "Cells of `base` and the best reading (rank 1) in {}:\n\n",
                d.display()
            ));
            text.push_str(&super::sweep::cells_markdown(d, "base", &best)?);
            if d.join("sensitivity.csv").exists() {
                text.push_str(&format!("Sensitivity in {}:\n\n", d.display()));
                text.push_str(&super::sweep::sensitivity_markdown(d)?);
            }
        }
        return write_out(args, &text);
    }
    let folders = args
        .dirs
        .iter()
        .map(|d| load_folder(d))
        .collect::<Result<Vec<_>>>()?;
    let opts = ReportOptions {
        solved_threshold: args.solved_threshold,
        ..ReportOptions::default()
    };
    let text = render(&folders, &opts);
    write_out(args, &text)
}

/// Write `results/REPORT.md` for every results folder under `results`;
/// returns its path.
pub fn write_page(results: &std::path::Path) -> Result<PathBuf> {
    let folders = super::page::find_folders(results)?;
    let text = super::page::page(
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

fn write_out(args: &ReportArgs, text: &str) -> Result<()> {
    match &args.out {
        Some(p) => std::fs::write(p, text).with_context(|| format!("writing {}", p.display()))?,
        None => print!("{text}"),
    }
    Ok(())
}

/// The reading ranked first in a sweep folder's `readings.csv`.
fn best_reading(dir: &std::path::Path) -> Result<String> {
    let p = dir.join("readings.csv");
    match super::sweep::ranked_readings(&p)?.into_iter().next() {
        Some(r) => Ok(r),
        None => anyhow::bail!("{}: no readings", p.display()),
    }
}
