//! `nepso merge --no-timing` of timed slices, and `nepso merge` of slices run
//! with `--no-timing`, write the summary.csv of a whole
//! `--no-timing` run, byte for byte; without the flag the merge reports the
//! slices' wall-clock times (so the comparison can fail). The scenario is
//! tests/golden/small.toml with its `timing = false` line removed, so timing
//! is on unless a command turns it off.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::bin::ok;
use std::path::Path;

#[test]
fn merge_no_timing_equals_a_whole_no_timing_run() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/small.toml"),
    )
    .unwrap();
    assert!(text.contains("timing = false\n"));
    let scen = tmp.path().join("timed.toml");
    std::fs::write(&scen, text.replace("timing = false\n", "")).unwrap();
    let p = |name: &str| tmp.path().join(name).to_str().unwrap().to_string();
    let s = p("timed.toml");
    ok(&["run", &s, "--out", &p("whole"), "--quiet", "--no-timing"]);
    // The slices run with timing on: their records hold wall-clock times.
    ok(&["run", &s, "--out", &p("a"), "--shard", "0/2", "--quiet"]);
    ok(&["run", &s, "--out", &p("b"), "--shard", "1/2", "--quiet"]);
    ok(&[
        "merge",
        &p("merged"),
        &p("a"),
        &p("b"),
        "--no-timing",
        "--quiet",
    ]);
    let read = |dir: &str, f: &str| std::fs::read(tmp.path().join(dir).join(f)).unwrap();
    for f in ["summary.csv", "curves.csv"] {
        assert!(read("merged", f) == read("whole", f), "{f} differs");
    }
    // Without --no-timing the merge fills mean_time_us, as a timed whole run does.
    ok(&["merge", &p("timed"), &p("a"), &p("b"), "--quiet"]);
    assert!(read("timed", "summary.csv") != read("whole", "summary.csv"));
    assert_eq!(read("timed", "curves.csv"), read("whole", "curves.csv"));
    // Slices run with --no-timing merge untimed without the flag, too.
    ok(&[
        "run",
        &s,
        "--out",
        &p("c"),
        "--shard",
        "0/2",
        "--quiet",
        "--no-timing",
    ]);
    ok(&["run", &s, "--out", &p("d"), "--shard", "1/2", "--quiet"]);
    ok(&["merge", &p("cd"), &p("c"), &p("d"), "--quiet"]);
    assert!(read("cd", "summary.csv") == read("whole", "summary.csv"));
    // A later timed run of a slice makes it timed again.
    ok(&[
        "run",
        &s,
        "--out",
        &p("c"),
        "--shard",
        "0/2",
        "--quiet",
        "--resume",
    ]);
    ok(&["merge", &p("cd2"), &p("c"), &p("d"), "--quiet"]);
    assert!(read("cd2", "summary.csv") != read("whole", "summary.csv"));
}
