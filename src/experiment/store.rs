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

/// Read a CBOR file, `None` when it does not exist. A file that does not
/// decode is an error that names it and says in words what is wrong
/// ([`DecodeError`]) and how to get past it.
///
/// Memory: the file's bytes, and what the decoded value holds; a length
/// field cannot make it allocate more, since ciborium reads strings in
/// 4 KiB pieces and serde reserves at most 1 MiB for a sequence before its
/// items are read (a crafted length of 2^64 is refused in a few MB), and
/// the diagnosis ([`decode`]) keeps only a stack of at most 256 open
/// containers.
pub fn load<T: DeserializeOwned>(path: &Path) -> Result<Option<T>> {
    let bytes = match fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    let kind = FileKind::of(path);
    decode(&bytes, kind)
        .map(Some)
        .map_err(|e| anyhow::anyhow!("{}: {e}; {}", path.display(), kind.way_out(path)))
}

/// What a CBOR file of an output folder should hold, by where it lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// `runs/*.cbor`.
    Record,
    /// `checkpoints/*.cbor`.
    Checkpoint,
    /// Another file (a sweep's `sweep-progress.cbor`).
    Other,
}

impl FileKind {
    /// The kind of the file at `path`: its folder's name says it.
    pub fn of(path: &Path) -> Self {
        let folder = path.parent().and_then(Path::file_name);
        match folder.and_then(|f| f.to_str()) {
            Some("runs") => FileKind::Record,
            Some("checkpoints") => FileKind::Checkpoint,
            _ => FileKind::Other,
        }
    }

    /// "a run record", "a checkpoint".
    pub fn name(self) -> &'static str {
        match self {
            FileKind::Record => "a run record",
            FileKind::Checkpoint => "a checkpoint",
            FileKind::Other => "the file expected here",
        }
    }

    /// What to do about a bad file of this kind at `path`.
    pub(crate) fn way_out(self, path: &Path) -> String {
        match self {
            FileKind::Record | FileKind::Checkpoint => {
                let folder = path
                    .parent()
                    .and_then(Path::parent)
                    .unwrap_or(Path::new("."));
                format!(
                    "`nepso check {} --quarantine` moves it aside, and `--resume` then reruns its job",
                    folder.display()
                )
            }
            FileKind::Other => "delete it to start its work over".to_string(),
        }
    }
}

/// Why bytes are not the file they should be, in words (the path is the
/// caller's: [`load`] puts it first).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DecodeError {
    /// No byte at all.
    #[error("an empty file (0 bytes), not {}: it was cut before its first byte was written", .0.name())]
    Empty(FileKind),
    /// It ends inside an item.
    #[error("truncated: it ends after {len} bytes, in the middle of {} (a write cut short)", .kind.name())]
    Truncated {
        /// What it should hold.
        kind: FileKind,
        /// Its length.
        len: usize,
    },
    /// A length field larger than the file.
    #[error(
        "damaged: a length field at byte {offset} claims {claimed} {unit}, more than the \
         {left} bytes left in the file (a damaged or crafted length)"
    )]
    Length {
        /// Where the item starts.
        offset: usize,
        /// What it claims.
        claimed: u64,
        /// What it counts.
        unit: &'static str,
        /// The bytes after its header.
        left: usize,
    },
    /// Not CBOR.
    #[error(
        "not {}: byte {offset} (0x{byte:02x}) cannot begin a CBOR item there (random bytes, \
         or a file of another kind)", .kind.name()
    )]
    NotCbor {
        /// What it should hold.
        kind: FileKind,
        /// Where.
        offset: usize,
        /// The byte.
        byte: u8,
    },
    /// Nested too deeply.
    #[error("not {}: its CBOR nests more than {} levels deep at byte {offset}", .kind.name(), super::cbor::MAX_DEPTH)]
    TooDeep {
        /// What it should hold.
        kind: FileKind,
        /// Where.
        offset: usize,
    },
    /// A record where a checkpoint should be, or the other way round.
    #[error("{} where {} should be (a file put in the wrong folder)", .found.name(), .kind.name())]
    WrongKind {
        /// What it should hold.
        kind: FileKind,
        /// What it holds.
        found: FileKind,
    },
    /// CBOR that does not hold the fields of `kind` (or bytes that end
    /// before they would, but break its layout first).
    #[error(
        "not {}: its CBOR does not hold the fields of one ({detail}): random bytes, or a file \
         of another kind", .kind.name()
    )]
    Shape {
        /// What it should hold.
        kind: FileKind,
        /// serde's words (a field missing, a type where another belongs).
        detail: String,
    },
}

/// Decode `bytes`, the content of a file of `kind`. On failure the error
/// says what is wrong, from a walk over the CBOR headers
/// (`cbor::shape`) and the kind of ciborium's error, never from
/// its debug format: a length no file reaches, a byte no CBOR item starts
/// with and too deep a nesting are what the walk finds; the bytes end
/// early (a write cut short) only when the decoder, too, read up to their
/// end without a complaint; otherwise they do not hold the fields of
/// `kind` (or those of the other kind: a file in the wrong folder).
pub fn decode<T: DeserializeOwned>(bytes: &[u8], kind: FileKind) -> Result<T, DecodeError> {
    use super::cbor::{shape, Shape};
    use ciborium::de::Error;
    let err = match ciborium::from_reader::<T, _>(bytes) {
        Ok(v) => return Ok(v),
        Err(e) => e,
    };
    let ran_out = matches!(&err, Error::Io(e) if e.kind() == std::io::ErrorKind::UnexpectedEof);
    Err(match shape(bytes) {
        Shape::Empty => DecodeError::Empty(kind),
        Shape::Length {
            offset,
            claimed,
            unit,
            left,
        } => DecodeError::Length {
            offset,
            claimed,
            unit,
            left,
        },
        Shape::Invalid { offset, byte } => DecodeError::NotCbor { kind, offset, byte },
        Shape::TooDeep { offset } => DecodeError::TooDeep { kind, offset },
        Shape::Truncated if ran_out => DecodeError::Truncated {
            kind,
            len: bytes.len(),
        },
        Shape::Truncated | Shape::Whole => {
            let other = match kind {
                FileKind::Record => ciborium::from_reader::<Checkpoint, _>(bytes)
                    .is_ok()
                    .then_some(FileKind::Checkpoint),
                FileKind::Checkpoint => ciborium::from_reader::<RunRecord, _>(bytes)
                    .is_ok()
                    .then_some(FileKind::Record),
                FileKind::Other => None,
            };
            match other {
                Some(found) => DecodeError::WrongKind { kind, found },
                None => DecodeError::Shape {
                    kind,
                    detail: match err {
                        Error::Semantic(_, m) => m,
                        Error::RecursionLimitExceeded => "nested too deeply".to_string(),
                        Error::Syntax(at) => format!("invalid CBOR at byte {at}"),
                        Error::Io(_) if ran_out => "it ends early".to_string(),
                        Error::Io(e) => format!("a read failed: {e}"),
                    },
                },
            }
        }
    })
}

/// Why a decoded record or checkpoint is not job `job` of the scenario
/// whose content hash is `hash` and whose method `job.method` is called
/// `method`; `None` when it is.
fn foreign(
    kind: FileKind,
    (their_hash, their_method, index, run): (&str, &str, usize, usize),
    hash: &str,
    job: Job,
    method: &str,
) -> Option<String> {
    let what = kind.name();
    if their_hash != hash {
        return Some(format!(
            "{what} of another scenario (content hash {their_hash}; this folder's is {hash})"
        ));
    }
    let theirs = Job { method: index, run };
    if theirs != job {
        return Some(format!(
            "{what} of job {} (method `{their_method}`, run {run}), not of {}",
            theirs.stem(),
            job.stem()
        ));
    }
    (their_method != method).then(|| {
        format!(
            "{what} of method `{their_method}`, but method {index} of this scenario is `{method}`"
        )
    })
}

impl RunRecord {
    /// Why this record is not job `job` of the scenario hashed `hash`
    /// (whose method `job.method` is `method`), in words; `None` when it is.
    pub fn foreign(&self, hash: &str, job: Job, method: &str) -> Option<String> {
        let own = (
            &*self.scenario_hash,
            &*self.method,
            self.method_index,
            self.run,
        );
        foreign(FileKind::Record, own, hash, job, method)
    }
}

impl Checkpoint {
    /// Why this checkpoint is not job `job` of the scenario hashed `hash`
    /// (whose method `job.method` is `method`), in words; `None` when it is.
    pub fn foreign(&self, hash: &str, job: Job, method: &str) -> Option<String> {
        let own = (
            &*self.scenario_hash,
            &*self.method,
            self.method_index,
            self.run,
        );
        foreign(FileKind::Checkpoint, own, hash, job, method)
    }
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

    fn record() -> RunRecord {
        RunRecord {
            scenario_hash: "h".into(),
            method: "a".into(),
            method_index: 0,
            run: 1,
            curve: vec![CurveRow {
                generation: 1,
                evaluations: 3,
                best_fitness: 0.5,
                branch: Some("eq28".into()),
            }],
            best: None,
            evaluations: 3,
            elapsed_us: 5,
            trace: Vec::new(),
        }
    }

    /// Each damage in words, never in Rust's debug format.
    #[test]
    fn decode_errors_say_what_is_wrong() {
        let mut bytes = Vec::new();
        ciborium::into_writer(&record(), &mut bytes).unwrap();
        let said = |b: &[u8], kind: FileKind| {
            let e = decode::<RunRecord>(b, kind).unwrap_err().to_string();
            for dump in ["Error {", "Semantic(", "Io(", "Syntax(", "failed to fill"] {
                assert!(!e.contains(dump), "{e}");
            }
            e
        };
        let r = FileKind::Record;
        assert!(said(&[], r).starts_with("an empty file (0 bytes), not a run record"));
        for cut in [1, 2, bytes.len() / 2, bytes.len() - 1] {
            let e = said(&bytes[..cut], r);
            assert!(
                e.starts_with(&format!("truncated: it ends after {cut} bytes")),
                "{e}"
            );
        }
        // A map header that claims 2^40 entries.
        let mut crafted = vec![0xbb];
        crafted.extend((1u64 << 40).to_be_bytes());
        crafted.extend(&bytes[1..]);
        let e = said(&crafted, r);
        assert!(
            e.contains("claims 1099511627776 entries") && e.contains("crafted"),
            "{e}"
        );
        // An integer, and a map of unknown keys that runs out: not records.
        let e = said(&[0x02, 0x10, 0x33], r);
        assert!(
            e.starts_with("not a run record") && e.contains("integer `2`"),
            "{e}"
        );
        let e = said(&[0xa3, 0xa1, 0x01, 0x02], r);
        assert!(
            e.starts_with("not a run record") && e.contains("random bytes"),
            "{e}"
        );
        assert!(said(&[0x1c], r).contains("byte 0 (0x1c) cannot begin a CBOR item"));
        // A record where a checkpoint belongs.
        let e = decode::<Checkpoint>(&bytes, FileKind::Checkpoint).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a run record where a checkpoint should be (a file put in the wrong folder)"
        );
        // load names the file first and says how out.
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("runs/m00-r0001.cbor");
        fs::create_dir_all(p.parent().unwrap()).unwrap();
        fs::write(&p, &bytes[..10]).unwrap();
        let e = load::<RunRecord>(&p).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}: truncated", p.display())), "{e}");
        assert!(
            e.contains(&format!(
                "`nepso check {} --quarantine`",
                dir.path().display()
            )),
            "{e}"
        );
    }

    #[test]
    fn foreign_records_say_whose_they_are() {
        let r = record();
        let job = Job { method: 0, run: 1 };
        assert_eq!(r.foreign("h", job, "a"), None);
        let e = r.foreign("g", job, "a").unwrap();
        assert!(
            e.starts_with("a run record of another scenario (content hash h;"),
            "{e}"
        );
        let e = r.foreign("h", Job { method: 0, run: 2 }, "a").unwrap();
        assert_eq!(
            e,
            "a run record of job m00-r0001 (method `a`, run 1), not of m00-r0002"
        );
        let e = r.foreign("h", job, "b").unwrap();
        assert_eq!(
            e,
            "a run record of method `a`, but method 0 of this scenario is `b`"
        );
    }
}
