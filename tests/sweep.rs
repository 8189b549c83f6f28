//! Sweeps: expansion (product, one at a time, cases, names, errors), the
//! sharing of identical cells (`effective_options`), the scores on a
//! hand-made result, and a golden tiny sweep (1 and 2 threads).
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::experiment::{Experiment, LoadedScenario};
use nepso::optim::config::{effective_options, Algorithm};
use nepso::optim::options::{Bandwidth, EBest, Sampling, Topology, WhenFull};
use nepso::optim::Direction;
use nepso::study::sweep::score::{self, fit_score};
use nepso::study::sweep::{run_sweep, BaseInfo, Sweep, SweepOptions, SweepResults};
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

const BASE: &str = "[experiment]\nname = \"b\"\nseed = 1\nruns = 2\n\n[problem]\nkind = \"function\"\nfunction = \"sphere\"\ndimension = 2\n\n[[methods]]\nname = \"C\"\nalgorithm = \"canonical\"\nswarm = 4\ngenerations = 3\nc1 = 1.7\nc2 = 1.7\n\n[[methods]]\nname = \"N\"\nalgorithm = \"nepso\"\nswarm = 4\ngenerations = 3\nk = 3\nm = 8\n";

fn sweep(head: &str) -> Result<Sweep, nepso::experiment::ScenarioError> {
    Sweep::from_text(Path::new("s.toml"), &format!("{head}\n{BASE}"))
}

#[test]
fn product_one_at_a_time_and_cases() {
    let s = sweep(
        "[sweep]\n[sweep.axes]\n\"interpretation.bounds\" = [\"clip\", \"reflect\"]\n\"methods.nepso.k\" = [3, 5, 7]\n[[sweep.cases]]\nname = \"mine\"\n\"interpretation.velocity_clamp\" = \"none\"\n",
    )
    .unwrap();
    let r = s.readings().unwrap();
    let names: Vec<&str> = r.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "base",
            "bounds=clip+nepso.k=3",
            "bounds=clip+nepso.k=5",
            "bounds=clip+nepso.k=7",
            "bounds=reflect+nepso.k=3",
            "bounds=reflect+nepso.k=5",
            "bounds=reflect+nepso.k=7",
            "mine"
        ]
    );
    // The overrides reach the scenario, and only the selected method.
    let l = s.instantiate(&r[6], 0).unwrap();
    assert_eq!(l.scenario.methods[1].k, Some(7));
    assert_eq!(l.scenario.methods[0].k, None);
    assert_eq!(
        l.scenario.interpretation.bounds,
        nepso::optim::options::BoundHandling::Reflect
    );
    // The sweep's defaults: paired seeding.
    assert_eq!(
        l.scenario.experiment.seeding,
        nepso::experiment::Seeding::Paired
    );
    let s = sweep(
        "[sweep]\nmode = \"one_at_a_time\"\ninclude_base = false\n[sweep.axes]\n\"interpretation.bounds\" = [\"clip\", \"reflect\"]\n\"methods.N.k\" = [3, 5, 7]\n",
    )
    .unwrap();
    assert_eq!(s.readings().unwrap().len(), 5);
}

#[test]
fn errors_name_the_axis_and_the_reading() {
    let e = sweep("[sweep]\n[sweep.axes]\n\"interpretation.bounds\" = [\"clip\", \"sideways\"]\n")
        .unwrap();
    let r = e.readings().unwrap();
    let err = e.instantiate(&r[2], 0).unwrap_err().to_string();
    assert!(err.contains("bounds=sideways"), "{err}");
    assert!(err.contains("unknown variant"), "{err}");
    let err = sweep("[sweep]\n[sweep.axes]\n\"interpretation.bounds\" = []\n")
        .unwrap()
        .readings()
        .unwrap_err();
    assert_eq!(err.field, "sweep.axes.interpretation.bounds");
    let e = sweep("[sweep]\n[sweep.axes]\n\"methods.variant9.alpha\" = [1.0]\n").unwrap();
    let err = e.instantiate(&e.readings().unwrap()[1], 0).unwrap_err();
    assert!(
        err.message
            .contains("no method has algorithm or name `variant9`"),
        "{err}"
    );
    let err = sweep("[sweep]\n[sweep.axes]\n\"other:problem.dimension\" = [3]\n")
        .unwrap()
        .readings()
        .unwrap_err();
    assert!(err.message.contains("no base is labelled `other`"), "{err}");
    let err = sweep("[sweep]\nbogus = 1\n").unwrap_err();
    assert!(err.message.contains("unknown field"), "{err}");
    let err = sweep("[sweep]\n[sweep.axes]\n\"problem.dimension\" = [0]\n").unwrap();
    assert!(err.instantiate(&err.readings().unwrap()[1], 0).is_err());
    // A product past the limit is refused before anything runs.
    let many: Vec<String> = (0..1000).map(|i| i.to_string()).collect();
    let head = format!(
        "[sweep]\n[sweep.axes]\n\"experiment.seed\" = [{0}]\n\"problem.dimension\" = [{0}]\n",
        many.join(",")
    );
    assert!(sweep(&head).unwrap().readings().is_err());
    // A scenario with a [sweep] table is not a plain scenario.
    let err =
        LoadedScenario::from_text(Path::new("x.toml"), format!("[sweep]\n{BASE}")).unwrap_err();
    assert!(err.message.contains("nepso sweep"), "{err}");
}

/// Options an algorithm does not read change none of its runs, so sharing
/// the cells that differ only in them is exact.
#[test]
fn dropped_options_change_no_run() {
    let s = sweep("[sweep]\n").unwrap();
    let base = s.instantiate(&s.readings().unwrap()[0], 0).unwrap();
    let run = |a: Algorithm, edit: &dyn Fn(&mut nepso::optim::SwarmOptions)| {
        let mut l = base.clone();
        l.scenario.methods.retain(|m| m.algorithm == a);
        if l.scenario.methods.is_empty() {
            let mut m = nepso::optim::MethodConfig::table5(a);
            m.swarm = 4;
            m.generations = 3;
            l.scenario.methods.push(m);
        }
        edit(&mut l.scenario.interpretation);
        let exp = Experiment::build(l).unwrap();
        (0..2)
            .map(|r| nepso::study::sweep::run_one(&exp, 0, r))
            .collect::<Vec<f64>>()
    };
    let edits: [&dyn Fn(&mut nepso::optim::SwarmOptions); 4] = [
        &|o| o.sampling = Sampling::Entries,
        &|o| o.when_full = WhenFull::SwitchEq17,
        &|o| {
            o.bandwidth = Bandwidth::Scott;
            o.e_best = EBest::PerParticle
        },
        &|o| o.topology = Topology::Global,
    ];
    for a in [
        Algorithm::Canonical,
        Algorithm::Variant2,
        Algorithm::Variant3,
        Algorithm::Nepso,
        Algorithm::Cmaes,
    ] {
        let plain = run(a, &|_| {});
        for (i, edit) in edits.iter().enumerate() {
            let mut o = nepso::optim::SwarmOptions::default();
            edit(&mut o);
            let dropped = effective_options(a, &o) == effective_options(a, &Default::default());
            let got = run(a, edit);
            if dropped {
                assert_eq!(got, plain, "{a:?}, edit {i}: dropped but changed a run");
            }
        }
    }
    // NEPSO reads its sampling domain.
    let o = nepso::optim::SwarmOptions {
        sampling: Sampling::Entries,
        ..Default::default()
    };
    assert_ne!(
        effective_options(Algorithm::Nepso, &o),
        effective_options(Algorithm::Nepso, &Default::default())
    );
}

/// The fit, claims and paired columns on a hand-made result.
#[test]
fn scores_on_a_hand_made_result() {
    let s = sweep("[sweep]\nreference = \"N\"\n[[sweep.claims]]\nkind = \"best\"\nname = \"n_best\"\nbase = \"self\"\nmethod = \"N\"\n[[sweep.claims]]\nkind = \"solved\"\nname = \"both\"\nbase = \"self\"\nmethods = [\"C\", \"N\"]\nthreshold = 1.5\n").unwrap();
    let res = SweepResults {
        readings: s.readings().unwrap(),
        bases: vec![BaseInfo {
            label: "self".into(),
            problem: "sphere".into(),
            methods: vec!["C".into(), "N".into()],
            paper: [("C".to_string(), 2.0), ("N".to_string(), 0.1)].into(),
            direction: Direction::Minimize,
        }],
        // C: runs 2, 2 (mean 2 = paper); N: runs 1, 1 (mean 1 = 10 x paper).
        finals: vec![vec![vec![
            Arc::new(vec![2.0, 2.0]),
            Arc::new(vec![1.0, 1.0]),
        ]]],
        distinct_jobs: 2,
        runs_executed: 4,
        seconds: 1.0,
    };
    let sc = score::score(&res, &s.spec).unwrap();
    // log10 ratios 0 and 1: sqrt((0 + 1) / 2).
    assert!((sc[0].fit - fit_score(&[(2.0, 2.0), (1.0, 0.1)])).abs() < 1e-15);
    assert!((sc[0].fit - 0.5f64.sqrt()).abs() < 1e-15);
    assert_eq!(sc[0].n_fit, 2);
    // N (mean 1) beats C (mean 2); C (2) does not solve under 1.5.
    assert!(sc[0].claims[0].0);
    assert!(!sc[0].claims[1].0);
    let csv = score::sweep_csv(&res, &s.spec, &sc);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3);
    // N minus C, pair by pair: -1, -1 (mean -1, se 0).
    assert!(
        lines[1].starts_with("base,self,sphere,C,2,2,0,2,2,2,2,0,-1,0,"),
        "{}",
        lines[1]
    );
}

fn run_golden(threads: usize) -> (String, String) {
    let s = Sweep::load(&golden("sweep-small.toml")).unwrap();
    let res = run_sweep(
        &s,
        &SweepOptions {
            threads: Some(threads),
            progress: false,
            ..Default::default()
        },
    )
    .unwrap();
    let sc = score::score(&res, &s.spec).unwrap();
    (
        score::sweep_csv(&res, &s.spec, &sc),
        score::readings_csv(&res, &s.spec, &sc),
    )
}

/// The tiny sweep reproduces its golden CSVs with 1 and 2 threads, and its
/// `base` reading equals `nepso run` of the base with the same seed block.
#[test]
fn golden_tiny_sweep() {
    let one = run_golden(1);
    assert_eq!(one, run_golden(2), "1 thread vs 2 threads");
    let files = [
        ("sweep-small-sweep.csv", &one.0),
        ("sweep-small-readings.csv", &one.1),
    ];
    for (name, got) in files {
        if std::env::var_os("NEPSO_BLESS").is_some() {
            std::fs::write(golden(name), got).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(golden(name))
            .unwrap_or_else(|e| panic!("{name}: {e}; bless with NEPSO_BLESS=1"));
        assert_eq!(got, &want, "{name} differs from the golden file");
    }
    // The same numbers through the run path (start_job, the runner's loop).
    let s = Sweep::load(&golden("sweep-small.toml")).unwrap();
    let base = s.instantiate(&s.readings().unwrap()[0], 0).unwrap();
    let exp = Experiment::build(base).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let opts = nepso::experiment::RunOptions {
        threads: Some(1),
        timing: false,
        ..nepso::experiment::RunOptions::new(tmp.path())
    };
    let nepso::experiment::RunOutcome::Complete(summary) =
        nepso::experiment::run(&exp, &opts).unwrap()
    else {
        panic!("the run completes")
    };
    let header: Vec<&str> = one.0.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    for row in &summary.rows {
        let line: Vec<&str> = one
            .0
            .lines()
            .map(|l| l.split(',').collect::<Vec<_>>())
            .find(|f| f[0] == "base" && f[col("method")] == row.method)
            .unwrap();
        let mean: f64 = line[col("mean_best")].parse().unwrap();
        assert_eq!(mean, row.mean_best, "{}", row.method);
    }
}

/// A sweep stopped after a few chunks leaves its progress file; the same
/// sweep run again continues from it and writes the uninterrupted bytes.
#[test]
fn interrupted_sweep_continues_from_its_progress_file() {
    let whole = run_golden(1);
    let s = Sweep::load(&golden("sweep-small.toml")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("sweep-progress.cbor");
    let opts = |max_chunks| SweepOptions {
        threads: Some(2),
        progress_file: Some(file.clone()),
        chunk: 7,
        max_chunks,
        ..Default::default()
    };
    let err = run_sweep(&s, &opts(Some(3))).unwrap_err().to_string();
    assert!(err.contains("21 of"), "{err}");
    assert!(file.exists());
    let res = run_sweep(&s, &opts(None)).unwrap();
    assert!(!file.exists(), "removed once the sweep is whole");
    let sc = score::score(&res, &s.spec).unwrap();
    assert_eq!(score::sweep_csv(&res, &s.spec, &sc), whole.0);
    assert_eq!(score::readings_csv(&res, &s.spec, &sc), whole.1);
}
