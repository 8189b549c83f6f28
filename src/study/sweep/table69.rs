//! The Tables 6–9 fit of a folder sweep's readings (`[sweep] table69`,
//! the NEPSO screen's "one NEPSO for the whole paper"). The named sweep file gives
//! the bases (the four table scenarios), the seed block and the runs; its
//! readings are replaced by the folder sweep's own (the same names and
//! overrides, less the `biped.` ones, which a test function does not
//! have, and less a method's `k` and `m`: those are each experiment's
//! budget, printed by the paper for the robot in Table 10 and for the
//! functions in Table 5, which the fit keeps, as docs/study-cpg.md wrote
//! before the screen), so a robot reading and its Tables 6–9 fit are the
//! same NEPSO reading by construction. The fit is the numerical study's
//! ([`super::score`]).

use super::execute::{run_sweep, SweepOptions};
use super::expand::Sweep;
use super::folders::FolderReading;
use super::score;
use anyhow::{Context, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The sweep file of `sweep`'s `table69`, with `readings` as its cases.
pub(crate) fn fit_sweep(sweep: &Sweep, readings: &[FolderReading]) -> Result<Option<Sweep>> {
    let Some(file) = &sweep.spec.table69 else {
        return Ok(None);
    };
    let path: PathBuf = sweep
        .path
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join(file);
    let mut fit = Sweep::load(&path).with_context(|| format!("sweep.table69 = {file:?}"))?;
    fit.spec.axes = toml::Table::new();
    fit.spec.include_base = true;
    fit.spec.cases = readings
        .iter()
        .filter(|r| r.spec.name != "base")
        .map(|r| {
            let mut case = toml::Table::new();
            case.insert("name".into(), toml::Value::String(r.spec.name.clone()));
            for (k, v) in &r.spec.overrides {
                if carries_over(k) {
                    case.insert(k.clone(), v.clone());
                }
            }
            case
        })
        .collect();
    Ok(Some(fit))
}

/// Whether a robot reading's override `key` is part of its NEPSO reading,
/// and so of its Tables 6–9 fit: not the robot's own (`biped.`), not a
/// method's K or M (`methods.<method>.k` / `.m`, the experiment's budget).
pub(crate) fn carries_over(key: &str) -> bool {
    if key.starts_with("biped.") {
        return false;
    }
    match key.strip_prefix("methods.") {
        Some(rest) => !(rest.ends_with(".k") || rest.ends_with(".m")),
        None => true,
    }
}

/// The fit sweep's score of one reading: its name, fit and claims.
#[derive(Debug, Clone, PartialEq)]
pub struct FitRow {
    /// The reading's name (`base` is the fit sweep's own bases unchanged).
    pub reading: String,
    /// The numerical study's fit.
    pub fit: f64,
    /// How many printed values entered it.
    pub n_fit: usize,
    /// Per claim of the fit sweep: (its name, its kind is `best`, whether
    /// it holds, its largest paired two-sided Wilcoxon p; NaN if none).
    pub claims: Vec<(String, bool, bool, f64)>,
}

/// Run the fit sweep of `sweep` for `readings` (in memory, seconds to
/// minutes), write its tables as `<out>-table69/` (`readings.csv`,
/// `sweep.csv`), and return each reading's fit by name. `None` without
/// `[sweep] table69`.
pub(crate) fn fits(
    sweep: &Sweep,
    readings: &[FolderReading],
    out: &Path,
    threads: Option<usize>,
    progress: bool,
) -> Result<Option<BTreeMap<String, f64>>> {
    Ok(fit_rows(sweep, readings, out, threads, progress)?
        .map(|rows| rows.into_iter().map(|r| (r.reading, r.fit)).collect()))
}

/// [`fits`] with each reading's claims, in the fit sweep's order (`base`
/// first).
pub(crate) fn fit_rows(
    sweep: &Sweep,
    readings: &[FolderReading],
    out: &Path,
    threads: Option<usize>,
    progress: bool,
) -> Result<Option<Vec<FitRow>>> {
    let Some(fit) = fit_sweep(sweep, readings)? else {
        return Ok(None);
    };
    let dir = PathBuf::from(format!("{}-table69", out.display()));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let _lock = crate::experiment::lock::FolderLock::acquire(&dir)?;
    let res = run_sweep(
        &fit,
        &SweepOptions {
            threads,
            progress,
            progress_file: Some(dir.join("sweep-progress.cbor")),
            ..Default::default()
        },
    )?;
    let scores = score::score(&res, &fit.spec)?;
    let write = |name: &str, text: String| {
        crate::experiment::store::write_atomic(&dir.join(name), text.as_bytes())
    };
    write(
        "readings.csv",
        score::readings_csv(&res, &fit.spec, &scores),
    )?;
    write("sweep.csv", score::sweep_csv(&res, &fit.spec, &scores))?;
    Ok(Some(
        scores
            .iter()
            .map(|s| FitRow {
                reading: res.readings[s.reading].name.clone(),
                fit: s.fit,
                n_fit: s.n_fit,
                claims: fit
                    .spec
                    .claims
                    .iter()
                    .zip(&s.claims)
                    .map(|(c, &(holds, p))| {
                        let best = matches!(c, super::spec::Claim::Best { .. });
                        (c.name().to_string(), best, holds, p)
                    })
                    .collect(),
            })
            .collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::carries_over;

    #[test]
    fn the_fit_keeps_nepso_fields_and_drops_the_robot_and_the_budget() {
        assert!(carries_over("interpretation.sampling"));
        assert!(carries_over("interpretation.bandwidth_h"));
        assert!(carries_over("methods.nepso.alpha"));
        assert!(!carries_over("biped.model.inertia_radius"));
        assert!(!carries_over("methods.nepso.k"));
        assert!(!carries_over("methods.nepso.m"));
    }
}
