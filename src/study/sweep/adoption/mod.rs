//! Adoption on block D (docs/study-cpg.md, "Adoption on block D"; the
//! protocol was committed before the first run): two candidate readings
//! of the paper-fit robot, each with Table 10's five methods, tested in a
//! fixed sequence by T1 (NEPSO's eq. 28 count above every PSO's, Fisher)
//! and T2 (NEPSO's final values above every PSO's, Mann–Whitney); the
//! second candidate's Tables 6–9 on a fresh function block; the context
//! rows beside them; the power of the tests.
//!
//! A folder sweep with `[sweep.adoption]` is scored here instead of by the
//! screen's table: [`score`] reads the candidates' folders, the functions
//! block (`super::table69::fit_rows`), the context folders and the prior
//! blocks, and [`write_all`] writes `<out>.csv` (one row per candidate ×
//! method), `<out>-power.csv`, `<out>-functions.csv`, `<out>-context.csv`,
//! the eq. 28 and walk figures and `<out>-fig17/`.

pub(crate) mod context;
pub(crate) mod power;
pub(crate) mod rule;
pub(crate) mod tables;

use super::expand::Sweep;
use super::folders::{folder_readings, FolderReading};
use super::spec::{AdoptionSpec, PriorReading};
use super::table11::{self, ReadingScore};
use super::table69::{self, FitRow};
use anyhow::{bail, Context, Result};
use context::ContextRow;
use power::PowerRow;
use rule::{Decision, PsoTests};
use std::path::{Path, PathBuf};

/// Everything the adoption's tables show.
#[derive(Debug, Clone)]
pub struct Adoption {
    /// The `[sweep.adoption]` table.
    pub spec: AdoptionSpec,
    /// Seeds per method the block has.
    pub runs: usize,
    /// The first candidate's score (None before a run of every method).
    pub first: Option<ReadingScore>,
    /// The second candidate's score.
    pub second: Option<ReadingScore>,
    /// The functions block: today's profile (`base`) and the candidates.
    pub fits: Vec<FitRow>,
    /// Each candidate's NEPSO as a context row (its `source` is the
    /// candidate's name), for the comparison with the context rows.
    pub nepso: Vec<ContextRow>,
    /// The context rows.
    pub context: Vec<ContextRow>,
    /// The power of T1 and T2.
    pub power: Vec<PowerRow>,
}

impl Adoption {
    /// The tests of a candidate (empty before its runs).
    pub fn tests(score: &Option<ReadingScore>) -> Vec<PsoTests> {
        score.as_ref().map(rule::pso_tests).unwrap_or_default()
    }

    /// The fit row of reading `name`.
    pub fn fit(&self, name: &str) -> Option<&FitRow> {
        self.fits.iter().find(|f| f.reading == name)
    }

    /// Whether the second candidate passes the functions (None before the
    /// fits).
    pub fn second_functions(&self) -> Option<bool> {
        Some(rule::functions_pass(
            self.fit(&self.spec.second)?,
            self.fit("base")?,
        ))
    }

    /// Whether both candidates have every run of every method.
    pub fn complete(&self) -> bool {
        [&self.first, &self.second]
            .iter()
            .all(|s| s.as_ref().is_some_and(|s| s.seeds() == self.runs))
    }

    /// The rule's decision (`Decision::Incomplete` until every run and
    /// the functions are in).
    pub fn decision(&self) -> Decision {
        match self.second_functions() {
            Some(functions) if self.complete() => rule::decide(
                &Self::tests(&self.first),
                &Self::tests(&self.second),
                functions,
            ),
            _ => Decision::Incomplete,
        }
    }
}

/// The folder that holds `out` = `<root>/<name>`: the root under which the
/// other studies' folders are found by their names.
pub fn results_root(out: &Path, name: &str) -> Result<PathBuf> {
    let mut root = out.to_path_buf();
    for part in name.split('/').rev() {
        if root.file_name().and_then(|f| f.to_str()) != Some(part) {
            bail!(
                "{}: an adoption sweep finds the other studies' folders beside its own, so its \
                 folder must end in its name `{name}` (the default `results/{name}`)",
                out.display()
            );
        }
        root.pop();
    }
    Ok(root)
}

/// The score of reading `reading` of the earlier folder sweep `file`
/// (relative to `sweep`'s file), from its folder under `root`; no replay.
fn prior_score(sweep: &Sweep, root: &Path, p: &PriorReading) -> Result<ReadingScore> {
    let path = sweep
        .path
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join(&p.sweep);
    let prior = Sweep::load(&path).with_context(|| format!("sweep.adoption: {}", p.sweep))?;
    let Some(name) = prior.spec.name.clone() else {
        bail!("{}: a prior block's sweep needs a `name`", path.display());
    };
    let readings = folder_readings(
        &prior,
        &root.join(&name),
        Some(std::slice::from_ref(&p.reading)),
    )?;
    let Some(r) = readings.first() else {
        bail!("{}: no reading `{}`", path.display(), p.reading);
    };
    table11::score_reading(r, false)?.with_context(|| {
        format!(
            "{}: reading `{}` has no finished runs in {}",
            path.display(),
            p.reading,
            r.dir.display()
        )
    })
}

/// The candidate `name` among `readings`, scored with replays (for the
/// walks).
fn candidate(readings: &[FolderReading], name: &str) -> Result<Option<ReadingScore>> {
    let Some(r) = readings.iter().find(|r| r.spec.name == name) else {
        bail!("sweep.adoption: `{name}` is not a reading of this sweep");
    };
    table11::score_reading(r, true)
}

/// The NEPSO of candidate `name` as a context row: its score (with the
/// walks) and its runs' curves.
fn nepso_row(
    readings: &[FolderReading],
    name: &str,
    score: &ReadingScore,
    runs: usize,
) -> Result<Option<ContextRow>> {
    let Some(r) = readings.iter().find(|r| r.spec.name == name) else {
        return Ok(None);
    };
    let Some(m) = r
        .methods
        .iter()
        .find(|m| m.config.algorithm == crate::optim::Algorithm::Nepso)
    else {
        return Ok(None);
    };
    let Some(s) = score.methods.iter().find(|x| x.is_nepso) else {
        return Ok(None);
    };
    let records = m.records(runs)?;
    Ok(Some(ContextRow {
        source: name.to_string(),
        score: s.clone(),
        evaluations: records.iter().map(|x| x.evaluations).max().unwrap_or(0),
        curves: records.iter().map(context::record_curve).collect(),
    }))
}

/// Score the adoption sweep `sweep` from its folder `out`.
pub fn score(
    sweep: &Sweep,
    spec: &AdoptionSpec,
    readings: &[FolderReading],
    out: &Path,
    threads: Option<usize>,
    progress: bool,
) -> Result<Adoption> {
    let name = sweep
        .spec
        .name
        .as_deref()
        .context("an adoption sweep needs a `name`")?;
    let root = results_root(out, name)?;
    let runs = sweep.spec.runs.unwrap_or(1);
    let seed = sweep.spec.seed.unwrap_or(0);
    let first = candidate(readings, &spec.first)?;
    let second = candidate(readings, &spec.second)?;
    let fits = table69::fit_rows(sweep, readings, out, threads, progress)?.unwrap_or_default();
    let mut nepso = Vec::new();
    for (name, s) in [(&spec.first, &first), (&spec.second, &second)] {
        if let Some(s) = s {
            nepso.extend(nepso_row(readings, name, s, runs)?);
        }
    }
    let mut context = Vec::new();
    let dir = sweep.path.parent().unwrap_or_else(|| Path::new("."));
    let context_file = dir.join(&spec.context);
    let context_name = crate::experiment::LoadedScenario::load(&context_file)?
        .scenario
        .experiment
        .name;
    context.extend(context::folder_rows(
        &context_file,
        &root.join(&context_name),
    )?);
    context.extend(context::pycma_row(&root.join(&spec.pycma))?);
    let prior = prior_score(sweep, &root, &spec.prior)?;
    let pooled = spec
        .pooled
        .iter()
        .map(|p| prior_score(sweep, &root, p))
        .collect::<Result<Vec<_>>>()?;
    let mut power = power::t1_design(&prior, &pooled, runs);
    for s in [&first, &second].into_iter().flatten() {
        power.extend(power::t1_detectable(s));
    }
    power.extend(power::t2_resampled(&prior, runs, seed, power::T2_RESAMPLES));
    Ok(Adoption {
        spec: spec.clone(),
        runs,
        first,
        second,
        fits,
        nepso,
        context,
        power,
    })
}

/// Write the adoption's files beside `out`; returns what they show (its
/// summary as Markdown is [`crate::report::adoption::markdown`]).
pub fn write_all(
    sweep: &Sweep,
    spec: &AdoptionSpec,
    readings: &[FolderReading],
    out: &Path,
    threads: Option<usize>,
    progress: bool,
) -> Result<Adoption> {
    // The sweep's own files are written under its folder's lock.
    let _lock = crate::experiment::lock::FolderLock::acquire(out)?;
    let a = score(sweep, spec, readings, out, threads, progress)?;
    let file = |suffix: &str| PathBuf::from(format!("{}{suffix}", out.display()));
    let write = |suffix: &str, text: String| {
        crate::experiment::store::write_atomic(&file(suffix), text.as_bytes())
    };
    write(".csv", tables::adoption_csv(&a))?;
    write("-power.csv", tables::power_csv(&a))?;
    write("-functions.csv", tables::functions_csv(&a))?;
    write("-context.csv", tables::context_csv(&a))?;
    tables::figures(&a, readings, out)?;
    Ok(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_is_the_folder_above_the_sweeps_name() {
        let out = Path::new("results/cpg-study/adoption");
        assert_eq!(
            results_root(out, "cpg-study/adoption").unwrap(),
            PathBuf::from("results")
        );
        let e = results_root(Path::new("/tmp/x"), "cpg-study/adoption").unwrap_err();
        assert!(e.to_string().contains("must end in its name"), "{e}");
    }
}
