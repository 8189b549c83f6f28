//! `nepso reproduce`: every scenario of `scenarios/quick/` or `scenarios/`.

use anyhow::Result;
use nepso::experiment;
use nepso::report::reproduce::{self, ReproduceOptions, Reproduced};
use std::path::PathBuf;
use std::time::Duration;

/// Arguments of `nepso reproduce`.
#[derive(Debug, Clone, clap::Args)]
pub struct ReproduceArgs {
    /// Run the small scenarios of `<dir>/quick/` (minutes on 2 cores) instead
    /// of the full ones of `<dir>/` (each with its `literal/` and
    /// `paper-fit/` profile folders).
    #[arg(long)]
    pub quick: bool,
    /// The scenario folder.
    #[arg(long, default_value = "scenarios")]
    pub dir: PathBuf,
    /// Discard earlier results instead of resuming them.
    #[arg(long)]
    pub force: bool,
    /// How the jobs run.
    #[command(flatten)]
    pub flags: super::run::RunFlags,
    /// Write the results under this folder (each scenario into
    /// `<root>/<experiment.name>/`).
    #[arg(long, default_value = "results")]
    pub out_root: PathBuf,
    /// The committed full results, whose verdicts close the run.
    #[arg(long, default_value = "results")]
    pub committed: PathBuf,
}

/// Run `nepso reproduce`.
pub fn reproduce(args: &ReproduceArgs) -> Result<()> {
    experiment::install_interrupt_handler();
    let opts = ReproduceOptions {
        quick: args.quick,
        dir: args.dir.clone(),
        force: args.force,
        threads: args.flags.threads,
        quiet: args.flags.quiet,
        timing: !args.flags.no_timing,
        checkpoint_interval: Duration::from_secs_f64(args.flags.checkpoint_secs),
        out_root: args.out_root.clone(),
        committed: args.committed.clone(),
    };
    let done = reproduce::reproduce(&opts, |file, out| {
        eprintln!("== {} -> {}", file.display(), out.display())
    })?;
    match done {
        Reproduced::Complete {
            tables,
            verdicts,
            page,
        } => {
            println!("\n{tables}");
            println!("{verdicts}");
            println!("The report, with every figure: {}", page.display());
            Ok(())
        }
        Reproduced::Stopped {
            experiment,
            file,
            options,
            outcome,
        } => super::run::report(&experiment, &options, &file, outcome),
    }
}
