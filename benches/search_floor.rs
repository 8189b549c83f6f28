//! The search against ODE's own step (docs/performance.md): a Table 10 search of the
//! CPG biped (`scenarios/fig17-cpg-search.toml`, or `--paper-fit` for
//! `scenarios/paper-fit/fig17-cpg-search.toml`; the five methods with
//! Table 10's swarms, reduced to `--generations` generations and `--runs`
//! runs) on one thread, against the floor: the same count of `dWorldStep`
//! calls on the same scenes from C.
//!
//! * **The search** is the runner's loop (`run_job` of
//!   `experiment/runner.rs`: ask, `evaluate_rows`, tell, a checkpoint
//!   after every generation, the record at the end) with every phase on
//!   this thread's CPU clock and the wall clock. Its run records are checked
//!   equal to those of `experiment::run` on the same scenario, so it is that
//!   search. Its CPU time is this thread's plus that of its sandbox
//!   workers (reaped, and so counted, when its problem is dropped).
//! * **The scenes**: every candidate it evaluates is run again outside the
//!   clocks to log its torques (`run_episode_logged`). The log, replayed
//!   through ODE's C API (`csrc/biped_floor.c`: the robot of the parity
//!   test's `csrc/biped_ref.c`), is the same episode step for step: its
//!   contact counts are checked equal to the Rust replay's.
//! * **The floor** is the C replay's `dWorldStep` time. The C replay runs
//!   once untimed (thread CPU time) and once with the clock read between
//!   its calls; the timed run's shares (less the clock's own cost) split
//!   the untimed time into build, torques, collision, step,
//!   `dJointGroupEmpty` and teardown.
//!
//! A repetition runs the isolated search and the same search in process
//! (`isolate = false`, same records) in lockstep, one generation of each
//! in turn, and after every generation that generation's scenes through
//! each replay below, so that a change in the machine's load falls on all
//! of them alike. The rest of the search, as shares of the floor:
//!
//! * contacts: collision (`dSpaceCollide`, the near callback, the contact
//!   joints) and `dJointGroupEmpty`, from C;
//! * world build and teardown, and the torques' application, from C;
//! * the Rust wrapper over C: the Rust replay of the same logs (the same
//!   ODE calls through `nepso::ode`, with its divergence check) less the
//!   C replay;
//! * the joint angles and rates that PD control reads (ODE's getters): the
//!   Rust replay that also reads them before every step, less the plain
//!   Rust replay;
//! * the CPG: the network of every scene run alone for its steps;
//! * PD, the fall check, the measurements and the fitness: the episodes
//!   (`outcome_in_process`) less the two above and the Rust replay;
//! * the sandbox round trip: the isolated search less the in-process one;
//! * the optimiser (init, ask, tell), the checkpoints and records (CBOR,
//!   write, fsync, rename; CPU, and wall apart), and the rest of the
//!   in-process search (its loop, curve rows, setup) less its episodes.
//!
//! Each line is the median over `--reps` repetitions of its ratio to that
//! repetition's floor. Target: search time / floor <= 1.10.
//!
//! `cargo bench --bench search_floor [-- --generations 3 --runs 1 --reps 5 --paper-fit]`
//! (or `--scenario <file>`, relative to the crate root);
//! `-- --episodes-only` runs the search once, then its episodes again in
//! this process and nothing else (for `perf record` or `valgrind
//! --tool=callgrind`).

#[path = "support/cpu.rs"]
mod cpu;

use nepso::biped::episode::{run_episode_logged, world_settings};
use nepso::biped::model::Robot;
use nepso::biped::{BipedConfig, BipedProblem, Stepper};
use nepso::cpg::{CpgNetwork, CpgParams};
use nepso::experiment::store::{self, Checkpoint, CurveRow, OutDir, RunRecord};
use nepso::experiment::{self, Experiment, Job, LoadedScenario, ProblemInstance, RunOptions};
use nepso::optim::start::start_job;
use nepso::optim::Evaluation;
use std::path::{Path, PathBuf};
use std::time::Instant;

use nepso_csrc::{nepso_floor_biped, nepso_floor_clock_ns};

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// CPU time (s) of this process and of its waited-for children so far.
fn cpu_with_children() -> f64 {
    let secs = |who| {
        // SAFETY: an all-zero rusage is a valid value for getrusage to fill.
        let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
        // SAFETY: `ru` is a valid rusage to write.
        unsafe { libc::getrusage(who, &mut ru) };
        let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
        t(ru.ru_utime) + t(ru.ru_stime)
    };
    secs(libc::RUSAGE_SELF) + secs(libc::RUSAGE_CHILDREN)
}

/// The scenario's text with every method's generations and the run count
/// replaced.
fn reduced(text: &str, generations: usize, runs: usize) -> String {
    text.lines()
        .map(|l| {
            let t = l.trim_start();
            if t.starts_with("generations =") {
                format!("generations = {generations}")
            } else if t.starts_with("runs =") {
                format!("runs = {runs}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn experiment(text: &str, isolate: bool) -> Experiment {
    let loaded = LoadedScenario::from_text(Path::new("search_floor.toml"), text.to_string())
        .expect("the scenario loads");
    let mut exp = Experiment::build(loaded).expect("the scenario builds");
    let mut cfg = exp
        .problem
        .biped()
        .expect("a biped scenario")
        .config()
        .clone();
    if cfg.isolate != isolate {
        cfg.isolate = isolate;
        exp.problem = ProblemInstance::Biped(Box::new(BipedProblem::new(cfg).expect("builds")));
    }
    exp
}

/// One search's clocks (s): this thread's CPU time and the wall time of
/// each phase of the loop.
#[derive(Default, Clone, Copy)]
struct Phases {
    optimiser: f64,
    evaluate: f64,
    checkpoint: f64,
    checkpoint_wall: f64,
    other: f64,
    wall: f64,
}

impl Phases {
    fn cpu(&self) -> f64 {
        self.optimiser + self.evaluate + self.checkpoint + self.other
    }
}

/// Time `f` on both clocks: adds its thread CPU time to `cpu` and its wall
/// time to `wall`.
fn clocked<T>(cpu: &mut f64, wall: &mut f64, f: impl FnOnce() -> T) -> T {
    let (t, w) = (cpu::thread_cpu_seconds(), Instant::now());
    let r = f();
    *cpu += cpu::thread_cpu_seconds() - t;
    *wall += w.elapsed().as_secs_f64();
    r
}

/// The runner's loop (`run_job`, job after job), one generation per call.
struct Search {
    exp: Experiment,
    dir: OutDir,
    jobs: Vec<Job>,
    next: usize,
    current: Option<(Job, Checkpoint)>,
    xs: Vec<f64>,
    evals: Vec<Evaluation>,
    records: Vec<RunRecord>,
    ph: Phases,
}

impl Search {
    fn new(text: &str, isolate: bool, out: &Path) -> Self {
        let mut ph = Phases::default();
        let (exp, dir) = clocked(&mut ph.other, &mut ph.wall, || {
            let _ = std::fs::remove_dir_all(out);
            let exp = experiment(text, isolate);
            let dir = OutDir::new(out);
            dir.prepare(&exp.loaded.text, &exp.hash).expect("folder");
            (exp, dir)
        });
        Search {
            jobs: exp.all_jobs(),
            exp,
            dir,
            next: 0,
            current: None,
            xs: Vec::new(),
            evals: Vec::new(),
            records: Vec::new(),
            ph,
        }
    }

    /// The next generation (the next job's first when a job has ended):
    /// how many candidates it evaluated, appended to `rows` if given; None
    /// once every job has its record.
    fn generation(&mut self, mut rows: Option<&mut Vec<Vec<f64>>>) -> Option<usize> {
        let exp = &self.exp;
        let problem = exp.problem.as_problem();
        let ph = &mut self.ph;
        loop {
            if self.current.is_none() {
                let job = *self.jobs.get(self.next)?;
                self.next += 1;
                let ck = clocked(&mut ph.optimiser, &mut ph.wall, || {
                    let t0 = Instant::now();
                    let method = &exp.scenario().methods[job.method];
                    let e = &exp.scenario().experiment;
                    let solver = exp.solvers[job.method].as_ref();
                    let (state, rng) =
                        start_job(solver, problem, method, e.seeding, e.seed, job.run);
                    Checkpoint {
                        scenario_hash: exp.hash.clone(),
                        method: method.name.clone(),
                        method_index: job.method,
                        run: job.run,
                        state,
                        rng,
                        curve: Vec::new(),
                        elapsed_us: t0.elapsed().as_micros() as u64,
                        trace: Vec::new(),
                    }
                });
                self.current = Some((job, ck));
            }
            let (job, ck) = self.current.as_mut().expect("a job");
            let job = *job;
            let solver = exp.solvers[job.method].as_ref();
            if solver.is_done(&ck.state) {
                let (_, ck) = self.current.take().expect("a job");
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
                let dir = &self.dir;
                clocked(&mut ph.checkpoint, &mut ph.checkpoint_wall, || {
                    store::save(&dir.record_path(job), &record).expect("record");
                    let _ = std::fs::remove_file(dir.checkpoint_path(job));
                });
                self.records.push(record);
                continue;
            }
            let g0 = Instant::now();
            let generation = ck.state.progress.generation;
            let before = ck.state.progress.evaluations;
            let dim = problem.bounds().dim();
            while ck.state.progress.generation == generation {
                let (xs, evals) = (&mut self.xs, &mut self.evals);
                clocked(&mut ph.optimiser, &mut ph.wall, || {
                    solver.ask_into(&mut ck.state, &mut ck.rng, xs)
                });
                clocked(&mut ph.evaluate, &mut ph.wall, || {
                    problem.evaluate_rows(xs, evals)
                });
                clocked(&mut ph.optimiser, &mut ph.wall, || {
                    solver.tell(&mut ck.state, evals, &mut ck.rng)
                });
                if let Some(r) = rows.as_deref_mut() {
                    r.extend(xs.chunks_exact(dim).map(<[f64]>::to_vec));
                }
            }
            clocked(&mut ph.other, &mut ph.wall, || {
                ck.elapsed_us += g0.elapsed().as_micros() as u64;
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
            });
            let n = ck.state.progress.evaluations - before;
            if !solver.is_done(&ck.state) {
                let path = self.dir.checkpoint_path(job);
                let ck = &*ck;
                clocked(&mut ph.checkpoint, &mut ph.checkpoint_wall, || {
                    store::save(&path, ck).expect("checkpoint")
                });
            }
            return Some(n);
        }
    }

    /// The clocks and the records; the experiment is dropped on the clock
    /// (its sandbox workers end and are reaped then).
    fn finish(self) -> (Phases, Vec<RunRecord>) {
        let Search {
            exp,
            records,
            mut ph,
            ..
        } = self;
        clocked(&mut ph.other, &mut ph.wall, || drop(exp));
        (ph, records)
    }
}

/// CPU time (s) of this process's waited-for children so far.
fn children_cpu() -> f64 {
    // SAFETY: an all-zero rusage is a valid value for getrusage to fill.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `ru` is a valid rusage to write.
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut ru) };
    let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
    t(ru.ru_utime) + t(ru.ru_stime)
}

/// A one-thread pool: the batch's chunks then run on the calling thread
/// (its CPU clock sees them), one sandbox worker at a time.
fn one_thread() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a pool")
}

/// The records without their wall-clock field.
fn untimed(mut v: Vec<RunRecord>) -> Vec<RunRecord> {
    for r in &mut v {
        r.elapsed_us = 0;
    }
    v
}

/// `experiment::run` on one thread: its records and its time (wall, and
/// CPU with the workers), outputs (figures, gaits) included.
fn runner(text: &str, out: &Path) -> (Vec<RunRecord>, f64, f64) {
    let loaded = LoadedScenario::from_text(Path::new("search_floor.toml"), text.to_string())
        .expect("the scenario loads");
    let _ = std::fs::remove_dir_all(out);
    let c0 = cpu_with_children();
    let w0 = Instant::now();
    let exp = Experiment::build(loaded).expect("builds");
    let mut opts = RunOptions::new(out);
    opts.threads = Some(1);
    opts.quiet = true;
    opts.timing = false;
    experiment::run(&exp, &opts).expect("the search runs");
    let jobs = exp.all_jobs();
    drop(exp);
    let (wall, cpu) = (w0.elapsed().as_secs_f64(), cpu_with_children() - c0);
    let dir = OutDir::new(out);
    let records = jobs
        .iter()
        .map(|j: &Job| {
            store::load::<RunRecord>(&dir.record_path(*j))
                .expect("a record")
                .expect("every job finished")
        })
        .collect();
    (records, wall, cpu)
}

/// One episode's scene: its CPG parameters, its torques (12 doubles a
/// step) and step count.
struct Scene {
    row: Vec<f64>,
    params: CpgParams,
    torques: Vec<f64>,
    steps: usize,
}

fn scenes(cfg: &BipedConfig, problem: &BipedProblem, rows: &[Vec<f64>]) -> Vec<Scene> {
    rows.iter()
        .map(|x| {
            let p = problem.space().decode(x);
            let mut log = Vec::new();
            let _ = run_episode_logged(cfg, &p, None, Some(&mut log));
            // An episode that stopped at a non-finite torque applied none:
            // the replay stops before it (ODE is never given one).
            let steps = log
                .iter()
                .position(|t| t.iter().flatten().any(|v| !v.is_finite()))
                .unwrap_or(log.len());
            Scene {
                row: x.clone(),
                params: p,
                torques: log[..steps]
                    .iter()
                    .flat_map(|t| t.iter().flatten().copied())
                    .collect(),
                steps,
            }
        })
        .collect()
}

fn quick_iters(cfg: &BipedConfig) -> i32 {
    if cfg.sim.stepper == Stepper::Quick {
        cfg.sim.quick_iterations as i32
    } else {
        0
    }
}

/// One scene replayed through ODE's C API; with `times`, every part on the
/// clock (see `csrc/biped_floor.c`). Returns the contacts.
fn c_replay(cfg: &BipedConfig, flat: &[f64], s: &Scene, times: Option<&mut [i64; 7]>) -> i64 {
    let ptr = times.map_or(std::ptr::null_mut(), |t| t.as_mut_ptr());
    // SAFETY: `flat` and the torques are valid for their lengths (12
    // doubles a step); `ptr` is null or the 7 counters the C side adds to.
    let n = unsafe {
        nepso_floor_biped(
            flat.as_ptr(),
            flat.len() as i64,
            s.torques.as_ptr(),
            s.steps as i32,
            quick_iters(cfg),
            cfg.sim.dt,
            ptr,
        )
    };
    assert!(n >= 0, "the C replay refused the robot");
    n
}

/// One scene replayed through the wrapper (the same ODE calls; with
/// `read_state`, also the joint angles and rates before every step, as the
/// episode's PD control reads them). Returns the contacts.
fn rust_replay(cfg: &BipedConfig, s: &Scene, read_state: bool) -> i64 {
    let mut r = Robot::build(&cfg.model.spec(), &world_settings(cfg)).expect("builds");
    let mut contacts = 0;
    for k in 0..s.steps {
        if read_state {
            std::hint::black_box(r.dof_state());
        }
        let mut per_joint = [[0.0; 2]; 6];
        for (j, pj) in per_joint.iter_mut().enumerate() {
            *pj = [s.torques[k * 12 + 2 * j], s.torques[k * 12 + 2 * j + 1]];
        }
        r.apply_joint_torques(&per_joint).expect("finite torques");
        let stepped = match cfg.sim.stepper {
            Stepper::World => r.world.step(cfg.sim.dt),
            Stepper::Quick => r.world.quick_step(cfg.sim.dt, cfg.sim.quick_iterations),
        };
        contacts += r.world.contact_count() as i64;
        if stepped.is_err() {
            // The episode's last step (a divergence): ODE ran it.
            break;
        }
    }
    contacts
}

/// The CPG of one scene alone, as the episode runs it: its warm-up, then
/// the targets and one step per physics step.
fn cpg_run(cfg: &BipedConfig, s: &Scene) {
    let dt = cfg.sim.dt;
    let mut net = CpgNetwork::new(cfg.cpg, s.params);
    if cfg.cpg.warmup > 0.0 {
        for _ in 0..(cfg.cpg.warmup / dt).round() as u64 {
            net.step(dt);
        }
    }
    for _ in 0..s.steps {
        std::hint::black_box(net.targets());
        net.step(dt);
    }
    std::hint::black_box(&net);
}

/// The per-scene measurements of one repetition, summed over the scenes
/// (thread CPU s; C parts in ns).
#[derive(Default)]
struct Replays {
    c_untimed: f64,
    c_parts: [i64; 7],
    rust: f64,
    rust_state: f64,
    cpg: f64,
    episodes: f64,
    contacts: [i64; 4],
}

impl Replays {
    /// Every scene through each measurement in turn (the order rotates
    /// from scene to scene).
    fn add(&mut self, cfg: &BipedConfig, problem: &BipedProblem, flat: &[f64], scenes: &[Scene]) {
        for (k, s) in scenes.iter().enumerate() {
            for m in 0..6 {
                let which = (m + k) % 6;
                let t = cpu::thread_cpu_seconds();
                match which {
                    0 => self.contacts[0] += c_replay(cfg, flat, s, None),
                    1 => self.contacts[1] += c_replay(cfg, flat, s, Some(&mut self.c_parts)),
                    2 => self.contacts[2] += rust_replay(cfg, s, false),
                    3 => self.contacts[3] += rust_replay(cfg, s, true),
                    4 => cpg_run(cfg, s),
                    _ => {
                        std::hint::black_box(problem.outcome_in_process(&s.row, None));
                    }
                }
                let dt = cpu::thread_cpu_seconds() - t;
                match which {
                    0 => self.c_untimed += dt,
                    1 => {}
                    2 => self.rust += dt,
                    3 => self.rust_state += dt,
                    4 => self.cpg += dt,
                    _ => self.episodes += dt,
                }
            }
        }
    }
}

/// One repetition's lines (CPU s, wall where named).
struct Split {
    search: f64,
    floor: f64,
    contacts: f64,
    build: f64,
    torques: f64,
    wrapper: f64,
    angles: f64,
    cpg: f64,
    pd: f64,
    sandbox: f64,
    optimiser: f64,
    checkpoints: f64,
    other: f64,
    checkpoints_wall: f64,
    search_wall: f64,
    here_wall: f64,
    c_untimed: f64,
    rust: f64,
}

fn split(
    iso: f64,
    iso_wall: f64,
    here: &Phases,
    r: &Replays,
    clock_ns: f64,
    counts: &[f64; 6],
) -> Split {
    assert_eq!(r.c_parts[6] as f64, counts.iter().sum::<f64>());
    // Each interval holds about one clock read: take it out, then share
    // the untimed replay's time by the timed parts.
    let mut v = [0.0; 6];
    for i in 0..6 {
        v[i] = (r.c_parts[i] as f64 - clock_ns * counts[i]).max(0.0);
    }
    let sum: f64 = v.iter().sum();
    let part = |i: usize| r.c_untimed * v[i] / sum;
    let here_cpu = here.cpu();
    Split {
        search: iso,
        floor: part(3),
        contacts: part(2) + part(4),
        build: part(0) + part(5),
        torques: part(1),
        wrapper: r.rust - r.c_untimed,
        angles: r.rust_state - r.rust,
        cpg: r.cpg,
        pd: r.episodes - r.rust_state - r.cpg,
        sandbox: iso - here_cpu,
        optimiser: here.optimiser,
        checkpoints: here.checkpoint,
        other: here_cpu - r.episodes - here.optimiser - here.checkpoint,
        checkpoints_wall: here.checkpoint_wall,
        search_wall: iso_wall,
        here_wall: here.wall,
        c_untimed: r.c_untimed,
        rust: r.rust,
    }
}

fn main() {
    nepso::ode::init();
    let args: Vec<String> = std::env::args().collect();
    let generations: usize = arg(&args, "--generations", 3);
    let runs: usize = arg(&args, "--runs", 1);
    let reps: usize = arg(&args, "--reps", 5).max(1);
    let paper_fit = args.iter().any(|a| a == "--paper-fit");
    // `--scenario` measures any robot scenario (e.g. the paper-fit robot
    // before the adoption, scenarios/cpg-study/bases/fig17-cpg-search.toml).
    let file = arg(&args, "--scenario", String::new());
    let file = match (file.is_empty(), paper_fit) {
        (false, _) => file.as_str(),
        (true, true) => "scenarios/paper-fit/fig17-cpg-search.toml",
        (true, false) => "scenarios/fig17-cpg-search.toml",
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = reduced(
        &std::fs::read_to_string(root.join(file)).expect("the scenario file"),
        generations,
        runs,
    );
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let out = |name: &str| -> PathBuf { tmp.path().join(name) };
    let pool = one_thread();

    // The search's evaluated rows (outside the clocks), and the check that
    // this loop is the runner's search.
    let mut rows = Vec::new();
    let here_records = pool.install(|| {
        let mut s = Search::new(&text, false, &out("rows"));
        while s.generation(Some(&mut rows)).is_some() {}
        s.finish().1
    });
    let exp = experiment(&text, false);
    let problem = exp.problem.biped().expect("biped");
    if args.iter().any(|a| a == "--episodes-only") {
        // For a profiler (perf, callgrind): the search's episodes again, in
        // this process, and nothing else.
        let t = cpu::thread_cpu_seconds();
        for x in &rows {
            std::hint::black_box(problem.outcome_in_process(x, None));
        }
        println!(
            "{} episodes in process: {:.3} s CPU",
            rows.len(),
            cpu::thread_cpu_seconds() - t
        );
        return;
    }
    let (run_records, run_wall, run_cpu) = runner(&text, &out("runner"));
    assert!(
        untimed(here_records.clone()) == untimed(run_records),
        "the bench's loop must give experiment::run's records"
    );
    let evaluations: usize = here_records.iter().map(|r| r.evaluations).sum();
    assert_eq!(evaluations, rows.len());

    let cfg = problem.config().clone();
    let scenes = scenes(&cfg, problem, &rows);
    let steps: usize = scenes.iter().map(|s| s.steps).sum();
    let flat = cfg.model.spec().to_flat(&world_settings(&cfg));
    // Intervals per timed part: build and teardown once an episode, the
    // four parts of a step once a step.
    let (e, n) = (scenes.len() as f64, steps as f64);
    let counts = [e, n, n, n, n, e];
    // SAFETY: a plain C loop over clock_gettime.
    let clock_ns = unsafe { nepso_floor_clock_ns(1_000_000) };

    let mut splits = Vec::new();
    let mut contacts = 0;
    for rep in 0..reps {
        let (iso, iso_wall, here, r) = pool.install(|| {
            let c0 = children_cpu();
            let mut iso = Search::new(&text, true, &out("iso"));
            let mut here = Search::new(&text, false, &out("here"));
            let mut r = Replays::default();
            let (mut k, mut g) = (0, 0);
            loop {
                let (a, b) = if (g + rep) % 2 == 0 {
                    let a = iso.generation(None);
                    (a, here.generation(None))
                } else {
                    let b = here.generation(None);
                    (iso.generation(None), b)
                };
                assert_eq!(a, b);
                let Some(n) = a else { break };
                r.add(&cfg, problem, &flat, &scenes[k..k + n]);
                k += n;
                g += 1;
            }
            assert_eq!(k, scenes.len());
            let (iso_ph, iso_rec) = iso.finish();
            let workers = children_cpu() - c0;
            let (here_ph, here_rec) = here.finish();
            assert!(
                untimed(iso_rec) == untimed(here_records.clone()),
                "same search"
            );
            assert!(
                untimed(here_rec) == untimed(here_records.clone()),
                "same search"
            );
            (iso_ph.cpu() + workers, iso_ph.wall, here_ph, r)
        });
        assert!(
            r.contacts.iter().all(|&c| c == r.contacts[0]),
            "the C and Rust replays must see the same contacts: {:?}",
            r.contacts
        );
        contacts = r.contacts[0];
        splits.push(split(iso, iso_wall, &here, &r, clock_ns, &counts));
    }
    // Medians of the per-repetition values and of their ratios to that
    // repetition's floor.
    let med = |f: &dyn Fn(&Split) -> f64| median(&splits.iter().map(f).collect::<Vec<_>>());
    let ratio = |f: &dyn Fn(&Split) -> f64| med(&|s: &Split| f(s) / s.floor);

    let methods = exp.scenario().methods.len();
    println!(
        "search_floor: {file}, {methods} methods x {runs} run(s) x {generations} generations \
         (Table 10's swarms), {evaluations} evaluations, 1 thread, {reps} repetitions, medians"
    );
    println!(
        "  ODE steps: {steps} ({:.0} per episode, {:.1} simulated s in all), contacts {contacts} \
         ({:.2} per step); clock read {clock_ns:.1} ns",
        n / e,
        n * cfg.sim.dt,
        contacts as f64 / n
    );
    println!(
        "  experiment::run (records checked equal; figures and gaits included): {run_wall:.3} s \
         wall, {run_cpu:.3} s CPU"
    );
    println!("{:<58} {:>10} {:>10}", "", "CPU s", "/ floor");
    let line = |label: &str, f: &dyn Fn(&Split) -> f64| {
        println!("  {label:<56} {:>10.4} {:>10.4}", med(f), ratio(f))
    };
    line("search (isolated: this thread + sandbox workers)", &|s| {
        s.search
    });
    line("ODE step floor (C: dWorldStep of the same scenes)", &|s| {
        s.floor
    });
    println!("  the rest:");
    line(
        "  contacts (dSpaceCollide, contact joints, group empty)",
        &|s| s.contacts,
    );
    line("  world build + teardown (C)", &|s| s.build);
    line("  torques applied (C)", &|s| s.torques);
    line("  Rust wrapper over C (the same calls; checks)", &|s| {
        s.wrapper
    });
    line(
        "  joint angles and rates (ODE's getters, 10 a step)",
        &|s| s.angles,
    );
    line("  CPG (Matsuoka network, RK4)", &|s| s.cpg);
    line("  PD, fall check, measurements, fitness (Rust)", &|s| s.pd);
    line(
        "  sandbox round trip (isolated - in-process search)",
        &|s| s.sandbox,
    );
    line("  optimiser (init, ask, tell)", &|s| s.optimiser);
    line(
        "  checkpoints and records (CBOR, write, fsync, rename)",
        &|s| s.checkpoints,
    );
    line("  other (the loop, curve rows, setup)", &|s| s.other);
    println!(
        "  checkpoints' wall time: {:.4} s ({:.4} of the floor)",
        med(&|s| s.checkpoints_wall),
        ratio(&|s| s.checkpoints_wall)
    );
    println!(
        "  wall: search {:.3} s isolated, {:.3} s in-process; C replay {:.3} s CPU, Rust \
         replay {:.3} s CPU (Rust/C {:.4})",
        med(&|s| s.search_wall),
        med(&|s| s.here_wall),
        med(&|s| s.c_untimed),
        med(&|s| s.rust),
        med(&|s| s.rust / s.c_untimed)
    );
    let per_rep: Vec<String> = splits
        .iter()
        .map(|s| format!("{:.3}", s.search / s.floor))
        .collect();
    println!(
        "search time / ODE step floor: {:.3} CPU, {:.3} wall (target <= 1.10); per repetition \
         (CPU): {}",
        ratio(&|s| s.search),
        ratio(&|s| s.search_wall),
        per_rep.join(", ")
    );
}
