//! `nepso reproduce`: every scenario of a folder (its `quick/` copies, or
//! the full ones) with the two profile folders of the numerical study, run
//! one after the other, then the verdicts from the committed results and a
//! report page with every table, figure and gait.

use crate::experiment::scenario::toml_files;
use crate::experiment::{self, outputs, Experiment, LoadedScenario, RunOptions, RunOutcome};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The profile folders whose scenarios are run after the table scenarios.
pub const PROFILE_DIRS: [&str; 2] = ["literal", "paper-fit"];

/// How `nepso reproduce` runs.
#[derive(Debug, Clone)]
pub struct ReproduceOptions {
    /// The small scenarios of `<dir>/quick/` instead of `<dir>/`.
    pub quick: bool,
    /// The scenario folder.
    pub dir: PathBuf,
    /// Discard earlier results instead of resuming them.
    pub force: bool,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// No progress display.
    pub quiet: bool,
    /// Time the runs (`mean_time_us`).
    pub timing: bool,
    /// Checkpoint a job at most this often (zero: every generation).
    pub checkpoint_interval: Duration,
    /// Each scenario writes into `<out_root>/<experiment.name>/`.
    pub out_root: PathBuf,
    /// The committed full results the verdicts come from.
    pub committed: PathBuf,
}

/// How it ended.
pub enum Reproduced {
    /// Every scenario finished: their tables, the verdicts, the page.
    Complete {
        /// Every scenario's table, as `nepso run` prints it.
        tables: String,
        /// "What reproduces", for a terminal.
        verdicts: String,
        /// The report page written.
        page: PathBuf,
    },
    /// A scenario did not finish (interrupted): it, its options and how.
    Stopped {
        /// The scenario's experiment.
        experiment: Box<Experiment>,
        /// Its file.
        file: PathBuf,
        /// How it ran.
        options: RunOptions,
        /// What it ended with.
        outcome: RunOutcome,
    },
}

/// The scenario files `nepso reproduce` runs: `dir` (or `dir/quick`), then
/// its profile folders.
pub fn scenario_files(dir: &Path, quick: bool) -> Result<Vec<PathBuf>> {
    let dir = if quick {
        dir.join("quick")
    } else {
        dir.to_path_buf()
    };
    let list = |d: &Path| toml_files(d).with_context(|| format!("reading {}", d.display()));
    let mut files = list(&dir)?;
    for sub in PROFILE_DIRS {
        let d = dir.join(sub);
        if d.is_dir() {
            files.extend(list(&d)?);
        }
    }
    if files.is_empty() {
        anyhow::bail!("no scenario (*.toml) in {}", dir.display());
    }
    Ok(files)
}

/// Run them all (every file validated before the first runs); `started`
/// is told each file and its folder as it starts.
pub fn reproduce(
    opts: &ReproduceOptions,
    mut started: impl FnMut(&Path, &Path),
) -> Result<Reproduced> {
    let files = scenario_files(&opts.dir, opts.quick)?;
    let mut exps = Vec::new();
    for f in &files {
        exps.push(Experiment::build(LoadedScenario::load(f)?)?);
    }
    let mut tables = String::new();
    let mut outs = Vec::new();
    for (exp, file) in exps.into_iter().zip(&files) {
        let options = RunOptions {
            threads: opts.threads,
            resume: !opts.force,
            force: opts.force,
            quiet: opts.quiet,
            timing: opts.timing,
            checkpoint_interval: opts.checkpoint_interval,
            ..RunOptions::new(opts.out_root.join(&exp.scenario().experiment.name))
        };
        started(file, &options.out);
        match experiment::run(&exp, &options)? {
            RunOutcome::Complete(summary) => {
                tables.push_str(&outputs::format_table(&summary));
                tables.push('\n');
                outs.push(options.out.clone());
            }
            outcome => {
                return Ok(Reproduced::Stopped {
                    experiment: Box::new(exp),
                    file: file.clone(),
                    options,
                    outcome,
                })
            }
        }
    }
    let v = super::verdicts::verdicts(&opts.committed)?;
    let verdicts = super::verdicts::verdicts_text(&v, &opts.committed);
    let page_dir = if opts.quick {
        opts.out_root.join("quick")
    } else {
        opts.out_root.clone()
    };
    std::fs::create_dir_all(&page_dir)
        .with_context(|| format!("creating {}", page_dir.display()))?;
    let (title, flag) = if opts.quick {
        ("The quick reproduction", " --quick")
    } else {
        ("The full reproduction", "")
    };
    let intro = format!(
        "Written by `nepso reproduce{flag}`: each scenario's budget against the paper's, its \
         table, its convergence figure and its best gaits. A quick budget cannot show the \
         paper's numbers; the verdicts come from the committed full results."
    );
    let text = super::page::page(title, &intro, &outs, &page_dir, &opts.committed)?;
    let page = page_dir.join("REPORT.md");
    std::fs::write(&page, text).with_context(|| format!("writing {}", page.display()))?;
    Ok(Reproduced::Complete {
        tables,
        verdicts,
        page,
    })
}
