//! The screen's figures: Fig. 17 of a reading (median, interquartile band,
//! best run, the paper's marks) and the groups of the eq. 28 and walk rate
//! figures.

use super::replay::finished_runs;
use super::score::{ranking, MethodScore, ReadingScore, WALK_METRES};
use crate::experiment::store::RunRecord;
use crate::study::sweep::folders::FolderReading;
use crate::study::sweep::spec::RankBy;
use anyhow::Result;

/// Fig. 17 of reading `r` at `stem` (`.svg`, `.png`): every method, its
/// own runs and the shared ones, over the runs finished for every method
/// (the median with its interquartile band, the best run dashed, the
/// paper's value marked).
pub fn reading_figure(r: &FolderReading, stem: &std::path::Path) -> Result<()> {
    let (panel, seeds) = reading_panel(r)?;
    crate::plot::bands(
        stem,
        &format!("`{}`: Fig. 17 ({seeds} seeds)", r.spec.name),
        &[panel],
        1,
    )
}

/// The panel of [`reading_figure`], and how many seeds it shows.
pub fn reading_panel(r: &FolderReading) -> Result<(crate::plot::Panel, usize)> {
    use crate::experiment::outputs::{band_series, search_panel_title};
    let (records, runs) = finished_runs(r)?;
    let direction = r.exp.problem.as_problem().direction();
    let series = r
        .methods
        .iter()
        .zip(&records)
        .enumerate()
        .map(|(i, (m, recs))| {
            let mine: Vec<&RunRecord> = recs.iter().filter(|x| runs.contains(&x.run)).collect();
            let paper = r.paper.get(&m.config.name).copied();
            band_series(&m.config.name, i, &mine, paper, direction)
        })
        .collect();
    let panel = crate::plot::Panel {
        title: search_panel_title(!r.paper.is_empty()),
        y_label: "best fitness (higher is better)".into(),
        series,
        ..Default::default()
    };
    Ok((panel, runs.len()))
}

/// The Table 11 figure's groups: the paper's row (each method's Table 11
/// value read as one run: in eq. 28 when it is above C_add = 20, which
/// only NEPSO's 47.92 is), then the `top` best readings in rank order.
pub fn rate_groups(
    scores: &[ReadingScore],
    top: usize,
    rank: RankBy,
) -> Vec<crate::plot::RateGroup> {
    groups(scores, top, rank, PAPER_EQ28_ABOVE, MethodScore::eq28_runs)
}

/// The walk figure's groups ([`rate_groups`] with [`MethodScore::walk_runs`]):
/// the paper's row counts a Table 11 value of at least
/// [`PAPER_WALK_ABOVE`] as a walk (only NEPSO's 47.92 is).
pub fn walk_groups(
    scores: &[ReadingScore],
    top: usize,
    rank: RankBy,
) -> Vec<crate::plot::RateGroup> {
    groups(scores, top, rank, PAPER_WALK_ABOVE, MethodScore::walk_runs)
}

fn groups(
    scores: &[ReadingScore],
    top: usize,
    rank: RankBy,
    paper_above: f64,
    count: fn(&MethodScore) -> usize,
) -> Vec<crate::plot::RateGroup> {
    let mut groups = Vec::new();
    if let Some(first) = scores.first() {
        groups.push(crate::plot::RateGroup {
            label: "paper, Table 11 (one search each)".into(),
            bars: first
                .methods
                .iter()
                .map(|m| {
                    let counted = m.paper.is_some_and(|p| p > paper_above);
                    (m.method.clone(), u64::from(counted), 1)
                })
                .collect(),
        });
    }
    for &i in ranking(scores, rank).iter().take(top) {
        let r = &scores[i];
        groups.push(crate::plot::RateGroup {
            label: format!("{} ({} seeds)", r.reading, r.seeds()),
            bars: r
                .methods
                .iter()
                .map(|m| (m.method.clone(), count(m) as u64, m.runs.len() as u64))
                .collect(),
        });
    }
    groups
}

/// A Table 11 value above this is eq. 28's (a robot that stood T_pre
/// scores at least C_add = 20 there); the paper prints values only.
pub const PAPER_EQ28_ABOVE: f64 = 20.0;

/// A Table 11 value above this is a walk: eq. 28 is C_add + 20 (torso_x +
/// S_max) − 5 |torso_z| with C_add = 20, so a value above 20 + 20 ×
/// [`WALK_METRES`] = 40 has torso_x + S_max above [`WALK_METRES`] whatever
/// torso_z is.
pub const PAPER_WALK_ABOVE: f64 = PAPER_EQ28_ABOVE + 20.0 * WALK_METRES;
