//! The Table 11 score of a folder sweep of the biped (issue 14; the score
//! was fixed before the runs in docs/study-cpg.md, "Table 11 by its own
//! protocol"):
//!
//! * `shape` = NEPSO's fraction of runs whose final best is in eq. 28 (its
//!   branch tag) minus the largest such fraction among the other methods
//!   (Table 11: 1 − 0 = 1);
//! * `baselines_under_eq27` = how many of the other methods have their
//!   median run(s) in eq. 27 (Table 11: 4);
//! * `table11_fit` = RMS of log10(median) − log10(paper) over the methods
//!   with a paper value, a median below [`FIT_FLOOR`] counted as that floor;
//! * ranking: shape, then baselines_under_eq27 (both higher first), then
//!   table11_fit (lower first).
//!
//! Only the runs finished for *every* method of a reading are used, so the
//! methods of a row are compared on the same seeds; the `seeds` column says
//! how many. Per method row it also gives the one-sided Fisher exact test
//! of NEPSO's eq. 28 count against that method's, the one-sided
//! Mann–Whitney test of NEPSO's final values against that method's, and
//! (the seeds being paired) the exact McNemar test of the eq. 28 outcomes
//! seed by seed.

use super::folders::FolderReading;
use super::spec::RankBy;
use crate::experiment::store::RunRecord;
use crate::optim::{Algorithm, Profile};
use crate::stats::{
    fisher_detectable_rate, fisher_exact_greater, mann_whitney_greater, mcnemar_exact_greater,
    Describe,
};
use anyhow::Result;
use std::collections::BTreeSet;
use std::fmt::Write as _;

/// Medians below this count as this in `table11_fit` (eq. 27 is negative
/// for a robot that falls backwards; log10 needs a positive number).
pub const FIT_FLOOR: f64 = 0.01;

/// One run as the score sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunEnd {
    /// The final best value.
    pub value: f64,
    /// Whether that best was scored by eq. 28.
    pub eq28: bool,
    /// The first generation whose best-so-far was in eq. 28, if any.
    pub first_eq28: Option<usize>,
    /// torso_x and S_max of the final best, replayed (when the score
    /// replays the runs).
    pub gait: Option<(f64, f64)>,
}

impl RunEnd {
    /// From a run record (a run with no best counts as NaN, eq. 27).
    pub fn of(r: &RunRecord) -> Self {
        let eq28 = |b: Option<&str>| b == Some("eq28");
        RunEnd {
            value: r.best.as_ref().map_or(f64::NAN, |b| b.evaluation.value),
            eq28: eq28(r.best.as_ref().and_then(|b| b.evaluation.tag.as_deref())),
            first_eq28: r
                .curve
                .iter()
                .find(|c| eq28(c.branch.as_deref()))
                .map(|c| c.generation),
            gait: None,
        }
    }

    /// From a run record, its final best replayed (one nominal episode of
    /// `problem`) for torso_x and S_max.
    pub fn replayed(r: &RunRecord, problem: &crate::biped::BipedProblem) -> Self {
        let mut end = RunEnd::of(r);
        if let Some(best) = &r.best {
            end.gait = problem
                .nominal_outcome(&best.position)
                .measurements
                .map(|ms| (ms.torso_x, ms.s_max));
        }
        end
    }
    /// Whether the final best walks: in eq. 28, with torso_x + S_max at
    /// least [`WALK_METRES`] (unknown without a replay: false).
    pub fn walks(&self) -> bool {
        self.eq28 && self.gait.is_some_and(|(x, s)| x + s >= WALK_METRES)
    }
}

/// A run *walks* when its final best is in eq. 28 with torso_x + S_max of
/// at least this many metres in T_pre (issue 24's score, fixed before the
/// runs in docs/study-cpg.md): Table 11's 47.9 = C_add + 20 (torso_x +
/// S_max) needs about 1.4 m, a stander about 0.
pub const WALK_METRES: f64 = 1.0;

/// One method of one reading.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodScore {
    /// Its label.
    pub method: String,
    /// Whether it is NEPSO (the method the claim is about).
    pub is_nepso: bool,
    /// The runs, in run order: `runs[i]` of every method of a reading is
    /// the same run (seed) of the block.
    pub runs: Vec<RunEnd>,
    /// The paper's value (Table 11), if given.
    pub paper: Option<f64>,
    /// torso_x and S_max of the best run's best vector, replayed.
    pub best_gait: Option<(f64, f64)>,
}

impl MethodScore {
    /// Runs whose final best is in eq. 28.
    pub fn eq28_runs(&self) -> usize {
        self.runs.iter().filter(|r| r.eq28).count()
    }
    /// Fraction of runs in eq. 28 (NaN without runs).
    pub fn eq28_rate(&self) -> f64 {
        self.eq28_runs() as f64 / self.runs.len() as f64
    }
    /// Runs that walk ([`RunEnd::walks`]).
    pub fn walk_runs(&self) -> usize {
        self.runs.iter().filter(|r| r.walks()).count()
    }
    /// Fraction of runs that walk (NaN without runs).
    pub fn walk_rate(&self) -> f64 {
        self.walk_runs() as f64 / self.runs.len() as f64
    }
    /// The median of torso_x + S_max over the runs' final bests (NaN
    /// without replays).
    pub fn median_walk_distance(&self) -> f64 {
        let d: Vec<f64> = self
            .runs
            .iter()
            .filter_map(|r| r.gait.map(|(x, s)| x + s))
            .collect();
        if d.is_empty() {
            f64::NAN
        } else {
            Describe::of(&d).median
        }
    }
    /// The final values.
    pub fn finals(&self) -> Vec<f64> {
        self.runs.iter().map(|r| r.value).collect()
    }
    /// Whether every median run (the middle one, or both middle ones for
    /// an even count, runs sorted by final value) is in eq. 27.
    pub fn median_under_eq27(&self) -> bool {
        let n = self.runs.len();
        if n == 0 {
            return false;
        }
        let mut v = self.runs.clone();
        v.sort_by(|a, b| a.value.total_cmp(&b.value));
        let mid: &[RunEnd] = if n % 2 == 1 {
            &v[n / 2..=n / 2]
        } else {
            &v[n / 2 - 1..=n / 2]
        };
        mid.iter().all(|r| !r.eq28)
    }
    /// The median of the generations of first eq. 28, over the runs that
    /// reached it.
    pub fn first_eq28_median(&self) -> Option<f64> {
        let g: Vec<f64> = self
            .runs
            .iter()
            .filter_map(|r| r.first_eq28.map(|g| g as f64))
            .collect();
        (!g.is_empty()).then(|| Describe::of(&g).median)
    }
}

/// The score of one reading.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingScore {
    /// The reading's name.
    pub reading: String,
    /// Its overrides, `key=value` joined by `;`.
    pub fields: String,
    /// The optimiser reading: `literal`, `paper-fit` or `custom`.
    pub profile: String,
    /// Its methods, in scenario order.
    pub methods: Vec<MethodScore>,
    /// Its Tables 6–9 fit (`[sweep] table69`), when computed.
    pub table69_fit: Option<f64>,
}

impl ReadingScore {
    /// Seeds compared (the same for every method).
    pub fn seeds(&self) -> usize {
        self.methods.first().map_or(0, |m| m.runs.len())
    }
    fn nepso(&self) -> Option<&MethodScore> {
        self.methods.iter().find(|m| m.is_nepso)
    }
    /// NEPSO's eq. 28 rate minus the largest other one.
    pub fn shape(&self) -> f64 {
        let Some(n) = self.nepso() else {
            return f64::NAN;
        };
        let best_other = self
            .methods
            .iter()
            .filter(|m| !m.is_nepso)
            .map(MethodScore::eq28_rate)
            .fold(f64::NEG_INFINITY, f64::max);
        n.eq28_rate() - best_other
    }
    /// NEPSO's walk rate minus the largest other one.
    pub fn walk_shape(&self) -> f64 {
        let Some(n) = self.nepso() else {
            return f64::NAN;
        };
        let best_other = self
            .methods
            .iter()
            .filter(|m| !m.is_nepso)
            .map(MethodScore::walk_rate)
            .fold(f64::NEG_INFINITY, f64::max);
        n.walk_rate() - best_other
    }
    /// Fisher's one-sided p of NEPSO's walk count against `m`'s.
    pub fn fisher_walk_p(&self, m: &MethodScore) -> Option<f64> {
        let n = self.nepso()?;
        (!m.is_nepso && !m.runs.is_empty()).then(|| {
            fisher_exact_greater(
                n.walk_runs() as u64,
                n.runs.len() as u64,
                m.walk_runs() as u64,
                m.runs.len() as u64,
            )
        })
    }
    /// NEPSO's median walk distance (NaN without NEPSO or replays).
    pub fn nepso_walk_distance(&self) -> f64 {
        self.nepso()
            .map_or(f64::NAN, MethodScore::median_walk_distance)
    }
    /// How many of the other methods have their median run(s) in eq. 27.
    pub fn baselines_under_eq27(&self) -> usize {
        self.methods
            .iter()
            .filter(|m| !m.is_nepso && m.median_under_eq27())
            .count()
    }
    /// RMS log10 error of the medians against the paper's values.
    pub fn table11_fit(&self) -> f64 {
        let errs: Vec<f64> = self
            .methods
            .iter()
            .filter_map(|m| {
                let p = m.paper?;
                let med = Describe::of(&m.finals()).median.max(FIT_FLOOR);
                Some(med.log10() - p.log10())
            })
            .collect();
        (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt()
    }
    /// Fisher's one-sided p of NEPSO's eq. 28 count against `m`'s.
    pub fn fisher_p(&self, m: &MethodScore) -> Option<f64> {
        let n = self.nepso()?;
        (!m.is_nepso && !m.runs.is_empty()).then(|| {
            fisher_exact_greater(
                n.eq28_runs() as u64,
                n.runs.len() as u64,
                m.eq28_runs() as u64,
                m.runs.len() as u64,
            )
        })
    }
    /// The exact one-sided McNemar p of NEPSO's eq. 28 outcomes against
    /// `m`'s on the same seeds (the seeds are paired: run r of both
    /// methods starts from seed r). Reported beside Fisher's test, which
    /// the protocol fixed as the decisive one before the runs.
    pub fn mcnemar_p(&self, m: &MethodScore) -> Option<f64> {
        let n = self.nepso()?;
        if m.is_nepso || m.runs.is_empty() || m.runs.len() != n.runs.len() {
            return None;
        }
        let pairs = || n.runs.iter().zip(&m.runs);
        let b = pairs().filter(|(x, y)| x.eq28 && !y.eq28).count();
        let c = pairs().filter(|(x, y)| !x.eq28 && y.eq28).count();
        Some(mcnemar_exact_greater(b as u64, c as u64))
    }
    /// The one-sided Mann–Whitney p of NEPSO's final values against `m`'s.
    pub fn mannwhitney_p(&self, m: &MethodScore) -> Option<f64> {
        let n = self.nepso()?;
        (!m.is_nepso && !m.runs.is_empty())
            .then(|| mann_whitney_greater(&n.finals(), &m.finals()).1)
    }
}

/// Order readings by `rank` ([`RankBy`]; NaN last among the higher-first
/// keys), then by name. Returns indices into `scores`.
pub fn ranking(scores: &[ReadingScore], rank: RankBy) -> Vec<usize> {
    // Higher first, NaN (no replay) last.
    let desc = |a: f64, b: f64| {
        let key = |v: f64| if v.is_nan() { f64::NEG_INFINITY } else { v };
        key(b).total_cmp(&key(a))
    };
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (&scores[a], &scores[b]);
        let by_shape = || {
            y.shape()
                .total_cmp(&x.shape())
                .then(y.baselines_under_eq27().cmp(&x.baselines_under_eq27()))
                .then(x.table11_fit().total_cmp(&y.table11_fit()))
        };
        let first = match rank {
            RankBy::Table11Shape => by_shape(),
            RankBy::WalkShape => desc(x.walk_shape(), y.walk_shape())
                .then(y.shape().total_cmp(&x.shape()))
                .then(desc(x.nepso_walk_distance(), y.nepso_walk_distance()))
                .then(x.table11_fit().total_cmp(&y.table11_fit())),
        };
        first.then(x.reading.cmp(&y.reading))
    });
    order
}

/// Every method's records of reading `r`, and the runs every method has
/// finished.
fn finished_runs(r: &FolderReading) -> Result<(Vec<Vec<RunRecord>>, BTreeSet<usize>)> {
    let n_runs = r.exp.scenario().experiment.runs;
    let mut records = Vec::with_capacity(r.methods.len());
    for m in &r.methods {
        records.push(m.records(n_runs)?);
    }
    let runs = (0..n_runs)
        .filter(|&run| records.iter().all(|recs| recs.iter().any(|x| x.run == run)))
        .collect();
    Ok((records, runs))
}

/// The score of a reading from its folders (its own, and those of the
/// readings that share its jobs): the runs finished for every method; with
/// `replay`, every run's final best is replayed for its torso_x and S_max
/// (one episode per run; the walk columns need them). `None` before any run
/// of every method has finished.
pub fn score_reading(r: &FolderReading, replay: bool) -> Result<Option<ReadingScore>> {
    let s = r.exp.scenario();
    let (records, runs) = finished_runs(r)?;
    if runs.is_empty() {
        return Ok(None);
    }
    let biped = if replay { r.exp.problem.biped() } else { None };
    let mut methods = Vec::with_capacity(r.methods.len());
    for (m, recs) in r.methods.iter().zip(&records) {
        // Run order, the same for every method: runs[i] of two methods
        // started from the same seed (the McNemar test pairs them).
        let recs: Vec<&RunRecord> = recs.iter().filter(|x| runs.contains(&x.run)).collect();
        let ends: Vec<RunEnd> = recs
            .iter()
            .map(|rec| match biped {
                Some(b) => RunEnd::replayed(rec, b),
                None => RunEnd::of(rec),
            })
            .collect();
        // The best run's gait: the last of equal maxima, as `max_by` picks.
        let best_gait = recs
            .iter()
            .zip(&ends)
            .filter(|(rec, _)| rec.best.is_some())
            .max_by(|a, b| a.1.value.total_cmp(&b.1.value))
            .and_then(|(_, e)| e.gait);
        methods.push(MethodScore {
            method: m.config.name.clone(),
            is_nepso: m.config.algorithm == Algorithm::Nepso,
            runs: ends,
            paper: r.paper.get(&m.config.name).copied(),
            best_gait,
        });
    }
    let fields = r
        .spec
        .fields()
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(";");
    let profile = Profile::identify(&s.interpretation).map_or("custom", Profile::name);
    Ok(Some(ReadingScore {
        reading: r.spec.name.clone(),
        fields,
        profile: profile.to_string(),
        methods,
        table69_fit: None,
    }))
}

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

fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        v.to_string()
    }
}

fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_default()
}

fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The score table: one row per (reading, method), readings in rank order.
pub fn table_csv(scores: &[ReadingScore], rank: RankBy) -> String {
    let mut s = String::from(
        "rank,reading,fields,profile,method,seeds,eq28_runs,median_final,mean_final,min_final,max_final,\
         first_eq28_generation_median,best_torso_x,best_s_max,paper_value,fisher_p,mannwhitney_p,\
         mcnemar_p,shape,baselines_under_eq27,table11_fit,walk_runs,walk_shape,fisher_walk_p,\
         table69_fit\n",
    );
    for (place, &i) in ranking(scores, rank).iter().enumerate() {
        let r = &scores[i];
        for m in &r.methods {
            let d = Describe::of(&m.finals());
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                place + 1,
                field(&r.reading),
                field(&r.fields),
                r.profile,
                field(&m.method),
                m.runs.len(),
                m.eq28_runs(),
                num(d.median),
                num(d.mean),
                num(d.min),
                num(d.max),
                opt(m.first_eq28_median()),
                opt(m.best_gait.map(|g| g.0)),
                opt(m.best_gait.map(|g| g.1)),
                opt(m.paper),
                opt(r.fisher_p(m)),
                opt(r.mannwhitney_p(m)),
                opt(r.mcnemar_p(m)),
                num(r.shape()),
                r.baselines_under_eq27(),
                num(r.table11_fit()),
                m.walk_runs(),
                num(r.walk_shape()),
                opt(r.fisher_walk_p(m)),
                opt(r.table69_fit),
            );
        }
    }
    s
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

/// The readings in rank order as a Markdown table: eq. 28 counts per
/// method, medians, and the scores of `rank` (with `walk_shape`: the walk
/// counts too, and the Tables 6–9 fit, marked when at most
/// [`TABLE69_FIT_MARK`]).
pub fn table_markdown(scores: &[ReadingScore], rank: RankBy) -> String {
    let mut s = String::new();
    let Some(first) = scores.first() else {
        return s;
    };
    let walk = rank == RankBy::WalkShape;
    let labels: Vec<&str> = first.methods.iter().map(|m| m.method.as_str()).collect();
    let _ = write!(s, "| rank | reading | seeds |");
    for l in &labels {
        if walk {
            let _ = write!(s, " {l}: eq. 28, walks, median |");
        } else {
            let _ = write!(s, " {l}: eq. 28, median |");
        }
    }
    let tail = if walk {
        " walk_shape | shape | NEPSO median torso_x + S_max (m) | Tables 6–9 fit |"
    } else {
        " shape | PSOs under eq. 27 | table11_fit |"
    };
    let _ = writeln!(s, "{tail}");
    let _ = write!(s, "|---|---|---|");
    for _ in &labels {
        let _ = write!(s, "---|");
    }
    let _ = writeln!(
        s,
        "{}",
        if walk {
            "---|---|---|---|"
        } else {
            "---|---|---|"
        }
    );
    for (place, &i) in ranking(scores, rank).iter().enumerate() {
        let r = &scores[i];
        let _ = write!(s, "| {} | {} | {} |", place + 1, r.reading, r.seeds());
        for m in &r.methods {
            let d = Describe::of(&m.finals());
            let n = m.runs.len();
            if walk {
                let _ = write!(
                    s,
                    " {}/{n}, {}/{n}, {:.2} |",
                    m.eq28_runs(),
                    m.walk_runs(),
                    d.median
                );
            } else {
                let _ = write!(s, " {}/{n}, {:.2} |", m.eq28_runs(), d.median);
            }
        }
        if walk {
            let fit = match r.table69_fit {
                Some(f) if f <= TABLE69_FIT_MARK => format!("**{f:.3}** ✓"),
                Some(f) => format!("{f:.3}"),
                None => "–".into(),
            };
            let _ = writeln!(
                s,
                " {:+.2} | {:+.2} | {:.2} | {fit} |",
                r.walk_shape(),
                r.shape(),
                r.nepso_walk_distance()
            );
        } else {
            let _ = writeln!(
                s,
                " {:+.2} | {} | {:.3} |",
                r.shape(),
                r.baselines_under_eq27(),
                r.table11_fit()
            );
        }
    }
    s
}

/// Readings whose Tables 6–9 fit is at most this are marked in the walk
/// screen's table (issue 24; the paper-fit profile fits to 0.293 on its
/// confirmation block): "one NEPSO for the whole paper".
pub const TABLE69_FIT_MARK: f64 = 0.35;

/// Whether a reading is one of the screen's first stage: neither a
/// paper-fit copy (`NAME@paper-fit`) nor a combination (`A+B`).
pub fn is_single(name: &str) -> bool {
    !name.contains(['@', '+'])
}

/// The overrides that turn a reading into its paper-fit copy: the
/// interpretation fields where [`Profile::PaperFit`] differs from the
/// default, and variant 1's α of the profile.
pub fn paper_fit_overrides() -> Vec<(String, toml::Value)> {
    let table = |o: &crate::optim::SwarmOptions| {
        toml::Table::try_from(o).expect("the options serialise to a TOML table")
    };
    let lit = table(&Profile::Literal.options());
    let fit = table(&Profile::PaperFit.options());
    let mut v: Vec<(String, toml::Value)> = fit
        .into_iter()
        .filter(|(k, val)| lit.get(k) != Some(val))
        .map(|(k, val)| (format!("interpretation.{k}"), val))
        .collect();
    v.push((
        "methods.variant1.alpha".into(),
        toml::Value::Float(Profile::PaperFit.variant1_alpha()),
    ));
    v
}

/// The screen's second stage as `[[sweep.cases]]` TOML: the `top` best
/// single readings under the paper-fit optimiser reading
/// (`NAME@paper-fit`), and the pairwise combinations (`A+B`) of the
/// `pairs` best single readings other than `base`; a pair whose readings
/// set the same field cannot be combined and is listed as a comment.
pub fn next_stage_cases(
    readings: &[FolderReading],
    scores: &[ReadingScore],
    top: usize,
    pairs: usize,
) -> String {
    let ranked: Vec<&ReadingScore> = ranking(scores, RankBy::Table11Shape)
        .into_iter()
        .map(|i| &scores[i])
        .filter(|s| is_single(&s.reading))
        .collect();
    let overrides = |name: &str| {
        readings
            .iter()
            .find(|r| r.spec.name == name)
            .map(|r| r.spec.overrides.clone())
            .unwrap_or_default()
    };
    let case = |out: &mut String, name: &str, ov: &[(String, toml::Value)]| {
        let _ = writeln!(out, "\n[[sweep.cases]]\nname = {}", toml::Value::from(name));
        for (k, v) in ov {
            let _ = writeln!(out, "{} = {v}", toml::Value::from(k.as_str()));
        }
    };
    let mut s = format!(
        "# Stage 2 of the screen, from the ranking of {} single readings \
         (`nepso sweep ... --next-stage`).\n# The {top} best under the paper-fit optimiser reading:\n",
        ranked.len()
    );
    for r in ranked.iter().take(top) {
        let mut ov = overrides(&r.reading);
        ov.extend(paper_fit_overrides());
        case(&mut s, &format!("{}@paper-fit", r.reading), &ov);
    }
    let best: Vec<&str> = ranked
        .iter()
        .map(|r| r.reading.as_str())
        .filter(|n| *n != "base")
        .take(pairs)
        .collect();
    let _ = writeln!(
        s,
        "\n# The pairwise combinations of the {} best single readings:",
        best.len()
    );
    for (i, a) in best.iter().enumerate() {
        for b in &best[i + 1..] {
            let (oa, ob) = (overrides(a), overrides(b));
            if oa.iter().any(|(k, _)| ob.iter().any(|(k2, _)| k2 == k)) {
                let _ = writeln!(s, "# {a}+{b}: both set the same field, not combined");
                continue;
            }
            let ov: Vec<_> = oa.into_iter().chain(ob).collect();
            case(&mut s, &format!("{a}+{b}"), &ov);
        }
    }
    s
}

/// The power of `n` against `n` seeds: per PSO eq. 28 rate `p0`, the
/// smallest NEPSO rate detected by the one-sided Fisher test at p < 0.05
/// with probability 0.8, as CSV (`seeds,p0,p1_detectable,difference`).
pub fn power_csv(n: usize) -> String {
    let mut s = String::from("seeds,p0,p1_detectable,difference\n");
    for k in 0..=10 {
        let p0 = f64::from(k) / 20.0;
        let p1 = fisher_detectable_rate(n as u64, n as u64, p0, 0.05, 0.8);
        let _ = writeln!(
            s,
            "{n},{p0},{},{}",
            opt(p1),
            opt(p1.map(|p| ((p - p0) * 1000.0).round() / 1000.0))
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(value: f64, eq28: bool) -> RunEnd {
        RunEnd {
            value,
            eq28,
            first_eq28: eq28.then_some(7),
            gait: None,
        }
    }

    fn method(name: &str, nepso: bool, runs: Vec<RunEnd>, paper: f64) -> MethodScore {
        MethodScore {
            method: name.into(),
            is_nepso: nepso,
            runs,
            paper: Some(paper),
            best_gait: None,
        }
    }

    /// A made-up reading: NEPSO 2 of 2 in eq. 28; canonical 1 of 2;
    /// variant 3 none.
    fn reading() -> ReadingScore {
        ReadingScore {
            reading: "r".into(),
            fields: "biped.control.kv=1".into(),
            profile: "literal".into(),
            methods: vec![
                method("C", false, vec![run(3.0, false), run(25.0, true)], 3.0),
                method("V3", false, vec![run(5.0, false), run(6.0, false)], 6.0),
                method("N", true, vec![run(30.0, true), run(50.0, true)], 40.0),
            ],
            table69_fit: None,
        }
    }

    #[test]
    fn walk_groups_count_walks_and_read_the_paper_by_its_value() {
        let mut r = reading();
        r.methods[0].paper = Some(9.3);
        r.methods[2].paper = Some(47.92);
        // NEPSO's second run walks (1.2 m); its first only stands (0.3 m).
        r.methods[2].runs[0].gait = Some((0.2, 0.1));
        r.methods[2].runs[1].gait = Some((0.9, 0.3));
        let g = walk_groups(std::slice::from_ref(&r), 5, RankBy::WalkShape);
        assert_eq!(g.len(), 2);
        let paper: Vec<u64> = g[0].bars.iter().map(|b| b.1).collect();
        assert_eq!(paper, [0, 0, 1]);
        let counts: Vec<(u64, u64)> = g[1].bars.iter().map(|b| (b.1, b.2)).collect();
        assert_eq!(counts, [(0, 2), (0, 2), (1, 2)]);
        // The eq. 28 figure of the same reading counts both NEPSO runs.
        let e = rate_groups(std::slice::from_ref(&r), 5, RankBy::WalkShape);
        assert_eq!(e[1].bars[2].1, 2);
        assert_eq!(PAPER_WALK_ABOVE, 40.0);
    }

    #[test]
    fn scores_by_hand() {
        let r = reading();
        assert_eq!(r.seeds(), 2);
        // 1 - max(0.5, 0).
        assert_eq!(r.shape(), 0.5);
        // C's two median runs are 3 (eq27) and 25 (eq28): not all eq27.
        // V3's are 5 and 6, both eq27: counted.
        assert_eq!(r.baselines_under_eq27(), 1);
        // medians 14, 5.5, 40 against 3, 6, 40.
        let e = [
            (14.0f64.log10() - 3.0f64.log10()),
            (5.5f64.log10() - 6.0f64.log10()),
            0.0,
        ];
        let want = ((e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) / 3.0).sqrt();
        assert!((r.table11_fit() - want).abs() < 1e-15);
        // Fisher: 2 of 2 against 0 of 2 = C(2,2)/C(4,2) = 1/6.
        let v3 = &r.methods[1];
        assert!((r.fisher_p(v3).unwrap() - 1.0 / 6.0).abs() < 1e-15);
        assert!((r.mannwhitney_p(v3).unwrap() - 1.0 / 6.0).abs() < 1e-15);
        assert_eq!(r.fisher_p(&r.methods[2]), None);
        // McNemar, seed by seed: against V3 both seeds go to NEPSO (1/4);
        // against C only seed 0 does (C stood on seed 1 too): 1/2.
        assert_eq!(r.mcnemar_p(v3), Some(0.25));
        assert_eq!(r.mcnemar_p(&r.methods[0]), Some(0.5));
        assert_eq!(r.mcnemar_p(&r.methods[2]), None);
        assert_eq!(r.methods[2].first_eq28_median(), Some(7.0));
        assert_eq!(r.methods[1].first_eq28_median(), None);
    }

    #[test]
    fn a_negative_median_is_floored_and_odd_medians_use_the_middle_run() {
        let mut r = reading();
        r.methods[1].runs = vec![run(-2.0, false), run(-1.0, false), run(30.0, true)];
        assert!(r.methods[1].median_under_eq27());
        let fit = r.table11_fit();
        assert!(fit.is_finite());
        // The middle run in eq. 28: not under eq. 27.
        r.methods[1].runs = vec![run(-2.0, false), run(21.0, true), run(30.0, true)];
        assert!(!r.methods[1].median_under_eq27());
    }

    #[test]
    fn ranking_follows_shape_then_baselines_then_fit() {
        let a = reading();
        let mut b = reading();
        b.reading = "b".into();
        // b: NEPSO 1 of 2: shape 0.
        b.methods[2].runs[0] = run(3.0, false);
        let mut c = reading();
        c.reading = "c".into();
        // c: same shape as a, canonical's median runs both eq27: 2 baselines.
        c.methods[0].runs = vec![run(3.0, false), run(4.0, false)];
        let scores = vec![a, b, c];
        // c has shape 1 (no PSO reached eq. 28) and is first.
        assert_eq!(ranking(&scores, RankBy::Table11Shape), vec![2, 0, 1]);
        let csv = table_csv(&scores, RankBy::Table11Shape);
        let first_row = csv.lines().nth(1).unwrap();
        assert!(first_row.starts_with("1,c,biped.control.kv=1,literal,C,2,0,"));
        assert_eq!(csv.lines().count(), 1 + 3 * 3);
    }

    #[test]
    fn paper_fit_overrides_make_the_profile() {
        let mut t = toml::Table::new();
        let mut alpha = None;
        for (k, v) in paper_fit_overrides() {
            match k.strip_prefix("interpretation.") {
                Some(key) => {
                    t.insert(key.to_string(), v);
                }
                None => alpha = Some((k, v)),
            }
        }
        let o: crate::optim::SwarmOptions = t.try_into().unwrap();
        assert_eq!(o, Profile::PaperFit.options());
        assert_eq!(
            alpha,
            Some(("methods.variant1.alpha".into(), toml::Value::Float(0.66)))
        );
        assert!(is_single("control.kv=1.0"));
        assert!(!is_single("base@paper-fit"));
        assert!(!is_single("a=1+b=2"));
    }

    #[test]
    fn power_table_starts_at_the_hand_value() {
        let csv = power_csv(20);
        let row = csv.lines().nth(1).unwrap();
        let p1: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
        // Against p0 = 0 the test needs 5 of 20: P(Bin(20, p1) >= 5) >= 0.8.
        assert!(p1 > 0.3 && p1 < 0.4, "{p1}");
    }
}
