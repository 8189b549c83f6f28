//! `nepso sweep` of a tiny NEPSO screen (`rank_by = "walk_shape"`, shared
//! PSO jobs), through the command line: the score table, the eq. 28 and walk
//! figures and the Fig. 17 folder are written, and `--next-stage` prints
//! stage 2's cases, then, once a K = 30 reading is in, the confirmation's.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::bin::ok_in;
use crate::support::tiny::BIPED;
use std::path::Path;

/// The tiny search of `support::tiny`, with Table 10's K: the screen's
/// stages tell a K = 30 reading by it.
fn methods() -> String {
    let m = BIPED.replace("k = 3\nm = 8\n", "k = 10\nm = 12\n");
    assert_ne!(m, BIPED);
    m
}

const SWEEP: &str = r#"
[sweep]
name = "tiny-walk"
folders = true
share_jobs = true
rank_by = "walk_shape"
seed = 7
runs = 2

[sweep.bases]
robot = "tiny-walk-base.toml"

[[sweep.cases]]
name = "around_entries-fixed0.1-per_particle-switch_eq17"
"interpretation.sampling" = "around_entries"
"interpretation.bandwidth" = "fixed"
"interpretation.bandwidth_h" = 0.1
"interpretation.e_best" = "per_particle"
"interpretation.when_full" = "switch_eq17"
"interpretation.nepso_rule" = "eq17_plus_ebest"
"#;

const K30: &str = r#"
[[sweep.cases]]
name = "uniform-fixed0.1-per_swarm-keep_eq18-k30"
"methods.nepso.k" = 30
"#;

/// `nepso ARGS` in `dir`, which must succeed: its stdout.
fn nepso(dir: &Path, args: &[&str]) -> String {
    ok_in(Some(dir), args).0
}

#[test]
fn a_walk_screen_writes_its_figures_and_prints_its_next_stages() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join("tiny-walk-base.toml"), methods()).unwrap();
    std::fs::write(dir.join("walk.toml"), SWEEP).unwrap();
    nepso(dir, &["sweep", "walk.toml", "--threads", "2", "-q"]);
    let out = dir.join("results");
    for f in [
        "tiny-walk.csv",
        "tiny-walk-power.csv",
        "tiny-walk-eq28.svg",
        "tiny-walk-eq28.png",
        "tiny-walk-walks.svg",
        "tiny-walk-walks.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let walks = std::fs::read_to_string(out.join("tiny-walk-walks.svg")).unwrap();
    assert!(walks.contains("walk rate per method"));
    assert!(
        walks.contains("torso_x + S_max &gt;= 1 m") || walks.contains("torso_x + S_max >= 1 m")
    );
    let fig17 = std::fs::read_dir(out.join("tiny-walk-fig17"))
        .unwrap()
        .count();
    assert!(fig17 > 0);
    let csv = std::fs::read_to_string(out.join("tiny-walk.csv")).unwrap();
    // Two readings, two methods each.
    assert_eq!(csv.lines().count(), 1 + 2 * 2);

    // Stage 2: the five other bandwidths of each of the two readings.
    let stage2 = nepso(dir, &["sweep", "walk.toml", "--next-stage", "-q"]);
    assert!(
        stage2.starts_with("# Stage 2 of the NEPSO screen"),
        "{stage2}"
    );
    assert_eq!(stage2.matches("[[sweep.cases]]").count(), 2 * 5);
    assert!(stage2.contains("name = \"around_entries-silverman-per_particle-switch_eq17\""));

    // With a K = 30 reading in (and run), the confirmation's cases: no
    // `table69` here, so no reading fits and only the leader is printed.
    std::fs::write(dir.join("walk.toml"), format!("{SWEEP}{K30}")).unwrap();
    nepso(dir, &["sweep", "walk.toml", "--threads", "2", "-q"]);
    let confirm = nepso(dir, &["sweep", "walk.toml", "--next-stage", "-q"]);
    assert!(
        confirm.starts_with("# The confirmation's readings"),
        "{confirm}"
    );
    assert_eq!(
        confirm.matches("# rank 1 (best regardless of fit)").count(),
        1
    );
    assert!(confirm.matches("[[sweep.cases]]").count() <= 1, "{confirm}");
}
