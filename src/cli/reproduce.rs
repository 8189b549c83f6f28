//! `nepso reproduce`: every scenario of `scenarios/quick/` or `scenarios/`.

use super::inspect::toml_files;
use crate::experiment::{self, outputs, Experiment, LoadedScenario, RunOptions, RunOutcome};
use anyhow::Result;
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

/// Sub-folders of the scenario folder that `reproduce` runs too: the
/// literal and the paper-fit profile of Tables 6-9.
pub const PROFILE_DIRS: [&str; 2] = ["literal", "paper-fit"];

/// Run `nepso reproduce`.
pub fn reproduce(args: &ReproduceArgs) -> Result<()> {
    experiment::install_interrupt_handler();
    let dir = if args.quick {
        args.dir.join("quick")
    } else {
        args.dir.clone()
    };
    // The table scenarios, then the two profiles of the numerical study.
    let mut files = toml_files(&dir)?;
    for sub in PROFILE_DIRS {
        let d = dir.join(sub);
        if d.is_dir() {
            files.extend(toml_files(&d)?);
        }
    }
    if files.is_empty() {
        anyhow::bail!("no scenario (*.toml) in {}", dir.display());
    }
    // Validate everything before running anything.
    let mut exps = Vec::new();
    for f in &files {
        exps.push(Experiment::build(LoadedScenario::load(f)?)?);
    }
    let mut tables = String::new();
    let mut outs = Vec::new();
    for (exp, file) in exps.iter().zip(&files) {
        let opts = RunOptions {
            threads: args.flags.threads,
            resume: !args.force,
            force: args.force,
            quiet: args.flags.quiet,
            timing: !args.flags.no_timing,
            checkpoint_interval: Duration::from_secs_f64(args.flags.checkpoint_secs),
            ..RunOptions::new(args.out_root.join(&exp.scenario().experiment.name))
        };
        eprintln!("== {} -> {}", file.display(), opts.out.display());
        match experiment::run(exp, &opts)? {
            RunOutcome::Complete(summary) => {
                tables.push_str(&outputs::format_table(&summary));
                tables.push('\n');
                outs.push(opts.out.clone());
            }
            other => return super::run::report(exp, &opts, file, other),
        }
    }
    println!("\n{tables}");
    let verdicts = crate::report::verdicts::verdicts(&args.committed)?;
    println!(
        "{}",
        crate::report::verdicts::verdicts_text(&verdicts, &args.committed)
    );
    let page_dir = if args.quick {
        args.out_root.join("quick")
    } else {
        args.out_root.clone()
    };
    std::fs::create_dir_all(&page_dir)?;
    let title = if args.quick {
        "The quick reproduction"
    } else {
        "The full reproduction"
    };
    let intro = format!(
        "Written by `nepso reproduce{}`: each scenario's budget against the paper's, its \
         table, its convergence figure and its best gaits. A quick budget cannot show the \
         paper's numbers; the verdicts come from the committed full results.",
        if args.quick { " --quick" } else { "" }
    );
    let text = crate::report::page::page(title, &intro, &outs, &page_dir, &args.committed)?;
    let path = page_dir.join("REPORT.md");
    std::fs::write(&path, text)?;
    println!("The report, with every figure: {}", path.display());
    Ok(())
}
