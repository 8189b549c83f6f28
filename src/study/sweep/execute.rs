//! Running every reading of a sweep in-process, in parallel, with the same
//! seeds as `nepso run` of the scenario a reading describes.
//!
//! Many (reading, base, method) cells run the same job: an axis that only
//! NEPSO reads leaves canonical PSO unchanged. Each cell's job is keyed by
//! everything its numbers depend on (the problem, the seed block, the
//! method and the interpretation options that algorithm reads, see
//! [`crate::optim::config::effective_options`]), and each key runs once.
//! Every run is a pure function of its key and run index, so the results do
//! not depend on the number of threads or on the order of the work.

use super::expand::{ReadingSpec, Sweep};
use crate::experiment::seeding::{job_key, start_job};
use crate::experiment::setup::Experiment;
use crate::experiment::store;
use crate::optim::Direction;
use anyhow::{Context, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// What the report needs of one base.
#[derive(Debug, Clone)]
pub struct BaseInfo {
    /// Its label.
    pub label: String,
    /// `problem.function` (or `biped`).
    pub problem: String,
    /// The method labels, in order.
    pub methods: Vec<String>,
    /// The paper's value per method label, where given.
    pub paper: BTreeMap<String, f64>,
    /// Minimise or maximise.
    pub direction: Direction,
}

/// The final best value of every run of every (reading, base, method).
#[derive(Debug, Clone)]
pub struct SweepResults {
    /// The readings, in order.
    pub readings: Vec<ReadingSpec>,
    /// The bases, in order.
    pub bases: Vec<BaseInfo>,
    /// `finals[reading][base][method]`: the runs' final best values.
    pub finals: Vec<Vec<Vec<Arc<Vec<f64>>>>>,
    /// Distinct jobs run (after sharing identical cells).
    pub distinct_jobs: usize,
    /// Runs executed.
    pub runs_executed: usize,
    /// Wall time of the runs (s).
    pub seconds: f64,
}

/// How to run a sweep.
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Print progress to stderr.
    pub progress: bool,
    /// Run only these readings (by name), in the sweep's order.
    pub only: Option<Vec<String>>,
    /// Save the finished runs here after every chunk, and continue from
    /// this file when it belongs to the same jobs: an interrupted sweep
    /// (Ctrl-C, a kill) loses at most one chunk. Deleted at the end.
    pub progress_file: Option<PathBuf>,
    /// Runs between two saves of the progress file (0: 4096).
    pub chunk: usize,
    /// Test hook: stop as if interrupted after this many chunks.
    pub max_chunks: Option<usize>,
}

/// Runs between two saves of the progress file, by default.
const CHUNK: usize = 4096;

/// The progress file: the finished values of the first `done` units of the
/// jobs whose keys hash to `jobs_hash`.
#[derive(Debug, Serialize, Deserialize)]
struct Partial {
    jobs_hash: String,
    values: Vec<f64>,
}

struct Job {
    exp: usize,
    method: usize,
    runs: usize,
}

/// Every (reading, base) experiment of a sweep, and its distinct jobs.
struct Cells {
    exps: Vec<Experiment>,
    bases: Vec<BaseInfo>,
    /// The distinct jobs and their keys, in first-seen order.
    jobs: Vec<Job>,
    keys: Vec<String>,
    /// `cell_job[reading][base][method]`: the cell's job.
    cell_job: Vec<Vec<Vec<usize>>>,
}

/// What the report needs of base `b`, from one of its experiments.
fn base_info(sweep: &Sweep, b: usize, exp: &Experiment) -> BaseInfo {
    let s = exp.scenario();
    BaseInfo {
        label: sweep.bases[b].label.clone(),
        problem: s.problem.function.clone().unwrap_or_else(|| "biped".into()),
        methods: s.methods.iter().map(|m| m.name.clone()).collect(),
        paper: s
            .paper
            .iter()
            .flat_map(|p| p.values.iter())
            .filter_map(|(k, v)| v.value.map(|x| (k.clone(), x)))
            .collect(),
        direction: exp.problem.as_problem().direction(),
    }
}

/// Build every (reading, base) experiment and key every cell: each key
/// becomes one job, whichever cells share it.
fn key_cells(sweep: &Sweep, readings: &[ReadingSpec]) -> Result<Cells> {
    let nb = sweep.bases.len();
    let mut c = Cells {
        exps: Vec::with_capacity(readings.len() * nb),
        bases: Vec::new(),
        jobs: Vec::new(),
        keys: Vec::new(),
        cell_job: Vec::with_capacity(readings.len()),
    };
    let mut index: BTreeMap<String, usize> = BTreeMap::new();
    for r in readings {
        let mut per_base = Vec::with_capacity(nb);
        for b in 0..nb {
            let exp = Experiment::build(sweep.instantiate(r, b)?)?;
            if c.bases.len() < nb {
                c.bases.push(base_info(sweep, b, &exp));
            }
            let s = exp.scenario();
            let mut per_method = Vec::with_capacity(s.methods.len());
            for mi in 0..s.methods.len() {
                let key = job_key(s, mi).context("keying a sweep cell")?;
                let j = *index.entry(key.clone()).or_insert_with(|| {
                    c.keys.push(key);
                    c.jobs.push(Job {
                        exp: c.exps.len(),
                        method: mi,
                        runs: s.experiment.runs,
                    });
                    c.jobs.len() - 1
                });
                per_method.push(j);
            }
            per_base.push(per_method);
            c.exps.push(exp);
        }
        c.cell_job.push(per_base);
    }
    Ok(c)
}

/// The finished values of an earlier, interrupted sweep of these very jobs.
fn load_partial(opts: &SweepOptions, jobs_hash: &str, total: usize) -> Result<Vec<f64>> {
    let Some(p) = &opts.progress_file else {
        return Ok(Vec::new());
    };
    match store::load::<Partial>(p)? {
        Some(partial) if partial.jobs_hash == jobs_hash && partial.values.len() <= total => {
            if opts.progress {
                eprintln!(
                    "sweep: continuing after {} of {total} runs ({})",
                    partial.values.len(),
                    p.display()
                );
            }
            Ok(partial.values)
        }
        _ => Ok(Vec::new()),
    }
}

/// Save `values` as the progress of the jobs hashed `jobs_hash`.
fn save_partial(opts: &SweepOptions, jobs_hash: &str, values: &[f64]) -> Result<()> {
    if let Some(p) = &opts.progress_file {
        store::save(
            p,
            &Partial {
                jobs_hash: jobs_hash.to_string(),
                values: values.to_vec(),
            },
        )?;
    }
    Ok(())
}

/// The progress display of an in-memory sweep: a line every 2 s.
struct Progress<'a> {
    opts: &'a SweepOptions,
    done: AtomicUsize,
    total: usize,
    resumed: usize,
    t0: Instant,
    last_print: std::sync::Mutex<Instant>,
}

impl Progress<'_> {
    fn tick(&self) {
        let k = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if !self.opts.progress {
            return;
        }
        let mut last = self.last_print.lock().expect("progress lock");
        if last.elapsed().as_secs_f64() >= 2.0 || k == self.total {
            *last = Instant::now();
            let s = self.t0.elapsed().as_secs_f64();
            let new = k.saturating_sub(self.resumed).max(1);
            let left = s / new as f64 * (self.total - k) as f64;
            eprintln!(
                "sweep: {k}/{} runs ({:.1} %), {s:.0} s, about {left:.0} s left",
                self.total,
                100.0 * k as f64 / self.total as f64
            );
        }
    }
}

/// Run the readings of `sweep`.
pub fn run_sweep(sweep: &Sweep, opts: &SweepOptions) -> Result<SweepResults> {
    // The progress file's folder has one writer (`experiment::lock`).
    let folder = opts
        .progress_file
        .as_deref()
        .and_then(std::path::Path::parent);
    let _lock = match folder {
        Some(dir) => Some(crate::experiment::lock::FolderLock::acquire(dir)?),
        None => None,
    };
    let mut readings = sweep.readings()?;
    if let Some(only) = &opts.only {
        sweep.check_names(only)?;
        readings.retain(|r| only.contains(&r.name));
    }
    let cells = key_cells(sweep, &readings)?;
    let jobs = &cells.jobs;
    // Every (job, run) pair, flattened in job order.
    let units: Vec<(usize, usize)> = jobs
        .iter()
        .enumerate()
        .flat_map(|(j, job)| (0..job.runs).map(move |r| (j, r)))
        .collect();
    let total = units.len();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .context("building the thread pool")?;
    // Continue from the progress file when it belongs to these very jobs.
    let jobs_hash = format!(
        "{:016x}",
        crate::seed::fnv1a(&format!(
            "{:?}",
            (&cells.keys, jobs.iter().map(|j| j.runs).collect::<Vec<_>>())
        ))
    );
    let mut values = load_partial(opts, &jobs_hash, total)?;
    let progress = Progress {
        opts,
        done: AtomicUsize::new(values.len()),
        total,
        resumed: values.len(),
        t0: Instant::now(),
        last_print: std::sync::Mutex::new(Instant::now()),
    };
    let chunk_len = if opts.chunk == 0 { CHUNK } else { opts.chunk };
    let mut chunks = 0;
    while values.len() < total {
        let hook = opts.max_chunks.is_some_and(|m| chunks >= m);
        chunks += 1;
        if crate::experiment::stop_requested() || hook {
            if let Some(p) = &opts.progress_file {
                save_partial(opts, &jobs_hash, &values)?;
                anyhow::bail!(
                    "interrupted: {} of {total} runs are saved in {}; run the same command again to continue",
                    progress.done.load(Ordering::Relaxed),
                    p.display()
                );
            }
            anyhow::bail!("interrupted");
        }
        let (from, to) = (values.len(), (values.len() + chunk_len).min(total));
        let chunk: Vec<f64> = pool.install(|| {
            units[from..to]
                .par_iter()
                .map(|&(j, run)| {
                    let job = &jobs[j];
                    let v = run_one(&cells.exps[job.exp], job.method, run);
                    progress.tick();
                    v
                })
                .collect()
        });
        values.extend(chunk);
        if values.len() < total {
            save_partial(opts, &jobs_hash, &values)?;
        }
    }
    if let Some(p) = &opts.progress_file {
        match std::fs::remove_file(p) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e).with_context(|| format!("removing {}", p.display())),
        }
    }
    let seconds = progress.t0.elapsed().as_secs_f64();
    Ok(SweepResults {
        finals: regroup(&values, &cells),
        readings,
        bases: cells.bases,
        distinct_jobs: jobs.len(),
        runs_executed: total,
        seconds,
    })
}

/// From the flat list of values back to each cell's runs.
fn regroup(values: &[f64], cells: &Cells) -> Vec<Vec<Vec<Arc<Vec<f64>>>>> {
    let mut per_job: Vec<Arc<Vec<f64>>> = Vec::with_capacity(cells.jobs.len());
    let mut at = 0;
    for job in &cells.jobs {
        per_job.push(Arc::new(values[at..at + job.runs].to_vec()));
        at += job.runs;
    }
    cells
        .cell_job
        .iter()
        .map(|pb| {
            pb.iter()
                .map(|pm| pm.iter().map(|&j| per_job[j].clone()).collect())
                .collect()
        })
        .collect()
}

/// The final best value of run `run` of method `mi` of `exp`: the same
/// seeds and loop as `nepso run` (see [`start_job`]).
pub fn run_one(exp: &Experiment, mi: usize, run: usize) -> f64 {
    let s = exp.scenario();
    let method = &s.methods[mi];
    let solver = exp.solvers[mi].as_ref();
    let problem = exp.problem.as_problem();
    let e = &s.experiment;
    let (mut state, mut rng) = start_job(solver, problem, method, e.seeding, e.seed, run);
    let (mut xs, mut evals) = (Vec::new(), Vec::new());
    while !solver.is_done(&state) {
        solver.ask_into(&mut state, &mut rng, &mut xs);
        problem.evaluate_rows(&xs, &mut evals);
        solver.tell(&mut state, &evals, &mut rng);
    }
    state
        .progress
        .best
        .map_or(problem.direction().worst(), |b| b.evaluation.value)
}
