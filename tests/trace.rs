//! `nepso run --trace` changes no bit of a run: the same curves, summary,
//! best parameters and run records (less the trace itself) as without it,
//! on a tiny biped search with NEPSO and variant 3 and on a test function;
//! and the trace has one row per method, run and generation, with NEPSO's
//! e_best columns filled while eq. (18) is in force.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::experiment::store::{self, RunRecord};
use nepso::experiment::{self, Experiment, Job, LoadedScenario, RunOptions, RunOutcome};
use std::path::Path;

use crate::support::tiny::BIPED;

const SPHERE: &str = r#"
[experiment]
name = "tiny-trace-sphere"
seed = 4
runs = 2
timing = false

[problem]
kind = "function"
function = "sphere"
dimension = 3

[interpretation]
profile = "paper-fit"

[[methods]]
name = "NEPSO"
algorithm = "nepso"
swarm = 5
generations = 6
k = 4
m = 10
"#;

fn run(text: &str, dir: &Path, out: &str, trace: bool) -> Experiment {
    let path = dir.join("s.toml");
    std::fs::write(&path, text).unwrap();
    let exp = Experiment::build(LoadedScenario::load(&path).unwrap()).unwrap();
    let opts = RunOptions {
        threads: Some(2),
        timing: false,
        trace,
        ..RunOptions::new(dir.join(out))
    };
    let outcome = experiment::run(&exp, &opts).unwrap();
    assert!(matches!(outcome, RunOutcome::Complete(_)), "{outcome:?}");
    exp
}

fn record(dir: &Path, job: Job) -> RunRecord {
    store::load(&store::OutDir::new(dir).record_path(job))
        .unwrap()
        .unwrap()
}

fn check(text: &str, files: &[&str], generations: &[usize]) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let exp = run(text, tmp.path(), "plain", false);
    run(text, tmp.path(), "traced", true);
    let (plain, traced) = (tmp.path().join("plain"), tmp.path().join("traced"));
    for f in files {
        assert_eq!(
            std::fs::read(plain.join(f)).unwrap(),
            std::fs::read(traced.join(f)).unwrap(),
            "{f} differs with --trace"
        );
    }
    assert!(!plain.join("trace.csv").exists());
    for job in exp.all_jobs() {
        let a = record(&plain, job);
        let mut b = record(&traced, job);
        assert!(a.trace.is_empty());
        assert_eq!(b.trace.len(), generations[job.method]);
        b.trace.clear();
        // The trace took its own time: the clocks differ, nothing else.
        b.elapsed_us = a.elapsed_us;
        assert_eq!(a, b, "{job:?}");
    }
    assert!(traced.join("trace.png").exists() && traced.join("trace.svg").exists());
    let csv = std::fs::read_to_string(traced.join("trace.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 2 * generations.iter().sum::<usize>()
    );
    csv
}

#[test]
fn the_trace_changes_no_bit_of_a_biped_search() {
    let csv = check(
        BIPED,
        &["curves.csv", "summary.csv", "best-params.csv"],
        &[3, 4],
    );
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    for r in &rows {
        // eq28_fraction, moving_fraction and diversity on every row.
        for col in 4..=6 {
            let v: f64 = r[col].parse().unwrap();
            assert!((0.0..=1.0).contains(&v), "{r:?}");
        }
    }
    // NEPSO moves by eq. (18) from its second generation (the repository
    // holds the first): e_best filled there, never for variant 3.
    let nepso_eq18: Vec<&Vec<&str>> = rows
        .iter()
        .filter(|r| r[0] == "NEPSO" && r[7] == "true")
        .collect();
    assert!(!nepso_eq18.is_empty());
    for r in &nepso_eq18 {
        for col in 8..=11 {
            assert!(r[col].parse::<f64>().unwrap().is_finite(), "{r:?}");
        }
        assert!(r[12] == "eq27" || r[12] == "eq28", "{r:?}");
    }
    assert!(rows
        .iter()
        .filter(|r| r[0] == "PSO Variant 3")
        .all(|r| r[7] == "false" && r[8].is_empty()));
}

#[test]
fn the_trace_changes_no_bit_of_a_function_search() {
    let csv = check(SPHERE, &["curves.csv", "summary.csv"], &[7]);
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    // No biped columns; e_best's true value is the function's value there.
    assert!(rows.iter().all(|r| r[4].is_empty() && r[5].is_empty()));
    let with_ebest: Vec<_> = rows.iter().filter(|r| r[7] == "true").collect();
    assert!(!with_ebest.is_empty());
    for r in with_ebest {
        let truth: f64 = r[11].parse().unwrap();
        assert!(truth >= 0.0, "sphere is never negative: {r:?}");
    }
}
