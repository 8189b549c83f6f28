//! `nepso check <results folder>`: every run record and checkpoint of an
//! output folder decoded ([`store::decode`]) and matched against the
//! folder's scenario (its content hash, the job its name says, the
//! method's label); the damaged and the foreign ones listed in words, and
//! with `--quarantine` moved to `<folder>/quarantine/` under their names,
//! so that `nepso run --resume` reruns just their jobs (a job's outputs
//! are a pure function of its seeds, so the rerun gives the same bytes).

use super::job::Job;
use super::scenario::LoadedScenario;
use super::store::{self, Checkpoint, FileKind, OutDir, RunRecord};
use anyhow::{bail, Context, Result};
use std::fmt;
use std::fs;
use std::path::{Path, PathBuf};

/// The folder the quarantined files go to, inside the output folder.
pub const QUARANTINE: &str = "quarantine";

/// What is wrong with a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Fault {
    /// It does not decode as what its folder holds.
    Damaged(String),
    /// It decodes, but is not the job of this folder's scenario that its
    /// name says.
    Foreign(String),
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fault::Damaged(why) | Fault::Foreign(why) => f.write_str(why),
        }
    }
}

/// A damaged or foreign record or checkpoint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadFile {
    /// The file.
    pub path: PathBuf,
    /// What is wrong with it.
    pub fault: Fault,
}

/// What `check_folder` found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FolderCheck {
    /// The folder.
    pub root: PathBuf,
    /// The scenario's jobs.
    pub jobs: usize,
    /// Sound records (each of a distinct job).
    pub records: usize,
    /// Sound checkpoints.
    pub checkpoints: usize,
    /// The damaged and foreign files, by path.
    pub bad: Vec<BadFile>,
    /// What is odd about the folder but moves nothing (its scenario files
    /// disagree).
    pub notes: Vec<String>,
}

impl FolderCheck {
    /// The summary line.
    pub fn summary(&self) -> String {
        let damaged = self
            .bad
            .iter()
            .filter(|b| matches!(b.fault, Fault::Damaged(_)))
            .count();
        let foreign = self.bad.len() - damaged;
        format!(
            "{}: {} jobs, {} sound records, {} sound checkpoints, {damaged} damaged and {foreign} \
             foreign file(s)",
            self.root.display(),
            self.jobs,
            self.records,
            self.checkpoints
        )
    }

    /// The command that reruns the jobs of the quarantined files.
    pub fn resume_command(&self) -> String {
        let out = OutDir::new(&self.root);
        format!(
            "nepso run {} --out {} --resume",
            out.scenario_path().display(),
            self.root.display()
        )
    }
}

/// Check every `runs/*.cbor` and `checkpoints/*.cbor` of the output
/// folder `root` against its `scenario.toml` and `scenario.hash`. An
/// error only when the folder is not an output folder (no scenario
/// files) or cannot be read; every bad record or checkpoint is a
/// [`BadFile`].
pub fn check_folder(root: &Path) -> Result<FolderCheck> {
    let out = OutDir::new(root);
    let Some(hash) = out.stored_hash()? else {
        bail!(
            "{} has no scenario.hash: not an output folder of `nepso run`",
            root.display()
        );
    };
    let path = out.scenario_path();
    let text = fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let loaded = LoadedScenario::from_text(&path, text)?;
    let mut notes = Vec::new();
    let own = loaded.content_hash();
    if own != hash {
        notes.push(format!(
            "{}'s content hash is {own}, but scenario.hash says {hash}: the records are checked \
             against scenario.hash, which `nepso run --resume` compares",
            path.display()
        ));
    }
    let s = &loaded.scenario;
    let method = |job: Job| {
        (job.method < s.methods.len() && job.run < s.experiment.runs)
            .then(|| s.methods[job.method].name.as_str())
    };
    let mut check = FolderCheck {
        root: root.to_path_buf(),
        jobs: s.methods.len() * s.experiment.runs,
        records: 0,
        checkpoints: 0,
        bad: Vec::new(),
        notes,
    };
    for (dir, kind) in [
        (out.runs(), FileKind::Record),
        (out.checkpoints(), FileKind::Checkpoint),
    ] {
        for path in cbor_files(&dir)? {
            let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
            let Some((job, method)) = Job::from_stem(stem).and_then(|j| Some((j, method(j)?)))
            else {
                check.bad.push(BadFile {
                    path,
                    fault: Fault::Foreign(format!(
                        "not a job of this scenario ({} methods, {} runs; a job's file is named \
                         like m00-r0000.cbor)",
                        s.methods.len(),
                        s.experiment.runs
                    )),
                });
                continue;
            };
            let bytes = fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
            let fault = match kind {
                FileKind::Record => match store::decode::<RunRecord>(&bytes, kind) {
                    Ok(r) => r.foreign(&hash, job, method).map(Fault::Foreign),
                    Err(e) => Some(Fault::Damaged(e.to_string())),
                },
                _ => match store::decode::<Checkpoint>(&bytes, kind) {
                    Ok(c) => c.foreign(&hash, job, method).map(Fault::Foreign),
                    Err(e) => Some(Fault::Damaged(e.to_string())),
                },
            };
            match fault {
                Some(fault) => check.bad.push(BadFile { path, fault }),
                None if kind == FileKind::Record => check.records += 1,
                None => check.checkpoints += 1,
            }
        }
    }
    Ok(check)
}

/// The `*.cbor` files of `dir` by name (none when it does not exist).
fn cbor_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries = match fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("reading {}", dir.display())),
    };
    let mut files = Vec::new();
    for e in entries {
        let p = e
            .with_context(|| format!("reading {}", dir.display()))?
            .path();
        if p.extension().is_some_and(|x| x == "cbor") && p.is_file() {
            files.push(p);
        }
    }
    files.sort();
    Ok(files)
}

/// Move every bad file of `check` into `<folder>/quarantine/runs/` or
/// `.../checkpoints/` under its name; a name already taken there gets a
/// number (`m00-r0001.2.cbor`), so no earlier quarantined file is ever
/// overwritten. Returns each (from, to).
pub fn quarantine(check: &FolderCheck) -> Result<Vec<(PathBuf, PathBuf)>> {
    // It moves a folder's files: not while a run writes there (one writer per folder).
    let _lock = super::lock::FolderLock::acquire(&check.root)?;
    let mut moved = Vec::new();
    for bad in &check.bad {
        let from = &bad.path;
        let sub = from
            .parent()
            .and_then(Path::file_name)
            .map(PathBuf::from)
            .unwrap_or_default();
        let dir = check.root.join(QUARANTINE).join(sub);
        fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let to = move_without_overwriting(from, &dir)?;
        moved.push((from.clone(), to));
    }
    Ok(moved)
}

/// Move `from` into `dir` under its name, or the first free numbered one.
fn move_without_overwriting(from: &Path, dir: &Path) -> Result<PathBuf> {
    let stem = from.file_stem().and_then(|s| s.to_str()).unwrap_or("file");
    let ext = from.extension().and_then(|s| s.to_str()).unwrap_or("cbor");
    for n in 1..=u32::MAX {
        let name = if n == 1 {
            format!("{stem}.{ext}")
        } else {
            format!("{stem}.{n}.{ext}")
        };
        let to = dir.join(name);
        // A hard link is made only where no file is: the no-clobber move.
        match fs::hard_link(from, &to) {
            Ok(()) => {
                fs::remove_file(from).with_context(|| format!("removing {}", from.display()))?;
                return Ok(to);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            // No hard links here (some file systems): a rename after a look.
            Err(_) if !to.exists() => {
                fs::rename(from, &to)
                    .with_context(|| format!("moving {} to {}", from.display(), to.display()))?;
                return Ok(to);
            }
            Err(e) => {
                return Err(e)
                    .with_context(|| format!("moving {} to {}", from.display(), to.display()))
            }
        }
    }
    bail!("{} holds 2^32 files named like {stem}", dir.display())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::store::{save, CurveRow};

    const SCENARIO: &str = "[experiment]\nname = \"c\"\nseed = 1\nruns = 2\n\n[problem]\nkind = \
                            \"function\"\nfunction = \"sphere\"\ndimension = 2\n\n[[methods]]\nname \
                            = \"a\"\nalgorithm = \"canonical\"\nswarm = 4\ngenerations = 2\n";

    fn record(hash: &str, run: usize) -> RunRecord {
        RunRecord {
            scenario_hash: hash.into(),
            method: "a".into(),
            method_index: 0,
            run,
            curve: vec![CurveRow {
                generation: 1,
                evaluations: 4,
                best_fitness: 1.0,
                branch: None,
            }],
            best: None,
            evaluations: 4,
            elapsed_us: 0,
            trace: Vec::new(),
        }
    }

    #[test]
    fn check_lists_and_quarantine_moves_without_overwriting() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("out");
        let out = OutDir::new(&root);
        let path = out.scenario_path();
        let loaded = LoadedScenario::from_text(&path, SCENARIO.to_string()).unwrap();
        let hash = loaded.content_hash();
        out.prepare(SCENARIO, &hash).unwrap();
        save(
            &out.record_path(Job { method: 0, run: 0 }),
            &record(&hash, 0),
        )
        .unwrap();
        // Empty, another scenario's, and a job the scenario has not.
        fs::write(out.record_path(Job { method: 0, run: 1 }), b"").unwrap();
        save(
            &out.checkpoints().join("m00-r0001.cbor"),
            &record("other", 1),
        )
        .unwrap();
        save(&out.runs().join("m01-r0000.cbor"), &record(&hash, 0)).unwrap();
        let c = check_folder(&root).unwrap();
        assert_eq!(
            (c.jobs, c.records, c.checkpoints, c.bad.len()),
            (2, 1, 0, 3),
            "{c:?}"
        );
        let why: Vec<String> = c.bad.iter().map(|b| b.fault.to_string()).collect();
        assert!(why[0].starts_with("an empty file"), "{why:?}");
        assert!(
            why[1].starts_with("not a job of this scenario (1 methods, 2 runs"),
            "{why:?}"
        );
        // A record in checkpoints/ is damaged there, whosever it is.
        assert!(
            why[2].contains("a run record where a checkpoint should be"),
            "{why:?}"
        );
        assert!(
            c.summary().ends_with("2 damaged and 1 foreign file(s)"),
            "{}",
            c.summary()
        );
        let moved = quarantine(&c).unwrap();
        assert_eq!(moved.len(), 3);
        assert!(moved
            .iter()
            .all(|(from, to)| !from.exists() && to.is_file()));
        assert!(root.join("quarantine/runs/m00-r0001.cbor").is_file());
        assert!(root.join("quarantine/checkpoints/m00-r0001.cbor").is_file());
        let c = check_folder(&root).unwrap();
        assert!(c.bad.is_empty() && c.records == 1, "{c:?}");
        // The same name again: numbered, the first kept.
        fs::write(out.record_path(Job { method: 0, run: 1 }), b"x").unwrap();
        let moved = quarantine(&check_folder(&root).unwrap()).unwrap();
        assert_eq!(moved[0].1, root.join("quarantine/runs/m00-r0001.2.cbor"));
        assert_eq!(
            fs::read(root.join("quarantine/runs/m00-r0001.cbor")).unwrap(),
            b""
        );
        // Not an output folder.
        let e = check_folder(dir.path()).unwrap_err().to_string();
        assert!(e.contains("no scenario.hash"), "{e}");
    }
}
