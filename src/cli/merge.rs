//! `nepso merge`: join slices into the files a whole run writes.

use anyhow::Result;
use nepso::experiment::{self, outputs};
use std::path::PathBuf;

/// Arguments of `nepso merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// The folder to write (created; may be one of the slices).
    pub out: PathBuf,
    /// The slices' output folders (written by `nepso run --runs/--shard`).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Leave `mean_time_us` empty.
    #[arg(long)]
    pub no_timing: bool,
    /// Do not print the summary table.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Run `nepso merge`.
pub fn merge(args: &MergeArgs) -> Result<()> {
    let summary = experiment::merge(&args.out, &args.dirs, !args.no_timing)?;
    if !args.quiet {
        print!("{}", outputs::format_table(&summary));
    }
    eprintln!("wrote {}/", args.out.display());
    Ok(())
}
