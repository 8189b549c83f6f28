//! `nepso scenarios` (list) and `nepso check` (validate scenarios only;
//! check a results folder's records and checkpoints, and quarantine the
//! bad ones).

use anyhow::Result;
use nepso::experiment::check;
use nepso::experiment::scenario::toml_files;
use nepso::experiment::{Experiment, LoadedScenario};
use nepso::study::sweep::{is_sweep_file, Sweep};
use std::path::{Path, PathBuf};

/// Arguments of `nepso check`.
#[derive(Debug, Clone, clap::Args)]
pub struct CheckArgs {
    /// Scenario files to validate (parse, ranges, problem and solvers
    /// built), or results folders to check (every run record and
    /// checkpoint decoded and matched against the folder's scenario).
    #[arg(required = true)]
    pub scenarios: Vec<PathBuf>,
    /// Move a results folder's damaged and foreign records and checkpoints
    /// to `<folder>/quarantine/`, so that `nepso run --resume` reruns just
    /// their jobs.
    #[arg(long)]
    pub quarantine: bool,
}

/// Arguments of `nepso scenarios`.
#[derive(Debug, Clone, clap::Args)]
pub struct ScenariosArgs {
    /// The folder to list.
    #[arg(default_value = "scenarios")]
    pub dir: PathBuf,
}

/// Run `nepso check`.
pub fn check(args: &CheckArgs) -> Result<()> {
    let mut bad = 0;
    for p in &args.scenarios {
        if p.is_dir() {
            match check_results(p, args.quarantine) {
                Ok(true) => {}
                Ok(false) => bad += 1,
                Err(e) => {
                    bad += 1;
                    println!("FAIL {e:#}");
                }
            }
            continue;
        }
        if is_sweep_file(p) {
            match Sweep::load(p).and_then(|s| s.check()) {
                Ok(d) => println!("ok   {}  {d}", p.display()),
                Err(e) => {
                    bad += 1;
                    println!("FAIL {e}");
                }
            }
            continue;
        }
        match LoadedScenario::load(p).and_then(|l| {
            let d = l.describe();
            Experiment::build(l).map(|_| d)
        }) {
            Ok(d) => println!("ok   {}  {d}", p.display()),
            Err(e) => {
                bad += 1;
                println!("FAIL {e}");
            }
        }
    }
    if bad > 0 {
        anyhow::bail!(
            "{bad} of {} scenario(s) or results folder(s) failed the check",
            args.scenarios.len()
        );
    }
    Ok(())
}

/// `nepso check` of a results folder: a line per damaged or foreign file,
/// then the summary; whether the folder is sound (after the quarantine).
fn check_results(dir: &Path, quarantine: bool) -> Result<bool> {
    let c = check::check_folder(dir)?;
    for n in &c.notes {
        println!("note {n}");
    }
    for b in &c.bad {
        let what = match b.fault {
            check::Fault::Damaged(_) => "damaged",
            check::Fault::Foreign(_) => "foreign",
        };
        println!("{what:<8} {}: {}", b.path.display(), b.fault);
    }
    if c.bad.is_empty() {
        println!("ok   {}", c.summary());
        return Ok(true);
    }
    if !quarantine {
        println!("FAIL {} (`--quarantine` moves them aside)", c.summary());
        return Ok(false);
    }
    let moved = check::quarantine(&c)?;
    for (from, to) in &moved {
        println!("moved    {} -> {}", from.display(), to.display());
    }
    println!(
        "ok   {}; {} moved to {}; `{}` reruns their jobs",
        c.summary(),
        moved.len(),
        dir.join(check::QUARANTINE).display(),
        c.resume_command()
    );
    Ok(true)
}

/// Run `nepso scenarios`.
pub fn scenarios(args: &ScenariosArgs) -> Result<()> {
    let mut dirs = vec![args.dir.clone()];
    let quick = args.dir.join("quick");
    if quick.is_dir() {
        dirs.push(quick);
    }
    for dir in dirs {
        println!("{}/", dir.display());
        let files =
            toml_files(&dir).map_err(|e| anyhow::anyhow!("reading {}: {e}", dir.display()))?;
        for p in files {
            match LoadedScenario::load(&p) {
                Ok(l) => println!("  {}  {}", p.display(), l.describe()),
                Err(e) => println!("  {}  INVALID: {e}", p.display()),
            }
        }
    }
    Ok(())
}
