//! `nepso report --walks`: the walk score of plain `nepso run` folders
//! follows the run records (eq. 28 from the final best's branch, a replay
//! for the distance), prints the Fisher tests between rows, and refuses a
//! folder with a missing record or no robot, with the reason.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::tiny::BIPED;
use nepso::experiment::{self, Experiment, LoadedScenario, RunOptions};
use nepso::report::walks::walks_markdown;
use nepso::study::walks::folder_walks;

#[test]
fn walks_follow_the_records_and_missing_ones_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = tmp.path().join("s.toml");
    std::fs::write(&scenario, BIPED).unwrap();
    let out = tmp.path().join("out");
    let exp = Experiment::build(LoadedScenario::load(&scenario).unwrap()).unwrap();
    experiment::run(
        &exp,
        &RunOptions {
            threads: Some(1),
            timing: false,
            ..RunOptions::new(&out)
        },
    )
    .unwrap();
    let rows = folder_walks(&out).unwrap();
    assert_eq!(rows.len(), 2);
    let curves = std::fs::read_to_string(out.join("curves.csv")).unwrap();
    for r in rows.iter().map(|r| &r.score) {
        assert_eq!(r.runs.len(), 2, "{}", r.method);
        // In eq. 28 as the last curve row of each run says.
        let eq28 = (0..2)
            .filter(|run| {
                curves
                    .lines()
                    .rfind(|l| l.starts_with(&format!("{},{run},", r.method)))
                    .unwrap()
                    .ends_with(",eq28")
            })
            .count();
        assert_eq!(r.eq28_runs(), eq28, "{}", r.method);
        assert!(r.walk_runs() <= r.eq28_runs());
        assert!(r.runs.iter().all(|e| e.gait.is_some()));
        assert!(r.median_walk_distance().is_finite());
    }
    let md = walks_markdown(&rows);
    assert!(md.contains("| 1 | ") && md.contains("| 2 | "), "{md}");
    assert!(md.contains("One-sided Fisher exact test"), "{md}");

    std::fs::remove_file(out.join("runs/m01-r0001.cbor")).unwrap();
    let e = folder_walks(&out).unwrap_err().to_string();
    assert!(e.contains("missing 1 job record(s)"), "{e}");
    let e = folder_walks(tmp.path()).unwrap_err();
    assert!(
        format!("{e:#}").contains("a `nepso run` output folder?"),
        "{e:#}"
    );
}
