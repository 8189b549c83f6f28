//! Failed writes (`src/experiment/write.rs`): a `nepso run` whose disk
//! fills up stops with an error that names the file, says "no space left"
//! and what to do; no file under a final name is partial (each one left is
//! the lone run's, a checkpoint decodes, no `*.tmp` is left); and once there
//! is space again, `--resume` finishes with the lone run's bytes. Two ways
//! to fill the disk, on the tiny search of `tests/support/tiny.rs`:
//!
//! * a real small file system: a tmpfs of a few KiB mounted on a temporary
//!   folder (root only), grown in place (`mount -o remount,size=`) before
//!   the resume; where mounting is refused the test says so on stderr and
//!   checks nothing (set `NEPSO_REQUIRE_TMPFS=1` to make that a failure);
//! * the test hook `NEPSO_TEST_FAIL_WRITE=N` (feature `test-hooks`, on in
//!   the tests' build): the N-th atomic write of the process and every later
//!   one fail with ENOSPC, for every N from the first write to the last, so
//!   that each write of a run is seen failing. It runs everywhere.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::folders::{assert_no_partial_file, assert_same_outputs, run_args};
use crate::support::tiny::BIPED;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `nepso run` of the tiny search into `out` (one thread, no timing,
/// quiet), `--resume` if asked, with `NEPSO_TEST_FAIL_WRITE` set to `fail`
/// or unset.
fn run(scenario: &Path, out: &Path, resume: bool, fail: Option<usize>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_nepso"));
    c.args(run_args(scenario, out, &[]));
    if resume {
        c.arg("--resume");
    }
    match fail {
        Some(n) => c.env("NEPSO_TEST_FAIL_WRITE", n.to_string()),
        None => c.env_remove("NEPSO_TEST_FAIL_WRITE"),
    };
    c.output().expect("the nepso binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The tiny scenario in `tmp`, and a lone run of it in `tmp/lone`.
fn scenario_and_lone_run(tmp: &Path) -> (PathBuf, PathBuf) {
    let scenario = tmp.join("tiny.toml");
    std::fs::write(&scenario, BIPED).unwrap();
    let lone = tmp.join("lone");
    let o = run(&scenario, &lone, false, None);
    assert!(o.status.success(), "the lone run failed:\n{}", stderr(&o));
    (scenario, lone)
}

/// The user's words after `cannot write FILE: `.
const NO_SPACE: &str = ": no space left on the device (os error 28); free space on that device, \
     then run the same command with --resume: every job goes on from its last checkpoint, to \
     the same results";

/// A failed run's stderr is the one line that names a file of `out` and
/// says there is no space and what to do; the file, relative to `out`.
fn no_space_file(o: &Output, out: &Path) -> PathBuf {
    let err = stderr(o);
    assert!(!o.status.success(), "the run succeeded:\n{err}");
    let line = err.trim_end();
    let rest = line
        .strip_prefix("error: cannot write ")
        .unwrap_or_else(|| panic!("not a write error:\n{err}"));
    let file = rest
        .strip_suffix(NO_SPACE)
        .unwrap_or_else(|| panic!("the error does not say no space and --resume:\n{err}"));
    let rel = Path::new(file)
        .strip_prefix(out)
        .unwrap_or_else(|_| panic!("{file} is not in {}", out.display()));
    // Written once in a run, it is not there; a checkpoint, rewritten every
    // generation, is the last one written whole (it decodes: see
    // `assert_no_partial_file`).
    if !rel.starts_with("checkpoints") {
        assert!(
            !out.join(rel).exists(),
            "the file it could not write exists: {file}"
        );
    }
    rel.to_path_buf()
}

/// Print a line that the test harness does not capture (a skip must be
/// seen in a passing run).
fn say(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// A tmpfs mounted on a folder, unmounted when dropped.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(dir: &Path, size: &str) -> Result<Tmpfs, String> {
        std::fs::create_dir_all(dir).unwrap();
        let o = Command::new("mount")
            .args([
                "-t",
                "tmpfs",
                "-o",
                &format!("size={size}"),
                "tmpfs",
                s(dir),
            ])
            .output()
            .map_err(|e| format!("cannot start mount: {e}"))?;
        if o.status.success() {
            Ok(Tmpfs(dir.to_path_buf()))
        } else {
            Err(String::from_utf8_lossy(&o.stderr).trim().to_string())
        }
    }

    /// Give it `size` in place, its files kept.
    fn grow(&self, size: &str) {
        let o = Command::new("mount")
            .args(["-o", &format!("remount,size={size}"), s(&self.0)])
            .output()
            .unwrap();
        assert!(o.status.success(), "remount: {}", stderr(&o));
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let ok = Command::new("umount")
            .arg(&self.0)
            .status()
            .is_ok_and(|s| s.success());
        if !ok {
            let _ = Command::new("umount").arg("-l").arg(&self.0).status();
        }
    }
}

#[test]
fn a_full_file_system_stops_a_run_cleanly_and_resume_finishes_it() {
    let tmp = tempfile::tempdir().unwrap();
    let (scenario, lone) = scenario_and_lone_run(tmp.path());
    // From the checkpoints (a few KiB) to the gait pictures (hundreds).
    let mut failed = BTreeMap::new();
    for size in ["16k", "32k", "64k", "256k"] {
        let mnt = tmp.path().join(format!("tmpfs-{size}"));
        let disk = match Tmpfs::mount(&mnt, size) {
            Ok(d) => d,
            Err(why) => {
                let why = why.split_whitespace().collect::<Vec<_>>().join(" ");
                let text = format!(
                    "\nSKIPPED experiment_write_faults::a_full_file_system_stops_a_run_cleanly_\
                     and_resume_finishes_it: cannot mount a tmpfs ({why}); \
                     experiment_write_faults::each_write_of_a_run_failing_leaves_no_partial_\
                     file_and_resume_finishes_it checks the same with NEPSO_TEST_FAIL_WRITE"
                );
                assert!(std::env::var_os("NEPSO_REQUIRE_TMPFS").is_none(), "{text}");
                say(&text);
                return;
            }
        };
        let out = mnt.join("out");
        let o = run(&scenario, &out, false, None);
        let file = no_space_file(&o, &out);
        let left = assert_no_partial_file(&out, &lone);
        disk.grow("64m");
        let o = run(&scenario, &out, true, None);
        assert!(o.status.success(), "the resume failed:\n{}", stderr(&o));
        assert_same_outputs(&out, &lone);
        eprintln!(
            "tmpfs of {size}: stopped at {} ({left} whole files left); --resume: the lone \
             run's bytes",
            file.display()
        );
        failed.insert(size, file);
        drop(disk);
    }
    let names: Vec<String> = failed.values().map(|p| p.display().to_string()).collect();
    assert!(
        names.iter().any(|n| n.starts_with("checkpoints/")),
        "{names:?}"
    );
    assert!(
        names
            .iter()
            .any(|n| n.ends_with(".svg") || n.ends_with(".png")),
        "{names:?}"
    );
}

#[test]
fn each_write_of_a_run_failing_leaves_no_partial_file_and_resume_finishes_it() {
    let tmp = tempfile::tempdir().unwrap();
    let (scenario, lone) = scenario_and_lone_run(tmp.path());
    // N = 1, 2, ... until a run no longer reaches its N-th write (it then
    // succeeds, and so would every larger N); a few N at a time.
    const CAP: usize = 200;
    let next = AtomicUsize::new(1);
    let first_success = AtomicUsize::new(CAP);
    let failed: Mutex<BTreeMap<usize, PathBuf>> = Mutex::new(BTreeMap::new());
    std::thread::scope(|sc| {
        for _ in 0..3 {
            sc.spawn(|| loop {
                let n = next.fetch_add(1, Ordering::SeqCst);
                if n >= first_success.load(Ordering::SeqCst) {
                    return;
                }
                let out = tmp.path().join(format!("fail-{n}"));
                let o = run(&scenario, &out, false, Some(n));
                if o.status.success() {
                    first_success.fetch_min(n, Ordering::SeqCst);
                    assert_same_outputs(&out, &lone);
                    return;
                }
                let file = no_space_file(&o, &out);
                assert_no_partial_file(&out, &lone);
                let o = run(&scenario, &out, true, None);
                assert!(
                    o.status.success(),
                    "N={n}: the resume failed:\n{}",
                    stderr(&o)
                );
                assert_same_outputs(&out, &lone);
                failed.lock().unwrap().insert(n, file);
            });
        }
    });
    let writes = first_success.into_inner() - 1;
    assert!(
        writes + 1 < CAP,
        "no run without a failed write below N={CAP}"
    );
    let failed = failed.into_inner().unwrap();
    let failed: BTreeMap<_, _> = failed.into_iter().filter(|&(n, _)| n <= writes).collect();
    assert_eq!(
        failed.len(),
        writes,
        "every N up to {writes} failed: {failed:?}"
    );
    let names: Vec<String> = failed.values().map(|p| p.display().to_string()).collect();
    eprintln!(
        "NEPSO_TEST_FAIL_WRITE: each of the {writes} writes failed in turn: {}",
        names.join(", ")
    );
    // The first write is the scenario's copy; among the others are each
    // kind of file a run writes.
    assert_eq!(names[0], "scenario.toml");
    for kind in [
        "scenario.hash",
        "untimed",
        "checkpoints/",
        "runs/",
        "curves.csv",
        "summary.csv",
        "best-params.csv",
        "convergence.svg",
        "gaits/nepso-trajectory.csv",
        "gaits/nepso-gait.svg",
    ] {
        assert!(
            names.iter().any(|n| n.starts_with(kind)),
            "no failed write of {kind}: {names:?}"
        );
    }
}
