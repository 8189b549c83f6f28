//! `nepso report --walks DIR...`: the NEPSO screen's walk score for plain `nepso
//! run` folders of the biped, such as the confirmation's control, which is
//! not a sweep reading. Each run's final best is replayed (one nominal
//! episode of the folder's own robot) for torso_x and S_max, and counted
//! as [`super::sweep::table11`] counts it in a screen: in eq. 28 by its branch
//! tag, a walk when also torso_x + S_max ≥ [`WALK_METRES`](super::sweep::table11::WALK_METRES).

use super::sweep::table11::{MethodScore, RunEnd};
use crate::experiment::outputs::load_records;
use crate::experiment::scenario::LoadedScenario;
use crate::experiment::setup::Experiment;
use crate::experiment::store::OutDir;
use crate::optim::Algorithm;
use anyhow::{bail, Context, Result};
use std::path::Path;

/// One method of one folder: its runs' ends, replayed, scored as a
/// screen scores them.
#[derive(Debug, Clone)]
pub struct MethodWalks {
    /// The folder, as given.
    pub folder: String,
    /// The method's runs and counts (no paper value, no best gait).
    pub score: MethodScore,
}

/// The walks of every method of the biped search in `dir` (every job's
/// record must be there).
pub fn folder_walks(dir: &Path) -> Result<Vec<MethodWalks>> {
    let scen = dir.join("scenario.toml");
    let text = std::fs::read_to_string(&scen)
        .with_context(|| format!("reading {} (a `nepso run` output folder?)", scen.display()))?;
    let exp = Experiment::build(LoadedScenario::from_text(&scen, text)?)?;
    let Some(problem) = exp.problem.biped() else {
        bail!("{}: not a biped scenario", dir.display());
    };
    let records = load_records(&exp, &OutDir::new(dir))?;
    let mut out: Vec<MethodWalks> = exp
        .scenario()
        .methods
        .iter()
        .map(|m| MethodWalks {
            folder: dir.display().to_string(),
            score: MethodScore {
                method: m.name.clone(),
                is_nepso: m.algorithm == Algorithm::Nepso,
                runs: Vec::new(),
                paper: None,
                best_gait: None,
            },
        })
        .collect();
    for rec in &records {
        out[rec.method_index]
            .score
            .runs
            .push(RunEnd::replayed(rec, problem));
    }
    Ok(out)
}
