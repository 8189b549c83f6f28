//! A reading's runs from its folders: the records every method has
//! finished, each final best replayed (one nominal episode of the
//! reading's robot) for its torso_x and S_max.

use super::score::{MethodScore, ReadingScore, RunEnd};
use crate::experiment::store::RunRecord;
use crate::optim::{Algorithm, Profile};
use crate::study::sweep::folders::FolderReading;
use anyhow::Result;
use std::collections::BTreeSet;

impl RunEnd {
    /// From a run record, its final best replayed (one nominal episode of
    /// `problem`) for torso_x and S_max.
    pub fn replayed(r: &RunRecord, problem: &crate::biped::BipedProblem) -> Self {
        let mut end = RunEnd::of(r);
        if let Some(best) = &r.best {
            end.gait = problem
                .nominal_outcome(&best.position)
                .measurements
                .map(|ms| (ms.torso_x, ms.s_max));
        }
        end
    }
}

/// Every method's records of reading `r`, and the runs every method has
/// finished.
pub(super) fn finished_runs(r: &FolderReading) -> Result<(Vec<Vec<RunRecord>>, BTreeSet<usize>)> {
    let n_runs = r.exp.scenario().experiment.runs;
    let mut records = Vec::with_capacity(r.methods.len());
    for m in &r.methods {
        records.push(m.records(n_runs)?);
    }
    let runs = (0..n_runs)
        .filter(|&run| records.iter().all(|recs| recs.iter().any(|x| x.run == run)))
        .collect();
    Ok((records, runs))
}

/// The score of a reading from its folders (its own, and those of the
/// readings that share its jobs): the runs finished for every method; with
/// `replay`, every run's final best is replayed for its torso_x and S_max
/// (one episode per run; the walk columns need them). `None` before any run
/// of every method has finished.
pub fn score_reading(r: &FolderReading, replay: bool) -> Result<Option<ReadingScore>> {
    let s = r.exp.scenario();
    let (records, runs) = finished_runs(r)?;
    if runs.is_empty() {
        return Ok(None);
    }
    let biped = if replay { r.exp.problem.biped() } else { None };
    let mut methods = Vec::with_capacity(r.methods.len());
    for (m, recs) in r.methods.iter().zip(&records) {
        // Run order, the same for every method: runs[i] of two methods
        // started from the same seed (the McNemar test pairs them).
        let recs: Vec<&RunRecord> = recs.iter().filter(|x| runs.contains(&x.run)).collect();
        let ends: Vec<RunEnd> = recs
            .iter()
            .map(|rec| match biped {
                Some(b) => RunEnd::replayed(rec, b),
                None => RunEnd::of(rec),
            })
            .collect();
        // The best run's gait: the last of equal maxima, as `max_by` picks.
        let best_gait = recs
            .iter()
            .zip(&ends)
            .filter(|(rec, _)| rec.best.is_some())
            .max_by(|a, b| a.1.value.total_cmp(&b.1.value))
            .and_then(|(_, e)| e.gait);
        methods.push(MethodScore {
            method: m.config.name.clone(),
            is_nepso: m.config.algorithm == Algorithm::Nepso,
            runs: ends,
            paper: r.paper.get(&m.config.name).copied(),
            best_gait,
        });
    }
    let fields = r
        .spec
        .fields()
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(";");
    let profile = Profile::identify(&s.interpretation).map_or("custom", Profile::name);
    Ok(Some(ReadingScore {
        reading: r.spec.name.clone(),
        fields,
        profile: profile.to_string(),
        methods,
        table69_fit: None,
    }))
}
