//! Output folders of `nepso run` compared file by file: what a lone run
//! wrote against what a disturbed one did (`tests/experiment_lock.rs`,
//! `tests/experiment_write_faults.rs`); the arguments of such a run, and
//! the count of its records or checkpoints.

use nepso::experiment::store::{self, Checkpoint, RunRecord};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// `nepso run` of a tiny search into `out`: one thread, no timing (so that
/// every file is reproducible), quiet; then `extra`.
pub fn run_args<'a>(scenario: &'a Path, out: &'a Path, extra: &[&'a str]) -> Vec<&'a str> {
    let path = |p: &'a Path| p.to_str().expect("a UTF-8 path");
    let mut a = vec![
        "run",
        path(scenario),
        "--out",
        path(out),
        "--quiet",
        "--threads",
        "1",
        "--no-timing",
    ];
    a.extend_from_slice(extra);
    a
}

/// How many `.cbor` files (records or checkpoints) `dir` holds; 0 when it
/// does not exist yet.
pub fn cbor_count(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|e| e.path().extension().is_some_and(|x| x == "cbor"))
                .count()
        })
        .unwrap_or(0)
}

/// Every file below `dir` (relative path -> bytes).
pub fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_path_buf();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn is_record(rel: &Path) -> bool {
    rel.parent() == Some(Path::new("runs"))
}

/// A run record's content with its wall clock (`elapsed_us`, the one field
/// `--no-timing` does not blank) set to 0.
fn record(path: &Path) -> RunRecord {
    let mut r = store::load::<RunRecord>(path)
        .unwrap_or_else(|e| panic!("{e:#}"))
        .unwrap_or_else(|| panic!("{} vanished", path.display()));
    r.elapsed_us = 0;
    r
}

/// `file` of `dir` is the lone run's: byte for byte, a run record up to
/// its wall clock `elapsed_us`.
fn assert_file_as_lone(dir: &Path, lone: &Path, rel: &Path, bytes: &[u8], want: &[u8]) {
    if is_record(rel) {
        assert_eq!(
            record(&dir.join(rel)),
            record(&lone.join(rel)),
            "{} differs from the lone run's (beyond its elapsed_us)",
            dir.join(rel).display()
        );
    } else {
        assert!(
            bytes == want,
            "{} differs from the lone run's",
            dir.join(rel).display()
        );
    }
}

/// `dir` holds exactly the files of `lone`, each byte for byte (a run
/// record up to its wall-clock `elapsed_us`; both ran with `--no-timing`,
/// so `mean_time_us` is empty in both).
pub fn assert_same_outputs(dir: &Path, lone: &Path) {
    let (got, want) = (files(dir), files(lone));
    assert_eq!(
        got.keys().collect::<Vec<_>>(),
        want.keys().collect::<Vec<_>>(),
        "the file lists of {} and of the lone run {} differ",
        dir.display(),
        lone.display()
    );
    for (rel, bytes) in &want {
        assert_file_as_lone(dir, lone, rel, &got[rel], bytes);
    }
}

/// What a stopped run left in `dir` is whole: no temporary file (`*.tmp`,
/// a figure's `*.tmp.svg`/`.png`), no `.lock`, every checkpoint decodes,
/// and every other file is the lone run's file of that name (byte for
/// byte; a record up to its `elapsed_us`). Returns the files' count.
pub fn assert_no_partial_file(dir: &Path, lone: &Path) -> usize {
    let got = files(dir);
    let want = files(lone);
    for (rel, bytes) in &got {
        let name = rel.file_name().unwrap().to_str().unwrap();
        assert!(
            !name.ends_with(".tmp") && !name.contains(".tmp."),
            "a temporary file was left: {}",
            dir.join(rel).display()
        );
        assert_ne!(name, ".lock", "the lock file outlived the process");
        if rel.parent() == Some(Path::new("checkpoints")) {
            let c = store::load::<Checkpoint>(&dir.join(rel)).unwrap_or_else(|e| panic!("{e:#}"));
            assert!(c.is_some_and(|c| !c.curve.is_empty()), "{}", rel.display());
            continue;
        }
        let Some(w) = want.get(rel) else {
            panic!("{} is not a file of the lone run", dir.join(rel).display())
        };
        assert_file_as_lone(dir, lone, rel, bytes, w);
    }
    got.len()
}
