//! The `nepso` binary end to end on the small scenarios of
//! `tests/golden/small.toml` (a test function) and
//! `tests/golden/biped-small.toml` (a tiny CPG search, evaluated in forked
//! sandbox children): SIGKILL at several points and resume gives the bytes of
//! an uninterrupted run; two shards merged equal a whole run; bad scenarios
//! are refused with the file and the field named.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::bin::{nepso, ok};
use crate::support::folders::cbor_count as count;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn small() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/small.toml")
}

fn small_async() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/small-async.toml")
}

fn biped_small() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/biped-small.toml")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The CSVs a whole run writes (`best-params.csv` only for the biped).
fn outputs(dir: &Path) -> (String, String, Option<String>) {
    let r = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let best = std::fs::read_to_string(dir.join("best-params.csv")).ok();
    (r("curves.csv"), r("summary.csv"), best)
}

/// Start a slow run (a delay after every generation), wait until `ready`
/// holds for the output folder (or the run ends), then SIGKILL it.
fn run_and_kill(
    scen: &Path,
    delay_ms: &str,
    out: &Path,
    resume: bool,
    ready: impl Fn(&Path) -> bool,
) {
    let mut args = vec![
        "run",
        s(scen),
        "--out",
        s(out),
        "--threads",
        "1",
        "--quiet",
        "--no-timing",
        "--generation-delay-ms",
        delay_ms,
    ];
    if resume {
        args.push("--resume");
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_nepso"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !ready(out) && start.elapsed() < Duration::from_secs(60) {
        if child.try_wait().unwrap().is_some() {
            return;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
}

/// Kill a run of `scen` (which has `jobs` jobs; each generation slowed by
/// `delay_ms` so that the kills land mid-run) at four points, resume it to
/// the end, and compare its CSVs with an uninterrupted run's.
fn kill_and_resume_matches_whole(scen: &Path, jobs: usize, delay_ms: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    ok(&["run", s(scen), "--out", s(&whole), "--quiet", "--no-timing"]);
    let want = outputs(&whole);

    let cut = tmp.path().join("cut");
    let ckpts = cut.join("checkpoints");
    let runs = cut.join("runs");
    // 1. As soon as the first checkpoint exists (mid-way through job 1).
    run_and_kill(scen, delay_ms, &cut, false, |_| count(&ckpts) >= 1);
    // (Under heavy load the kill may land a little later; only the final
    // comparison matters.)
    assert!(count(&runs) < jobs, "killed before the end");
    // 2. Right after the first record appears (record vs checkpoint window).
    run_and_kill(scen, delay_ms, &cut, true, |_| count(&runs) >= 1);
    // 3. A few jobs later, mid-job.
    run_and_kill(scen, delay_ms, &cut, true, |_| {
        count(&runs) >= jobs / 2 && count(&ckpts) >= 1
    });
    // 4. After a fixed time, wherever it is.
    let t0 = Instant::now();
    run_and_kill(scen, delay_ms, &cut, true, |_| {
        t0.elapsed() > Duration::from_millis(137)
    });
    assert!(count(&runs) < jobs, "the run finished before the last kill");
    assert!(!cut.join("curves.csv").exists());
    ok(&[
        "run",
        s(scen),
        "--out",
        s(&cut),
        "--quiet",
        "--no-timing",
        "--resume",
    ]);
    assert_eq!(outputs(&cut), want);
    assert_eq!(count(&ckpts), 0, "finished jobs leave no checkpoint");
}

#[test]
fn killed_and_resumed_runs_equal_an_uninterrupted_one() {
    kill_and_resume_matches_whole(&small(), 9, "15");
}

/// Under `update = "asynchronous"` (one ask per particle) too.
#[test]
fn killed_and_resumed_asynchronous_runs_equal_an_uninterrupted_one() {
    kill_and_resume_matches_whole(&small_async(), 9, "15");
}

#[test]
fn killed_and_resumed_cpg_search_equals_an_uninterrupted_one() {
    // 4 jobs of 3 generations: 60 ms a generation keeps the last, timed
    // kill (137 ms) before the end whatever the earlier kills left.
    kill_and_resume_matches_whole(&biped_small(), 4, "60");
}

/// Two `--shard` slices and two `--runs` slices of `scen` (which has at
/// least two runs) merged equal a whole run.
fn merged_slices_match_whole(scen: &Path) {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    ok(&["run", s(scen), "--out", s(&whole), "--quiet", "--no-timing"]);
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    ok(&["run", s(scen), "--out", s(&a), "--shard", "0/2", "--quiet"]);
    ok(&[
        "run",
        s(scen),
        "--out",
        s(&b),
        "--shard",
        "1/2",
        "--threads",
        "2",
        "--quiet",
    ]);
    assert!(
        !a.join("curves.csv").exists(),
        "a slice alone writes no CSV"
    );
    let merged = tmp.path().join("merged");
    // Incomplete: one slice only.
    let o = nepso(&["merge", s(&merged), s(&a), "--no-timing"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("lack"));
    ok(&["merge", s(&merged), s(&a), s(&b), "--no-timing", "--quiet"]);
    assert_eq!(outputs(&merged), outputs(&whole));
    // `--runs` slices too.
    let (c, d) = (tmp.path().join("c"), tmp.path().join("d"));
    ok(&["run", s(scen), "--out", s(&c), "--runs", "0..1", "--quiet"]);
    ok(&["run", s(scen), "--out", s(&d), "--runs", "1..99", "--quiet"]);
    let merged2 = tmp.path().join("merged2");
    ok(&["merge", s(&merged2), s(&c), s(&d), "--quiet"]);
    assert_eq!(outputs(&merged2), outputs(&whole));
}

#[test]
fn merged_shards_equal_a_whole_run() {
    merged_slices_match_whole(&small());
}

#[test]
fn merged_cpg_search_slices_equal_a_whole_run() {
    merged_slices_match_whole(&biped_small());
}

/// `nepso check` on a variant of the small scenario: the error text.
fn check_error(tmp: &Path, edit: impl Fn(&str) -> String) -> String {
    let text = std::fs::read_to_string(small()).unwrap();
    let path = tmp.join("bad.toml");
    std::fs::write(&path, edit(&text)).unwrap();
    let o = nepso(&["check", s(&path)]);
    assert!(!o.status.success(), "a bad scenario passed the check");
    let all = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(all.contains("bad.toml"), "the file is not named: {all}");
    all
}

#[test]
fn malformed_scenarios_name_the_file_and_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    // Unknown field in the second method.
    let e = check_error(t, |x| {
        x.replace(
            "name = \"PSO Variant 3\"\n",
            "name = \"PSO Variant 3\"\nswarn = 3\n",
        )
    });
    assert!(
        e.contains("methods[1].swarn") && e.contains("unknown field"),
        "{e}"
    );
    assert!(e.contains("swarm"), "the allowed names are listed: {e}");
    // Wrong type.
    let e = check_error(t, |x| x.replace("runs = 3", "runs = \"three\""));
    assert!(e.contains("experiment.runs") && e.contains(":10"), "{e}");
    // Out of range, caught after parsing.
    let e = check_error(t, |x| x.replace("runs = 3", "runs = 0"));
    assert!(
        e.contains("experiment.runs") && e.contains("0 is below the minimum 1"),
        "{e}"
    );
    let e = check_error(t, |x| x.replacen("swarm = 8", "swarm = 1", 1));
    assert!(
        e.contains("methods[0].swarm") && e.contains("1 is below the minimum 2"),
        "{e}"
    );
    // Unknown names.
    let e = check_error(t, |x| x.replace("\"variant3\"", "\"variant4\""));
    assert!(
        e.contains("methods[1].algorithm") && e.contains("variant3"),
        "{e}"
    );
    let e = check_error(t, |x| x.replace("rosenbrock-paper", "rosenbruck"));
    assert!(e.contains("problem.function"), "{e}");
    let e = check_error(t, |x| {
        x.replace("[interpretation]", "[interpretation]\nbound = \"clip\"")
    });
    assert!(
        e.contains("interpretation.bound") && e.contains("bounds"),
        "{e}"
    );
    let e = check_error(t, |x| {
        x.replace("[interpretation]", "[interpretation]\nbandwidth_h = -1.0")
    });
    assert!(e.contains("interpretation.bandwidth_h"), "{e}");
    // A [paper] value for a method that does not exist.
    let e = check_error(t, |x| {
        format!("{x}\n[paper.values]\nNEPS = {{ value = 1.0 }}\n")
    });
    assert!(e.contains("paper.values.NEPS"), "{e}");
    // An out-of-range biped value, caught by the biped's own validation.
    let biped = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/biped-small.toml");
    let text = std::fs::read_to_string(biped).unwrap();
    let e = check_error(t, |_| text.replace("t_pre = 1.0", "t_pre = -1.0"));
    assert!(e.contains("biped.sim.t_pre") && e.contains(":19"), "{e}");
    let e = check_error(t, |_| text.replace("t_pre = 1.0", "t_pre = 1.0\ntpre = 2"));
    assert!(
        e.contains("biped.sim.tpre") && e.contains("unknown field"),
        "{e}"
    );
    // The real scenarios all pass.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files: Vec<String> = Vec::new();
    for d in [dir.clone(), dir.join("quick")] {
        for e in std::fs::read_dir(d).unwrap().filter_map(Result::ok) {
            if e.path().extension().is_some_and(|x| x == "toml") {
                files.push(e.path().to_str().unwrap().to_string());
            }
        }
    }
    let mut args = vec!["check"];
    args.extend(files.iter().map(String::as_str));
    ok(&args);
}

#[test]
fn a_changed_scenario_is_not_resumed() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    ok(&[
        "run",
        s(&small()),
        "--out",
        s(&out),
        "--runs",
        "0..1",
        "--quiet",
    ]);
    let text = std::fs::read_to_string(small()).unwrap();
    let changed = tmp.path().join("changed.toml");
    std::fs::write(&changed, text.replace("seed = 2024", "seed = 2025")).unwrap();
    let o = nepso(&["run", s(&changed), "--out", s(&out), "--resume", "--quiet"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("different scenario"));
    // Without --resume an existing folder is refused too.
    let o = nepso(&["run", s(&small()), "--out", s(&out), "--quiet"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
}

#[test]
fn ctrl_c_stops_cleanly_and_says_how_to_resume() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    ok(&[
        "run",
        s(&small()),
        "--out",
        s(&whole),
        "--quiet",
        "--no-timing",
    ]);
    let out = tmp.path().join("o");
    let child = Command::new(env!("CARGO_BIN_EXE_nepso"))
        .args([
            "run",
            s(&small()),
            "--out",
            s(&out),
            "--threads",
            "1",
            "--quiet",
            "--no-timing",
            "--generation-delay-ms",
            "15",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    // Mid-way through the third job.
    let mid = || count(&out.join("runs")) >= 2 && count(&out.join("checkpoints")) >= 1;
    while !mid() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(2));
    }
    // SAFETY: sending a signal to our own child process, whose pid is valid
    // until we wait for it.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "an interrupted run exits non-zero");
    assert!(
        err.contains("interrupted") && err.contains("--resume"),
        "{err}"
    );
    let done = count(&out.join("runs"));
    assert!((2..9).contains(&done), "{done} jobs finished");
    // The running job stopped after its generation, checkpointed (unless
    // that generation was its last: then it wrote its record).
    assert!(count(&out.join("checkpoints")) <= 1);
    ok(&[
        "run",
        s(&small()),
        "--out",
        s(&out),
        "--quiet",
        "--no-timing",
        "--resume",
    ]);
    assert_eq!(outputs(&out), outputs(&whole));
}

#[test]
fn evaluate_refuses_too_many_perturbed_copies_and_non_finite_parameters() {
    let gait = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/gaits/walker-es-seed3.toml");
    let o = nepso(&[
        "evaluate",
        gait.to_str().unwrap(),
        "--perturb",
        "1000000000",
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--perturb: 1000000000 is above the maximum 10000"),
        "{err}"
    );
    // Refused before the nominal episode runs: nothing was printed.
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(&gait).unwrap();
    let (head, rest) = text.split_once("[params]\n").unwrap();
    let (first, tail) = rest.split_once('\n').unwrap();
    let name = first.split('=').next().unwrap().trim();
    let bad = dir.path().join("nan.toml");
    std::fs::write(&bad, format!("{head}[params]\n{name} = nan\n{tail}")).unwrap();
    let o = nepso(&["evaluate", bad.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!("parameter `{name}` is NaN, which is not finite")),
        "{err}"
    );
}
