//! Running the jobs of a scenario: in parallel, checkpointed after every
//! generation, resumable, interruptible.

use super::job::{Job, Selection};
use super::lock::FolderLock;
use super::outputs;
use super::progress::Progress;
use super::seeding::start_job;
use super::setup::Experiment;
use super::store::{self, Checkpoint, CurveRow, OutDir, RunRecord};
use super::summary::Summary;
use super::trace::Tracer;
use super::write;
use anyhow::{bail, Context, Result};
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

static STOP: AtomicBool = AtomicBool::new(false);
static HANDLER: OnceLock<()> = OnceLock::new();

/// Install the Ctrl-C handler (once per process): the first Ctrl-C asks every
/// job to stop after its current generation (its checkpoint is written); a
/// second one exits at once (the checkpoints on disk are still consistent).
pub fn install_interrupt_handler() {
    HANDLER.get_or_init(|| {
        let result = ctrlc::set_handler(|| {
            if STOP.swap(true, Ordering::SeqCst) {
                eprintln!("\nsecond interrupt: exiting now (checkpoints are consistent)");
                std::process::exit(130);
            }
            eprintln!("\ninterrupt: stopping after the current generation of every job ...");
        });
        if let Err(e) = result {
            eprintln!("warning: cannot install the Ctrl-C handler: {e}");
        }
    });
}

/// Whether a stop was requested.
pub fn stop_requested() -> bool {
    STOP.load(Ordering::SeqCst)
}

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The output folder.
    pub out: PathBuf,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Continue from checkpoints and records in `out`.
    pub resume: bool,
    /// Discard whatever `out` holds first.
    pub force: bool,
    /// Which jobs.
    pub selection: Selection,
    /// No progress display.
    pub quiet: bool,
    /// Report `mean_time_us` (false: leave it empty; see the scenario's
    /// `timing`, which must also be true).
    pub timing: bool,
    /// Minimum time between two checkpoints of a job (zero: after every
    /// generation). A resume from an older checkpoint recomputes the lost
    /// generations exactly, so this trades only redone work for less I/O.
    pub checkpoint_interval: Duration,
    /// Sleep this long after every generation (a test hook, feature
    /// `test-hooks`: makes a tiny search slow enough to be killed mid-way).
    #[cfg(feature = "test-hooks")]
    pub generation_delay: Option<Duration>,
    /// Trace the swarm's internals per generation into `trace.csv`
    /// ([`super::trace`]); changes no other output.
    pub trace: bool,
}

impl RunOptions {
    /// Every job into `out`, on all cores, from scratch (neither `resume`
    /// nor `force`), quiet, with timing, a checkpoint after every
    /// generation, no trace: the library's starting point, which callers
    /// change field by field (`RunOptions { threads: Some(1),
    /// ..RunOptions::new(out) }`); the CLI sets those its flags name.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        RunOptions {
            out: out.into(),
            threads: None,
            resume: false,
            force: false,
            selection: Selection::All,
            quiet: true,
            timing: true,
            checkpoint_interval: Duration::ZERO,
            #[cfg(feature = "test-hooks")]
            generation_delay: None,
            trace: false,
        }
    }
}

/// What a run ended with.
#[derive(Debug)]
pub enum RunOutcome {
    /// Every job of the scenario is finished and the outputs are written.
    Complete(Summary),
    /// The selected slice is finished; other jobs are missing from `out`.
    SliceDone {
        /// Jobs with records in `out`.
        finished: usize,
        /// Jobs of the scenario.
        total: usize,
    },
    /// Stopped by Ctrl-C; resume with `--resume`.
    Interrupted {
        /// Jobs with records in `out`.
        finished: usize,
        /// Jobs of the scenario.
        total: usize,
    },
}

/// Run the selected jobs of `exp` into `opts.out`, then write the outputs if
/// every job of the scenario is finished. The folder is locked for the call
/// ([`super::lock`]): a second writer is refused at once. A write that fails
/// (no space) stops the run with an error that names the file and says to
/// free space and resume ([`super::WriteError`]).
pub fn run(exp: &Experiment, opts: &RunOptions) -> Result<RunOutcome> {
    let _lock = FolderLock::acquire(&opts.out)?;
    run_locked(exp, opts).map_err(|e| {
        write::advise(
            e,
            "run the same command with --resume: every job goes on from its last \
             checkpoint, to the same results",
        )
    })
}

fn run_locked(exp: &Experiment, opts: &RunOptions) -> Result<RunOutcome> {
    let out = OutDir::new(&opts.out);
    if opts.force {
        out.wipe()?;
    }
    out.prepare(&exp.loaded.text, &exp.hash)?;
    out.set_timed(opts.timing)?;
    let jobs = opts.selection.apply(&exp.all_jobs());
    if !opts.resume {
        if let Some(j) = jobs
            .iter()
            .find(|j| out.record_path(**j).exists() || out.checkpoint_path(**j).exists())
        {
            bail!(
                "{} already holds results of this scenario (e.g. {}); pass --resume to continue, \
                 or --force to start over",
                out.root.display(),
                j.stem()
            );
        }
    }
    let pending: Vec<Job> = jobs
        .iter()
        .copied()
        .filter(|j| !out.record_path(*j).exists())
        .collect();
    // A record finished but its checkpoint left behind (killed in between).
    for j in &jobs {
        if out.record_path(*j).exists() && out.checkpoint_path(*j).exists() {
            let _ = std::fs::remove_file(out.checkpoint_path(*j));
        }
    }

    let methods = &exp.scenario().methods;
    let asks = |j: &Job| {
        exp.scenario()
            .interpretation
            .total_asks(methods[j.method].generations)
    };
    let total: u64 = pending.iter().map(|j| asks(j) as u64).sum();
    let mut done = 0u64;
    for j in &pending {
        if let Some(c) = store::load::<Checkpoint>(&out.checkpoint_path(*j))? {
            done += c.curve.len() as u64;
        }
    }
    let progress = Progress::new(total, done, !opts.quiet);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .context("building the thread pool")?;
    let failed = AtomicBool::new(false);
    let results: Vec<Result<()>> = pool.install(|| {
        pending
            .par_iter()
            .map(|j| {
                let r = run_job(exp, &out, *j, opts, &progress, &failed);
                if r.is_err() {
                    // Stop the other jobs at their next generation: the
                    // error is reported now, not after hours.
                    failed.store(true, Ordering::SeqCst);
                }
                r
            })
            .collect()
    });
    progress.finish();
    for r in results {
        r?;
    }

    let all = exp.all_jobs();
    let finished = all.iter().filter(|j| out.record_path(**j).exists()).count();
    if stop_requested() && finished < all.len() {
        return Ok(RunOutcome::Interrupted {
            finished,
            total: all.len(),
        });
    }
    if finished < all.len() {
        return Ok(RunOutcome::SliceDone {
            finished,
            total: all.len(),
        });
    }
    let records = outputs::load_records(exp, &out)?;
    let timing = opts.timing && exp.scenario().experiment.timing;
    let summary = outputs::write_all(exp, &records, &out.root, timing)?;
    if records.iter().any(|r| !r.trace.is_empty()) {
        super::trace::write(&records, &out.root)?;
    }
    Ok(RunOutcome::Complete(summary))
}

/// Run (or continue) one job to its end, or to a requested stop.
fn run_job(
    exp: &Experiment,
    out: &OutDir,
    job: Job,
    opts: &RunOptions,
    progress: &Progress,
    failed: &AtomicBool,
) -> Result<()> {
    let stop = || stop_requested() || failed.load(Ordering::SeqCst);
    if stop() {
        return Ok(());
    }
    let method = &exp.scenario().methods[job.method];
    let solver = exp.solvers[job.method].as_ref();
    let problem = exp.problem.as_problem();
    let ckpt_path = out.checkpoint_path(job);
    let mut ck = resume_or_start(exp, job, &ckpt_path)?;
    let worst = problem.direction().worst();
    let mut last_save = Instant::now();
    // Reused by every ask and tell of the job.
    let (mut xs, mut evals) = (Vec::new(), Vec::new());
    while !solver.is_done(&ck.state) {
        if stop() {
            return Ok(());
        }
        let before = ck.state.progress.evaluations;
        run_generation(exp, job, &mut ck, opts.trace, (&mut xs, &mut evals));
        let p = &ck.state.progress;
        let best = p.best.as_ref().map_or(worst, |b| b.evaluation.value);
        progress.generation(
            &method.name,
            job.run,
            p.generation,
            exp.scenario().interpretation.total_asks(method.generations),
            p.evaluations - before,
            best,
        );
        if solver.is_done(&ck.state) {
            break;
        }
        if last_save.elapsed() >= opts.checkpoint_interval {
            store::save(&ckpt_path, &ck)?;
            last_save = Instant::now();
        }
        generation_delay(opts);
    }
    finish_job(out, job, ck, &ckpt_path)?;
    generation_delay(opts);
    Ok(())
}

/// The test hook's sleep after a generation (nothing without it).
fn generation_delay(_opts: &RunOptions) {
    #[cfg(feature = "test-hooks")]
    if let Some(d) = _opts.generation_delay {
        std::thread::sleep(d);
    }
}

/// A job's checkpoint, checked to be this job's, or its fresh start.
fn resume_or_start(exp: &Experiment, job: Job, ckpt_path: &std::path::Path) -> Result<Checkpoint> {
    let method = &exp.scenario().methods[job.method];
    if let Some(c) = store::load::<Checkpoint>(ckpt_path)? {
        if let Some(why) = c.foreign(&exp.hash, job, &method.name) {
            let way_out = store::FileKind::Checkpoint.way_out(ckpt_path);
            bail!("{}: {why}; {way_out}", ckpt_path.display());
        }
        return Ok(c);
    }
    let t0 = Instant::now();
    let e = &exp.scenario().experiment;
    let solver = exp.solvers[job.method].as_ref();
    let problem = exp.problem.as_problem();
    let (state, rng) = start_job(solver, problem, method, e.seeding, e.seed, job.run);
    Ok(Checkpoint {
        scenario_hash: exp.hash.clone(),
        method: method.name.clone(),
        method_index: job.method,
        run: job.run,
        state,
        rng,
        curve: Vec::new(),
        elapsed_us: t0.elapsed().as_micros() as u64,
        trace: Vec::new(),
    })
}

/// One generation of `ck`'s job: one ask/tell (synchronous), or one per
/// particle (`update = "asynchronous"`, whose asks return one position
/// each); then its curve row (and trace row). `bufs` are the reused rows
/// and evaluations.
fn run_generation(
    exp: &Experiment,
    job: Job,
    ck: &mut Checkpoint,
    trace: bool,
    bufs: (&mut Vec<f64>, &mut Vec<crate::optim::Evaluation>),
) {
    let (xs, evals) = bufs;
    let solver = exp.solvers[job.method].as_ref();
    let problem = exp.problem.as_problem();
    let t0 = Instant::now();
    let generation = ck.state.progress.generation;
    let mut tracer = trace.then(Tracer::new);
    while ck.state.progress.generation == generation {
        solver.ask_into(&mut ck.state, &mut ck.rng, xs);
        match tracer.as_mut() {
            Some(t) => t.evaluate(&exp.problem, &ck.state, xs, evals),
            None => problem.evaluate_rows(xs, evals),
        }
        solver.tell(&mut ck.state, evals, &mut ck.rng);
    }
    ck.elapsed_us += t0.elapsed().as_micros() as u64;
    if let Some(t) = tracer {
        // After the clock: e_best's evaluation is not the search's time.
        ck.trace.push(t.finish(&exp.problem, &ck.state));
    }
    let p = &ck.state.progress;
    let (best, branch) = match &p.best {
        Some(b) => (b.evaluation.value, b.evaluation.tag.clone()),
        None => (problem.direction().worst(), None),
    };
    ck.curve.push(CurveRow {
        generation: p.generation,
        evaluations: p.evaluations,
        best_fitness: best,
        branch,
    });
}

/// The finished job's record, saved durably, then its checkpoint removed.
fn finish_job(out: &OutDir, job: Job, ck: Checkpoint, ckpt_path: &std::path::Path) -> Result<()> {
    let record = RunRecord {
        scenario_hash: ck.scenario_hash,
        method: ck.method,
        method_index: job.method,
        run: job.run,
        evaluations: ck.state.progress.evaluations,
        best: ck.state.progress.best,
        curve: ck.curve,
        elapsed_us: ck.elapsed_us,
        trace: ck.trace,
    };
    store::save(&out.record_path(job), &record)?;
    // The record is durable; the checkpoint is now stale.
    match std::fs::remove_file(ckpt_path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e).with_context(|| format!("removing {}", ckpt_path.display())),
    }
}
