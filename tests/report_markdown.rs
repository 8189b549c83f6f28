//! `nepso report` on a tiny hand-made results folder: ranks with ties, the
//! "NEPSO best?" and "solved" flags, 4-significant-digit numbers, the
//! cross-table's paper row.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::report::{load_folder, render, ReportOptions};
use std::path::Path;

const SUMMARY: &str = "\
method,runs,mean_best,std_best,median_best,min_best,max_best,mean_time_us,paper_value,paper_time_us
Canonical PSO,3,2.5,0.5,2.5,2,3,100.04,23.71134,5599.437
PSO Variant 3,3,0.000000001,,0.000000001,0,0.000000003,210,,
NEPSO,3,0.000000001,0.000000002,0,0,0.000000003,,0.1551262,19864.479
CMA-ES (not in paper),3,0,0,0,0,0,50,,
";

const SCENARIO: &str = r#"
[experiment]
name = "study/tiny-sphere"
description = "a tiny hand-made case"
seed = 1
runs = 3

[problem]
kind = "function"
function = "sphere"
dimension = 3

[interpretation]
velocity_clamp = "none"
bandwidth_h = 0.05
"#;

fn write_folder(dir: &Path, summary: &str, scenario: Option<&str>) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("summary.csv"), summary).unwrap();
    if let Some(s) = scenario {
        std::fs::write(dir.join("scenario.toml"), s).unwrap();
    }
}

#[test]
fn tiny_summary_gives_ranks_flags_and_cross_table() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("tiny");
    write_folder(&dir, SUMMARY, Some(SCENARIO));
    let f = load_folder(&dir).unwrap();
    assert_eq!(f.name, "study/tiny-sphere");
    assert_eq!(f.function.as_deref(), Some("sphere"));
    assert_eq!(f.rows.len(), 4);
    assert_eq!(f.rows[1].std_best, None);
    assert_eq!(f.rows[2].mean_time_us, None);
    assert!(f.rows[3].is_context());

    let md = render(&[f], &ReportOptions::default());
    // Variant 3 and NEPSO tie for first; canonical is third; CMA-ES unranked.
    assert!(md.contains("| 3 | Canonical PSO | 3 | 2.500 | 0.5000 | 2.500 | 2.000 | 3.000 | 100.0 | 23.71 | 5599 | no |"), "{md}");
    assert!(md.contains("| 1 | PSO Variant 3 | 3 | 1.000e-9 | – | 1.000e-9 | 0 | 3.000e-9 | 210.0 | – | – | yes |"), "{md}");
    assert!(
        md.contains(
            "| 1 | NEPSO | 3 | 1.000e-9 | 2.000e-9 | 0 | 0 | 3.000e-9 | – | 0.1551 | 19860 | yes |"
        ),
        "{md}"
    );
    assert!(md.contains("| ctx | CMA-ES (not in paper) |"), "{md}");
    assert!(
        md.contains(
            "- NEPSO best? **yes** (rank 1 of 3 by mean best; first: PSO Variant 3, NEPSO)"
        ),
        "{md}"
    );
    assert!(
        md.contains("- solved (mean best < 1.000e-8): PSO Variant 3, NEPSO, CMA-ES (not in paper)"),
        "{md}"
    );
    // Cross-table: the paper row from paper_value, our row with the
    // interpretation and NEPSO's rank.
    assert!(
        md.contains("| **paper** | (as printed) | 23.71 | – | 0.1551 | – | – | – | – |"),
        "{md}"
    );
    assert!(md.contains("| study/tiny-sphere | bandwidth_h=0.05, velocity_clamp=none | 2.500 | **1.000e-9** | **1.000e-9** | 0 | 1/3 | yes |"), "{md}");
}

#[test]
fn nepso_not_first_and_no_scenario_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("plain");
    let summary = "\
method,runs,mean_best,std_best,median_best,min_best,max_best,mean_time_us
NEPSO,2,5,1,5,4,6,1
PSO Variant 2,2,4,1,4,3,5,1
";
    write_folder(&dir, summary, None);
    let f = load_folder(&dir).unwrap();
    assert_eq!(f.name, "plain");
    let md = render(&[f], &ReportOptions::default());
    assert!(
        md.contains("- NEPSO best? **no** (rank 2 of 2 by mean best; first: PSO Variant 2)"),
        "{md}"
    );
    assert!(
        !md.contains("solved (mean best"),
        "no solved flag outside Sphere: {md}"
    );
    assert!(
        md.contains("| plain | defaults | 5.000 | **4.000** | 2/2 | no |"),
        "{md}"
    );
}

#[test]
fn malformed_summary_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("bad");
    write_folder(&dir, "method,runs,mean_best\nNEPSO,2,abc\n", None);
    let e = format!("{:#}", load_folder(&dir).unwrap_err());
    assert!(e.contains("missing column \"median_best\""), "{e}");
    let dir2 = tmp.path().join("bad2");
    write_folder(
        &dir2,
        "method,runs,mean_best,median_best,min_best,max_best\nNEPSO,2,abc,1,1,1\n",
        None,
    );
    let e = format!("{:#}", load_folder(&dir2).unwrap_err());
    assert!(
        e.contains("line 2: column mean_best: not a number: \"abc\""),
        "{e}"
    );
}

#[test]
fn a_robot_reading_is_labelled_and_the_papers_sim_values_are_not() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("robot");
    let scenario = r#"
[experiment]
name = "paper-fit/tiny-biped"
seed = 1
runs = 3

[problem]
kind = "biped"

[biped.model]
inertia_radius = 0.005

[biped.sim]
t_pre = 10.0
y_stable = 0.27
joint_separation_limit = 0.01
"#;
    write_folder(&dir, SUMMARY, Some(scenario));
    let f = load_folder(&dir).unwrap();
    let labels: Vec<String> = f
        .interpretation
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect();
    assert_eq!(
        labels,
        [
            "biped.model.inertia_radius=0.005",
            "biped.sim.joint_separation_limit=0.01"
        ]
    );
}

#[test]
fn the_page_takes_run_folders_only() {
    // A `nepso run` folder, a sweep's reading below it, and another tool's
    // summary (results/bbob/ has one with other columns): only the first.
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("table7");
    write_folder(&run, SUMMARY, Some(SCENARIO));
    write_folder(
        &tmp.path().join("sweep/readings/base"),
        SUMMARY,
        Some(SCENARIO),
    );
    let bbob = tmp.path().join("bbob");
    std::fs::create_dir_all(&bbob).unwrap();
    std::fs::write(
        bbob.join("summary.csv"),
        "method,profile,dimension\nNEPSO,paper-fit,2\n",
    )
    .unwrap();
    assert_eq!(
        nepso::report::page::find_folders(tmp.path()).unwrap(),
        vec![run]
    );
}
