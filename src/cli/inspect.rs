//! `nepso scenarios` (list) and `nepso check` (validate only).

use anyhow::Result;
use nepso::experiment::scenario::toml_files;
use nepso::experiment::{Experiment, LoadedScenario};
use nepso::study::sweep::{is_sweep_file, Sweep};
use std::path::PathBuf;

/// Arguments of `nepso check`.
#[derive(Debug, Clone, clap::Args)]
pub struct CheckArgs {
    /// Scenario files to validate (parse, ranges, problem and solvers built).
    #[arg(required = true)]
    pub scenarios: Vec<PathBuf>,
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
        anyhow::bail!("{bad} of {} scenario(s) invalid", args.scenarios.len());
    }
    Ok(())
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
