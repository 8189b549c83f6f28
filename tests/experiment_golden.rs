//! Regression tests: the small seeded scenarios `tests/golden/small.toml`
//! (three swarm methods on Rosenbrock 2-D) and `biped-small.toml` (a tiny
//! CPG search) must reproduce `tests/golden/<stem>-curves.csv`,
//! `<stem>-summary.csv` (and for the biped `<stem>-best-params.csv`) byte for
//! byte, with 1 and with 2 threads.
//!
//! The golden files were produced by this code and checked by eye (best so
//! far never worsens, magnitudes plausible for Rosenbrock 2-D). To
//! regenerate them on purpose (after an intended change of a solver, the
//! seed derivation or the CSV format):
//!
//! The biped files also pin the biped model and simulation: an intended
//! change there (src/biped/, src/cpg/, src/ode/) needs a re-bless too.
//!
//! ```text
//! NEPSO_BLESS=1 cargo test --test all experiment_golden
//! git diff tests/golden/
//! ```
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::experiment::{self, Experiment, LoadedScenario, RunOptions, RunOutcome};
use std::path::{Path, PathBuf};

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

fn run(scenario: &str, out: &Path, threads: usize) {
    let loaded = LoadedScenario::load(&golden(scenario)).unwrap();
    let exp = Experiment::build(loaded).unwrap();
    let opts = RunOptions {
        threads: Some(threads),
        timing: true, // the scenario's `timing = false` must win
        ..RunOptions::new(out)
    };
    let outcome = experiment::run(&exp, &opts).unwrap();
    assert!(matches!(outcome, RunOutcome::Complete(_)), "{outcome:?}");
}

/// Run `<stem>.toml` with 1 and 2 threads; compare with the golden files.
fn check(stem: &str, files: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let (one, two) = (tmp.path().join("one"), tmp.path().join("two"));
    run(&format!("{stem}.toml"), &one, 1);
    run(&format!("{stem}.toml"), &two, 2);
    for produced in files {
        let name = format!("{stem}-{produced}");
        let a = std::fs::read_to_string(one.join(produced)).unwrap();
        let b = std::fs::read_to_string(two.join(produced)).unwrap();
        assert_eq!(a, b, "{produced}: 1 thread vs 2 threads");
        if std::env::var_os("NEPSO_BLESS").is_some() {
            std::fs::write(golden(&name), &a).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(golden(&name)).unwrap_or_else(|e| {
            panic!(
                "{name}: {e}; create it with NEPSO_BLESS=1 cargo test --test all experiment_golden"
            )
        });
        assert_eq!(a, want, "{produced} differs from tests/golden/{name}");
    }
}

#[test]
fn small_scenario_matches_the_golden_files() {
    check("small", &["curves.csv", "summary.csv"]);
}

/// The same with `update = "asynchronous"` and paired seeding.
#[test]
fn small_asynchronous_scenario_matches_the_golden_files() {
    check("small-async", &["curves.csv", "summary.csv"]);
}

#[test]
fn small_cpg_search_matches_the_golden_files() {
    check(
        "biped-small",
        &["curves.csv", "summary.csv", "best-params.csv"],
    );
}

#[test]
fn small_robust_cpg_search_matches_the_golden_files() {
    check(
        "biped-robust-small",
        &["curves.csv", "summary.csv", "best-params.csv"],
    );
}

#[test]
fn golden_curves_are_sane() {
    if std::env::var_os("NEPSO_BLESS").is_some() {
        return; // the files are being rewritten concurrently
    }
    // Independent of the bytes: best so far never worsens, evaluations grow
    // by the swarm size, 3 methods x 3 runs x 10 generations.
    let text = std::fs::read_to_string(golden("small-curves.csv")).unwrap();
    let mut rows = text.lines();
    assert_eq!(
        rows.next(),
        Some("method,run,generation,evaluations,best_fitness")
    );
    let rows: Vec<Vec<&str>> = rows.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3 * 3 * 10);
    for w in rows.windows(2) {
        if w[0][0] == w[1][0] && w[0][1] == w[1][1] {
            let (a, b): (f64, f64) = (w[0][4].parse().unwrap(), w[1][4].parse().unwrap());
            assert!(b <= a, "best so far worsened: {w:?}");
            let (ea, eb): (usize, usize) = (w[0][3].parse().unwrap(), w[1][3].parse().unwrap());
            assert_eq!(eb, ea + 8, "{w:?}");
        }
    }
    for r in &rows {
        let v: f64 = r[4].parse().unwrap();
        assert!((0.0..100.0).contains(&v), "{r:?}");
    }
}
