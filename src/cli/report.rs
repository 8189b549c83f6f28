//! `nepso report DIR... [--out FILE]`.

use anyhow::{Context, Result};
use nepso::report::{self, load_folder, render, ReportOptions};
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
        let v = report::verdicts::verdicts(results)?;
        return write_out(args, &report::verdicts::verdicts_markdown(&v, ""));
    }
    if let Some(results) = &args.page {
        let path = report::page::write_page(results)?;
        eprintln!("wrote {}", path.display());
        return Ok(());
    }
    if args.walks {
        let mut rows = Vec::new();
        for d in &args.dirs {
            rows.extend(nepso::study::walks::folder_walks(d)?);
        }
        return write_out(args, &report::walks::walks_markdown(&rows));
    }
    if args.sweep {
        let text = report::sweep::folders_markdown(&args.dirs, args.top)?;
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

fn write_out(args: &ReportArgs, text: &str) -> Result<()> {
    match &args.out {
        Some(p) => std::fs::write(p, text).with_context(|| format!("writing {}", p.display()))?,
        None => print!("{text}"),
    }
    Ok(())
}
