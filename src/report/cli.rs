//! `nepso report DIR... [--out FILE]`.

use super::{load_folder, render, ReportOptions};
use anyhow::{Context, Result};
use std::path::PathBuf;

/// Arguments of `nepso report`.
#[derive(Debug, Clone, clap::Args)]
pub struct ReportArgs {
    /// Results folders (each with a summary.csv written by `nepso run`).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Write the Markdown here instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Mean best below which a method counts as having solved Sphere.
    #[arg(long, default_value_t = 1e-8)]
    pub solved_threshold: f64,
}

/// Run `nepso report`.
pub fn report(args: &ReportArgs) -> Result<()> {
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
    match &args.out {
        Some(p) => std::fs::write(p, text).with_context(|| format!("writing {}", p.display()))?,
        None => print!("{text}"),
    }
    Ok(())
}
