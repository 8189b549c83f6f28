//! The runner on a private dummy solver (a seeded random search) and problem:
//! byte-identical outputs whatever the number of threads or slicing, and the
//! resume guards. Independent of the real solvers.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::experiment::{
    self, Experiment, LoadedScenario, ProblemInstance, RunOptions, RunOutcome, Selection,
};
use nepso::optim::config::Algorithm;
use nepso::optim::{
    build_solver, BestSoFar, Bounds, Direction, Evaluation, MethodConfig, Progress, Solver,
    SolverState, SwarmOptions,
};
use nepso::seed::SearchRng;
use rand::Rng;
use std::path::Path;

/// The fields a `[[methods]]` table needs besides `name` (the dummy solvers
/// below ignore them; the scenario must still parse).
const METHOD_FIELDS: &str = "algorithm = \"random\"\nswarm = 4\ngenerations = 6\n";

use crate::support::sphere::Sphere;

/// Uniform random search, 4 positions a generation. It draws from the rng in
/// both `ask` and `tell`, so a resume that lost the stream would show.
struct Dummy {
    generations: usize,
    half_width: f64,
}

impl Solver for Dummy {
    fn init(&self, b: &Bounds, d: Direction, rng: &mut SearchRng) -> SolverState {
        // Any valid inner state will do (the dummy keeps nothing in it):
        // borrow random search's and reset the counters.
        let m = MethodConfig::new("inner", Algorithm::Random, 4, self.generations);
        let mut state = build_solver(&m, &SwarmOptions::default())
            .unwrap()
            .init(b, d, rng);
        state.progress = Progress {
            generation: 0,
            evaluations: 0,
            best: None,
        };
        state
    }
    fn ask_into(&self, _state: &mut SolverState, rng: &mut SearchRng, out: &mut Vec<f64>) -> usize {
        let w = self.half_width;
        out.clear();
        out.extend((0..8).map(|_| rng.random_range(-w..w)));
        4
    }
    fn tell(&self, state: &mut SolverState, evals: &[Evaluation], rng: &mut SearchRng) {
        let p = &mut state.progress;
        p.generation += 1;
        p.evaluations += evals.len();
        let jitter: f64 = rng.random::<f64>() * 1e-3;
        for e in evals {
            let v = e.value + jitter;
            if p.best.as_ref().is_none_or(|b| v < b.evaluation.value) {
                p.best = Some(BestSoFar {
                    position: vec![],
                    evaluation: Evaluation::new(v),
                });
            }
        }
    }
    fn is_done(&self, state: &SolverState) -> bool {
        state.progress.generation >= self.generations
    }
}

fn scenario_text(seed: u64) -> String {
    let mut t = format!(
        "[experiment]\nname = \"dummy\"\nseed = {seed}\nruns = 3\n\n[problem]\nkind = \"function\"\nfunction = \"sphere\"\ndimension = 2\n"
    );
    for name in ["narrow", "wide"] {
        t.push_str(&format!(
            "\n[[methods]]\nname = \"{name}\"\n{METHOD_FIELDS}"
        ));
    }
    t
}

fn experiment(seed: u64) -> Experiment {
    let loaded = LoadedScenario::from_text(Path::new("dummy.toml"), scenario_text(seed)).unwrap();
    let solvers: Vec<Box<dyn Solver>> = vec![
        Box::new(Dummy {
            generations: 6,
            half_width: 1.0,
        }),
        Box::new(Dummy {
            generations: 6,
            half_width: 5.0,
        }),
    ];
    let bounds = Bounds::uniform(2, -5.0, 5.0).unwrap();
    let problem = ProblemInstance::Function(Box::new(Sphere(bounds)));
    Experiment::from_parts(loaded, problem, solvers)
}

fn opts(out: &Path, threads: usize, selection: Selection, resume: bool) -> RunOptions {
    RunOptions {
        threads: Some(threads),
        resume,
        selection,
        timing: false,
        ..RunOptions::new(out)
    }
}

fn read(dir: &Path, f: &str) -> String {
    std::fs::read_to_string(dir.join(f)).unwrap()
}

#[test]
fn threads_do_not_change_the_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = experiment(11);
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let outcome = experiment::run(&exp, &opts(&a, 1, Selection::All, false)).unwrap();
    assert!(matches!(outcome, RunOutcome::Complete(_)), "{outcome:?}");
    experiment::run(&exp, &opts(&b, 2, Selection::All, false)).unwrap();
    for f in ["curves.csv", "summary.csv"] {
        assert_eq!(read(&a, f), read(&b, f), "{f}");
    }
    let curves = read(&a, "curves.csv");
    assert_eq!(curves.lines().count(), 1 + 2 * 3 * 6);
    assert!(
        curves.starts_with("method,run,generation,evaluations,best_fitness\nnarrow,0,1,4,"),
        "{curves}"
    );
    // Timing off: the mean_time_us column is present and empty.
    let summary = read(&a, "summary.csv");
    assert!(summary.lines().nth(1).unwrap().ends_with(','), "{summary}");
    assert!(a.join("convergence.svg").exists() && a.join("convergence.png").exists());
    // A second run without --resume is refused; with it, nothing changes.
    assert!(experiment::run(&exp, &opts(&a, 1, Selection::All, false)).is_err());
    experiment::run(&exp, &opts(&a, 1, Selection::All, true)).unwrap();
    assert_eq!(read(&a, "curves.csv"), curves);
}

#[test]
fn a_slice_resumed_to_the_end_equals_a_whole_run() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = experiment(11);
    let whole = tmp.path().join("whole");
    experiment::run(&exp, &opts(&whole, 2, Selection::All, false)).unwrap();
    let part = tmp.path().join("part");
    let sel = Selection::Shard { index: 1, count: 3 };
    match experiment::run(&exp, &opts(&part, 1, sel, false)).unwrap() {
        RunOutcome::SliceDone { finished, total } => assert_eq!((finished, total), (2, 6)),
        other => panic!("{other:?}"),
    }
    assert!(!part.join("curves.csv").exists());
    experiment::run(&exp, &opts(&part, 2, Selection::All, true)).unwrap();
    for f in ["curves.csv", "summary.csv"] {
        assert_eq!(read(&whole, f), read(&part, f), "{f}");
    }
}

#[test]
fn a_changed_scenario_is_refused_on_resume() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let sel = Selection::Runs { start: 0, end: 1 };
    experiment::run(&experiment(11), &opts(&out, 1, sel, false)).unwrap();
    let e = experiment::run(&experiment(12), &opts(&out, 1, Selection::All, true)).unwrap_err();
    assert!(e.to_string().contains("different scenario"), "{e}");
}
