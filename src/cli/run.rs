//! `nepso run`: one scenario, or a slice of it.

use anyhow::Result;
use nepso::experiment::{
    self, outputs, parse_runs, parse_shard, Experiment, LoadedScenario, RunOptions, RunOutcome,
    Selection,
};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Arguments of `nepso run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// The scenario file (TOML), e.g. scenarios/quick/table6-rosenbrock.toml.
    pub scenario: PathBuf,
    /// Output folder [default: results/<experiment.name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// How the jobs run.
    #[command(flatten)]
    pub flags: RunFlags,
    /// Continue an interrupted run from the checkpoints and records in the
    /// output folder (refused if the scenario's content changed).
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Discard whatever the output folder holds and start over.
    #[arg(long)]
    pub force: bool,
    /// Run only runs A..B (half-open) of every method, e.g. 0..10.
    #[arg(long, value_name = "A..B", value_parser = parse_runs, conflicts_with = "shard")]
    pub runs: Option<Selection>,
    /// Run only shard i of n (0-based) of the (method, run) jobs, taken round
    /// robin; join the shards' folders with `nepso merge`.
    #[arg(long, value_name = "i/n", value_parser = parse_shard)]
    pub shard: Option<Selection>,
    /// Also trace the swarm's internals per generation into `trace.csv`
    /// and `trace.svg/.png`: the fraction of each generation in eq. 28 and
    /// moving (biped), the swarm's diversity, and NEPSO's e_best (its
    /// distances to gbest and to the nearest repository entry, its kernel
    /// estimate and its true value, evaluated outside the search). Changes
    /// no other output; costs one extra evaluation per NEPSO generation.
    #[arg(long)]
    pub trace: bool,
    /// With `--trace`: also draw the trace figure at BASE (`.svg`, `.png`)
    /// once every job is finished, e.g. results/cpg-study/nepso-diagnosis.
    #[arg(long, value_name = "BASE", requires = "trace")]
    pub trace_figure: Option<PathBuf>,
    /// Test hook: sleep this many milliseconds after every generation
    /// (feature `test-hooks`, which only the tests' build turns on).
    #[cfg(feature = "test-hooks")]
    #[arg(long, hide = true)]
    pub generation_delay_ms: Option<u64>,
}

/// How the jobs of `nepso run` and `nepso reproduce` run.
#[derive(Debug, Clone, clap::Args)]
pub struct RunFlags {
    /// Worker threads for the (method, run) jobs and the evaluations
    /// [default: all cores]. The CSVs do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress display (it is also off when stderr is not a terminal).
    #[arg(long, short)]
    pub quiet: bool,
    /// Checkpoint a job at most every SECS seconds instead of after every
    /// generation (fewer fsyncs for cheap test functions; a kill then redoes
    /// at most SECS of work, with the same results).
    #[arg(long, value_name = "SECS", default_value_t = 0.0, value_parser = parse_secs)]
    pub checkpoint_secs: f64,
    /// Leave `mean_time_us` empty (the only wall-clock, non-reproducible
    /// number), so that summary.csv is byte-stable.
    #[arg(long)]
    pub no_timing: bool,
}

/// Run `nepso run`.
pub fn run(args: &RunArgs) -> Result<()> {
    experiment::install_interrupt_handler();
    let loaded = LoadedScenario::load(&args.scenario)?;
    let out = args.out.clone().unwrap_or_else(|| loaded.default_out());
    let exp = Experiment::build(loaded)?;
    let opts = RunOptions {
        out,
        threads: args.flags.threads,
        resume: args.resume,
        force: args.force,
        selection: args.runs.or(args.shard).unwrap_or_default(),
        quiet: args.flags.quiet,
        timing: !args.flags.no_timing,
        #[cfg(feature = "test-hooks")]
        generation_delay: args.generation_delay_ms.map(Duration::from_millis),
        trace: args.trace,
        checkpoint_interval: Duration::from_secs_f64(args.flags.checkpoint_secs),
    };
    let outcome = experiment::run(&exp, &opts)?;
    if let (Some(base), RunOutcome::Complete(_)) = (&args.trace_figure, &outcome) {
        let records = outputs::load_records(&exp, &experiment::store::OutDir::new(&opts.out))?;
        experiment::trace::figure(&records, base)?;
        eprintln!("wrote {}.svg/.png", base.display());
    }
    report(&exp, &opts, &args.scenario, outcome)
}

/// Print what a run ended with; an interrupted run is an error exit.
pub fn report(
    exp: &Experiment,
    opts: &RunOptions,
    scenario: &Path,
    outcome: RunOutcome,
) -> Result<()> {
    let out = opts.out.display();
    match outcome {
        RunOutcome::Complete(summary) => {
            // The table goes to stdout even with --quiet (which silences
            // the progress display only).
            print!("{}", outputs::format_table(&summary));
            eprintln!("wrote {out}/ (curves.csv, summary.csv, convergence.svg/.png)");
            Ok(())
        }
        RunOutcome::SliceDone { finished, total } => {
            eprintln!(
                "{} of {} done; {finished} of {total} jobs of `{}` are in {out}. \
                 Join the slices with: nepso merge OUT {out} OTHER_SLICE...",
                opts.selection,
                exp.scenario().experiment.name,
                exp.scenario().experiment.name,
            );
            Ok(())
        }
        RunOutcome::Interrupted { finished, total } => {
            anyhow::bail!(
                "interrupted: {finished} of {total} jobs finished, the others checkpointed in {out}/. \
                 Resume with: nepso run {} --out {out} --resume",
                scenario.display()
            )
        }
    }
}

/// Parse a non-negative, finite number of seconds.
pub fn parse_secs(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("`{s}`: expected a number of seconds >= 0")),
    }
}
