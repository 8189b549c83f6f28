//! The first run says what it shows: `nepso reproduce` prints a
//! budget line above each table, then the verdicts of the committed
//! results, then the report's path, its last line; the report exists and
//! every image and file it links exists; and the verdicts follow the
//! committed CSVs (a changed copy changes them).
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::bin::ok_in;
use crate::support::tiny::robot_tables;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

const TABLE: &str = r#"
[experiment]
name = "quick/tiny-table"
description = "a tiny Rosenbrock run"
seed = 5
runs = 3

[problem]
kind = "function"
function = "rosenbrock-paper"
dimension = 2

[interpretation]

[[methods]]
name = "NEPSO"
algorithm = "nepso"
swarm = 6
generations = 5
k = 3
m = 12

[paper]
source = "Table 6"
quantity = "mean best fitness"

[paper.values.NEPSO]
value = 0.00233984
"#;

const BIPED: &str = concat!(
    r#"
[experiment]
name = "quick/tiny-biped"
description = "a tiny CPG search"
seed = 5
runs = 2
"#,
    robot_tables!(),
    r#"
[[methods]]
name = "NEPSO"
algorithm = "nepso"
swarm = 4
generations = 2
k = 3
m = 8

[[methods]]
name = "PSO Variant 3"
algorithm = "variant3"
swarm = 3
generations = 2
"#
);

/// `nepso ARGS` in `cwd`, which must succeed: its stdout.
fn nepso(args: &[&str], cwd: &Path) -> String {
    ok_in(Some(cwd), args).0
}

#[test]
fn reproduce_prints_budgets_then_verdicts_then_the_report_which_links_only_real_files() {
    let tmp = tempfile::tempdir().unwrap();
    let quick = tmp.path().join("scen/quick");
    std::fs::create_dir_all(&quick).unwrap();
    std::fs::write(quick.join("a-table.toml"), TABLE).unwrap();
    std::fs::write(quick.join("b-biped.toml"), BIPED).unwrap();
    let committed = root().join("results");
    let stdout = nepso(
        &[
            "reproduce",
            "--quick",
            "--quiet",
            "--dir",
            tmp.path().join("scen").to_str().unwrap(),
            "--out-root",
            tmp.path().join("res").to_str().unwrap(),
            "--committed",
            committed.to_str().unwrap(),
        ],
        tmp.path(),
    );
    let lines: Vec<&str> = stdout.lines().collect();
    // Each table has its budget line right above its title line.
    for (title, paper) in [
        (
            "quick/tiny-table",
            "Table 5, swarm 30, 50 generations, 50 runs per method",
        ),
        (
            "quick/tiny-biped",
            "Table 10, swarm 50 (variant 3 30), 50 generations",
        ),
    ] {
        let i = lines
            .iter()
            .position(|l| l.starts_with(title))
            .unwrap_or_else(|| panic!("no table {title}:\n{stdout}"));
        assert!(lines[i - 1].starts_with("quick budget: "), "{stdout}");
        assert!(lines[i - 1].contains(paper), "{}", lines[i - 1]);
        assert!(lines[i + 1].contains("paper*"), "{}", lines[i + 1]);
    }
    let verdicts = stdout.find("What reproduces").expect("the verdicts");
    assert!(verdicts > stdout.find("quick/tiny-biped").unwrap());
    let last = lines.last().unwrap();
    let page = tmp.path().join("res/quick/REPORT.md");
    assert_eq!(
        *last,
        format!("The report, with every figure: {}", page.display())
    );
    let text = std::fs::read_to_string(&page).unwrap();
    let links = nepso::report::page::links(&text);
    assert!(links.iter().any(|l| l.ends_with("convergence.png")));
    assert!(links.iter().any(|l| l.ends_with("-gait.png")));
    assert!(links
        .iter()
        .any(|l| l.contains("cpg-study/confirmation.csv")));
    for l in &links {
        let target = page.parent().unwrap().join(l);
        assert!(target.exists(), "REPORT.md links {l}, which does not exist");
    }
    assert!(text.contains("> quick budget: "), "{text}");
}

/// Copy the committed files the verdicts read into `dir`.
fn copy_committed(dir: &Path) {
    for f in [
        "study/confirmation/readings.csv",
        "cpg-study/confirmation.csv",
        "cpg-study/nepso-readings.csv",
        "paper-fit/table8-griewank/summary.csv",
        "paper-fit/table8-griewank/scenario.toml",
    ] {
        let to = dir.join(f);
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(root().join("results").join(f), to).unwrap();
    }
}

#[test]
fn the_verdicts_follow_the_committed_csvs() {
    let tmp = tempfile::tempdir().unwrap();
    copy_committed(tmp.path());
    let dir = tmp.path().to_str().unwrap();
    let before = nepso(&["report", "--verdicts", dir], tmp.path());
    assert!(
        before.contains("NEPSO 19 in eq. 28, the PSOs 8, 5, 11, 14"),
        "{before}"
    );
    assert!(before.contains("**reproduced under `model.inertia_radius=0.005`"));
    // NEPSO stands in 9 of 20 instead, and the tests no longer pass.
    let path = tmp.path().join("cpg-study/confirmation.csv");
    let csv = std::fs::read_to_string(&path).unwrap();
    let changed: String = csv
        .lines()
        .map(|l| {
            if l.starts_with("1,model.inertia_radius=0.005,") {
                let mut cells: Vec<String> = l.split(',').map(String::from).collect();
                if cells[4] == "NEPSO" {
                    cells[6] = "9".into();
                } else {
                    cells[15] = "0.5".into();
                }
                cells.join(",")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&path, changed + "\n").unwrap();
    let after = nepso(&["report", "--verdicts", dir], tmp.path());
    assert!(after.contains("NEPSO 9 in eq. 28"), "{after}");
    assert!(!after.contains("**reproduced under `model.inertia_radius=0.005`"));
    // A summary changed: the time ratio follows it.
    let summary = tmp.path().join("paper-fit/table8-griewank/summary.csv");
    let s = std::fs::read_to_string(&summary).unwrap();
    let doubled: String = s
        .lines()
        .map(|l| {
            if l.starts_with("NEPSO,") {
                let mut cells: Vec<String> = l.split(',').map(String::from).collect();
                let t: f64 = cells[7].parse().unwrap();
                cells[7] = (t * 100.0).to_string();
                cells.join(",")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let ratio = |text: &str| -> f64 {
        let i = text.find("NEPSO / canonical PSO = ").unwrap() + 24;
        text[i..].split('×').next().unwrap().parse().unwrap()
    };
    let r0 = ratio(&after);
    std::fs::write(&summary, doubled + "\n").unwrap();
    let r1 = ratio(&nepso(&["report", "--verdicts", dir], tmp.path()));
    assert!((r1 / r0 - 100.0).abs() < 0.1 * 100.0, "{r0} -> {r1}");
}

#[test]
fn the_walk_verdict_names_the_screens_leader_from_its_csv() {
    let tmp = tempfile::tempdir().unwrap();
    copy_committed(tmp.path());
    let dir = tmp.path().to_str().unwrap();
    let path = tmp.path().join("cpg-study/nepso-readings.csv");
    let csv = std::fs::read_to_string(&path).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let leader = csv
        .lines()
        .find(|l| {
            let c: Vec<&str> = l.split(',').collect();
            c[col("rank")] == "1" && c[col("method")] == "NEPSO"
        })
        .unwrap()
        .to_string();
    let cells: Vec<&str> = leader.split(',').collect();
    let (reading, walks) = (cells[col("reading")], cells[col("walk_runs")]);
    let before = nepso(&["report", "--verdicts", dir], tmp.path());
    let says = |walks: &str| format!("the leader `{reading}` walks in {walks} of ");
    assert!(before.contains(&says(walks)), "{before}");
    assert!(before.contains("not yet confirmed"), "{before}");
    // Its walk count changed in the copy: the line follows.
    let mut changed: Vec<String> = cells.iter().map(|c| c.to_string()).collect();
    changed[col("walk_runs")] = "17".into();
    std::fs::write(&path, csv.replace(&leader, &changed.join(","))).unwrap();
    let after = nepso(&["report", "--verdicts", dir], tmp.path());
    assert!(after.contains(&says("17")), "{after}");
    // Without the screen, the verdict is the robot's NEPSO's alone.
    std::fs::remove_file(&path).unwrap();
    let without = nepso(&["report", "--verdicts", dir], tmp.path());
    assert!(!without.contains("screen of NEPSO"), "{without}");
}
