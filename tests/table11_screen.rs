//! The Table 11 screen on a tiny biped folder sweep (five methods, 2
//! generations, 2 seeds): each reading's folder is what `nepso run` of its
//! scenario writes, the score's columns agree with the curves, the table
//! does not depend on the number of threads, and the confirmation's seed
//! block shares no seed with the screen's.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::tiny::robot_tables;
use nepso::experiment::{self, RunOptions};
use nepso::study::sweep::folders::FolderReading;
use nepso::study::sweep::{folder_readings, run_folders, table11, FolderOptions, Sweep};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

const TINY: &str = concat!(
    r#"
[experiment]
name = "tiny-table11"
seed = 1
runs = 1
"#,
    robot_tables!(),
    r#"
[[methods]]
name = "Canonical PSO"
algorithm = "canonical"
swarm = 4
generations = 2
c1 = 1.7
c2 = 1.7

[[methods]]
name = "PSO Variant 1"
algorithm = "variant1"
swarm = 4
generations = 2
c1 = 1.7
c2 = 1.7
alpha = 1.66

[[methods]]
name = "PSO Variant 2"
algorithm = "variant2"
swarm = 4
generations = 2
c1 = 1.7
c2 = 1.7

[[methods]]
name = "PSO Variant 3"
algorithm = "variant3"
swarm = 3
generations = 2

[[methods]]
name = "NEPSO"
algorithm = "nepso"
swarm = 4
generations = 2
k = 3
m = 8

[paper]
source = "Table 11"
quantity = "final fitness"

[paper.values]
"Canonical PSO" = { value = 3.4929 }
"PSO Variant 1" = { value = 3.60935 }
"PSO Variant 2" = { value = 9.31041 }
"PSO Variant 3" = { value = 5.74939 }
"NEPSO" = { value = 47.91904 }

[sweep]
folders = true
mode = "one_at_a_time"
seed = 5
runs = 2

[sweep.axes]
"biped.fitness.eq28_min_forward" = [0.1]
"#
);

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Write `text` as a sweep file in `dir`, run its folder sweep into
/// `dir/out` on `threads` threads, and check that every slice finished.
fn run_sweep_text(
    dir: &Path,
    text: &str,
    threads: usize,
    slices: usize,
) -> (Sweep, Vec<FolderReading>) {
    let path = dir.join("tiny.toml");
    std::fs::write(&path, text).unwrap();
    let sw = Sweep::load(&path).unwrap();
    let readings = folder_readings(&sw, &dir.join("out"), None).unwrap();
    let outcome = run_folders(
        &readings,
        &FolderOptions {
            threads: Some(threads),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!((outcome.finished, outcome.total), (slices, slices));
    assert!(!outcome.interrupted);
    (sw, readings)
}

fn screen(dir: &Path, threads: usize) -> (Sweep, Vec<table11::ReadingScore>, String) {
    let (sw, readings) = run_sweep_text(dir, TINY, threads, 4);
    let scores: Vec<_> = readings
        .iter()
        .map(|r| table11::score_reading(r, true).unwrap().unwrap())
        .collect();
    let csv = table11::table_csv(&scores, nepso::study::sweep::RankBy::Table11Shape);
    (sw, scores, csv)
}

/// Each reading's folder is `nepso run` of its scenario, and its eq. 28
/// counts and shape come from the curves' last rows.
fn assert_scores_follow_the_curves(tmp: &Path, sw: &Sweep, scores: &[table11::ReadingScore]) {
    let out = tmp.join("out");
    for (r, s) in sw.readings().unwrap().iter().zip(scores) {
        assert_eq!(s.seeds(), 2);
        assert_eq!(s.profile, "literal");
        // The folder is `nepso run` of the reading's scenario.
        let dir = nepso::study::sweep::folders::reading_dir(&out, &r.name);
        let direct = tmp.join(format!("direct-{}", r.name));
        let exp = nepso::experiment::Experiment::build(sw.instantiate(r, 0).unwrap()).unwrap();
        experiment::run(
            &exp,
            &RunOptions {
                threads: Some(1),
                timing: false,
                ..RunOptions::new(direct.clone())
            },
        )
        .unwrap();
        let curves = std::fs::read_to_string(dir.join("curves.csv")).unwrap();
        assert_eq!(
            curves,
            std::fs::read_to_string(direct.join("curves.csv")).unwrap()
        );
        // eq28_runs and shape from the curves' last rows (the final best's branch).
        let mut rate = Vec::new();
        for m in &s.methods {
            let last: Vec<&str> = (0..2)
                .map(|run| {
                    curves
                        .lines()
                        .rfind(|l| l.starts_with(&format!("{},{run},", m.method)))
                        .unwrap()
                })
                .collect();
            let eq28 = last.iter().filter(|l| l.ends_with(",eq28")).count();
            assert_eq!(m.eq28_runs(), eq28, "{} {}", r.name, m.method);
            rate.push((m.is_nepso, eq28 as f64 / 2.0));
            assert!(m.best_gait.is_some());
        }
        let nepso = rate.iter().find(|x| x.0).unwrap().1;
        let other = rate
            .iter()
            .filter(|x| !x.0)
            .map(|x| x.1)
            .fold(0.0, f64::max);
        assert_eq!(s.shape(), nepso - other);
        assert!(s.table11_fit().is_finite());
    }
}

/// A third seed of the same block for one reading keeps its first two runs
/// (re-stamped) and equals a 3-run screen of that reading; a folder never
/// shrinks when the screen is loaded again at its own 2 runs.
fn assert_a_third_seed_grows_a_reading(a: &Path, b: &Path, sw: &Sweep) {
    let out = a.join("out");
    // A third seed of the same block for one reading keeps its first two
    // runs (re-stamped) and equals a 3-run screen of that reading.
    let grow = |dir: &Path| {
        let path = dir.join("tiny.toml");
        let sw = Sweep::load_with(&path, None, Some(3)).unwrap();
        let only = vec!["base".to_string()];
        let readings = folder_readings(&sw, &dir.join("out"), Some(&only)).unwrap();
        let o = run_folders(&readings, &FolderOptions::default()).unwrap();
        (o, readings)
    };
    let (o, readings) = grow(a);
    assert_eq!((o.finished, o.total), (3, 3));
    let grown = std::fs::read_to_string(readings[0].dir.join("curves.csv")).unwrap();
    let fresh = tempfile::tempdir().unwrap();
    std::fs::write(fresh.path().join("tiny.toml"), TINY).unwrap();
    let (o, readings) = grow(fresh.path());
    assert_eq!((o.finished, o.total), (3, 3));
    assert_eq!(
        grown,
        std::fs::read_to_string(readings[0].dir.join("curves.csv")).unwrap()
    );
    assert!(grown.starts_with(
        &std::fs::read_to_string(b.join("out/readings/base/curves.csv"))
            .unwrap()
            .lines()
            .take(3)
            .collect::<Vec<_>>()
            .join("\n")
    ));
    // Loading the screen again at its own 2 runs (as `--score-only` or the
    // next stage do) keeps the grown reading's third seed: a folder never
    // shrinks.
    let readings = folder_readings(sw, &out, None).unwrap();
    let base = readings.iter().find(|r| r.spec.name == "base").unwrap();
    assert_eq!(base.exp.scenario().experiment.runs, 3);
    let again = run_folders(&readings, &FolderOptions::default()).unwrap();
    assert_eq!((again.finished, again.total), (5, 5));
    assert_eq!(
        grown,
        std::fs::read_to_string(base.dir.join("curves.csv")).unwrap()
    );
    let other = readings.iter().find(|r| r.spec.name != "base").unwrap();
    assert_eq!(other.exp.scenario().experiment.runs, 2);
}

#[test]
fn tiny_screen_scores_agree_with_the_curves_and_threads() {
    let a = tempfile::tempdir().unwrap();
    let (sw, scores, csv) = screen(a.path(), 2);
    assert_eq!(
        csv.lines().next().unwrap(),
        "rank,reading,fields,profile,method,seeds,eq28_runs,median_final,mean_final,min_final,\
         max_final,first_eq28_generation_median,best_torso_x,best_s_max,paper_value,fisher_p,\
         mannwhitney_p,mcnemar_p,shape,baselines_under_eq27,table11_fit,walk_runs,walk_shape,\
         fisher_walk_p,table69_fit"
    );
    assert_eq!(csv.lines().count(), 1 + 2 * 5);
    let out = a.path().join("out");
    assert_scores_follow_the_curves(a.path(), &sw, &scores);
    // The tiny screen has both branches, so the counts are exercised.
    let eq28: usize = scores[0].methods.iter().map(|m| m.eq28_runs()).sum();
    assert!(eq28 > 0 && eq28 < 10, "{eq28}");
    // Under eq28_min_forward = 0.1 a stander is eq. 27: no more eq. 28 runs
    // than in the base reading, method by method (same seeds).
    for (b, f) in scores[0].methods.iter().zip(&scores[1].methods) {
        assert!(f.eq28_runs() <= b.eq28_runs(), "{}", b.method);
    }
    // One thread gives the same table.
    let b = tempfile::tempdir().unwrap();
    let (_, _, csv1) = screen(b.path(), 1);
    assert_eq!(csv, csv1);
    // Running again finds everything finished and changes nothing.
    let readings = folder_readings(&sw, &out, None).unwrap();
    let again = run_folders(&readings, &FolderOptions::default()).unwrap();
    assert_eq!((again.finished, again.total), (4, 4));
    assert_a_third_seed_grows_a_reading(a.path(), b.path(), &sw);
}

#[test]
fn confirmation_block_is_disjoint_from_the_screen() {
    let dir = root().join("scenarios/cpg-study");
    let a = Sweep::load(&dir.join("table11-screen.toml")).unwrap();
    let b = Sweep::load(&dir.join("table11-confirm.toml")).unwrap();
    let (sa, sb) = (a.spec.seed.unwrap(), b.spec.seed.unwrap());
    assert_ne!(sa, sb);
    assert_eq!(b.spec.runs, Some(20));
    let base = a
        .instantiate(&a.readings().unwrap()[0], 0)
        .unwrap()
        .scenario;
    let mut seen = HashSet::new();
    // Block A, with room for leaders to get up to 20 seeds of it.
    for m in &base.methods {
        for run in 0..20u64 {
            seen.insert(nepso::seed::run_seed(sa, &m.name, run));
        }
    }
    let lo = vec![0.0; 26];
    let hi = vec![1.0; 26];
    let init_a: HashSet<u64> = (0..20u64)
        .flat_map(|r| [30, 50].map(|n| nepso::seed::init_seed(sa, r, n, &lo, &hi)))
        .collect();
    for m in &base.methods {
        for run in 0..20u64 {
            assert!(!seen.contains(&nepso::seed::run_seed(sb, &m.name, run)));
        }
    }
    for r in 0..20u64 {
        for n in [30, 50] {
            assert!(!init_a.contains(&nepso::seed::init_seed(sb, r, n, &lo, &hi)));
        }
    }
}

/// A sweep of one reading gives each slice the spare threads; the folder's
/// CSVs are the same as with one thread.
#[test]
fn a_one_reading_sweep_uses_the_spare_threads_with_the_same_csvs() {
    let one = TINY.replace("runs = 2\n", "runs = 2\ninclude_base = false\n");
    assert_ne!(one, TINY);
    let mut files = Vec::new();
    for threads in [1, 3] {
        let dir = tempfile::tempdir().unwrap();
        let (_, readings) = run_sweep_text(dir.path(), &one, threads, 2);
        assert_eq!(readings.len(), 1);
        let read = |f: &str| std::fs::read_to_string(readings[0].dir.join(f)).unwrap();
        files.push((read("curves.csv"), read("best-params.csv")));
    }
    assert_eq!(files[0], files[1]);
}
