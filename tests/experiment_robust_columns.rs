//! `nepso robustness` adds its columns to `best-params.csv`; a resumed
//! `nepso run` of the finished search keeps them (it used to rewrite the
//! file without them), and drops them once the rows they describe change.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::tiny::BIPED;
use nepso::experiment::best_params::holds_robustness_of;
use nepso::experiment::{self, Experiment, LoadedScenario, RunOptions, RunOutcome};
use nepso::study::robust_columns::add_robustness_columns;
use std::path::Path;

fn run(scenario: &Path, out: &Path, resume: bool) {
    let exp = Experiment::build(LoadedScenario::load(scenario).unwrap()).unwrap();
    let opts = RunOptions {
        threads: Some(1),
        resume,
        timing: false,
        ..RunOptions::new(out)
    };
    let outcome = experiment::run(&exp, &opts).unwrap();
    assert!(matches!(outcome, RunOutcome::Complete(_)), "{outcome:?}");
}

#[test]
fn a_resume_keeps_the_robustness_columns_of_the_same_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = tmp.path().join("s.toml");
    std::fs::write(&scenario, BIPED).unwrap();
    let out = tmp.path().join("out");
    run(&scenario, &out, false);
    let best = out.join("best-params.csv");
    let plain = std::fs::read_to_string(&best).unwrap();
    assert!(!plain.contains("robust_"));
    // Without the columns there is nothing to keep: the file is rewritten.
    assert!(!holds_robustness_of(&best, &plain));

    let with = add_robustness_columns(&out, 2, 0.01).unwrap();
    assert!(with
        .lines()
        .next()
        .unwrap()
        .contains("robust_eq28_r0.01_n2"));
    assert!(holds_robustness_of(&best, &plain));
    run(&scenario, &out, true);
    assert_eq!(std::fs::read_to_string(&best).unwrap(), with);

    // Other rows (one value changed): the columns describe them no more.
    let mut lines: Vec<String> = plain.lines().map(String::from).collect();
    let mut first: Vec<&str> = lines[1].split(',').collect();
    first[1] = "99"; // another run of that method
    lines[1] = first.join(",");
    let changed = lines.join("\n") + "\n";
    assert_ne!(changed, plain);
    assert!(!holds_robustness_of(&best, &changed));
}
