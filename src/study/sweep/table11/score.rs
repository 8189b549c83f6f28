//! The Table 11 and walk scores of a reading's runs, and the ranking of
//! readings by them (the definitions: [`super`]).

use crate::experiment::store::RunRecord;
use crate::stats::{fisher_exact_greater, mann_whitney_greater, mcnemar_exact_greater, Describe};
use crate::study::sweep::spec::RankBy;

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

    /// Whether the final best walks: in eq. 28, with torso_x + S_max at
    /// least [`WALK_METRES`] (unknown without a replay: false).
    pub fn walks(&self) -> bool {
        self.eq28 && self.gait.is_some_and(|(x, s)| x + s >= WALK_METRES)
    }
}

/// A run *walks* when its final best is in eq. 28 with torso_x + S_max of
/// at least this many metres in T_pre (the NEPSO screen's score, fixed before the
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
        self.margin(MethodScore::eq28_rate)
    }
    /// NEPSO's walk rate minus the largest other one.
    pub fn walk_shape(&self) -> f64 {
        self.margin(MethodScore::walk_rate)
    }
    /// NEPSO's `rate` minus the largest other method's (NaN without NEPSO).
    fn margin(&self, rate: fn(&MethodScore) -> f64) -> f64 {
        let Some(n) = self.nepso() else {
            return f64::NAN;
        };
        let best_other = self
            .methods
            .iter()
            .filter(|m| !m.is_nepso)
            .map(rate)
            .fold(f64::NEG_INFINITY, f64::max);
        rate(n) - best_other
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

/// Readings whose Tables 6–9 fit is at most this are marked in the walk
/// screen's table (the paper-fit profile fits to 0.293 on its
/// confirmation block): "one NEPSO for the whole paper".
pub const TABLE69_FIT_MARK: f64 = 0.35;
