//! The files a finished scenario leaves: `curves.csv`, `summary.csv`, the
//! convergence figure, and for the biped `best-params.csv` and the best
//! gaits. Everything is assembled from the run records in a fixed order
//! (methods as in the scenario, then runs), so the bytes do not depend on
//! how many threads or machines produced the records.

use super::best_params::{self, BestParams};
use super::curves;
use super::gaits::{self, slug, write_gait};
use super::setup::Experiment;
use super::store::{self, CurveRow, OutDir, RunRecord};
use super::summary::{self, Summary, SummaryRow};
use crate::optim::{Direction, MethodConfig};
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::Path;

/// The records of every job of `exp` in `out`, in output order. Errors if
/// one is missing or belongs to another scenario.
pub fn load_records(exp: &Experiment, out: &OutDir) -> Result<Vec<RunRecord>> {
    let mut records = Vec::new();
    let mut missing = Vec::new();
    for job in exp.all_jobs() {
        let path = out.record_path(job);
        match store::load::<RunRecord>(&path)? {
            Some(r) => {
                let method = &exp.scenario().methods[job.method].name;
                if let Some(why) = r.foreign(&exp.hash, job, method) {
                    let way_out = store::FileKind::Record.way_out(&path);
                    bail!("{}: {why}; {way_out}", path.display());
                }
                records.push(r);
            }
            None => missing.push(job.stem()),
        }
    }
    if !missing.is_empty() {
        bail!(
            "{} is missing {} job record(s): {}",
            out.root.display(),
            missing.len(),
            missing.join(", ")
        );
    }
    Ok(records)
}

/// Write every output of a finished scenario into `dir`.
pub fn write_all(
    exp: &Experiment,
    records: &[RunRecord],
    dir: &Path,
    timing: bool,
) -> Result<Summary> {
    let biped = exp.problem.biped();
    store::write_atomic(
        &dir.join(curves::FILE),
        curves::curves_csv(records, biped.is_some()).as_bytes(),
    )?;
    let summary = summarise(exp, records, timing);
    store::write_atomic(
        &dir.join(summary::FILE),
        summary::summary_csv(&summary).as_bytes(),
    )?;
    let series = mean_curves(exp, records);
    let direction = exp.problem.as_problem().direction();
    let title = match &exp.scenario().paper {
        Some(p) => format!("{} (cf. {})", exp.scenario().experiment.name, p.source),
        None => exp.scenario().experiment.name.clone(),
    };
    let y_label = match direction {
        Direction::Minimize => "mean best fitness (lower is better)",
        Direction::Maximize => "mean best fitness (higher is better)",
    };
    // Atomically, through temporary files, as every output.
    super::write::figure(&dir.join("convergence"), |stem| match biped {
        // Fig. 17 as the paper draws it, and better: one search per seed.
        Some(_) => crate::plot::bands(stem, &title, &[search_panel(exp, records)], 1),
        None => crate::plot::convergence(
            stem,
            &title,
            y_label,
            &series,
            direction == Direction::Maximize,
        ),
    })
    .context("drawing the convergence figure")?;
    if let Some(b) = biped {
        let best = best_per_method(exp, records, direction);
        let text = BestParams::from_records(&b.parameter_names(), &best).to_csv();
        let path = dir.join(best_params::FILE);
        // A resume of a finished search keeps `nepso robustness`'s columns.
        if !best_params::holds_robustness_of(&path, &text) {
            store::write_atomic(&path, text.as_bytes())?;
        }
        let gaits = dir.join(gaits::DIR);
        std::fs::create_dir_all(&gaits).with_context(|| format!("creating {}", gaits.display()))?;
        for rec in best.iter().flatten() {
            if let Some(bs) = &rec.best {
                write_gait(b, &bs.position, &gaits, &slug(&rec.method))
                    .with_context(|| format!("writing the best gait of {}", rec.method))?;
            }
        }
    }
    Ok(summary)
}

/// The scenario's methods in order, each with its index and its records
/// (in the order of `records`): the one grouping every per-method output
/// uses.
fn by_method<'a, 'e>(
    exp: &'e Experiment,
    records: &'a [RunRecord],
) -> impl Iterator<Item = (usize, &'e MethodConfig, Vec<&'a RunRecord>)> {
    exp.scenario()
        .methods
        .iter()
        .enumerate()
        .map(move |(mi, m)| {
            (
                mi,
                m,
                records.iter().filter(|r| r.method_index == mi).collect(),
            )
        })
}

fn final_best(r: &RunRecord) -> f64 {
    r.curve.last().map(|c| c.best_fitness).unwrap_or(f64::NAN)
}

/// The per-method statistics of the final best values.
pub fn summarise(exp: &Experiment, records: &[RunRecord], timing: bool) -> Summary {
    let paper = exp.scenario().paper.as_ref();
    let rows = by_method(exp, records)
        .map(|(_, m, mine)| {
            let v: Vec<f64> = mine.iter().map(|r| final_best(r)).collect();
            let d = crate::stats::Describe::of(&v);
            let pv = paper.and_then(|p| p.values.get(&m.name));
            SummaryRow {
                method: m.name.clone(),
                runs: d.n,
                mean_best: d.mean,
                std_best: d.std,
                median_best: d.median,
                min_best: d.min,
                max_best: d.max,
                mean_time_us: timing
                    .then(|| mine.iter().map(|r| r.elapsed_us as f64).sum::<f64>() / d.n as f64),
                paper_value: pv.and_then(|p| p.value),
                paper_time_us: pv.and_then(|p| p.time_us),
            }
        })
        .collect();
    Summary {
        name: exp.scenario().experiment.name.clone(),
        paper_source: paper.map(|p| p.source.clone()),
        direction: exp.problem.as_problem().direction(),
        rows,
        budget: super::budget::budget_line(exp.scenario()),
    }
}

/// Mean best-so-far per generation over the runs of each method.
pub fn mean_curves(exp: &Experiment, records: &[RunRecord]) -> Vec<(String, Vec<(f64, f64)>)> {
    by_method(exp, records)
        .map(|(_, m, mine)| {
            let len = mine.iter().map(|r| r.curve.len()).max().unwrap_or(0);
            let pts = (0..len)
                .filter_map(|g| {
                    let vals: Vec<&_> = mine.iter().filter_map(|r| r.curve.get(g)).collect();
                    if vals.is_empty() {
                        return None;
                    }
                    let mean = vals.iter().map(|c| c.best_fitness).sum::<f64>() / vals.len() as f64;
                    Some((vals[0].generation as f64, mean))
                })
                .collect();
            (m.name.clone(), pts)
        })
        .collect()
}

/// One method's series of the Fig. 17 figure: the median best-so-far over
/// `runs` with its interquartile band, the best run (by final value, the
/// first on ties, as `best-params.csv` picks it) dashed, and the paper's
/// final value marked at the last generation.
pub fn band_series(
    label: &str,
    color: usize,
    runs: &[&RunRecord],
    paper: Option<f64>,
    direction: Direction,
) -> crate::plot::BandSeries {
    let len = runs.iter().map(|r| r.curve.len()).max().unwrap_or(0);
    let quantiles = (0..len)
        .filter_map(|g| {
            let vals: Vec<&CurveRow> = runs.iter().filter_map(|r| r.curve.get(g)).collect();
            let v: Vec<f64> = vals.iter().map(|c| c.best_fitness).collect();
            let (a, med, b) = crate::plot::quartiles(&v)?;
            Some((vals[0].generation as f64, a, med, b))
        })
        .collect();
    let best = runs.iter().filter(|r| r.best.is_some()).fold(
        None,
        |acc: Option<&&RunRecord>, r| match acc {
            Some(a) if !direction.better(final_best(r), final_best(a)) => Some(a),
            _ => Some(r),
        },
    );
    let last = runs
        .iter()
        .flat_map(|r| r.curve.last())
        .map(|c| c.generation)
        .max();
    crate::plot::BandSeries {
        label: format!("{label} ({} runs)", runs.len()),
        color,
        quantiles,
        best: best
            .map(|r| {
                r.curve
                    .iter()
                    .map(|c| (c.generation as f64, c.best_fitness))
                    .collect()
            })
            .unwrap_or_default(),
        mark: paper.zip(last).map(|(v, g)| (g as f64, v)),
    }
}

/// The Fig. 17 panel's title.
pub fn search_panel_title(with_paper: bool) -> String {
    format!(
        "median and interquartile band over the runs; best run dashed{}",
        if with_paper { "; ▲ the paper" } else { "" }
    )
}

/// The convergence panel of a biped search (Fig. 17): a [`band_series`]
/// per method.
pub fn search_panel(exp: &Experiment, records: &[RunRecord]) -> crate::plot::Panel {
    let direction = exp.problem.as_problem().direction();
    let paper = exp.scenario().paper.as_ref();
    let series = by_method(exp, records)
        .map(|(mi, m, mine)| {
            let value = paper
                .and_then(|p| p.values.get(&m.name))
                .and_then(|v| v.value);
            band_series(&m.name, mi, &mine, value, direction)
        })
        .collect();
    crate::plot::Panel {
        title: search_panel_title(paper.is_some()),
        y_label: "best fitness (higher is better)".into(),
        series,
        ..Default::default()
    }
}

/// The best run of each method (ties: the lowest run index).
fn best_per_method<'a>(
    exp: &Experiment,
    records: &'a [RunRecord],
    direction: Direction,
) -> Vec<Option<&'a RunRecord>> {
    by_method(exp, records)
        .map(|(_, _, mine)| {
            mine.into_iter().filter(|r| r.best.is_some()).fold(
                None,
                |acc: Option<&RunRecord>, r| match acc {
                    Some(a) if !direction.better(final_best(r), final_best(a)) => Some(a),
                    _ => Some(r),
                },
            )
        })
        .collect()
}

/// The terminal table: ours beside the paper's.
pub fn format_table(summary: &Summary) -> String {
    let mut s = String::new();
    if let Some(b) = &summary.budget {
        let _ = writeln!(s, "{b}");
    }
    // Starred when the budget is not the paper's: the paper's value is at
    // its own budget.
    let paper = if summary.budget.is_some() {
        "paper*"
    } else {
        "paper"
    };
    let _ = writeln!(
        s,
        "{}{}",
        summary.name,
        summary
            .paper_source
            .as_ref()
            .map(|p| format!("  (paper: {p})"))
            .unwrap_or_default()
    );
    let _ = writeln!(
        s,
        "  {:<28} {:>5} {:>13} {:>12} {:>13} {:>13} {:>12} {:>12}",
        "method", "runs", "mean best", "std", "best of runs", paper, "time/run µs", "paper µs"
    );
    for r in &summary.rows {
        let g = |v: Option<f64>| v.map(|x| format!("{x:.6e}")).unwrap_or_else(|| "-".into());
        let t = |v: Option<f64>| v.map(|x| format!("{x:.1}")).unwrap_or_else(|| "-".into());
        let best = match summary.direction {
            Direction::Minimize => r.min_best,
            Direction::Maximize => r.max_best,
        };
        let _ = writeln!(
            s,
            "  {:<28} {:>5} {:>13} {:>12} {:>13} {:>13} {:>12} {:>12}",
            r.method,
            r.runs,
            format!("{:.6e}", r.mean_best),
            r.std_best
                .map(|x| format!("{x:.3e}"))
                .unwrap_or_else(|| "-".into()),
            format!("{best:.6e}"),
            g(r.paper_value),
            t(r.mean_time_us),
            t(r.paper_time_us),
        );
    }
    s
}
