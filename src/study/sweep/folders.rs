//! Running every reading of a sweep as a scenario folder of its own, for
//! problems whose runs take minutes (the biped's Table 10 search).
//!
//! [`run_sweep`](super::run_sweep) keeps only the final values in memory
//! and saves progress in chunks of thousands of runs: right for the test
//! functions, where a run takes a millisecond, useless when a run takes a
//! minute. Here each reading is what `nepso run` of the scenario it
//! describes would write (`OUT/readings/<name>/`: checkpoints after every
//! generation, run records, and once complete `curves.csv`, `summary.csv`,
//! `best-params.csv`, the best gaits), so a kill loses at most one
//! generation per job and every number can be rechecked from its folder.
//!
//! Work is handed out in *rounds*: run 0 of every reading, then run 1, ...,
//! so a screen stopped half-way has the same seeds for every reading.
//! Worker threads take the next (round, reading) slice in that order.
//! Slices of one reading never run at once (they write the same folder).
//! So when fewer readings are pending than there are threads, each slice
//! gets the spare threads for its (method, run) jobs and evaluations (the
//! CSVs do not depend on the thread count): a one-reading sweep is not
//! left on one core.

use super::expand::{ReadingSpec, Sweep};
use crate::experiment::runner::{self, stop_requested, RunOptions, RunOutcome};
use crate::experiment::scenario::ScenarioError;
use crate::experiment::setup::Experiment;
use crate::experiment::store::{self, OutDir, RunRecord};
use crate::experiment::LoadedScenario;
use crate::experiment::Selection;
use anyhow::{Context, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// How to run a folder sweep.
#[derive(Debug, Clone, Default)]
pub struct FolderOptions {
    /// Slices run at once (`None`: all cores). Each slice runs on one thread.
    pub threads: Option<usize>,
    /// Print a line per finished slice, with the time left.
    pub progress: bool,
    /// Run only these readings (by name), in the sweep's order.
    pub only: Option<Vec<String>>,
}

/// One reading of a folder sweep.
pub struct FolderReading {
    /// The reading.
    pub spec: ReadingSpec,
    /// Its folder.
    pub dir: PathBuf,
    /// Its scenario, ready to run: every method of the base, less those
    /// whose jobs an earlier reading runs (`share_jobs`).
    pub exp: Experiment,
    /// Every method of the reading, in the base's order, and where its runs
    /// are (this folder, or the folder of the reading that shares the job).
    pub methods: Vec<MethodRuns>,
    /// The paper's value per method label, where the base gives one.
    pub paper: BTreeMap<String, f64>,
}

/// Where the runs of one method of a reading are.
#[derive(Debug, Clone)]
pub struct MethodRuns {
    /// The method.
    pub config: crate::optim::MethodConfig,
    /// The reading that runs it: this one, or (`share_jobs`) the first
    /// reading of the sweep with the same job.
    pub owner: String,
    /// That reading's folder.
    pub dir: PathBuf,
    /// That folder's scenario hash.
    pub hash: String,
    /// The method's index in that folder's scenario.
    pub index: usize,
}

impl MethodRuns {
    /// The finished run records of this method, in run order.
    pub fn records(&self, runs: usize) -> Result<Vec<RunRecord>> {
        let out = OutDir::new(&self.dir);
        let mut v = Vec::new();
        for run in 0..runs {
            let job = crate::experiment::Job {
                method: self.index,
                run,
            };
            if let Some(rec) = store::load::<RunRecord>(&out.record_path(job))? {
                if rec.scenario_hash == self.hash {
                    v.push(rec);
                }
            }
        }
        Ok(v)
    }
}

/// The folder of reading `name` under `out`: `/` in a value becomes `_`.
pub fn reading_dir(out: &Path, name: &str) -> PathBuf {
    out.join("readings").join(name.replace(['/', '\\'], "_"))
}

/// The readings of a one-base `sweep` (all, or those named in `only`),
/// each with its folder under `out`.
pub fn folder_readings(
    sweep: &Sweep,
    out: &Path,
    only: Option<&[String]>,
) -> Result<Vec<FolderReading>> {
    if sweep.bases.len() != 1 {
        return Err(ScenarioError {
            file: sweep.path.clone(),
            field: "sweep.bases".into(),
            line: None,
            message: format!(
                "a sweep with `folders = true` runs one base scenario; this one has {}",
                sweep.bases.len()
            ),
        }
        .into());
    }
    let all = sweep.readings()?;
    if let Some(only) = only {
        sweep.check_names(only)?;
    }
    // The job of every (reading, method), and which reading runs it first:
    // over every reading of the sweep, so that `only` does not change who
    // owns a shared job.
    let mut owners = BTreeMap::new();
    let mut planned = Vec::with_capacity(all.len());
    for spec in all {
        planned.push(plan_reading(sweep, spec, out, &mut owners)?);
    }
    // Each reading's own experiment, then where each method's runs are.
    let mut built: Vec<(Planned, Experiment)> = Vec::with_capacity(planned.len());
    for mut p in planned {
        let loaded = p.loaded.take().expect("planned with its scenario");
        let exp = Experiment::build(loaded)?;
        built.push((p, exp));
    }
    let located: Vec<Vec<MethodRuns>> = built
        .iter()
        .map(|(p, _)| {
            p.methods
                .iter()
                .map(|(m, owner)| {
                    locate(&built, owner, &m.name).expect("every owner is a reading of the sweep")
                })
                .collect()
        })
        .collect();
    let mut readings_out = Vec::new();
    for ((p, exp), methods) in built.into_iter().zip(located) {
        if only.is_some_and(|o| !o.contains(&p.spec.name)) {
            continue;
        }
        adopt_other_run_count(&p.dir, &exp)?;
        readings_out.push(FolderReading {
            spec: p.spec,
            dir: p.dir,
            exp,
            methods,
            paper: p.paper,
        });
    }
    Ok(readings_out)
}

/// A reading before its experiment is built: its scenario (less the
/// methods whose jobs an earlier reading owns), and each method's owner.
struct Planned {
    spec: ReadingSpec,
    dir: PathBuf,
    loaded: Option<LoadedScenario>,
    methods: Vec<(crate::optim::MethodConfig, String)>,
    paper: BTreeMap<String, f64>,
}

/// Plan reading `spec`: key its jobs, take the ones `owners` (job key ->
/// reading) does not have yet (all of them without `share_jobs`).
fn plan_reading(
    sweep: &Sweep,
    spec: ReadingSpec,
    out: &Path,
    owners: &mut BTreeMap<String, String>,
) -> Result<Planned> {
    let dir = reading_dir(out, &spec.name);
    let mut loaded = sweep.instantiate(&spec, 0)?;
    if let Some(more) = stored_larger_run_count(&dir, &loaded)? {
        loaded = with_runs(&loaded, more)?;
    }
    let mut own = Vec::new();
    let mut methods = Vec::new();
    for (mi, m) in loaded.scenario.methods.iter().enumerate() {
        let key = crate::experiment::seeding::job_key(&loaded.scenario, mi)
            .context("keying a sweep job")?;
        let owner = match owners.get(&key) {
            Some(o) if sweep.spec.share_jobs => o.clone(),
            _ => {
                owners.entry(key).or_insert_with(|| spec.name.clone());
                own.push(m.name.clone());
                spec.name.clone()
            }
        };
        methods.push((m.clone(), owner));
    }
    if own.is_empty() {
        return Err(ScenarioError {
            file: sweep.path.clone(),
            field: "sweep".into(),
            line: None,
            message: format!(
                "reading `{}` runs exactly the jobs of earlier readings (every method's \
                 job is shared); list each reading once",
                spec.name
            ),
        }
        .into());
    }
    let paper = loaded
        .scenario
        .paper
        .iter()
        .flat_map(|p| p.values.iter())
        .filter_map(|(k, v)| v.value.map(|x| (k.clone(), x)))
        .collect();
    if own.len() < methods.len() {
        loaded = keep_methods(&loaded, &own)?;
    }
    Ok(Planned {
        spec,
        dir,
        loaded: Some(loaded),
        methods,
        paper,
    })
}

/// Where the runs of method `name` of reading `owner` are.
fn locate(built: &[(Planned, Experiment)], owner: &str, name: &str) -> Option<MethodRuns> {
    let (p, exp) = built.iter().find(|(p, _)| p.spec.name == owner)?;
    let index = exp.scenario().methods.iter().position(|m| m.name == name)?;
    Some(MethodRuns {
        config: exp.scenario().methods[index].clone(),
        owner: owner.to_string(),
        dir: p.dir.clone(),
        hash: exp.hash.clone(),
        index,
    })
}

/// `loaded` with only the methods named in `keep` (and their paper values).
fn keep_methods(loaded: &LoadedScenario, keep: &[String]) -> Result<LoadedScenario> {
    let mut t: toml::Table = toml::from_str(&loaded.text)?;
    if let Some(toml::Value::Array(ms)) = t.get_mut("methods") {
        ms.retain(|m| {
            m.get("name")
                .and_then(|n| n.as_str())
                .is_some_and(|n| keep.iter().any(|k| k == n))
        });
    }
    if let Some(vals) = t
        .get_mut("paper")
        .and_then(|p| p.get_mut("values"))
        .and_then(|v| v.as_table_mut())
    {
        vals.retain(|k, _| keep.iter().any(|n| n == k));
    }
    Ok(LoadedScenario::from_text(
        &loaded.path,
        toml::to_string(&t)?,
    )?)
}

/// The run count of a reading's folder when it holds this scenario with
/// *more* runs than asked for (a leader given more seeds with `--runs`):
/// a folder never shrinks, so the seeds already paid for stay, whatever
/// later command loads the sweep (`--score-only`, the next stage). Delete
/// the folder to run fewer.
fn stored_larger_run_count(dir: &Path, loaded: &LoadedScenario) -> Result<Option<usize>> {
    let out = OutDir::new(dir);
    if out.stored_hash()?.is_none() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(out.scenario_path())
        .with_context(|| format!("reading {}", out.scenario_path().display()))?;
    let old = LoadedScenario::from_text(&out.scenario_path(), text)?;
    let (asked, stored) = (
        loaded.scenario.experiment.runs,
        old.scenario.experiment.runs,
    );
    let mut same = old.scenario;
    same.experiment.runs = asked;
    Ok((stored > asked && same == loaded.scenario).then_some(stored))
}

/// `loaded` with `experiment.runs` replaced (text and parse, so the content
/// hash is the one a file with that count has).
fn with_runs(loaded: &LoadedScenario, runs: usize) -> Result<LoadedScenario> {
    let mut t: toml::Table = toml::from_str(&loaded.text)?;
    let exp = t
        .entry("experiment")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let toml::Value::Table(e) = exp {
        e.insert("runs".into(), toml::Value::Integer(runs as i64));
    }
    Ok(LoadedScenario::from_text(
        &loaded.path,
        toml::to_string(&t)?,
    )?)
}

/// A reading's folder that holds the same scenario with another number of
/// runs (`--runs` gives a leader more seeds of the same block): run r
/// depends only on the seed, the method and r (`seeding::start_job`), so
/// the records and checkpoints of the runs that are still wanted are
/// re-stamped with this scenario's hash, the others removed, and the
/// outputs of the old run count deleted (they are rewritten when the new
/// count is complete). Any other difference is left for
/// [`OutDir::prepare`] to refuse.
fn adopt_other_run_count(dir: &Path, exp: &Experiment) -> Result<()> {
    let out = OutDir::new(dir);
    let Some(stored) = out.stored_hash()? else {
        return Ok(());
    };
    if stored == exp.hash {
        return Ok(());
    }
    let text = std::fs::read_to_string(out.scenario_path())
        .with_context(|| format!("reading {}", out.scenario_path().display()))?;
    let old = crate::experiment::LoadedScenario::from_text(&out.scenario_path(), text)?;
    let mut same = old.scenario.clone();
    let runs = exp.scenario().experiment.runs;
    same.experiment.runs = runs;
    if same != *exp.scenario() || old.content_hash() != stored {
        return Ok(());
    }
    // It rewrites the folder: one writer per folder.
    let _lock = crate::experiment::lock::FolderLock::acquire(dir)?;
    for job in old_jobs(&old.scenario) {
        let (rec, ck) = (out.record_path(job), out.checkpoint_path(job));
        if job.run >= runs {
            for p in [rec, ck] {
                if p.exists() {
                    std::fs::remove_file(&p)
                        .with_context(|| format!("removing {}", p.display()))?;
                }
            }
            continue;
        }
        if let Some(mut r) = store::load::<RunRecord>(&rec)? {
            r.scenario_hash = exp.hash.clone();
            store::save(&rec, &r)?;
        }
        if let Some(mut c) = store::load::<store::Checkpoint>(&ck)? {
            c.scenario_hash = exp.hash.clone();
            store::save(&ck, &c)?;
        }
    }
    for f in [
        "curves.csv",
        "summary.csv",
        "best-params.csv",
        "convergence.svg",
        "convergence.png",
    ] {
        let p = dir.join(f);
        if p.exists() {
            std::fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
        }
    }
    let gaits = dir.join("gaits");
    if gaits.exists() {
        std::fs::remove_dir_all(&gaits).with_context(|| format!("removing {}", gaits.display()))?;
    }
    // Text first, hash last, as `OutDir::prepare` writes them.
    store::write_atomic(&out.scenario_path(), exp.loaded.text.as_bytes())?;
    store::write_atomic(&out.hash_path(), format!("{}\n", exp.hash).as_bytes())
}

/// Every (method, run) job of a scenario.
fn old_jobs(s: &crate::experiment::Scenario) -> Vec<crate::experiment::Job> {
    (0..s.methods.len())
        .flat_map(|m| {
            (0..s.experiment.runs).map(move |r| crate::experiment::Job { method: m, run: r })
        })
        .collect()
}

/// What a folder sweep ended with.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FolderOutcome {
    /// (round, reading) slices finished, this call and before.
    pub finished: usize,
    /// Slices in all.
    pub total: usize,
    /// Whether a stop (Ctrl-C) ended it early.
    pub interrupted: bool,
}

/// The finished run records of a reading's folder, in job order (method,
/// then run); jobs without a record are left out.
pub fn finished_records(r: &FolderReading) -> Result<Vec<RunRecord>> {
    let out = OutDir::new(&r.dir);
    let mut v = Vec::new();
    for job in r.exp.all_jobs() {
        if let Some(rec) = store::load::<RunRecord>(&out.record_path(job))? {
            if rec.scenario_hash == r.exp.hash {
                v.push(rec);
            }
        }
    }
    Ok(v)
}

/// Whether run `run` of every method of `r` has a record.
fn slice_done(r: &FolderReading, run: usize) -> bool {
    let out = OutDir::new(&r.dir);
    (0..r.exp.scenario().methods.len()).all(|m| {
        out.record_path(crate::experiment::Job { method: m, run })
            .exists()
    })
}

/// Every (round, reading) slice, round by round: (run, reading index).
fn all_slices(readings: &[FolderReading]) -> Vec<(usize, usize)> {
    let rounds = readings
        .iter()
        .map(|r| r.exp.scenario().experiment.runs)
        .max()
        .unwrap_or(0);
    (0..rounds)
        .flat_map(|run| {
            readings
                .iter()
                .enumerate()
                .filter(move |(_, r)| run < r.exp.scenario().experiment.runs)
                .map(move |(i, _)| (run, i))
        })
        .collect()
}

/// What is left of a folder sweep, and how long it should take.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Slices in all.
    pub total: usize,
    /// Slices finished.
    pub finished: usize,
    /// The mean search time of a finished slice (s, all its methods, from
    /// the run records' `elapsed_us`); `None` before the first one.
    pub mean_slice_s: Option<f64>,
    /// The time the pending slices should take on one thread (s): each at
    /// its own reading's mean where the reading has finished slices, else
    /// at the mean of all finished slices.
    pub pending_s: Option<f64>,
}

/// Estimate the remaining work of `readings` from the times of the slices
/// already finished (the first slices of a screen make the estimate).
pub fn estimate(readings: &[FolderReading]) -> Result<Estimate> {
    let slices = all_slices(readings);
    let mut per_reading: Vec<Vec<f64>> = vec![Vec::new(); readings.len()];
    for (i, r) in readings.iter().enumerate() {
        let recs = finished_records(r)?;
        for run in 0..r.exp.scenario().experiment.runs {
            if slice_done(r, run) {
                let us: u64 = recs
                    .iter()
                    .filter(|x| x.run == run)
                    .map(|x| x.elapsed_us)
                    .sum();
                per_reading[i].push(us as f64 * 1e-6);
            }
        }
    }
    let all: Vec<f64> = per_reading.iter().flatten().copied().collect();
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let mean_slice_s = mean(&all);
    // A reading with no finished slice is estimated from the readings it is
    // made of (`A@paper-fit` from A, `A+B` from A and B), else the overall
    // mean: the stage-2 readings of the screen cost what their parts cost.
    let by_name = |name: &str| {
        readings
            .iter()
            .position(|r| r.spec.name == name)
            .and_then(|j| mean(&per_reading[j]))
    };
    let guess = |i: usize, m: f64| {
        mean(&per_reading[i]).unwrap_or_else(|| {
            let stem = readings[i].spec.name.split('@').next().unwrap_or_default();
            let parts: Vec<f64> = stem.split('+').filter_map(by_name).collect();
            mean(&parts).unwrap_or(m)
        })
    };
    let pending_s = mean_slice_s.map(|m| {
        slices
            .iter()
            .filter(|&&(run, i)| !slice_done(&readings[i], run))
            .map(|&(_, i)| guess(i, m))
            // An empty float sum is -0.0; start at +0.0 so "0.0 h" prints.
            .fold(0.0, |a, b| a + b)
    });
    Ok(Estimate {
        total: slices.len(),
        finished: all.len(),
        mean_slice_s,
        pending_s,
    })
}

impl std::fmt::Display for Estimate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} of {} slices finished", self.finished, self.total)?;
        match (self.mean_slice_s, self.pending_s) {
            (Some(m), Some(p)) => write!(
                f,
                "; a slice took {m:.0} s of search time on average; the {} left need about \
                 {:.1} h on one thread ({:.1} h on two)",
                self.total - self.finished,
                p / 3600.0,
                p / 7200.0
            ),
            _ => write!(f, "; no estimate before the first slice has finished"),
        }
    }
}

/// Run slice `run` of reading `r` (its folder, resumed where it stopped,
/// checkpointed after every generation) on `threads` threads.
fn run_slice(r: &FolderReading, run: usize, threads: usize) -> Result<RunOutcome> {
    let opts = RunOptions {
        out: r.dir.clone(),
        threads: Some(threads),
        resume: true,
        force: false,
        selection: Selection::Runs {
            start: run,
            end: run + 1,
        },
        quiet: true,
        timing: true,
        checkpoint_interval: Duration::ZERO,
        #[cfg(feature = "test-hooks")]
        generation_delay: None,
        trace: false,
    };
    runner::run(&r.exp, &opts)
        .map_err(|e| {
            crate::experiment::write::advise(
                e,
                "run the same command again: every reading goes on from its last checkpoints",
            )
        })
        .with_context(|| format!("reading `{}`, run {run}", r.spec.name))
}

/// Run every (round, reading) slice not yet finished, round by round.
pub fn run_folders(readings: &[FolderReading], opts: &FolderOptions) -> Result<FolderOutcome> {
    let slices = all_slices(readings);
    let total = slices.len();
    let pending: Vec<(usize, usize)> = slices
        .iter()
        .copied()
        .filter(|&(run, i)| !slice_done(&readings[i], run))
        .collect();
    let already = total - pending.len();
    let threads = opts
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, pending.len().max(1));
    let pending_readings = {
        let mut r: Vec<usize> = pending.iter().map(|&(_, i)| i).collect();
        r.sort_unstable();
        r.dedup();
        r.len()
    };
    let slice_threads = (threads / pending_readings.max(1)).max(1);
    if opts.progress {
        eprintln!(
            "sweep: {} readings, {total} (round, reading) slices, {already} already finished, \
             {} to run on {threads} thread(s), {slice_threads} per slice",
            readings.len(),
            pending.len()
        );
        eprintln!("sweep: estimate: {}", estimate(readings)?);
    }
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(already);
    let busy: Vec<Mutex<()>> = readings.iter().map(|_| Mutex::new(())).collect();
    let t0 = Instant::now();
    let spent = Mutex::new(Duration::ZERO);
    let errors: Mutex<Vec<anyhow::Error>> = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                if stop_requested() || !errors.lock().expect("errors lock").is_empty() {
                    return;
                }
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(&(run, i)) = pending.get(k) else {
                    return;
                };
                let r = &readings[i];
                let _guard = busy[i].lock().expect("reading lock");
                let t = Instant::now();
                match run_slice(r, run, slice_threads) {
                    Ok(RunOutcome::Interrupted { .. }) => return,
                    Ok(_) if stop_requested() => return,
                    Ok(_) => {}
                    Err(e) => {
                        errors.lock().expect("errors lock").push(e);
                        return;
                    }
                }
                let dt = t.elapsed();
                let done = finished.fetch_add(1, Ordering::SeqCst) + 1;
                let mut sp = spent.lock().expect("time lock");
                *sp += dt;
                if opts.progress {
                    let new = done - already;
                    let left = (total - done) as f64 * sp.as_secs_f64() / new as f64
                        / threads as f64;
                    eprintln!(
                        "sweep: [{done}/{total}] run {run} of `{}` in {:.0} s; {:.1} h elapsed, about {:.1} h left",
                        r.spec.name,
                        dt.as_secs_f64(),
                        t0.elapsed().as_secs_f64() / 3600.0,
                        left / 3600.0
                    );
                }
            });
        }
    });
    if let Some(e) = errors.into_inner().expect("errors lock").into_iter().next() {
        return Err(e);
    }
    let finished = finished.into_inner();
    Ok(FolderOutcome {
        finished,
        total,
        interrupted: finished < total,
    })
}
