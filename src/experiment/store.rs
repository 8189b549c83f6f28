//! What an output folder holds between and after runs, and how it is written
//! so that a kill at any moment loses at most the current generation:
//!
//! ```text
//! <out>/scenario.toml        the scenario text as run
//! <out>/scenario.hash        hash of its parsed content (resume/merge guard)
//! <out>/checkpoints/<job>.cbor  an unfinished job after its last generation
//! <out>/runs/<job>.cbor      a finished job's record
//! ```
//!
//! Every file is written to `*.tmp`, fsynced, then renamed over the target
//! (atomic on POSIX), so a reader sees either the old or the new content.
//! CBOR keeps every `f64` exactly, infinities included.

use super::job::Job;
use crate::optim::{BestSoFar, SolverState};
use crate::seed::SearchRng;
use anyhow::{bail, Context, Result};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::fs;
use std::path::{Path, PathBuf};

/// One row of `curves.csv`: the best so far after a generation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveRow {
    /// Generations completed.
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Best value so far.
    pub best_fitness: f64,
    /// The tag of the best-so-far evaluation (the biped's fitness branch).
    pub branch: Option<String>,
}

/// One generation of the trace of a search's internals (`nepso run
/// --trace`; the columns are described in [`super::trace`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceRow {
    /// Generations completed.
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Fraction of the generation's evaluations in eq. 28 (biped).
    pub eq28_fraction: Option<f64>,
    /// Fraction with torso_x of at least [`super::trace::MOVING_METRES`] (biped).
    pub moving_fraction: Option<f64>,
    /// Mean RMS normalised distance of the evaluated positions to their
    /// centroid.
    pub diversity: Option<f64>,
    /// Whether NEPSO moved with an e_best (eq. 18) this generation.
    pub eq18: bool,
    /// RMS normalised distance from e_best to gbest.
    pub ebest_to_gbest: Option<f64>,
    /// RMS normalised distance from e_best to its nearest repository entry.
    pub ebest_to_nearest_entry: Option<f64>,
    /// e_best's kernel estimate.
    pub ebest_estimate: Option<f64>,
    /// e_best's value, evaluated outside the search.
    pub ebest_true: Option<f64>,
    /// The tag of that evaluation.
    pub ebest_branch: Option<String>,
}

/// An unfinished job, after its latest generation.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The scenario content hash.
    pub scenario_hash: String,
    /// Method label.
    pub method: String,
    /// The job.
    pub method_index: usize,
    /// The run.
    pub run: usize,
    /// The solver state.
    pub state: SolverState,
    /// The random stream, positioned after the generation.
    pub rng: SearchRng,
    /// Curve rows so far.
    pub curve: Vec<CurveRow>,
    /// Wall-clock microseconds spent in the search so far.
    pub elapsed_us: u64,
    /// The trace rows so far (`--trace`; absent otherwise, so an untraced
    /// checkpoint is byte for byte what it was before the trace existed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trace: Vec<TraceRow>,
}

/// A finished job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The scenario content hash.
    pub scenario_hash: String,
    /// Method label.
    pub method: String,
    /// Index of the method.
    pub method_index: usize,
    /// Run index.
    pub run: usize,
    /// One row per generation.
    pub curve: Vec<CurveRow>,
    /// The best position and its evaluation.
    pub best: Option<BestSoFar>,
    /// Evaluations used.
    pub evaluations: usize,
    /// Wall-clock microseconds spent in the search (init, ask, evaluate,
    /// tell; not checkpoint I/O).
    pub elapsed_us: u64,
    /// One trace row per generation (`--trace`; absent otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trace: Vec<TraceRow>,
}

/// The paths of an output folder.
#[derive(Debug, Clone)]
pub struct OutDir {
    /// The folder.
    pub root: PathBuf,
}

impl OutDir {
    /// Wrap a path (nothing is created).
    pub fn new(root: impl Into<PathBuf>) -> Self {
        OutDir { root: root.into() }
    }
    /// `runs/`.
    pub fn runs(&self) -> PathBuf {
        self.root.join("runs")
    }
    /// `checkpoints/`.
    pub fn checkpoints(&self) -> PathBuf {
        self.root.join("checkpoints")
    }
    /// A job's record.
    pub fn record_path(&self, job: Job) -> PathBuf {
        self.runs().join(format!("{}.cbor", job.stem()))
    }
    /// A job's checkpoint.
    pub fn checkpoint_path(&self, job: Job) -> PathBuf {
        self.checkpoints().join(format!("{}.cbor", job.stem()))
    }
    /// `scenario.hash`.
    pub fn hash_path(&self) -> PathBuf {
        self.root.join("scenario.hash")
    }
    /// `scenario.toml`.
    pub fn scenario_path(&self) -> PathBuf {
        self.root.join("scenario.toml")
    }

    /// `untimed`: present while the folder's last `nepso run` had
    /// `--no-timing`, so that `nepso merge` of such slices leaves
    /// `mean_time_us` empty as well.
    pub fn untimed_path(&self) -> PathBuf {
        self.root.join("untimed")
    }

    /// Whether the folder's last run had `--no-timing`.
    pub fn is_untimed(&self) -> bool {
        self.untimed_path().exists()
    }

    /// Record whether the folder's run is timed (writes or removes
    /// `untimed`).
    pub fn set_timed(&self, timed: bool) -> Result<()> {
        let p = self.untimed_path();
        if timed {
            match fs::remove_file(&p) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    Err(e).with_context(|| format!("removing {}", p.display()))
                }
                _ => Ok(()),
            }
        } else {
            write_atomic(&p, b"this folder was run with --no-timing\n")
        }
    }

    /// The stored scenario hash, if any.
    pub fn stored_hash(&self) -> Result<Option<String>> {
        match fs::read_to_string(self.hash_path()) {
            Ok(s) => Ok(Some(s.trim().to_string())),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(e).with_context(|| format!("reading {}", self.hash_path().display())),
        }
    }

    /// Create the folders and store the scenario (text and hash). Refuses a
    /// folder that holds a different scenario.
    pub fn prepare(&self, text: &str, hash: &str) -> Result<()> {
        fs::create_dir_all(self.runs())
            .with_context(|| format!("creating {}", self.runs().display()))?;
        fs::create_dir_all(self.checkpoints())
            .with_context(|| format!("creating {}", self.checkpoints().display()))?;
        if let Some(stored) = self.stored_hash()? {
            if stored != hash {
                bail!(
                    "{} holds results of a different scenario (content hash {stored}, this one {hash}); \
                     use another --out, or --force to discard them",
                    self.root.display()
                );
            }
            return Ok(());
        }
        // Scenario text first, hash last: a folder with a hash always has its text.
        write_atomic(&self.scenario_path(), text.as_bytes())?;
        write_atomic(&self.hash_path(), format!("{hash}\n").as_bytes())
    }

    /// Delete runs, checkpoints, the stored scenario and the outputs
    /// (`--force`), so no file of the old run survives to mislead.
    pub fn wipe(&self) -> Result<()> {
        for dir in [self.runs(), self.checkpoints(), self.root.join("gaits")] {
            if dir.exists() {
                fs::remove_dir_all(&dir).with_context(|| format!("removing {}", dir.display()))?;
            }
        }
        let outputs = [
            "curves.csv",
            "summary.csv",
            "best-params.csv",
            "convergence.svg",
            "convergence.png",
        ];
        let files = [self.hash_path(), self.scenario_path(), self.untimed_path()]
            .into_iter()
            .chain(outputs.iter().map(|f| self.root.join(f)));
        for f in files {
            if f.exists() {
                fs::remove_file(&f).with_context(|| format!("removing {}", f.display()))?;
            }
        }
        Ok(())
    }
}

/// Write `bytes` to `path` atomically: `path.tmp`, fsync, rename. A failed
/// write (no space, an I/O error) removes `path.tmp`, leaves `path` as it
/// was and returns a [`super::WriteError`] that names the file, the cause in
/// words and what to do.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(super::write::atomic(path, bytes)?)
}

/// Serialise `value` as CBOR atomically to `path`.
pub fn save<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let mut bytes = Vec::new();
    ciborium::into_writer(value, &mut bytes)
        .map_err(|e| anyhow::anyhow!("encoding {}: {e}", path.display()))?;
    write_atomic(path, &bytes)
}

/// Read a CBOR file, `None` when it does not exist.
pub fn load<T: DeserializeOwned>(path: &Path) -> Result<Option<T>> {
    let bytes = match fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    ciborium::from_reader(bytes.as_slice())
        .map(Some)
        .map_err(|e| {
            anyhow::anyhow!(
                "decoding {}: {e} (a damaged file: delete it to rerun that job)",
                path.display()
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_keep_floats_exactly() {
        let dir = tempfile::tempdir().unwrap();
        let rec = RunRecord {
            scenario_hash: "h".into(),
            method: "a".into(),
            method_index: 0,
            run: 1,
            curve: vec![
                CurveRow {
                    generation: 1,
                    evaluations: 3,
                    best_fitness: f64::INFINITY,
                    branch: None,
                },
                CurveRow {
                    generation: 2,
                    evaluations: 6,
                    best_fitness: 0.1 + 0.2,
                    branch: Some("eq28".into()),
                },
            ],
            best: None,
            evaluations: 6,
            elapsed_us: 5,
            trace: Vec::new(),
        };
        let p = dir.path().join("r.cbor");
        save(&p, &rec).unwrap();
        let back: RunRecord = load(&p).unwrap().unwrap();
        assert_eq!(back, rec);
        assert!(!dir.path().join("r.cbor.tmp").exists());
        assert!(load::<RunRecord>(&dir.path().join("none"))
            .unwrap()
            .is_none());
    }

    #[test]
    fn prepare_refuses_another_scenario() {
        let dir = tempfile::tempdir().unwrap();
        let out = OutDir::new(dir.path().join("o"));
        out.prepare("x", "aaaa").unwrap();
        out.prepare("x", "aaaa").unwrap();
        let e = out.prepare("y", "bbbb").unwrap_err();
        assert!(e.to_string().contains("different scenario"), "{e}");
        out.wipe().unwrap();
        out.prepare("y", "bbbb").unwrap();
    }
}
