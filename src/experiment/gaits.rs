//! The `gaits/` folder of a biped search, the one owner of its layout:
//! per method, its best run's gait replayed once more, as
//! `gaits/<slug>-trajectory.csv` (every 10th step, [`Trajectory`]'s
//! format) and the picture `gaits/<slug>-gait.svg`/`.png`.
//!
//! `nepso run` writes it from the run records ([`super::outputs`]);
//! [`rebuild`] writes it again from the folder's `best-params.csv` (the
//! same vectors, so the same bytes: the trajectories are not committed,
//! they are rebuilt); `nepso render` finds the trajectories
//! ([`trajectories`]) and the robot they ran on ([`config_of`]).

use super::best_params::{self, BestParams};
use super::scenario::LoadedScenario;
use crate::biped::{BipedConfig, BipedProblem, Trajectory};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// The folder's name in a results folder.
pub const DIR: &str = "gaits";

/// Every how many steps the trajectory CSV keeps a row.
pub const EVERY: usize = 10;

/// The suffix of a trajectory file.
pub const TRAJECTORY_SUFFIX: &str = "-trajectory.csv";

/// A file-name-safe form of a method label (`Canonical PSO` ->
/// `canonical-pso`).
pub fn slug(name: &str) -> String {
    let mut s = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c.to_ascii_lowercase());
        } else if !s.ends_with('-') {
            s.push('-');
        }
    }
    s.trim_matches('-').to_string()
}

/// The trajectory file of `stem` in `dir`.
pub fn trajectory_path(dir: &Path, stem: &str) -> PathBuf {
    dir.join(format!("{stem}{TRAJECTORY_SUFFIX}"))
}

/// Evaluate `params` once more, write its trajectory CSV and gait picture
/// into `dir` (`<stem>-trajectory.csv`, `<stem>-gait.svg`/`.png`).
pub fn write_gait(problem: &BipedProblem, params: &[f64], dir: &Path, stem: &str) -> Result<()> {
    let mut traj = Trajectory::default();
    let o = problem.outcome_in_process(params, Some(&mut traj));
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = trajectory_path(dir, stem);
    // Atomically, as every output (about 1 MB in memory).
    let mut csv = Vec::new();
    traj.write_csv(&mut csv, EVERY)?;
    super::store::write_atomic(&path, &csv)?;
    let title = format!("{stem}: {} fitness {:.3}", o.tag, o.value);
    super::write::figure(&dir.join(format!("{stem}-gait")), |base| {
        crate::plot::gait::render_gait(&traj, &problem.config().model, base, &title)
    })
}

/// Write `run/gaits/` again from `run/best-params.csv` and the robot of
/// `run/scenario.toml`: what `nepso run` wrote there, bit for bit (the
/// episode is deterministic). Returns the trajectory files written.
pub fn rebuild(run: &Path) -> Result<Vec<PathBuf>> {
    // One writer per folder: not while a `nepso run` writes `run`.
    let _lock = super::lock::FolderLock::acquire(run)?;
    let scenario = run.join("scenario.toml");
    let loaded = LoadedScenario::load(&scenario)?;
    let Some(cfg) = loaded.scenario.biped.clone().or_else(|| {
        (loaded.scenario.problem.kind == super::scenario::ProblemKind::Biped)
            .then(BipedConfig::default)
    }) else {
        bail!("{}: not a biped search", scenario.display());
    };
    let problem = BipedProblem::new(cfg)?;
    let file = BestParams::read(&run.join(best_params::FILE))?;
    let dir = run.join(DIR);
    let mut out = Vec::new();
    for row in &file.rows {
        let stem = slug(&row.method);
        write_gait(&problem, &row.params, &dir, &stem)
            .with_context(|| format!("writing the gait of {}", row.method))?;
        out.push(trajectory_path(&dir, &stem));
    }
    Ok(out)
}

/// Every `*-trajectory.csv` below `dir`, in sorted order.
pub fn trajectories(dir: &Path) -> Result<Vec<PathBuf>> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .with_context(|| format!("reading {}", dir.display()))?
            .map(|e| e.map(|e| e.path()))
            .collect::<Result<_, _>>()?;
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out)?;
            } else if p
                .file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.ends_with(TRAJECTORY_SUFFIX))
            {
                out.push(p);
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(dir, &mut out)?;
    Ok(out)
}

/// The biped configuration of the run a gait CSV belongs to: the
/// `[biped]` table of `RUN/scenario.toml` for `RUN/gaits/X.csv`, else the
/// defaults.
pub fn config_of(csv: &Path) -> Result<BipedConfig> {
    let scenario = csv
        .parent()
        .filter(|d| d.file_name().is_some_and(|n| n == DIR))
        .and_then(Path::parent)
        .map(|run| run.join("scenario.toml"));
    match scenario {
        Some(p) if p.is_file() => {
            let text =
                std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
            let v: toml::Table =
                toml::from_str(&text).with_context(|| format!("parsing {}", p.display()))?;
            match v.get("biped") {
                Some(_) => super::param_file::parse_config(&text)
                    .with_context(|| format!("the [biped] table of {}", p.display())),
                None => Ok(BipedConfig::default()),
            }
        }
        _ => Ok(BipedConfig::default()),
    }
}

/// The stem of a still picture for trajectory `csv` (`X-trajectory.csv` ->
/// `X-gait`), beside it.
pub fn picture_stem(csv: &Path) -> PathBuf {
    let stem = csv
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("trajectory");
    let stem = stem.strip_suffix("-trajectory").unwrap_or(stem);
    csv.with_file_name(format!("{stem}-gait"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_and_stems() {
        assert_eq!(slug("Canonical PSO"), "canonical-pso");
        assert_eq!(slug("PSO variant 3 (Gaussian)"), "pso-variant-3-gaussian");
        assert_eq!(
            picture_stem(Path::new("r/gaits/nepso-trajectory.csv")),
            PathBuf::from("r/gaits/nepso-gait")
        );
        assert_eq!(
            trajectory_path(Path::new("g"), "nepso"),
            PathBuf::from("g/nepso-trajectory.csv")
        );
    }
}
