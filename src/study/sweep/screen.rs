//! The score step of a folder sweep that is a screen (no
//! `[sweep.adoption]`): the Table 11 and walk table, its power table and
//! figures, and the next stage's cases (`nepso sweep --next-stage`).

use super::expand::Sweep;
use super::folders::FolderReading;
use super::spec::RankBy;
use super::{nepso_stages, table11, table69};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// The next stage's `[[sweep.cases]]` from the finished runs' ranking:
/// the Table 11 screen's 10 best single readings under the paper-fit
/// optimiser reading and the pairs of the 5 best; the NEPSO screen's
/// stage 2, 3 or confirmation (`nepso_stages`).
pub fn next_stage(
    sw: &Sweep,
    readings: &[FolderReading],
    out: &Path,
    threads: Option<usize>,
    progress: bool,
) -> Result<String> {
    // The walk score needs every run's final best replayed.
    let walk = sw.spec.rank_by == RankBy::WalkShape;
    let mut scores = Vec::new();
    for r in readings {
        if let Some(s) = table11::score_reading(r, walk)? {
            scores.push(s);
        }
    }
    Ok(match sw.spec.rank_by {
        RankBy::WalkShape => {
            // After the last stage the confirmation's cases are chosen by
            // the Tables 6–9 fit too (the same fits as the table's).
            if nepso_stages::last_stage_is_in(readings) {
                let fits = table69::fits(sw, readings, out, threads, progress)?;
                for s in &mut scores {
                    s.table69_fit = fits.as_ref().and_then(|f| f.get(&s.reading).copied());
                }
            }
            nepso_stages::next_stage(readings, &scores)
        }
        RankBy::Table11Shape => table11::next_stage_cases(readings, &scores, 10, 5),
    })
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
/// and the Fig. 17 folder `<out>-fig17/`). Returns the scores (the
/// ranking as Markdown is [`crate::report::table11::table_markdown`]) and
/// a line that says what was written.
pub fn write_screen(
    sw: &Sweep,
    out: &Path,
    readings: &[FolderReading],
    threads: Option<usize>,
    progress: bool,
) -> Result<(Vec<table11::ReadingScore>, String)> {
    // The sweep's own files are written under its folder's lock.
    let _lock = crate::experiment::lock::FolderLock::acquire(out)?;
    let mut scores = Vec::new();
    for r in readings {
        if let Some(s) = table11::score_reading(r, true)? {
            scores.push(s);
        }
    }
    if let Some(fits) = table69::fits(sw, readings, out, threads, progress)? {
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
    if rank == RankBy::WalkShape {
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
    let note = format!(
        "{} of {} readings have finished runs -> {}, {} and {}.svg/.png",
        scores.len(),
        readings.len(),
        table.display(),
        power.display(),
        figure.display()
    );
    Ok((scores, note))
}
