//! `nepso scenarios` (list) and `nepso check` (validate only).

use crate::experiment::{Experiment, LoadedScenario};
use anyhow::Result;
use std::path::{Path, PathBuf};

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

/// The `*.toml` files of `dir` (sorted), not recursive.
pub fn toml_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| anyhow::anyhow!("reading {}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
        .collect();
    v.sort();
    Ok(v)
}

fn describe(loaded: &LoadedScenario) -> String {
    let s = &loaded.scenario;
    let problem = match &s.problem.function {
        Some(f) => format!("{f} {}-D", s.problem.dimension.unwrap_or(0)),
        None => "biped CPG search".to_string(),
    };
    let methods: Vec<&str> = s.methods.iter().map(|m| m.name.as_str()).collect();
    format!(
        "{}: {problem}, {} runs x [{}]{}",
        s.experiment.name,
        s.experiment.runs,
        methods.join(", "),
        s.experiment
            .description
            .as_ref()
            .map(|d| format!("\n    {d}"))
            .unwrap_or_default()
    )
}

/// Run `nepso check`.
pub fn check(args: &CheckArgs) -> Result<()> {
    let mut bad = 0;
    for p in &args.scenarios {
        if is_sweep(p) {
            match check_sweep(p) {
                Ok(d) => println!("ok   {}  {d}", p.display()),
                Err(e) => {
                    bad += 1;
                    println!("FAIL {e}");
                }
            }
            continue;
        }
        match LoadedScenario::load(p).and_then(|l| {
            let d = describe(&l);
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

/// Whether a file has a top-level `[sweep]` table.
fn is_sweep(p: &Path) -> bool {
    std::fs::read_to_string(p)
        .ok()
        .and_then(|t| toml::from_str::<toml::Table>(&t).ok())
        .is_some_and(|t| t.contains_key("sweep"))
}

/// Expand a sweep and build every reading on every base.
fn check_sweep(p: &Path) -> Result<String, crate::experiment::ScenarioError> {
    let sweep = crate::experiment::sweep::Sweep::load(p)?;
    let readings = sweep.readings()?;
    for r in &readings {
        for b in 0..sweep.bases.len() {
            Experiment::build(sweep.instantiate(r, b)?)?;
        }
    }
    Ok(format!(
        "sweep: {} readings x {} base(s) [{}]",
        readings.len(),
        sweep.bases.len(),
        sweep
            .bases
            .iter()
            .map(|b| b.label.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    ))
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
        for p in toml_files(&dir)? {
            match LoadedScenario::load(&p) {
                Ok(l) => println!("  {}  {}", p.display(), describe(&l)),
                Err(e) => println!("  {}  INVALID: {e}", p.display()),
            }
        }
    }
    Ok(())
}
