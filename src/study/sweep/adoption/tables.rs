//! The adoption's files: the CSV tables, the Markdown summary and the
//! figures (one owner: nothing else writes them).

use super::context::{mann_whitney_two_sided, ContextRow, PYCMA};
use super::rule::{self, candidate_passes, claims_at_alpha, PsoTests};
use super::Adoption;
use crate::experiment::csv_text::{field, num, opt};
use crate::plot::{BandSeries, Panel, RateGroup};
use crate::stats::Describe;
use crate::study::sweep::folders::FolderReading;
use crate::study::sweep::table11::{
    self, MethodScore, ReadingScore, PAPER_EQ28_ABOVE, PAPER_WALK_ABOVE, WALK_METRES,
};
use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// The candidates in the sequence's order, with their scores.
pub(crate) fn candidates(a: &Adoption) -> [(&str, &Option<ReadingScore>); 2] {
    [
        (a.spec.first.as_str(), &a.first),
        (a.spec.second.as_str(), &a.second),
    ]
}

/// `adoption.csv`: one row per candidate × method. A PSO row `passes` when
/// T1 and T2 against it both reject; NEPSO's row when the candidate
/// passes (all of them). `decides`: whether the candidate's tests decide
/// (the first always; the second only if the first passes).
pub(crate) fn adoption_csv(a: &Adoption) -> String {
    let mut s = String::from(
        "candidate,method,seeds,eq28_runs,walk_runs,median_final,fisher_p,mannwhitney_p,\
         table69_fit,passes,decides\n",
    );
    let first_passes = candidate_passes(&Adoption::tests(&a.first));
    for (i, (name, score)) in candidates(a).into_iter().enumerate() {
        let Some(score) = score else { continue };
        let tests = rule::pso_tests(score);
        let fit = a.fit(name).map(|f| f.fit);
        for m in &score.methods {
            let passes = if m.is_nepso {
                candidate_passes(&tests)
            } else {
                tests
                    .iter()
                    .find(|t| t.method == m.method)
                    .is_some_and(PsoTests::passes)
            };
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
                field(name),
                field(&m.method),
                m.runs.len(),
                m.eq28_runs(),
                m.walk_runs(),
                num(Describe::of(&m.finals()).median),
                opt(score.fisher_p(m)),
                opt(score.mannwhitney_p(m)),
                opt(fit),
                yes(passes),
                yes(i == 0 || first_passes),
            );
        }
    }
    s
}

/// `adoption-power.csv`.
pub(crate) fn power_csv(a: &Adoption) -> String {
    let mut s =
        String::from("test,candidate,method,seeds,assumption,power,detectable_nepso_rate\n");
    for r in &a.power {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            r.test,
            field(&r.candidate),
            field(&r.method),
            r.seeds,
            field(&r.assumption),
            opt(r.power),
            opt(r.detectable)
        );
    }
    s
}

/// `adoption-functions.csv`: every reading of the functions block (`base`
/// is today's profile), its fit, its claims and how many hold at p <
/// 0.05; `passes` for the second candidate only (the rule reads it).
pub(crate) fn functions_csv(a: &Adoption) -> String {
    let claim_names: Vec<&str> = a
        .fits
        .first()
        .map(|f| f.claims.iter().map(|c| c.0.as_str()).collect())
        .unwrap_or_default();
    let mut s = String::from("reading,fit,n_fit,claims_at_p05");
    for c in &claim_names {
        let _ = write!(s, ",{c},{c}_p");
    }
    s.push_str(",passes\n");
    let second = a.second_functions();
    for f in &a.fits {
        let _ = write!(
            s,
            "{},{},{},{}",
            field(&f.reading),
            num(f.fit),
            f.n_fit,
            claims_at_alpha(f)
        );
        for (_, _, holds, p) in &f.claims {
            let _ = write!(s, ",{holds},{}", num(*p));
        }
        let passes = if f.reading == a.spec.second {
            second.map(yes).unwrap_or_default()
        } else {
            ""
        };
        let _ = writeln!(s, ",{passes}");
    }
    s
}

/// The rows of `adoption-context.csv` and of the context panel: each
/// candidate's NEPSO, then the context rows.
pub(crate) fn context_rows(a: &Adoption) -> Vec<(String, &ContextRow)> {
    a.nepso
        .iter()
        .map(|r| (r.source.clone(), r))
        .chain(a.context.iter().map(|r| (r.source.clone(), r)))
        .collect()
}

/// `adoption-context.csv`: the candidates' NEPSO beside the context rows;
/// CMA-ES's row has the two-sided Mann–Whitney p against pycma's finals.
pub(crate) fn context_csv(a: &Adoption) -> String {
    let mut s = String::from(
        "method,source,seeds,evaluations,eq28_runs,walk_runs,median_final,mean_final,max_final,\
         mannwhitney_p_vs_pycma\n",
    );
    let pycma = a.context.iter().find(|r| r.score.method == PYCMA);
    for (source, r) in context_rows(a) {
        let d = Describe::of(&r.score.finals());
        let vs = match pycma {
            Some(p) if r.score.method.starts_with("CMA-ES") && !r.score.runs.is_empty() => {
                Some(mann_whitney_two_sided(&r.score.finals(), &p.score.finals()))
            }
            _ => None,
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{}",
            field(&r.score.method),
            field(&source),
            r.score.runs.len(),
            r.evaluations,
            r.score.eq28_runs(),
            r.score.walk_runs(),
            num(d.median),
            num(d.mean),
            num(d.max),
            opt(vs)
        );
    }
    s
}

/// The bars of one group: per method, `count` of its runs.
fn bars<'a>(
    methods: impl Iterator<Item = &'a MethodScore>,
    count: fn(&MethodScore) -> usize,
) -> Vec<(String, u64, u64)> {
    methods
        .map(|m| (m.method.clone(), count(m) as u64, m.runs.len() as u64))
        .collect()
}

/// The rate figure's groups: the paper's row, each candidate, the context.
fn rate_groups(a: &Adoption, above: f64, count: fn(&MethodScore) -> usize) -> Vec<RateGroup> {
    let mut groups = Vec::new();
    if let Some(first) = a.first.as_ref().or(a.second.as_ref()) {
        groups.push(RateGroup {
            label: "paper, Table 11 (one search each)".into(),
            bars: first
                .methods
                .iter()
                .map(|m| {
                    let counted = m.paper.is_some_and(|p| p > above);
                    (m.method.clone(), u64::from(counted), 1)
                })
                .collect(),
        });
    }
    for (name, score) in candidates(a) {
        if let Some(score) = score {
            groups.push(RateGroup {
                label: format!("{name} ({} seeds)", score.seeds()),
                bars: bars(score.methods.iter(), count),
            });
        }
    }
    if !a.context.is_empty() {
        groups.push(RateGroup {
            label: "context, not in the paper".into(),
            bars: bars(a.context.iter().map(|r| &r.score), count),
        });
    }
    groups
}

/// Per run, its curve as (evaluations / 50, best) series: the median with
/// its interquartile band and the best run (highest final).
fn curve_series(label: &str, color: usize, curves: &[Vec<(f64, f64)>]) -> BandSeries {
    let len = curves.iter().map(Vec::len).max().unwrap_or(0);
    let quantiles = (0..len)
        .filter_map(|g| {
            let pts: Vec<&(f64, f64)> = curves.iter().filter_map(|c| c.get(g)).collect();
            let v: Vec<f64> = pts.iter().map(|p| p.1).collect();
            let (q1, med, q3) = crate::plot::quartiles(&v)?;
            Some((pts[0].0 / 50.0, q1, med, q3))
        })
        .collect();
    let last = |c: &Vec<(f64, f64)>| c.last().map_or(f64::NEG_INFINITY, |p| p.1);
    let best = curves
        .iter()
        .fold(None, |acc: Option<&Vec<(f64, f64)>>, c| match acc {
            Some(b) if last(b) >= last(c) => Some(b),
            _ => Some(c),
        })
        .map(|c| c.iter().map(|p| (p.0 / 50.0, p.1)).collect())
        .unwrap_or_default();
    BandSeries {
        label: format!("{label} ({} runs)", curves.len()),
        color,
        quantiles,
        best,
        mark: None,
    }
}

/// `<out>-eq28`, `<out>-walks` and `<out>-fig17/<candidate>`: the rates
/// of every method of both candidates and of the context rows; Fig. 17 of
/// each candidate (median, interquartile band, best run, the paper's
/// marks) with a second panel of the context rows beside its NEPSO, on
/// one axis of evaluations.
pub(crate) fn figures(a: &Adoption, readings: &[FolderReading], out: &Path) -> Result<()> {
    let stem = |suffix: &str| PathBuf::from(format!("{}{suffix}", out.display()));
    crate::plot::eq28_rates(
        &stem("-eq28"),
        "Adoption on block D: eq. 28 rate per method",
        &rate_groups(a, PAPER_EQ28_ABOVE, MethodScore::eq28_runs),
    )?;
    crate::plot::rate_bars(
        &stem("-walks"),
        "Adoption on block D: walk rate per method",
        &format!(
            "fraction of runs whose final best walks (eq. 28, torso_x + S_max >= {WALK_METRES} m; \
             95 % Wilson interval)"
        ),
        &rate_groups(a, PAPER_WALK_ABOVE, MethodScore::walk_runs),
    )?;
    let dir = stem("-fig17");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    for (name, _) in candidates(a) {
        let Some(r) = readings.iter().find(|r| r.spec.name == name) else {
            continue;
        };
        let (panel, seeds) = table11::reading_panel(r)?;
        if seeds == 0 {
            continue;
        }
        let nepso_color = r.methods.len().saturating_sub(1);
        let mut series: Vec<BandSeries> = a
            .nepso
            .iter()
            .filter(|n| n.source == name)
            .map(|n| curve_series(&format!("NEPSO of `{name}`"), nepso_color, &n.curves))
            .collect();
        for (i, c) in a.context.iter().enumerate() {
            series.push(curve_series(
                &c.score.method,
                r.methods.len() + i,
                &c.curves,
            ));
        }
        let context = Panel {
            title: "context rows, not in the paper (same evaluations)".into(),
            y_label: "best fitness (higher is better)".into(),
            x_label: "evaluations / 50 (a generation of a swarm of 50)".into(),
            series,
        };
        crate::plot::bands(
            &dir.join(name.replace(['/', '\\'], "_")),
            &format!("`{name}`: Fig. 17 on block D ({seeds} seeds)"),
            &[panel, context],
            2,
        )?;
    }
    Ok(())
}
