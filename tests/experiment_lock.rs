//! One writer per output folder (`src/experiment/lock.rs`), with real
//! processes of the `nepso` binary on the tiny search of
//! `tests/support/tiny.rs`: a second `nepso run` (plain, `--resume` or
//! `--force`), a `nepso merge` and a `nepso gaits` onto a folder that a run
//! (itself started with `--force` over an older run) holds are refused at
//! once with a message that names the folder, the holder's pid and its
//! start time, and the holder's outputs are then those of a lone run, byte
//! for byte (`tests/support/folders.rs`); the lock of a run killed by
//! SIGKILL is taken over by `--resume`, with a note on stderr, to the same
//! bytes.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::bin::nepso;
use crate::support::folders::{assert_same_outputs, run_args};
use crate::support::tiny::BIPED;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The tiny scenario in `tmp`, and a lone run of it in `tmp/lone`.
fn scenario_and_lone_run(tmp: &Path) -> (PathBuf, PathBuf) {
    let scenario = tmp.join("tiny.toml");
    std::fs::write(&scenario, BIPED).unwrap();
    let lone = tmp.join("lone");
    let o = nepso(&run_args(&scenario, &lone, &[]));
    assert!(o.status.success(), "the lone run failed:\n{}", stderr(&o));
    (scenario, lone)
}

/// A slowed run (`delay_ms` after every generation) of the tiny search
/// into `out`, with `extra` options, its stderr captured.
fn slow_run(scenario: &Path, out: &Path, delay_ms: &str, extra: &[&str]) -> Child {
    let mut args = run_args(scenario, out, &["--generation-delay-ms", delay_ms]);
    args.extend_from_slice(extra);
    Command::new(env!("CARGO_BIN_EXE_nepso"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the nepso binary starts")
}

/// Wait until `dir/.lock` names `child` and says when it started; the
/// lock file's text.
fn wait_for_lock(dir: &Path, child: &mut Child) -> String {
    let want = format!("pid {}\n", child.id());
    let t0 = Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(dir.join(".lock")) {
            if text.starts_with(&want) && text.contains("\nstarted ") && text.contains("\ncommand ")
            {
                return text;
            }
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the first run ended before its lock was seen"
        );
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no lock file in {}",
            dir.display()
        );
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// Wait until `dir/checkpoints/` holds a file (the run is past its start).
fn wait_for_checkpoint(dir: &Path, child: &mut Child) {
    let t0 = Instant::now();
    while std::fs::read_dir(dir.join("checkpoints")).map_or(0, Iterator::count) == 0 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before a checkpoint was seen"
        );
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no checkpoint in {}",
            dir.display()
        );
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// The lock file's start time: (seconds since 1970, `YYYY-MM-DD HH:MM:SS UTC`).
fn started(lock_text: &str) -> (u64, String) {
    let line = lock_text
        .lines()
        .find_map(|l| l.strip_prefix("started "))
        .expect("a started line");
    let (secs, date) = line.split_once(' ').expect("seconds and a date");
    let date = date.trim_start_matches('(').trim_end_matches(')');
    (secs.parse().unwrap(), date.to_string())
}

fn now_secs() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap()
        .as_secs()
}

#[test]
fn a_second_writer_is_refused_at_once_and_the_first_writes_a_lone_runs_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let (scenario, lone) = scenario_and_lone_run(tmp.path());
    let shared = tmp.path().join("shared");

    // The folder holds a finished run, which the first writer's `--force`
    // wipes while it holds the lock (the wipe leaves `.lock` alone: the
    // refusals below would not happen otherwise).
    let o = Command::new("cp")
        .args(["-r", s(&lone), s(&shared)])
        .output()
        .unwrap();
    assert!(o.status.success(), "cp: {}", stderr(&o));
    let before = now_secs();
    // 14 generations and 4 job ends, 250 ms after each: about 4.5 s, in
    // which the five refusals below (tens of ms each) take place.
    let mut first = slow_run(&scenario, &shared, "250", &["--force"]);
    let lock = wait_for_lock(&shared, &mut first);
    // Past the wipe: the first checkpoint of the new run is written.
    wait_for_checkpoint(&shared, &mut first);
    assert!(
        !shared.join("summary.csv").exists(),
        "--force wiped the old run"
    );
    assert_eq!(std::fs::read_to_string(shared.join(".lock")).unwrap(), lock);
    let (secs, date) = started(&lock);
    assert!(
        (before..=now_secs()).contains(&secs),
        "the lock's start {secs} is not between {before} and now"
    );
    let pid = first.id();
    let expected = format!(
        "another nepso (pid {pid}, started at {date}) is writing {}; wait for it, or stop it, \
         then run the same command again (under Slurm, give each array task its own --out)",
        shared.display()
    );

    let second_writers: [(&str, Vec<&str>); 5] = [
        ("run", run_args(&scenario, &shared, &[])),
        ("run --resume", run_args(&scenario, &shared, &["--resume"])),
        ("run --force", run_args(&scenario, &shared, &["--force"])),
        (
            "merge",
            vec!["merge", s(&shared), s(&lone), "--quiet", "--no-timing"],
        ),
        ("gaits", vec!["gaits", s(&shared)]),
    ];
    for (what, args) in &second_writers {
        let t = Instant::now();
        let o = nepso(args);
        let took = t.elapsed();
        let err = stderr(&o);
        assert!(
            !o.status.success(),
            "nepso {what} onto a held folder succeeded:\n{err}"
        );
        assert!(
            err.contains(&expected),
            "nepso {what}: the message\n{err}\nlacks\n{expected}"
        );
        assert!(
            first.try_wait().unwrap().is_none(),
            "the first run ended before nepso {what} was refused ({took:?}): \
             it did not meet the lock"
        );
        eprintln!("nepso {what} refused in {took:?}: {}", err.trim_end());
        assert!(
            took < Duration::from_secs(3),
            "nepso {what} took {took:?} to be refused"
        );
    }

    let status = first.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(first.stderr.as_mut().unwrap(), &mut err).unwrap();
    assert!(status.success(), "the first run failed:\n{err}");
    assert!(!err.contains("took over"), "{err}");
    assert!(
        !shared.join(".lock").exists(),
        "the lock file outlived the run"
    );
    // Neither the refused `--force` nor the refused merge touched a byte.
    assert_same_outputs(&shared, &lone);
}

#[test]
fn a_killed_runs_lock_is_taken_over_by_resume_with_a_note() {
    let tmp = tempfile::tempdir().unwrap();
    let (scenario, lone) = scenario_and_lone_run(tmp.path());
    let cut = tmp.path().join("cut");

    let mut first = slow_run(&scenario, &cut, "100", &[]);
    let lock = wait_for_lock(&cut, &mut first);
    let (_, date) = started(&lock);
    // Mid-run: once its first checkpoint is on disk.
    wait_for_checkpoint(&cut, &mut first);
    let pid = first.id();
    first.kill().unwrap(); // SIGKILL: no destructor runs, .lock stays
    first.wait().unwrap();
    assert_eq!(
        std::fs::read_to_string(cut.join(".lock")).unwrap(),
        lock,
        "left as it was"
    );

    let o = nepso(&run_args(&scenario, &cut, &["--resume"]));
    let err = stderr(&o);
    assert!(o.status.success(), "the resume failed:\n{err}");
    let note = format!(
        "note: took over the lock of pid {pid}, which is no longer running (it started writing \
         {} at {date} and left .lock behind)",
        cut.display()
    );
    assert!(err.contains(&note), "the stderr\n{err}\nlacks\n{note}");
    eprintln!("{}", err.trim_end());
    assert!(!cut.join(".lock").exists());
    assert_same_outputs(&cut, &lone);

    // A lock file that names a pid that never held it (copied from another
    // machine, say): taken over the same way, and the run is a lone run.
    let other = tmp.path().join("other");
    std::fs::create_dir(&other).unwrap();
    std::fs::write(
        other.join(".lock"),
        "pid 4194000\nstarted 1700000000 (2023-11-14 22:13:20 UTC)\ncommand nepso run x\n",
    )
    .unwrap();
    let o = nepso(&run_args(&scenario, &other, &[]));
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("took over the lock of pid 4194000")
            && err.contains("2023-11-14 22:13:20 UTC"),
        "{err}"
    );
    assert_same_outputs(&other, &lone);
}
