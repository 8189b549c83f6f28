//! `nepso merge`: join the run records of slices (`--runs`, `--shard`) into
//! the files one whole run writes.

use super::outputs;
use super::scenario::LoadedScenario;
use super::setup::Experiment;
use super::store::{self, OutDir};
use super::summary::Summary;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// Merge the slices in `dirs` into `out`; every (method, run) job must be in
/// one of them, all of the same scenario (same content hash). `mean_time_us`
/// is left empty unless `timing`, the scenario's `timing` and every slice
/// (none was run with `--no-timing`) allow it. `out` is locked while it is
/// written ([`super::lock`]).
pub fn merge(out: &Path, dirs: &[PathBuf], timing: bool) -> Result<Summary> {
    if dirs.is_empty() {
        bail!("nothing to merge: give at least one slice folder");
    }
    let slices: Vec<OutDir> = dirs.iter().map(OutDir::new).collect();
    let first = &slices[0];
    let text = std::fs::read_to_string(first.scenario_path()).with_context(|| {
        format!(
            "reading {} (is {} an output folder of `nepso run`?)",
            first.scenario_path().display(),
            first.root.display()
        )
    })?;
    let loaded = LoadedScenario::from_text(&first.scenario_path(), text)?;
    let exp = Experiment::build(loaded)?;
    for s in &slices {
        match s.stored_hash()? {
            Some(h) if h == exp.hash => {}
            Some(h) => bail!(
                "{} holds another scenario (hash {h}, {} has {}); only slices of one scenario merge",
                s.root.display(),
                first.root.display(),
                exp.hash
            ),
            None => bail!("{} has no scenario.hash: not an output folder", s.root.display()),
        }
    }
    let target = OutDir::new(out);
    // One writer per folder: the target is locked while it is written.
    let _lock = super::lock::FolderLock::acquire(out)?;
    target.prepare(&exp.loaded.text, &exp.hash)?;
    let mut missing = Vec::new();
    for job in exp.all_jobs() {
        let dst = target.record_path(job);
        if dst.exists() {
            continue;
        }
        match slices
            .iter()
            .map(|s| s.record_path(job))
            .find(|p| p.exists())
        {
            Some(src) => {
                let bytes =
                    std::fs::read(&src).with_context(|| format!("reading {}", src.display()))?;
                store::write_atomic(&dst, &bytes)?;
            }
            None => missing.push(job.stem()),
        }
    }
    if !missing.is_empty() {
        bail!(
            "the slices lack {} job(s): {} (run them with `nepso run --resume` on a slice folder)",
            missing.len(),
            missing.join(", ")
        );
    }
    let records = outputs::load_records(&exp, &target)?;
    // Slices run with --no-timing merge without times, as if --no-timing.
    let timing =
        timing && exp.scenario().experiment.timing && !slices.iter().any(OutDir::is_untimed);
    outputs::write_all(&exp, &records, &target.root, timing)
}
