//! Adoption on block D (docs/study-cpg.md): its two fresh seed blocks, the
//! robot's (seed 1444, 30 runs) and the functions' (seed 4004, 100 runs),
//! share no run seed and no initial-swarm seed with any other seed block of
//! the project: every `experiment.seed` and `sweep.seed` of every file under
//! `scenarios/` (but the files that run these blocks, [`own_files`]), and
//! the seeds the docs pass on the command line. The
//! streams are the project's own (`nepso::seed::run_seed`, `init_seed`),
//! over every method label of every scenario file, the swarm sizes and the
//! boxes the blocks' problems have.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::experiment::{Experiment, LoadedScenario};
use nepso::seed::{init_seed, run_seed};
use nepso::study::sweep::Sweep;
use std::collections::{BTreeSet, HashSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Seeds given with `--seed` in the docs and READMEs (`grep -- '--seed '`):
/// blocks that exist only on a command line.
const COMMAND_LINE_SEEDS: [u64; 6] = [1, 3, 4, 5, 21, 2002];

/// The label pycma's runs are seeded by (examples/python/pycma_biped.py).
const PYCMA_LABEL: &str = "pycma";

/// A box: its lower and upper corners.
type Box = (Vec<f64>, Vec<f64>);

/// What a seed block is made of: the scenarios it runs.
struct Block {
    seed: u64,
    runs: u64,
    scenarios: Vec<LoadedScenario>,
}

impl Block {
    /// (method label, swarm size, box) of every method of every scenario.
    fn methods(&self) -> Vec<(String, usize, Box)> {
        let mut out = Vec::new();
        for loaded in &self.scenarios {
            let exp = Experiment::build(loaded.clone()).expect("a valid scenario");
            let b = exp.problem.as_problem().bounds();
            let bx = (b.lower().to_vec(), b.upper().to_vec());
            for m in &exp.scenario().methods {
                out.push((m.name.clone(), m.swarm, bx.clone()));
            }
        }
        out
    }

    /// Its run seeds and initial-swarm seeds.
    fn streams(&self, extra_labels: &[&str]) -> (HashSet<u64>, HashSet<u64>) {
        let methods = self.methods();
        let mut run_seeds = HashSet::new();
        let mut init_seeds = HashSet::new();
        for run in 0..self.runs {
            for (label, swarm, (lo, hi)) in &methods {
                run_seeds.insert(run_seed(self.seed, label, run));
                init_seeds.insert(init_seed(self.seed, run, *swarm, lo, hi));
            }
            for l in extra_labels {
                run_seeds.insert(run_seed(self.seed, l, run));
            }
        }
        (run_seeds, init_seeds)
    }
}

/// Every scenario and sweep file under `dir`, recursively.
fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        // Hidden files are no scenario of the project (an editor's copy, or
        // the private copy a resumed study runs from; never committed).
        if p.file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        {
            continue;
        }
        if p.is_dir() {
            toml_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "toml") {
            out.push(p);
        }
    }
}

/// Every seed that some file of `scenarios/` or a documented command line
/// sets, with the file that sets it; and every method label and swarm size
/// of those files.
fn other_blocks(skip: &[PathBuf]) -> (BTreeSet<u64>, BTreeSet<String>, BTreeSet<usize>) {
    let mut files = Vec::new();
    toml_files(&root().join("scenarios"), &mut files);
    let (mut seeds, mut labels, mut swarms) = (BTreeSet::new(), BTreeSet::new(), BTreeSet::new());
    seeds.extend(COMMAND_LINE_SEEDS);
    for f in files {
        let t: toml::Table = toml::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
        let get = |table: &str, key: &str| {
            t.get(table)
                .and_then(|x| x.get(key))
                .and_then(|v| v.as_integer())
        };
        let own = skip.iter().any(|s| s == &f);
        for s in [get("experiment", "seed"), get("sweep", "seed")]
            .into_iter()
            .flatten()
        {
            if !own {
                seeds.insert(s as u64);
            }
        }
        for m in t
            .get("methods")
            .and_then(|m| m.as_array())
            .into_iter()
            .flatten()
        {
            if let Some(n) = m.get("name").and_then(|n| n.as_str()) {
                labels.insert(n.to_string());
            }
            if let Some(s) = m.get("swarm").and_then(|s| s.as_integer()) {
                swarms.insert(s as usize);
            }
        }
    }
    labels.insert(PYCMA_LABEL.to_string());
    (seeds, labels, swarms)
}

/// The boxes of both fresh blocks (the robot's and the four functions'), as
/// bits: an initial-swarm seed is a function of the box, so another block's
/// swarm is checked on each of them.
fn boxes() -> BTreeSet<(Vec<u64>, Vec<u64>)> {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    block_d()
        .methods()
        .into_iter()
        .chain(block_functions().methods())
        .map(|(_, _, (lo, hi))| (bits(&lo), bits(&hi)))
        .collect()
}

/// Whether `block` shares a run seed or an initial-swarm seed with any of
/// `seeds` (at up to `runs` runs each), for every label and swarm size of
/// the project on every box of the fresh blocks.
fn overlaps(
    block: &Block,
    seeds: &BTreeSet<u64>,
    labels: &BTreeSet<String>,
    swarms: &BTreeSet<usize>,
    runs: u64,
) -> Vec<String> {
    let (mine_run, mine_init) = block.streams(&[PYCMA_LABEL]);
    let boxes = boxes();
    let mut hits = Vec::new();
    for &s in seeds {
        for run in 0..runs {
            for l in labels {
                if mine_run.contains(&run_seed(s, l, run)) {
                    hits.push(format!("run seed of block {s}, `{l}`, run {run}"));
                }
            }
            for &n in swarms {
                for (lo, hi) in &boxes {
                    let f = |v: &[u64]| v.iter().map(|&b| f64::from_bits(b)).collect::<Vec<_>>();
                    if mine_init.contains(&init_seed(s, run, n, &f(lo), &f(hi))) {
                        hits.push(format!("initial swarm of block {s}, swarm {n}, run {run}"));
                    }
                }
            }
        }
    }
    hits
}

/// The robot's block D: the two candidates' readings and the context rows.
fn block_d() -> Block {
    let dir = root().join("scenarios/cpg-study");
    let sweep = Sweep::load(&dir.join("adoption.toml")).unwrap();
    let mut scenarios: Vec<LoadedScenario> = sweep
        .readings()
        .unwrap()
        .iter()
        .map(|r| sweep.instantiate(r, 0).unwrap())
        .collect();
    let context = dir.join("adoption-context.toml");
    scenarios.push(LoadedScenario::load(&context).unwrap());
    let seed = sweep.spec.seed.unwrap();
    for s in &scenarios {
        assert_eq!(s.scenario.experiment.seed, seed, "{}", s.path.display());
        assert_eq!(s.scenario.experiment.runs, 30, "{}", s.path.display());
    }
    Block {
        seed,
        runs: 30,
        scenarios,
    }
}

/// The functions' block: the four table scenarios of the fit sweep.
fn block_functions() -> Block {
    let sweep = Sweep::load(&root().join("scenarios/cpg-study/adoption-functions.toml")).unwrap();
    let base = &sweep.readings().unwrap()[0];
    let scenarios: Vec<LoadedScenario> = (0..sweep.bases.len())
        .map(|b| sweep.instantiate(base, b).unwrap())
        .collect();
    Block {
        seed: sweep.spec.seed.unwrap(),
        runs: sweep.spec.runs.unwrap() as u64,
        scenarios,
    }
}

/// The files that run block D or the functions' block: the adoption's own,
/// and the paper-fit robot's scenario and its quick copy, which run block D
/// since the adoption, as its protocol said they would (docs/study-cpg.md).
fn own_files() -> Vec<PathBuf> {
    [
        "cpg-study/adoption.toml",
        "cpg-study/adoption-context.toml",
        "cpg-study/adoption-functions.toml",
        "paper-fit/fig17-cpg-search.toml",
        "quick/paper-fit/fig17-cpg-search.toml",
    ]
    .iter()
    .map(|f| root().join("scenarios").join(f))
    .collect()
}

#[test]
fn block_d_shares_no_seed_with_blocks_a_b_c_or_any_other() {
    let d = block_d();
    assert_eq!(d.seed, 1444);
    let (seeds, labels, swarms) = other_blocks(&own_files());
    // Blocks A, B and C are among those checked.
    for abc in [1411, 1422, 1433] {
        assert!(seeds.contains(&abc), "block {abc} is not in the files");
    }
    assert!(!seeds.contains(&d.seed), "another file uses block D's seed");
    let hits = overlaps(&d, &seeds, &labels, &swarms, 100);
    assert!(hits.is_empty(), "{hits:?}");
}

#[test]
fn the_functions_block_shares_no_seed_with_the_numerical_sweeps() {
    let f = block_functions();
    assert_eq!((f.seed, f.runs), (4004, 100));
    let (seeds, labels, swarms) = other_blocks(&own_files());
    for numerical in [1001, 2002, 3003] {
        assert!(
            seeds.contains(&numerical),
            "block {numerical} is not in the files"
        );
    }
    assert!(
        !seeds.contains(&f.seed),
        "another file uses the functions' seed"
    );
    let hits = overlaps(&f, &seeds, &labels, &swarms, 100);
    assert!(hits.is_empty(), "{hits:?}");
}

/// The check can fail: block A checked against a set that holds block A
/// finds every one of its seeds.
#[test]
fn the_check_finds_a_block_that_is_reused() {
    let mut d = block_d();
    d.seed = 1411;
    let (seeds, labels, swarms) = other_blocks(&own_files());
    let hits = overlaps(&d, &seeds, &labels, &swarms, 30);
    assert!(
        hits.iter().any(|h| h.starts_with("run seed of block 1411"))
            && hits
                .iter()
                .any(|h| h.starts_with("initial swarm of block 1411")),
        "{} hits",
        hits.len()
    );
}
