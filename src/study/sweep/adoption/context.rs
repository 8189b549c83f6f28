//! The adoption's context rows (not in the paper, in no test): the
//! project's CMA-ES and random search (a `nepso run` folder) and pycma
//! (the folder of `examples/python/pycma_biped.py`), scored as the
//! candidates' methods are: eq. 28 by the final best's branch tag, a walk
//! by its torso_x + S_max.

use super::super::table11::{MethodScore, RunEnd};
use crate::experiment::csv_text::CsvTable;
use crate::experiment::scenario::LoadedScenario;
use crate::experiment::setup::Experiment;
use crate::experiment::store::{self, OutDir, RunRecord};
use crate::optim::Algorithm;
use anyhow::{bail, Context, Result};
use std::collections::BTreeMap;
use std::path::Path;

/// One context row: a method's runs and its curves.
#[derive(Debug, Clone)]
pub struct ContextRow {
    /// Where its runs are (a folder, as given).
    pub source: String,
    /// The runs, scored (run order).
    pub score: MethodScore,
    /// Evaluations per run (the largest, if they differ).
    pub evaluations: usize,
    /// Per run, (evaluations so far, best so far) after each generation.
    pub curves: Vec<Vec<(f64, f64)>>,
}

/// Per run, (evaluations, best so far) of a record's curve.
pub(crate) fn record_curve(r: &RunRecord) -> Vec<(f64, f64)> {
    r.curve
        .iter()
        .map(|c| (c.evaluations as f64, c.best_fitness))
        .collect()
}

/// The rows of the `nepso run` folder `dir` of `scenario`: the runs that
/// have a record of this scenario, each replayed for its walk.
pub(crate) fn folder_rows(scenario: &Path, dir: &Path) -> Result<Vec<ContextRow>> {
    let exp = Experiment::build(LoadedScenario::load(scenario)?)?;
    let Some(biped) = exp.problem.biped() else {
        bail!("{}: not a biped scenario", scenario.display());
    };
    let out = OutDir::new(dir);
    let mut rows = Vec::new();
    for (mi, m) in exp.scenario().methods.iter().enumerate() {
        let mut runs = Vec::new();
        let mut curves = Vec::new();
        let mut evaluations = 0;
        for run in 0..exp.scenario().experiment.runs {
            let job = crate::experiment::Job { method: mi, run };
            let Some(rec) = store::load::<RunRecord>(&out.record_path(job))? else {
                continue;
            };
            if rec.scenario_hash != exp.hash {
                continue;
            }
            runs.push(RunEnd::replayed(&rec, biped));
            curves.push(record_curve(&rec));
            evaluations = evaluations.max(rec.evaluations);
        }
        rows.push(ContextRow {
            source: dir.display().to_string(),
            score: MethodScore {
                method: m.name.clone(),
                is_nepso: m.algorithm == Algorithm::Nepso,
                runs,
                paper: None,
                best_gait: None,
            },
            evaluations,
            curves,
        });
    }
    Ok(rows)
}

/// The label of pycma's row.
pub(crate) const PYCMA: &str = "pycma (not in paper)";

fn number(cell: &str, what: &str, path: &Path) -> Result<f64> {
    cell.parse()
        .with_context(|| format!("{}: {what} `{cell}` is not a number", path.display()))
}

/// pycma's row from its folder (`runs.csv`: run, evaluations, final, tag,
/// torso_x, s_max; `curves.csv`: run, evaluations, best_fitness). `None`
/// when the folder has no `runs.csv` yet.
pub(crate) fn pycma_row(dir: &Path) -> Result<Option<ContextRow>> {
    let runs_path = dir.join("runs.csv");
    if !runs_path.exists() {
        return Ok(None);
    }
    let t = CsvTable::load(&runs_path)?;
    let (c, rows) = (|n: &str| t.col(n), &t.rows);
    let (run, evals, fin, tag, tx, sm) = (
        c("run")?,
        c("evaluations")?,
        c("final")?,
        c("tag")?,
        c("torso_x")?,
        c("s_max")?,
    );
    let mut ends = Vec::new();
    let mut order = Vec::new();
    let mut evaluations = 0usize;
    for r in rows {
        let gait = match (r[tx].as_str(), r[sm].as_str()) {
            ("", _) | (_, "") => None,
            (x, s) => Some((
                number(x, "torso_x", &runs_path)?,
                number(s, "s_max", &runs_path)?,
            )),
        };
        ends.push(RunEnd {
            value: number(&r[fin], "final", &runs_path)?,
            eq28: r[tag] == "eq28",
            first_eq28: None,
            gait,
        });
        order.push(r[run].clone());
        evaluations = evaluations.max(number(&r[evals], "evaluations", &runs_path)? as usize);
    }
    let curves_path = dir.join("curves.csv");
    let mut by_run: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    if curves_path.exists() {
        let t = CsvTable::load(&curves_path)?;
        let (c, rows) = (|n: &str| t.col(n), &t.rows);
        let (run, evals, best) = (c("run")?, c("evaluations")?, c("best_fitness")?);
        for r in rows {
            by_run.entry(r[run].clone()).or_default().push((
                number(&r[evals], "evaluations", &curves_path)?,
                number(&r[best], "best_fitness", &curves_path)?,
            ));
        }
    }
    Ok(Some(ContextRow {
        source: dir.display().to_string(),
        score: MethodScore {
            method: PYCMA.into(),
            is_nepso: false,
            runs: ends,
            paper: None,
            best_gait: None,
        },
        evaluations,
        curves: order
            .iter()
            .map(|r| by_run.remove(r).unwrap_or_default())
            .collect(),
    }))
}

/// The two-sided exact Mann–Whitney p of two samples of finals (twice the
/// smaller one-sided p, at most 1).
pub(crate) fn mann_whitney_two_sided(x: &[f64], y: &[f64]) -> f64 {
    use crate::stats::mann_whitney_greater;
    let a = mann_whitney_greater(x, y).1;
    let b = mann_whitney_greater(y, x).1;
    (2.0 * a.min(b)).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pycma_rows_are_read_with_their_walks_and_curves() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("runs.csv"),
            "run,seed,pycma_seed,evaluations,final,tag,torso_x,s_max\n\
             0,1,2,2496,45.5,eq28,1.0,0.2\n1,3,4,2496,3.0,eq27,,\n",
        )
        .unwrap();
        std::fs::write(
            dir.path().join("curves.csv"),
            "run,generation,evaluations,best_fitness\n0,1,13,1.0\n0,2,26,45.5\n1,1,13,3.0\n",
        )
        .unwrap();
        let row = pycma_row(dir.path()).unwrap().unwrap();
        assert_eq!(row.score.runs.len(), 2);
        assert_eq!((row.score.eq28_runs(), row.score.walk_runs()), (1, 1));
        assert_eq!(row.evaluations, 2496);
        assert_eq!(row.curves[0], vec![(13.0, 1.0), (26.0, 45.5)]);
        assert!(pycma_row(&dir.path().join("none")).unwrap().is_none());
        std::fs::write(
            dir.path().join("runs.csv"),
            "run,seed,pycma_seed,evaluations,final,tag,torso_x,s_max\n0,1,2,x,1,eq27,,\n",
        )
        .unwrap();
        let e = format!("{:#}", pycma_row(dir.path()).unwrap_err());
        assert!(e.contains("evaluations `x` is not a number"), "{e}");
    }

    #[test]
    fn the_two_sided_test_is_symmetric() {
        let x = [1.0, 2.0, 3.0, 4.0];
        let y = [5.0, 6.0, 7.0, 8.0];
        assert_eq!(
            mann_whitney_two_sided(&x, &y),
            mann_whitney_two_sided(&y, &x)
        );
        assert!(mann_whitney_two_sided(&x, &y) < 0.05);
        assert_eq!(mann_whitney_two_sided(&x, &x), 1.0);
    }
}
