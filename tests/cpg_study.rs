//! The robot-readings study on a tiny sweep: readings expand from the
//! sweep table, each row has the random and Table 12 columns, and the
//! measurements are deterministic.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)
use nepso::study::cpg_study::{self, StudyOptions};

const TINY: &str = r#"
[experiment]
name = "tiny-cpg-study"
seed = 3
runs = 2

[problem]
kind = "biped"

[biped]
isolate = false

[biped.sim]
t_pre = 0.5

[interpretation]

[[methods]]
name = "Canonical PSO"
algorithm = "canonical"
swarm = 4
generations = 2
c1 = 1.7
c2 = 1.7

[sweep]
mode = "one_at_a_time"

[sweep.axes]
"biped.model.torso_above_hip" = [0.05]
"biped.fitness.eq28_min_forward" = [0.1]
"#;

#[test]
fn tiny_study_rows_are_deterministic_and_readings_differ() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tiny.toml");
    std::fs::write(&path, TINY).unwrap();
    let readings = cpg_study::expand_readings(&path).unwrap();
    let names: Vec<&str> = readings.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names.len(), 3, "{names:?}");
    assert_eq!(names[0], "base");
    let o = StudyOptions {
        random_n: 20,
        random_seed: 1,
    };
    let rows: Vec<_> = readings
        .iter()
        .map(|r| cpg_study::study_reading(r, &o).unwrap())
        .collect();
    let again = cpg_study::study_reading(&readings[0], &o).unwrap();
    assert_eq!(rows[0].random_eq28, again.random_eq28);
    assert_eq!(rows[0].pso_first_eq28, again.pso_first_eq28);
    assert_eq!(rows[0].table12, again.table12);
    for r in &rows {
        assert_eq!(r.table12.len(), 5);
        assert_eq!(r.pso_first_eq28.len(), 2);
    }
    // Table 12 (printed) stands for 0.5 s under the base (eq. 28); the
    // stay-up-and-move reading scores the same stand by eq. 27.
    let by = |n: &str| rows.iter().find(|r| r.name.contains(n)).unwrap();
    assert_eq!(rows[0].table12[0].branch, "eq28");
    assert_eq!(by("eq28_min_forward").table12[0].branch, "eq27");
    let csv = cpg_study::readings_csv(&rows);
    let header = csv.lines().next().unwrap();
    assert!(header.contains("random_eq28_rate") && header.contains("table12_fitness"));
    assert_eq!(csv.lines().count(), 4);
}
