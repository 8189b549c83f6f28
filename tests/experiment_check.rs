//! Damaged and foreign run records and checkpoints, in words, and the way
//! out: a tiny CPG search (tests/support/tiny.rs) run to the end, a copy
//! of its folder damaged (a truncated, an empty, a random and a
//! crafted-length record; a record of another scenario and one of
//! another job; a file no job owns), then
//!
//! * `nepso run --resume` stops with an error that names the file, says in
//!   plain words what is wrong (no Rust debug dump such as `Io(Error {` or
//!   `Semantic(`) and how out (`nepso check ... --quarantine`), for each
//!   damage alone;
//! * `nepso check <folder>` lists each bad file with its reason and exits
//!   non-zero; `--quarantine` moves them to `quarantine/` and exits 0;
//! * `nepso run --resume` then reruns just their jobs (the sound records
//!   keep their bytes and their modification time) and the folder equals
//!   the undisturbed run's: every file byte for byte, except quarantine/
//!   and the records' `elapsed_us` (wall-clock time, stored even under
//!   `--no-timing`; no output reads it there).
//!
//! And the same for the checkpoints of an unfinished run (killed after its
//! first checkpoint): a truncated checkpoint and one of another job.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::bin::{nepso, ok_in, said};
use crate::support::disk::plain;
use crate::support::folders::cbor_count as count;
use crate::support::tiny::BIPED;
use nepso::experiment::store::{self, FileKind, RunRecord};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

/// `nepso ARGS`, which must succeed: its stdout, then its stderr.
fn ok(args: &[&str]) -> String {
    let (out, err) = ok_in(None, args);
    out + &err
}

fn fails(args: &[&str]) -> String {
    let o = nepso(args);
    assert!(!o.status.success(), "nepso {args:?} passed:\n{}", said(&o));
    said(&o)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A file's content as the comparison sees it: bytes, or (a run record)
/// the record with its wall-clock time set to 0.
#[derive(Debug, PartialEq)]
enum Content {
    Bytes(Vec<u8>),
    Record(Box<RunRecord>),
}

/// Every file under `dir` by its path there, except `quarantine/` and the
/// lock file.
fn files(dir: &Path) -> BTreeMap<String, Content> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Content>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(root).unwrap().to_str().unwrap().to_string();
            if rel == "quarantine" || rel == ".lock" {
                continue;
            }
            if p.is_dir() {
                walk(root, &p, out);
                continue;
            }
            let bytes = std::fs::read(&p).unwrap();
            let content = if rel.starts_with("runs/") {
                let mut r: RunRecord = store::decode(&bytes, FileKind::Record).unwrap();
                r.elapsed_us = 0;
                Content::Record(Box::new(r))
            } else {
                Content::Bytes(bytes)
            };
            out.insert(rel, content);
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn same_folder(got: &Path, want: &Path) {
    let (g, w) = (files(got), files(want));
    assert_eq!(
        g.keys().collect::<Vec<_>>(),
        w.keys().collect::<Vec<_>>(),
        "the files of {}",
        got.display()
    );
    for (name, content) in &w {
        assert!(
            g[name] == *content,
            "{name} differs from the undisturbed run's"
        );
    }
}

/// Copy a folder (files and folders only).
fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let dst = to.join(p.file_name().unwrap());
        if p.is_dir() {
            copy(&p, &dst);
        } else {
            std::fs::copy(&p, &dst).unwrap();
        }
    }
}

/// Bytes of a fixed xorshift stream.
fn random_bytes(n: usize, mut x: u64) -> Vec<u8> {
    (0..n)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 32) as u8
        })
        .collect()
}

/// A record whose `curve` array claims 2^62 items: its header (one byte
/// after the key) becomes an 8-byte length.
fn crafted_length(record: &[u8]) -> Vec<u8> {
    let key = b"ecurve";
    let at = record
        .windows(key.len())
        .position(|w| w == key)
        .expect("a record has a curve")
        + key.len();
    assert_eq!(record[at] >> 5, 4, "the curve is an array");
    let mut out = record[..at].to_vec();
    out.push(0x9b);
    out.extend((1u64 << 62).to_be_bytes());
    out.extend(&record[at + 1..]);
    out
}

fn modified(p: &Path) -> SystemTime {
    std::fs::metadata(p).unwrap().modified().unwrap()
}

/// The tiny search with `runs` seeds, written to `dir/<name>.toml`.
fn scenario(dir: &Path, name: &str, runs: usize, seed: u64) -> PathBuf {
    let text = BIPED
        .replace("runs = 2", &format!("runs = {runs}"))
        .replace("seed = 3", &format!("seed = {seed}"));
    assert!(text.contains(&format!("runs = {runs}")) && text.contains(&format!("seed = {seed}")));
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

fn run(scen: &Path, out: &Path, resume: bool) -> Vec<String> {
    let mut a = vec!["run", s(scen), "--out", s(out), "--quiet", "--no-timing"];
    a.extend(["--threads", "2"]);
    if resume {
        a.push("--resume");
    }
    a.into_iter().map(String::from).collect()
}

fn args(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// One damage to a finished folder: the file, its new bytes (`None`: a
/// copy of another file's), and the words `nepso check` and `nepso run
/// --resume` must say about it.
struct Damage {
    file: &'static str,
    bytes: Vec<u8>,
    words: &'static [&'static str],
}

#[test]
fn damaged_and_foreign_records_are_named_quarantined_and_rerun() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    // Four seeds of each method: eight jobs, two of which stay sound.
    let scen = scenario(t, "tiny", 4, 3);
    let whole = t.join("whole");
    ok(&args(&run(&scen, &whole, false)));
    let other_scen = scenario(t, "other", 4, 4);
    let other = t.join("other");
    ok(&args(&run(&other_scen, &other, false)));

    let record =
        |dir: &Path, stem: &str| std::fs::read(dir.join(format!("runs/{stem}.cbor"))).unwrap();
    let r = record(&whole, "m00-r0000");
    let damages = [
        Damage {
            file: "runs/m00-r0000.cbor",
            bytes: r[..r.len() / 2].to_vec(),
            words: &["truncated", "a write cut short"],
        },
        Damage {
            file: "runs/m00-r0001.cbor",
            bytes: Vec::new(),
            words: &["an empty file (0 bytes)"],
        },
        Damage {
            file: "runs/m00-r0002.cbor",
            bytes: random_bytes(600, 0x9e37_79b9_7f4a_7c15),
            words: &["not a run record"],
        },
        Damage {
            file: "runs/m01-r0000.cbor",
            bytes: crafted_length(&record(&whole, "m01-r0000")),
            words: &["a length field", "4611686018427387904 items", "crafted"],
        },
        Damage {
            file: "runs/m01-r0001.cbor",
            bytes: record(&other, "m01-r0001"),
            words: &["a run record of another scenario"],
        },
        Damage {
            file: "runs/m01-r0002.cbor",
            bytes: record(&whole, "m01-r0003"),
            words: &["a run record of job m01-r0003", "not of m01-r0002"],
        },
    ];

    // Each damage alone: `--resume` stops, names the file and the way out.
    for (i, d) in damages.iter().enumerate() {
        let dir = t.join(format!("alone-{i}"));
        copy(&whole, &dir);
        std::fs::write(dir.join(d.file), &d.bytes).unwrap();
        let e = fails(&args(&run(&scen, &dir, true)));
        plain(&e);
        assert!(
            e.contains(s(&dir.join(d.file))),
            "the file is not named: {e}"
        );
        for w in d.words {
            assert!(e.contains(w), "`{w}` is not said: {e}");
        }
        let way_out = format!("nepso check {} --quarantine", dir.display());
        assert!(
            e.contains(&way_out) && e.contains("--resume"),
            "no way out: {e}"
        );
        println!("{}: {}", d.file, e.trim());
    }

    // All of them, and a file that no job of the scenario owns.
    let bad = t.join("bad");
    copy(&whole, &bad);
    for d in &damages {
        std::fs::write(bad.join(d.file), &d.bytes).unwrap();
    }
    std::fs::write(bad.join("runs/m02-r0000.cbor"), record(&whole, "m00-r0003")).unwrap();
    let sound: Vec<PathBuf> = ["runs/m00-r0003.cbor", "runs/m01-r0003.cbor"]
        .iter()
        .map(|f| bad.join(f))
        .collect();
    let before: Vec<SystemTime> = sound.iter().map(|p| modified(p)).collect();
    // A second apart: a rewrite would show in the modification time.
    std::thread::sleep(Duration::from_millis(1100));

    plain(&fails(&args(&run(&scen, &bad, true))));
    let listed = fails(&["check", s(&bad)]);
    plain(&listed);
    for d in &damages {
        let line = listed
            .lines()
            .find(|l| l.contains(s(&bad.join(d.file))))
            .unwrap_or_else(|| panic!("{} is not listed: {listed}", d.file));
        for w in d.words {
            assert!(line.contains(w), "`{w}` is not said: {line}");
        }
    }
    assert!(
        listed.contains("m02-r0000.cbor: not a job of this scenario"),
        "{listed}"
    );
    assert!(
        listed.contains("4 damaged and 3 foreign file(s)") && listed.contains("--quarantine"),
        "{listed}"
    );
    println!("{listed}");

    let moved = ok(&["check", s(&bad), "--quarantine"]);
    plain(&moved);
    let q = bad.join("quarantine");
    for f in damages
        .iter()
        .map(|d| d.file)
        .chain(["runs/m02-r0000.cbor"])
    {
        assert!(!bad.join(f).exists(), "{f} stayed");
        assert!(q.join(f).is_file(), "{f} is not in quarantine/: {moved}");
        assert!(
            moved.contains(&format!("-> {}", q.join(f).display())),
            "{moved}"
        );
    }
    assert_eq!(
        std::fs::read(q.join("runs/m00-r0001.cbor")).unwrap(),
        Vec::<u8>::new(),
        "moved as it was"
    );
    let resume = format!(
        "nepso run {} --out {} --resume",
        bad.join("scenario.toml").display(),
        bad.display()
    );
    assert!(moved.contains(&resume), "{moved}");
    ok(&["check", s(&bad)]);

    ok(&args(&run(&scen, &bad, true)));
    same_folder(&bad, &whole);
    // Only the quarantined jobs ran again.
    for (p, t0) in sound.iter().zip(&before) {
        assert_eq!(modified(p), *t0, "{} was rewritten", p.display());
    }
    // The resume command the check printed works as well (nothing to do).
    let v: Vec<&str> = resume.split(' ').skip(1).collect();
    ok(&[v[0], v[1], v[2], v[3], v[4], "--quiet", "--no-timing"]);
    same_folder(&bad, &whole);

    // A second quarantine of a file of the same name keeps the first.
    std::fs::write(bad.join("runs/m00-r0001.cbor"), b"").unwrap();
    ok(&["check", s(&bad), "--quarantine"]);
    assert!(q.join("runs/m00-r0001.cbor").is_file() && q.join("runs/m00-r0001.2.cbor").is_file());
}

#[test]
fn damaged_and_foreign_checkpoints_of_an_unfinished_run() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let scen = scenario(t, "tiny", 2, 3);
    let whole = t.join("whole");
    ok(&args(&run(&scen, &whole, false)));

    // Killed after its first checkpoint: a generation takes 300 ms more.
    let cut = t.join("cut");
    let ckpts = cut.join("checkpoints");
    let mut child = Command::new(env!("CARGO_BIN_EXE_nepso"))
        .args([
            "run",
            s(&scen),
            "--out",
            s(&cut),
            "--threads",
            "1",
            "--quiet",
            "--no-timing",
        ])
        .args(["--generation-delay-ms", "300"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while count(&ckpts) == 0 && start.elapsed() < Duration::from_secs(60) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before a checkpoint"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let mut found: Vec<PathBuf> = std::fs::read_dir(&ckpts)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "cbor"))
        .collect();
    found.sort();
    assert!(!found.is_empty(), "no checkpoint");
    let real = found[0].clone();
    let stem = real.file_stem().unwrap().to_str().unwrap().to_string();
    let bytes = std::fs::read(&real).unwrap();
    // A job not begun: its checkpoint becomes a copy of the real one.
    let jobs = ["m00-r0000", "m00-r0001", "m01-r0000", "m01-r0001"];
    let idle = jobs
        .iter()
        .rev()
        .find(|j| {
            !cut.join(format!("runs/{j}.cbor")).exists()
                && !ckpts.join(format!("{j}.cbor")).exists()
        })
        .expect("a job not begun");
    let foreign = ckpts.join(format!("{idle}.cbor"));
    std::fs::write(&foreign, &bytes).unwrap();
    std::fs::write(&real, &bytes[..bytes.len() * 2 / 3]).unwrap();
    let records: Vec<(PathBuf, SystemTime)> = std::fs::read_dir(cut.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| {
            let m = modified(&p);
            (p, m)
        })
        .collect();
    std::thread::sleep(Duration::from_millis(1100));

    let e = fails(&args(&run(&scen, &cut, true)));
    plain(&e);
    assert!(
        e.contains(s(&real))
            && e.contains("truncated")
            && e.contains("in the middle of a checkpoint"),
        "{e}"
    );
    assert!(
        e.contains(&format!("nepso check {} --quarantine", cut.display())),
        "{e}"
    );
    println!("{}", e.trim());
    let listed = fails(&["check", s(&cut)]);
    plain(&listed);
    assert!(
        listed.contains(&format!("{}: truncated", real.display())),
        "{listed}"
    );
    assert!(
        listed.contains(&format!(
            "{}: a checkpoint of job {stem}",
            foreign.display()
        )) && listed.contains(&format!("not of {idle}")),
        "{listed}"
    );
    println!("{listed}");
    ok(&["check", s(&cut), "--quarantine"]);
    let q = cut.join("quarantine/checkpoints");
    assert!(q.join(format!("{stem}.cbor")).is_file() && q.join(format!("{idle}.cbor")).is_file());
    ok(&args(&run(&scen, &cut, true)));
    same_folder(&cut, &whole);
    for (p, t0) in &records {
        assert_eq!(modified(p), *t0, "{} was rewritten", p.display());
    }
}

#[test]
fn check_tells_a_results_folder_from_a_scenario_file() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let scen = scenario(t, "tiny", 2, 3);
    let out = t.join("out");
    ok(&args(&run(&scen, &out, false)));
    // A scenario file and a results folder in one call.
    let both = ok(&["check", s(&scen), s(&out)]);
    assert!(both.contains(&format!("ok   {}", scen.display())), "{both}");
    assert!(
        both.contains("4 jobs, 4 sound records, 0 sound checkpoints, 0 damaged"),
        "{both}"
    );
    // A folder that is not an output folder.
    let empty = t.join("empty");
    std::fs::create_dir(&empty).unwrap();
    let e = fails(&["check", s(&empty)]);
    assert!(e.contains("not an output folder"), "{e}");
}

#[test]
fn quarantine_waits_for_no_writer() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let scen = scenario(t, "tiny", 2, 3);
    let out = t.join("out");
    ok(&args(&run(&scen, &out, false)));
    std::fs::write(out.join("runs/m00-r0000.cbor"), b"").unwrap();
    // This process writes the folder: the quarantine is refused, the
    // check alone (it reads) is not.
    let lock = nepso::experiment::lock::FolderLock::acquire(&out).unwrap();
    let e = fails(&["check", s(&out), "--quarantine"]);
    assert!(
        e.contains(&format!("pid {}", std::process::id())) && e.contains(s(&out)),
        "{e}"
    );
    assert!(
        out.join("runs/m00-r0000.cbor").is_file(),
        "moved while locked"
    );
    let listed = fails(&["check", s(&out)]);
    assert!(listed.contains("an empty file"), "{listed}");
    drop(lock);
    ok(&["check", s(&out), "--quarantine"]);
    assert!(!out.join("runs/m00-r0000.cbor").exists());
}
