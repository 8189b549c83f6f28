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

/// Run the readings of `sweep`.
pub fn run_sweep(sweep: &Sweep, opts: &SweepOptions) -> Result<SweepResults> {
    let mut readings = sweep.readings()?;
    if let Some(only) = &opts.only {
        sweep.check_names(only)?;
        readings.retain(|r| only.contains(&r.name));
    }
    let nb = sweep.bases.len();
    // Build every (reading, base) experiment; key every cell.
    let mut exps: Vec<Experiment> = Vec::with_capacity(readings.len() * nb);
    let mut keys: BTreeMap<String, usize> = BTreeMap::new();
    let mut key_list: Vec<String> = Vec::new();
    let mut jobs: Vec<Job> = Vec::new();
    let mut cell_job: Vec<Vec<Vec<usize>>> = Vec::with_capacity(readings.len());
    let mut bases: Vec<BaseInfo> = Vec::new();
    for r in &readings {
        let mut per_base = Vec::with_capacity(nb);
        for b in 0..nb {
            let exp = Experiment::build(sweep.instantiate(r, b)?)?;
            let s = exp.scenario();
            if bases.len() < nb {
                bases.push(BaseInfo {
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
                });
            }
            let e = &s.experiment;
            let mut per_method = Vec::with_capacity(s.methods.len());
            for mi in 0..s.methods.len() {
                let key = job_key(s, mi).context("keying a sweep cell")?;
                let j = match keys.get(&key) {
                    Some(&j) => j,
                    None => {
                        let j = jobs.len();
                        keys.insert(key.clone(), j);
                        key_list.push(key);
                        jobs.push(Job {
                            exp: exps.len(),
                            method: mi,
                            runs: e.runs,
                        });
                        j
                    }
                };
                per_method.push(j);
            }
            per_base.push(per_method);
            exps.push(exp);
        }
        cell_job.push(per_base);
    }
    // Every (job, run) pair, flattened in job order.
    let units: Vec<(usize, usize)> = jobs
        .iter()
        .enumerate()
        .flat_map(|(j, job)| (0..job.runs).map(move |r| (j, r)))
        .collect();
    let total = units.len();
    let done = AtomicUsize::new(0);
    let t0 = Instant::now();
    let last_print = std::sync::Mutex::new(Instant::now());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .context("building the thread pool")?;
    // Continue from the progress file when it belongs to these very jobs.
    let jobs_hash = format!(
        "{:016x}",
        crate::seed::fnv1a(&format!(
            "{:?}",
            (&key_list, jobs.iter().map(|j| j.runs).collect::<Vec<_>>())
        ))
    );
    let mut values: Vec<f64> = Vec::with_capacity(total);
    if let Some(p) = &opts.progress_file {
        if let Some(partial) = store::load::<Partial>(p)? {
            if partial.jobs_hash == jobs_hash && partial.values.len() <= total {
                values = partial.values;
                done.store(values.len(), Ordering::Relaxed);
                if opts.progress {
                    eprintln!(
                        "sweep: continuing after {} of {total} runs ({})",
                        values.len(),
                        p.display()
                    );
                }
            }
        }
    }
    let resumed = values.len();
    let chunk_len = if opts.chunk == 0 { CHUNK } else { opts.chunk };
    let mut chunks = 0;
    while values.len() < total {
        let hook = opts.max_chunks.is_some_and(|m| chunks >= m);
        chunks += 1;
        if crate::experiment::stop_requested() || hook {
            if let Some(p) = &opts.progress_file {
                store::save(
                    p,
                    &Partial {
                        jobs_hash: jobs_hash.clone(),
                        values,
                    },
                )?;
                anyhow::bail!(
                    "interrupted: {} of {total} runs are saved in {}; run the same command again to continue",
                    done.load(Ordering::Relaxed),
                    p.display()
                );
            }
            anyhow::bail!("interrupted");
        }
        let from = values.len();
        let to = (from + chunk_len).min(total);
        let chunk: Vec<f64> = pool.install(|| {
            units[from..to]
                .par_iter()
                .map(|&(j, run)| {
                    let job = &jobs[j];
                    let v = run_one(&exps[job.exp], job.method, run);
                    let k = done.fetch_add(1, Ordering::Relaxed) + 1;
                    if opts.progress {
                        let mut last = last_print.lock().expect("progress lock");
                        if last.elapsed().as_secs_f64() >= 2.0 || k == total {
                            *last = Instant::now();
                            let s = t0.elapsed().as_secs_f64();
                            let new = k.saturating_sub(resumed).max(1);
                            let left = s / new as f64 * (total - k) as f64;
                            eprintln!(
                                "sweep: {k}/{total} runs ({:.1} %), {s:.0} s, about {left:.0} s left",
                                100.0 * k as f64 / total as f64
                            );
                        }
                    }
                    v
                })
                .collect()
        });
        values.extend(chunk);
        if let (Some(p), true) = (&opts.progress_file, values.len() < total) {
            store::save(
                p,
                &Partial {
                    jobs_hash: jobs_hash.clone(),
                    values: values.clone(),
                },
            )?;
        }
    }
    if let Some(p) = &opts.progress_file {
        match std::fs::remove_file(p) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e).with_context(|| format!("removing {}", p.display())),
        }
    }
    let seconds = t0.elapsed().as_secs_f64();
    // Back from the flat list to each job's runs.
    let mut per_job: Vec<Arc<Vec<f64>>> = Vec::with_capacity(jobs.len());
    let mut at = 0;
    for job in &jobs {
        per_job.push(Arc::new(values[at..at + job.runs].to_vec()));
        at += job.runs;
    }
    let finals = cell_job
        .iter()
        .map(|pb| {
            pb.iter()
                .map(|pm| pm.iter().map(|&j| per_job[j].clone()).collect())
                .collect()
        })
        .collect();
    Ok(SweepResults {
        readings,
        bases,
        finals,
        distinct_jobs: jobs.len(),
        runs_executed: total,
        seconds,
    })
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
