//! The opt-in trace of a search's internals (`nepso run --trace`): one row
//! per generation of what the convergence curve does not show, for the
//! swarm methods. It only reads the solver's state and evaluates NEPSO's
//! e_best *outside* the search (not told to the solver, not counted in its
//! budget), so a traced run gives the same bits as an untraced one
//! (`tests/trace.rs`).
//!
//! Columns (`trace.csv`, one row per method, run and generation):
//!
//! * `eq28_fraction`, `moving_fraction` (biped): the fraction of the
//!   generation's evaluations that stayed up for T_pre (eq. 28), and that
//!   moved the torso forward at least [`MOVING_METRES`];
//! * `diversity`: the mean over the particles evaluated in the generation of
//!   their RMS distance to the swarm's centroid, in coordinates normalised
//!   to the unit box (0: collapsed; a uniform swarm gives about 0.41);
//! * `eq18`: whether NEPSO moved by eq. (18) with an e_best this
//!   generation; then (normalised RMS distances as above):
//!   `ebest_to_gbest`, `ebest_to_nearest_entry` (the nearest repository
//!   entry), `ebest_estimate` (the kernel estimate that chose it, eq. 22),
//!   `ebest_true` and `ebest_branch` (its evaluation).

use super::setup::ProblemInstance;
pub use super::store::TraceRow;
use crate::optim::{Evaluation, InnerState, SolverState};
use std::fmt::Write as _;

/// The torso displacement that counts as moving in `moving_fraction` (m).
pub const MOVING_METRES: f64 = 0.5;

/// What the trace gathers during one generation (its asks and evaluations).
#[derive(Debug, Default)]
pub struct Tracer {
    rows: Vec<f64>,
    eq28: usize,
    moving: usize,
    evaluated: usize,
    ebest: Option<EbestSeen>,
}

#[derive(Debug)]
struct EbestSeen {
    norm: Vec<f64>,
    estimate: f64,
    to_gbest: f64,
    to_nearest: Option<f64>,
}

/// RMS over dimensions of `a - b`.
fn rms_distance(a: &[f64], b: &[f64]) -> f64 {
    let s: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    (s / a.len().max(1) as f64).sqrt()
}

impl Tracer {
    /// A tracer for the next generation.
    pub fn new() -> Self {
        Self::default()
    }

    /// Evaluate the rows `xs` that `state`'s solver just asked for, as
    /// `problem.evaluate_rows` would (the same values and tags), and note
    /// what the trace needs of them and of the state.
    pub fn evaluate(
        &mut self,
        problem: &ProblemInstance,
        state: &SolverState,
        xs: &[f64],
        evals: &mut Vec<Evaluation>,
    ) {
        let p = problem.as_problem();
        let dim = p.bounds().dim();
        match problem.biped() {
            Some(b) => {
                let rows: Vec<Vec<f64>> = xs.chunks_exact(dim).map(<[f64]>::to_vec).collect();
                let outcomes = b.outcomes(&rows);
                evals.clear();
                for o in outcomes {
                    if let Some(m) = &o.measurements {
                        self.moving += usize::from(m.torso_x >= MOVING_METRES);
                    }
                    self.eq28 += usize::from(o.tag == "eq28");
                    evals.push(Evaluation {
                        value: o.value,
                        tag: Some(o.tag),
                    });
                }
            }
            None => p.evaluate_rows(xs, evals),
        }
        self.evaluated += evals.len();
        // Normalised rows, for the diversity.
        let (lo, w) = (p.bounds().lower(), p.bounds().widths());
        for row in xs.chunks_exact(dim) {
            self.rows
                .extend(row.iter().enumerate().map(|(d, x)| (x - lo[d]) / w[d]));
        }
        if self.ebest.is_none() {
            self.ebest = ebest_of(state, lo, &w);
        }
    }

    /// The generation's row, once the solver has been told all of it:
    /// evaluates e_best outside the search.
    pub fn finish(self, problem: &ProblemInstance, state: &SolverState) -> TraceRow {
        let p = problem.as_problem();
        let dim = p.bounds().dim();
        let frac = |k: usize, n: usize| (n > 0).then(|| k as f64 / n as f64);
        let biped = problem.biped().is_some();
        let n = self.rows.len() / dim.max(1);
        let diversity = (n > 0).then(|| {
            let mut c = vec![0.0; dim];
            for row in self.rows.chunks_exact(dim) {
                for (cd, x) in c.iter_mut().zip(row) {
                    *cd += x / n as f64;
                }
            }
            self.rows
                .chunks_exact(dim)
                .map(|row| rms_distance(row, &c))
                .sum::<f64>()
                / n as f64
        });
        let mut row = TraceRow {
            generation: state.progress.generation,
            evaluations: state.progress.evaluations,
            eq28_fraction: if biped {
                frac(self.eq28, self.evaluated)
            } else {
                None
            },
            moving_fraction: if biped {
                frac(self.moving, self.evaluated)
            } else {
                None
            },
            diversity,
            eq18: self.ebest.is_some(),
            ebest_to_gbest: None,
            ebest_to_nearest_entry: None,
            ebest_estimate: None,
            ebest_true: None,
            ebest_branch: None,
        };
        if let Some(e) = self.ebest {
            let (lo, w) = (p.bounds().lower(), p.bounds().widths());
            let x: Vec<f64> = e
                .norm
                .iter()
                .enumerate()
                .map(|(d, u)| lo[d] + u * w[d])
                .collect();
            let (value, tag) = match problem.biped() {
                Some(b) => {
                    let o = b.outcomes(std::slice::from_ref(&x)).remove(0);
                    (o.value, Some(o.tag))
                }
                None => {
                    let ev = p.evaluate(&x);
                    (ev.value, ev.tag)
                }
            };
            row.ebest_to_gbest = Some(e.to_gbest);
            row.ebest_to_nearest_entry = e.to_nearest;
            row.ebest_estimate = Some(e.estimate);
            row.ebest_true = Some(value);
            row.ebest_branch = tag;
        }
        row
    }
}

/// NEPSO's e_best of the step that produced the current positions, with
/// its distances to gbest and to the nearest repository entry.
fn ebest_of(state: &SolverState, lo: &[f64], w: &[f64]) -> Option<EbestSeen> {
    let InnerState::Swarm(s) = &state.inner else {
        return None;
    };
    let (norm, estimate) = s.last_ebest()?;
    let gbest: Vec<f64> = s
        .gbest_position()
        .iter()
        .enumerate()
        .map(|(d, x)| (x - lo[d]) / w[d])
        .collect();
    let to_nearest = s.repository.as_ref().and_then(|r| {
        r.entries()
            .iter()
            .map(|(x, _)| rms_distance(norm, x))
            .min_by(f64::total_cmp)
    });
    Some(EbestSeen {
        norm: norm.to_vec(),
        estimate,
        to_gbest: rms_distance(norm, &gbest),
        to_nearest,
    })
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// `trace.csv`: one row per (method, run, generation), records in scenario
/// order; empty cells where a column does not apply.
pub fn trace_csv(records: &[super::store::RunRecord]) -> String {
    let mut s = String::from(
        "method,run,generation,evaluations,eq28_fraction,moving_fraction,diversity,eq18,\
         ebest_to_gbest,ebest_to_nearest_entry,ebest_estimate,ebest_true,ebest_branch\n",
    );
    for r in records {
        for t in &r.trace {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{}",
                super::csv_text::field(&r.method),
                r.run,
                t.generation,
                t.evaluations,
                opt(t.eq28_fraction),
                opt(t.moving_fraction),
                opt(t.diversity),
                t.eq18,
                opt(t.ebest_to_gbest),
                opt(t.ebest_to_nearest_entry),
                opt(t.ebest_estimate),
                opt(t.ebest_true),
                super::csv_text::field(t.ebest_branch.as_deref().unwrap_or("")),
            );
        }
    }
    s
}

/// Write `trace.csv` and the trace figure `trace.svg/.png` into `dir`.
pub fn write(records: &[super::store::RunRecord], dir: &std::path::Path) -> anyhow::Result<()> {
    super::store::write_atomic(&dir.join("trace.csv"), trace_csv(records).as_bytes())?;
    super::write::figure(&dir.join("trace"), |stem| figure(records, stem))
}

/// The trace figure at `stem` (`.svg`, `.png`): per generation, the median
/// over the runs with its interquartile band, one panel per column and
/// one line per method (NEPSO's e_best panels: one line per quantity).
pub fn figure(records: &[super::store::RunRecord], stem: &std::path::Path) -> anyhow::Result<()> {
    use crate::plot::{quartiles, BandSeries, Panel};
    let mut methods: Vec<&str> = Vec::new();
    for r in records {
        if !r.trace.is_empty() && !methods.contains(&r.method.as_str()) {
            methods.push(&r.method);
        }
    }
    // One series from `get` over the runs of the method at every generation.
    let series =
        |method: &str, color: usize, label: String, get: &dyn Fn(&TraceRow) -> Option<f64>| {
            let mut by_gen: std::collections::BTreeMap<usize, Vec<f64>> = Default::default();
            for r in records.iter().filter(|r| r.method == method) {
                for t in &r.trace {
                    if let Some(v) = get(t) {
                        by_gen.entry(t.generation).or_default().push(v);
                    }
                }
            }
            BandSeries {
                label,
                color,
                quantiles: by_gen
                    .iter()
                    .filter_map(|(&g, v)| quartiles(v).map(|(a, m, b)| (g as f64, a, m, b)))
                    .collect(),
                ..Default::default()
            }
        };
    let per_method = |title: &str, y: &str, get: &dyn Fn(&TraceRow) -> Option<f64>| Panel {
        title: title.into(),
        y_label: y.into(),
        series: methods
            .iter()
            .enumerate()
            .map(|(i, m)| series(m, i, (*m).to_string(), get))
            .filter(|s| !s.quantiles.is_empty())
            .collect(),
        ..Default::default()
    };
    let mut panels = vec![
        per_method("fraction of the evaluations in eq. 28", "fraction", &|t| {
            t.eq28_fraction
        }),
        per_method("fraction moving (torso_x >= 0.5 m)", "fraction", &|t| {
            t.moving_fraction
        }),
        per_method(
            "diversity (RMS normalised distance to the centroid)",
            "distance",
            &|t| t.diversity,
        ),
    ];
    for m in &methods {
        let has = |f: &dyn Fn(&TraceRow) -> Option<f64>| {
            records
                .iter()
                .filter(|r| r.method == *m)
                .any(|r| r.trace.iter().any(|t| f(t).is_some()))
        };
        if !has(&|t| t.ebest_estimate) {
            continue;
        }
        let k = methods.len();
        panels.push(Panel {
            title: format!("{m}: e_best's distance (normalised RMS)"),
            y_label: "distance".into(),
            series: vec![
                series(m, k, "to gbest".into(), &|t| t.ebest_to_gbest),
                series(m, k + 1, "to the nearest entry".into(), &|t| {
                    t.ebest_to_nearest_entry
                }),
            ],
            ..Default::default()
        });
        panels.push(Panel {
            title: format!("{m}: e_best, estimated and true value"),
            y_label: "fitness".into(),
            series: vec![
                series(m, k + 2, "kernel estimate (eq. 22)".into(), &|t| {
                    t.ebest_estimate
                }),
                series(m, k + 3, "evaluated (outside the search)".into(), &|t| {
                    t.ebest_true
                }),
            ],
            ..Default::default()
        });
    }
    panels.retain(|p| !p.series.is_empty());
    if panels.is_empty() {
        return Ok(());
    }
    crate::plot::bands(
        stem,
        "trace: median over the runs, interquartile band",
        &panels,
        if panels.len() > 3 { 3 } else { panels.len() },
    )
}
