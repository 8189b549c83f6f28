//! `nepso sweep`: every reading of a sweep file, in-process and in
//! parallel, scored against the paper; optionally only the best readings of
//! an earlier sweep, on a fresh seed block (the confirmation).

use crate::study::sweep::{run_sweep, score, Sweep, SweepOptions};
use anyhow::{Context, Result};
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

/// The first `top` readings of an earlier `readings.csv` (ranked by fit
/// there), plus `base`.
fn top_readings(path: &Path, top: usize) -> Result<Vec<String>> {
    let mut names = vec!["base".to_string()];
    for name in crate::report::sweep::ranked_readings(path)? {
        if names.len() > top {
            break;
        }
        if !names.contains(&name) {
            names.push(name);
        }
    }
    Ok(names)
}

/// Run `nepso sweep`.
pub fn sweep(args: &SweepArgs) -> Result<()> {
    let sw = Sweep::load_with(&args.sweep, args.seed, args.runs)?;
    let only = match &args.confirm {
        Some(p) => Some(top_readings(p, args.top)?),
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
    let name = sw.spec.name.clone().unwrap_or_else(|| "sweep".into());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("results").join(&name));
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    crate::experiment::install_interrupt_handler();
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
    let write = |file: &str, text: String| -> Result<()> {
        let p = out.join(file);
        std::fs::write(&p, text).with_context(|| format!("writing {}", p.display()))
    };
    write("sweep.csv", score::sweep_csv(&res, &sw.spec, &scores))?;
    write("readings.csv", score::readings_csv(&res, &sw.spec, &scores))?;
    write("sensitivity.csv", score::sensitivity_csv(&res, &scores))?;
    std::fs::copy(&args.sweep, out.join("sweep.toml"))
        .with_context(|| format!("copying {}", args.sweep.display()))?;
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
    use crate::study::sweep::{folder_readings, run_folders, FolderOptions};
    let readings = folder_readings(sw, out, only.as_deref())?;
    if args.estimate {
        println!("{}", crate::study::sweep::estimate(&readings)?);
        return Ok(());
    }
    if args.next_stage {
        use crate::study::sweep::table11;
        // The walk score needs every run's final best replayed.
        let walk = sw.spec.rank_by == crate::study::sweep::RankBy::WalkShape;
        let mut scores = Vec::new();
        for r in &readings {
            if let Some(s) = table11::score_reading(r, walk)? {
                scores.push(s);
            }
        }
        match sw.spec.rank_by {
            crate::study::sweep::RankBy::WalkShape => {
                use crate::study::sweep::{nepso_stages, table69};
                // After the last stage the confirmation's cases are chosen
                // by the Tables 6–9 fit too (the same fits as the table's).
                if nepso_stages::last_stage_is_in(&readings) {
                    let fits = table69::fits(sw, &readings, out, args.threads, !args.quiet)?;
                    for s in &mut scores {
                        s.table69_fit = fits.as_ref().and_then(|f| f.get(&s.reading).copied());
                    }
                }
                print!("{}", nepso_stages::next_stage(&readings, &scores))
            }
            crate::study::sweep::RankBy::Table11Shape => {
                print!("{}", table11::next_stage_cases(&readings, &scores, 10, 5))
            }
        }
        return Ok(());
    }
    std::fs::copy(&args.sweep, out.join("sweep.toml"))
        .with_context(|| format!("copying {}", args.sweep.display()))?;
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
        Some(spec) => crate::study::sweep::adoption::write_all(
            sw,
            spec,
            &readings,
            out,
            args.threads,
            !args.quiet,
        ),
        None => write_table11(sw, out, &readings, args),
    }
}

/// How many readings the Table 11 figure shows.
const FIGURE_TOP: usize = 12;

/// The figures' title says which readings they show: all of them, or the
/// best [`FIGURE_TOP`] of how many.
fn shown(readings: usize) -> String {
    if readings <= FIGURE_TOP {
        format!("its {readings} readings")
    } else {
        format!("best {FIGURE_TOP} of {readings} readings")
    }
}

/// The Table 11 score of the finished runs: `<out>.csv` (one row per
/// reading and method, in rank order), `<out>-power.csv` and the figure
/// `<out>-eq28.svg/.png` (with the walk ranking also `<out>-walks.svg/.png`
/// and the Fig. 17 folder `<out>-fig17/`); the ranking as Markdown on stdout.
fn write_table11(
    sw: &Sweep,
    out: &Path,
    readings: &[crate::study::sweep::FolderReading],
    args: &SweepArgs,
) -> Result<()> {
    use crate::study::sweep::{table11, table69};
    let mut scores = Vec::new();
    for r in readings {
        if let Some(s) = table11::score_reading(r, true)? {
            scores.push(s);
        }
    }
    if let Some(fits) = table69::fits(sw, readings, out, args.threads, !args.quiet)? {
        for s in &mut scores {
            s.table69_fit = fits.get(&s.reading).copied();
        }
    }
    let table = PathBuf::from(format!("{}.csv", out.display()));
    let rank = sw.spec.rank_by;
    crate::experiment::store::write_atomic(&table, table11::table_csv(&scores, rank).as_bytes())?;
    let power = PathBuf::from(format!("{}-power.csv", out.display()));
    let seeds = sw.spec.runs.unwrap_or(1);
    crate::experiment::store::write_atomic(&power, table11::power_csv(seeds).as_bytes())?;
    let figure = PathBuf::from(format!("{}-eq28", out.display()));
    crate::plot::eq28_rates(
        &figure,
        &format!(
            "{}: eq. 28 rate per method, {}",
            sw.spec.name.as_deref().unwrap_or("sweep"),
            shown(scores.len())
        ),
        &table11::rate_groups(&scores, FIGURE_TOP, rank),
    )?;
    if rank == crate::study::sweep::RankBy::WalkShape {
        // The walk counts that rank the readings, drawn like eq. 28's.
        crate::plot::rate_bars(
            &PathBuf::from(format!("{}-walks", out.display())),
            &format!(
                "{}: walk rate per method, {}",
                sw.spec.name.as_deref().unwrap_or("sweep"),
                shown(scores.len())
            ),
            &format!(
                "fraction of runs whose final best walks (eq. 28, torso_x + S_max >= {} m; \
                 95 % Wilson interval)",
                table11::WALK_METRES
            ),
            &table11::walk_groups(&scores, FIGURE_TOP, rank),
        )?;
        // Fig. 17 of `base` and of the best readings.
        let dir = PathBuf::from(format!("{}-fig17", out.display()));
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let order = table11::ranking(&scores, rank);
        let names: Vec<&str> = std::iter::once("base")
            .chain(
                order
                    .iter()
                    .take(FIGURE_TOP)
                    .map(|&i| scores[i].reading.as_str()),
            )
            .collect();
        for r in readings
            .iter()
            .filter(|r| names.contains(&r.spec.name.as_str()))
        {
            let stem = dir.join(r.spec.name.replace(['/', '\\'], "_"));
            table11::reading_figure(r, &stem)?;
        }
    }
    print!("{}", crate::report::table11::table_markdown(&scores, rank));
    eprintln!(
        "{} of {} readings have finished runs -> {}, {} and {}.svg/.png",
        scores.len(),
        readings.len(),
        table.display(),
        power.display(),
        figure.display()
    );
    Ok(())
}
