//! `nepso sweep`: every reading of a sweep file, in-process and in
//! parallel, scored against the paper; optionally only the best readings of
//! an earlier sweep, on a fresh seed block (the confirmation).

use anyhow::{Context, Result};
use nepso::study::sweep::{run_sweep, score, screen, Sweep, SweepOptions};
use std::path::{Path, PathBuf};

/// Arguments of `nepso sweep`.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    /// The sweep file (TOML with a `[sweep]` table), e.g.
    /// scenarios/study/numerical.toml.
    pub sweep: PathBuf,
    /// Output folder [default: results/<sweep.name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads [default: all cores]. The CSVs do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Replace the sweep's seed block (`sweep.seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Replace the sweep's runs per method (`sweep.runs`).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Confirmation: run only the best `--top` readings of this earlier
    /// `readings.csv` (ranked by fit there), plus the `base` reading.
    #[arg(long, value_name = "READINGS_CSV")]
    pub confirm: Option<PathBuf>,
    /// How many readings `--confirm` takes.
    #[arg(long, default_value_t = 20, requires = "confirm")]
    pub top: usize,
    /// Write nothing but the readings' names (a dry run).
    #[arg(long)]
    pub list: bool,
    /// Run (or list) only this reading; repeat for several. With
    /// `--runs` it gives leaders more seeds of the same block.
    #[arg(long = "reading", value_name = "NAME")]
    pub readings: Vec<String>,
    /// Folder sweeps: run nothing, only write the score table from the
    /// runs already finished.
    #[arg(long)]
    pub score_only: bool,
    /// Folder sweeps: print the next stage's `[[sweep.cases]]` from the
    /// finished runs' ranking, then stop. The Table 11 screen (`rank_by =
    /// "table11_shape"`): the 10 best single readings under the paper-fit
    /// optimiser reading and the pairs of the 5 best. The NEPSO screen
    /// (`rank_by = "walk_shape"`): stage 2, the other bandwidths of the best
    /// readings; then stage 3, a larger K for the best of stages 1–2; after
    /// stage 3, the confirmation's readings, which also need the Tables 6–9
    /// fits (`nepso::study::sweep::nepso_stages`).
    #[arg(long)]
    pub next_stage: bool,
    /// Folder sweeps: print what is left and how long it should take
    /// (from the slices already finished), then stop.
    #[arg(long)]
    pub estimate: bool,
    /// No progress lines.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Run `nepso sweep`.
pub fn sweep(args: &SweepArgs) -> Result<()> {
    let sw = Sweep::load_with(&args.sweep, args.seed, args.runs)?;
    let only = match &args.confirm {
        Some(p) => Some(score::confirm_readings(p, args.top)?),
        None if !args.readings.is_empty() => Some(args.readings.clone()),
        None => None,
    };
    if args.list {
        for r in sw.readings()? {
            if only.as_ref().is_none_or(|o| o.contains(&r.name)) {
                println!("{}", r.name);
            }
        }
        return Ok(());
    }
    let out = args.out.clone().unwrap_or_else(|| sw.default_out());
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    // One writer per sweep folder, for the whole command (`--estimate` only
    // reads, and may run beside the sweep it estimates).
    let _lock = match args.estimate {
        false => Some(nepso::experiment::lock::FolderLock::acquire(&out)?),
        true => None,
    };
    nepso::experiment::install_interrupt_handler();
    if sw.spec.folders {
        return folder_sweep(&sw, &out, only, args);
    }
    let opts = SweepOptions {
        threads: args.threads,
        progress: !args.quiet,
        only,
        progress_file: Some(out.join("sweep-progress.cbor")),
        ..Default::default()
    };
    let res = run_sweep(&sw, &opts)?;
    let scores = score::score(&res, &sw.spec)?;
    score::write_files(&out, &res, &sw.spec, &scores)?;
    copy_sweep_file(&args.sweep, &out)?;
    let rate = res.readings.len() as f64 / res.seconds.max(1e-9);
    eprintln!(
        "{} readings ({} distinct jobs, {} runs) in {:.1} s: {:.1} readings/s, {:.0} runs/s -> {}",
        res.readings.len(),
        res.distinct_jobs,
        res.runs_executed,
        res.seconds,
        rate,
        res.runs_executed as f64 / res.seconds.max(1e-9),
        out.display()
    );
    let order = score::ranking(&scores);
    for &ri in order.iter().take(5) {
        eprintln!(
            "  fit {:.3}  claims {}/{}  {}",
            scores[ri].fit,
            scores[ri].claims.iter().filter(|c| c.0).count(),
            scores[ri].claims.len(),
            res.readings[ri].name
        );
    }
    Ok(())
}

/// `nepso sweep` of a sweep with `folders = true`: every reading a scenario
/// folder under `OUT/readings/`, round by round; then the score table.
fn folder_sweep(sw: &Sweep, out: &Path, only: Option<Vec<String>>, args: &SweepArgs) -> Result<()> {
    use nepso::study::sweep::{folder_readings, run_folders, FolderOptions};
    let readings = folder_readings(sw, out, only.as_deref())?;
    if args.estimate {
        println!("{}", nepso::study::sweep::estimate(&readings)?);
        return Ok(());
    }
    if args.next_stage {
        let text = screen::next_stage(sw, &readings, out, args.threads, !args.quiet)?;
        print!("{text}");
        return Ok(());
    }
    copy_sweep_file(&args.sweep, out)?;
    if !args.score_only {
        let outcome = run_folders(
            &readings,
            &FolderOptions {
                threads: args.threads,
                progress: !args.quiet,
                only: None,
            },
        )?;
        if outcome.interrupted {
            eprintln!(
                "interrupted: {} of {} slices finished in {}; run the same command again to continue",
                outcome.finished,
                outcome.total,
                out.display()
            );
        }
    }
    match &sw.spec.adoption {
        Some(spec) => {
            let a = nepso::study::sweep::adoption::write_all(
                sw,
                spec,
                &readings,
                out,
                args.threads,
                !args.quiet,
            )?;
            print!("{}", nepso::report::adoption::markdown(&a));
            eprintln!(
                "adoption: {} -> {}.csv, -power.csv, -functions.csv, -context.csv, -eq28, \
                 -walks, -fig17/",
                a.decision().sentence(&spec.first, &spec.second),
                out.display()
            );
        }
        None => {
            let (scores, note) =
                screen::write_screen(sw, out, &readings, args.threads, !args.quiet)?;
            print!(
                "{}",
                nepso::report::table11::table_markdown(&scores, sw.spec.rank_by)
            );
            eprintln!("{note}");
        }
    }
    Ok(())
}

/// Copy the sweep file to `out/sweep.toml`, atomically.
fn copy_sweep_file(sweep: &Path, out: &Path) -> Result<()> {
    let text = std::fs::read(sweep).with_context(|| format!("reading {}", sweep.display()))?;
    nepso::experiment::store::write_atomic(&out.join("sweep.toml"), &text)
}
