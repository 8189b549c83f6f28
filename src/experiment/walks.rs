//! `nepso report --walks DIR...`: issue 24's walk score for plain `nepso
//! run` folders of the biped, such as the confirmation's control, which is
//! not a sweep reading. Each run's final best is replayed (one nominal
//! episode of the folder's own robot) for torso_x and S_max, and counted
//! as [`super::sweep::table11`] counts it in a screen: in eq. 28 by its branch
//! tag, a walk when also torso_x + S_max ≥ [`WALK_METRES`].

use super::outputs::load_records;
use super::scenario::LoadedScenario;
use super::setup::Experiment;
use super::store::OutDir;
use super::sweep::table11::{MethodScore, RunEnd, WALK_METRES};
use crate::optim::Algorithm;
use crate::stats::two_sample::fisher_exact_greater;
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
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

/// The largest pooled sample [`fisher_exact_greater`] takes.
const FISHER_MAX_N: usize = 120;

/// The table of `rows` and the one-sided Fisher tests of their walk counts
/// (the row walks more often than the column), as Markdown.
pub fn walks_markdown(rows: &[MethodWalks]) -> String {
    let mut s = format!(
        "| # | folder | method | runs | in eq. 28 | walks (torso_x + S_max ≥ {WALK_METRES} m) | \
         median torso_x + S_max |\n|---|---|---|---|---|---|---|\n"
    );
    for (i, r) in rows.iter().enumerate() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.2} m |",
            i + 1,
            r.folder,
            r.score.method,
            r.score.runs.len(),
            r.score.eq28_runs(),
            r.score.walk_runs(),
            r.score.median_walk_distance()
        );
    }
    if rows.len() > 1 {
        s.push_str("\nOne-sided Fisher exact test of the walk counts, p that row # walks more often than column #:\n\n|   |");
        for j in 0..rows.len() {
            let _ = write!(s, " {} |", j + 1);
        }
        s.push_str("\n|---|");
        s.push_str(&"---|".repeat(rows.len()));
        s.push('\n');
        for (i, a) in rows.iter().enumerate() {
            let _ = write!(s, "| {} |", i + 1);
            for (j, b) in rows.iter().enumerate() {
                if i == j {
                    s.push_str(" – |");
                } else if a.score.runs.len() + b.score.runs.len() > FISHER_MAX_N {
                    s.push_str(" (n > 120) |");
                } else {
                    let (a, b) = (&a.score, &b.score);
                    let p = fisher_exact_greater(
                        a.walk_runs() as u64,
                        a.runs.len() as u64,
                        b.walk_runs() as u64,
                        b.runs.len() as u64,
                    );
                    let _ = write!(s, " {p:.3} |");
                }
            }
            s.push('\n');
        }
    }
    s
}
