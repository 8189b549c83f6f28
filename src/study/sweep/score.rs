//! What a sweep measured, scored against the paper:
//!
//! * the **fit** of a reading: `sqrt(mean over every (base, method) with a
//!   printed value of log10(our mean / paper)^2)`. With the paper's Tables
//!   6 and 8 as bases that is the RMS log10 error over their 10 printed
//!   means (0 = exact; 1 = a typical factor of 10). A mean <= 0 counts as
//!   1e-300;
//! * the **claims** of `[[sweep.claims]]`, each true or false, with the
//!   largest paired Wilcoxon p-value of the claimed method against its
//!   competitors (small: the claim holds beyond seed noise);
//! * for every cell, the **paired difference** of the reference method
//!   (NEPSO) minus that method over the same runs: mean, standard error and
//!   the two-sided Wilcoxon signed-rank p-value.
//!
//! Files: `sweep.csv` (one row per reading, base and method), `readings.csv`
//! (one row per reading, ranked by fit), `sensitivity.csv` (the mean fit of
//! the readings that give an axis each of its values).

use super::execute::SweepResults;
use super::expand::value_text;
use super::spec::{Claim, SweepSection};
use crate::experiment::csv_text::field as csv_field;
use crate::stats::{paired, Describe, Paired};
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::Path;

/// The evaluation of one reading.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingScore {
    /// Index into [`SweepResults::readings`].
    pub reading: usize,
    /// The fit (NaN when no base has paper values).
    pub fit: f64,
    /// How many printed values entered the fit.
    pub n_fit: usize,
    /// Per claim: whether it holds, and its largest paired p (NaN if none).
    pub claims: Vec<(bool, f64)>,
}

/// The fit of (our mean, paper value) pairs: RMS of log10 ratios.
///
/// ```
/// use nepso::study::sweep::score::fit_score;
/// assert_eq!(fit_score(&[(1.0, 1.0), (10.0, 10.0)]), 0.0);
/// // A factor 10 on one of two values: sqrt((1 + 0) / 2).
/// assert!((fit_score(&[(10.0, 1.0), (2.0, 2.0)]) - 0.5f64.sqrt()).abs() < 1e-15);
/// ```
pub fn fit_score(pairs: &[(f64, f64)]) -> f64 {
    if pairs.is_empty() {
        return f64::NAN;
    }
    let s: f64 = pairs
        .iter()
        .map(|&(ours, paper)| {
            let r = (ours.max(1e-300) / paper).log10();
            r * r
        })
        .sum();
    (s / pairs.len() as f64).sqrt()
}

/// Score every reading.
pub fn score(res: &SweepResults, spec: &SweepSection) -> Result<Vec<ReadingScore>> {
    let mut out = Vec::with_capacity(res.readings.len());
    for (ri, per_base) in res.finals.iter().enumerate() {
        let mut pairs = Vec::new();
        for (bi, b) in res.bases.iter().enumerate() {
            for (mi, m) in b.methods.iter().enumerate() {
                if let Some(&p) = b.paper.get(m) {
                    pairs.push((Describe::of(&per_base[bi][mi]).mean, p));
                }
            }
        }
        let mut claims = Vec::new();
        for c in &spec.claims {
            let bi = res
                .bases
                .iter()
                .position(|b| b.label == c.base())
                .expect("claims were checked against the bases");
            let b = &res.bases[bi];
            let idx = |label: &str| -> Result<usize> {
                match b.methods.iter().position(|m| m == label) {
                    Some(i) => Ok(i),
                    None => bail!(
                        "claim `{}`: base `{}` has no method `{label}`; it has {:?}",
                        c.name(),
                        b.label,
                        b.methods
                    ),
                }
            };
            let mean = |mi: usize| Describe::of(&per_base[bi][mi]).mean;
            claims.push(match c {
                Claim::Best { method, among, .. } => {
                    let me = idx(method)?;
                    let others: Vec<usize> = if among.is_empty() {
                        (0..b.methods.len()).filter(|&i| i != me).collect()
                    } else {
                        among
                            .iter()
                            .map(|l| idx(l))
                            .collect::<Result<Vec<_>>>()?
                            .into_iter()
                            .filter(|&i| i != me)
                            .collect()
                    };
                    let holds = others
                        .iter()
                        .all(|&o| b.direction.better(mean(me), mean(o)));
                    let p = others
                        .iter()
                        .map(|&o| paired(&per_base[bi][me], &per_base[bi][o]).p_wilcoxon)
                        .fold(f64::NAN, f64::max);
                    (holds, p)
                }
                Claim::Solved {
                    methods, threshold, ..
                } => {
                    let mut holds = true;
                    for l in methods {
                        holds &= mean(idx(l)?) < *threshold;
                    }
                    (holds, f64::NAN)
                }
            });
        }
        out.push(ReadingScore {
            reading: ri,
            fit: fit_score(&pairs),
            n_fit: pairs.len(),
            claims,
        });
    }
    Ok(out)
}

/// Reading indices from best to worst fit (NaN last; ties by sweep order).
pub fn ranking(scores: &[ReadingScore]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (scores[a].fit, scores[b].fit);
        match (x.is_nan(), y.is_nan()) {
            (true, true) => a.cmp(&b),
            (true, false) => std::cmp::Ordering::Greater,
            (false, true) => std::cmp::Ordering::Less,
            _ => x.total_cmp(&y).then(a.cmp(&b)),
        }
    });
    order
}

/// The axis columns: every override key, in order of first appearance.
pub fn axis_columns(res: &SweepResults) -> Vec<String> {
    let mut cols: Vec<String> = Vec::new();
    for r in &res.readings {
        for (k, _) in &r.overrides {
            if !cols.contains(k) {
                cols.push(k.clone());
            }
        }
    }
    cols
}

fn num(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x}")
    }
}

fn axis_cells(res: &SweepResults, cols: &[String], ri: usize) -> String {
    let r = &res.readings[ri];
    cols.iter()
        .map(|c| {
            r.overrides
                .iter()
                .find(|(k, _)| k == c)
                .map(|(_, v)| csv_field(&value_text(v)))
                .unwrap_or_default()
        })
        .collect::<Vec<_>>()
        .join(",")
}

fn header_cols(cols: &[String]) -> String {
    cols.iter()
        .map(|c| csv_field(c))
        .collect::<Vec<_>>()
        .join(",")
}

/// `sweep.csv`: one row per (reading, base, method). Axis columns left
/// empty mean the base's value.
pub fn sweep_csv(res: &SweepResults, spec: &SweepSection, scores: &[ReadingScore]) -> String {
    let cols = axis_columns(res);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "reading,{}{}base,problem,method,runs,mean_best,std_best,median_best,min_best,max_best,paper_value,log10_ratio,ref_minus_mean,ref_minus_se,ref_minus_p_wilcoxon,reading_fit",
        header_cols(&cols),
        if cols.is_empty() { "" } else { "," }
    );
    for (ri, per_base) in res.finals.iter().enumerate() {
        let axes = axis_cells(res, &cols, ri);
        for (bi, b) in res.bases.iter().enumerate() {
            let reference = b.methods.iter().position(|m| *m == spec.reference);
            for (mi, m) in b.methods.iter().enumerate() {
                let v = &per_base[bi][mi];
                let d = Describe::of(v);
                let paper = b.paper.get(m).copied();
                let ratio = paper.map(|p| (d.mean.max(1e-300) / p).log10());
                let pr: Option<Paired> = match reference {
                    Some(r) if r != mi => Some(paired(&per_base[bi][r], v)),
                    _ => None,
                };
                let _ = writeln!(
                    s,
                    "{},{}{}{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                    csv_field(&res.readings[ri].name),
                    axes,
                    if cols.is_empty() { "" } else { "," },
                    csv_field(&b.label),
                    csv_field(&b.problem),
                    csv_field(m),
                    d.n,
                    num(d.mean),
                    d.std.map(num).unwrap_or_default(),
                    num(d.median),
                    num(d.min),
                    num(d.max),
                    paper.map(num).unwrap_or_default(),
                    ratio.map(num).unwrap_or_default(),
                    pr.map(|p| num(p.mean_diff)).unwrap_or_default(),
                    pr.map(|p| num(p.se)).unwrap_or_default(),
                    pr.map(|p| num(p.p_wilcoxon)).unwrap_or_default(),
                    num(scores[ri].fit),
                );
            }
        }
    }
    s
}

/// `readings.csv`: one row per reading, best fit first.
pub fn readings_csv(res: &SweepResults, spec: &SweepSection, scores: &[ReadingScore]) -> String {
    let cols = axis_columns(res);
    let mut s = String::new();
    let claim_cols: Vec<String> = spec
        .claims
        .iter()
        .flat_map(|c| [csv_field(c.name()), csv_field(&format!("{}_p", c.name()))])
        .collect();
    let _ = writeln!(
        s,
        "rank,reading,{}{}fit,n_fit,claims_held{}{}",
        header_cols(&cols),
        if cols.is_empty() { "" } else { "," },
        if claim_cols.is_empty() { "" } else { "," },
        claim_cols.join(",")
    );
    for (rank, &ri) in ranking(scores).iter().enumerate() {
        let sc = &scores[ri];
        let held = sc.claims.iter().filter(|c| c.0).count();
        let claims: Vec<String> = sc
            .claims
            .iter()
            .flat_map(|(h, p)| [h.to_string(), num(*p)])
            .collect();
        let _ = writeln!(
            s,
            "{},{},{}{}{},{},{}{}{}",
            rank + 1,
            csv_field(&res.readings[ri].name),
            axis_cells(res, &cols, ri),
            if cols.is_empty() { "" } else { "," },
            num(sc.fit),
            sc.n_fit,
            held,
            if claims.is_empty() { "" } else { "," },
            claims.join(",")
        );
    }
    s
}

/// `sensitivity.csv`: for each axis and value, how many readings give the
/// axis that value, their median, mean and best fit. The spread of an
/// axis's median fits says how much that reading moves the fit (the median,
/// because a few readings with exact-zero means have enormous fits).
pub fn sensitivity_csv(res: &SweepResults, scores: &[ReadingScore]) -> String {
    let mut s = String::from("axis,value,readings,median_fit,mean_fit,best_fit,axis_spread\n");
    for col in axis_columns(res) {
        let mut groups: Vec<(String, Vec<f64>)> = Vec::new();
        for (ri, r) in res.readings.iter().enumerate() {
            if let Some((_, v)) = r.overrides.iter().find(|(k, _)| *k == col) {
                let t = value_text(v);
                let fit = scores[ri].fit;
                match groups.iter_mut().find(|(g, _)| *g == t) {
                    Some((_, fits)) => fits.push(fit),
                    None => groups.push((t, vec![fit])),
                }
            }
        }
        let desc: Vec<Describe> = groups.iter().map(|(_, f)| Describe::of(f)).collect();
        let spread = desc
            .iter()
            .map(|d| d.median)
            .fold(f64::NEG_INFINITY, f64::max)
            - desc.iter().map(|d| d.median).fold(f64::INFINITY, f64::min);
        for ((value, fits), d) in groups.iter().zip(&desc) {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{}",
                csv_field(&col),
                csv_field(value),
                fits.len(),
                num(d.median),
                num(d.mean),
                num(d.min),
                num(spread)
            );
        }
    }
    s
}
/// The reading names of a `readings.csv` (written by [`readings_csv`]),
/// best fit first (its order).
pub fn ranked_readings(path: &Path) -> Result<Vec<String>> {
    let mut rd =
        csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    let c = rd
        .headers()?
        .iter()
        .position(|h| h == "reading")
        .with_context(|| format!("{}: no column `reading`", path.display()))?;
    let mut out = Vec::new();
    for (i, rec) in rd.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: line {}", path.display(), i + 2))?;
        out.push(rec.get(c).unwrap_or("").to_string());
    }
    Ok(out)
}

/// The confirmation's readings (`nepso sweep --confirm`): `base`, then the
/// first `top` readings of an earlier `readings.csv` (ranked by fit there).
pub fn confirm_readings(path: &Path, top: usize) -> Result<Vec<String>> {
    let mut names = vec!["base".to_string()];
    for name in ranked_readings(path)? {
        if names.len() > top {
            break;
        }
        if !names.contains(&name) {
            names.push(name);
        }
    }
    Ok(names)
}

/// Write an in-memory sweep's tables into `out`: `sweep.csv`,
/// `readings.csv` and `sensitivity.csv`.
pub fn write_files(
    out: &Path,
    res: &SweepResults,
    spec: &SweepSection,
    scores: &[ReadingScore],
) -> Result<()> {
    // Under the sweep folder's lock, atomically.
    let _lock = crate::experiment::lock::FolderLock::acquire(out)?;
    let write = |file: &str, text: String| -> Result<()> {
        crate::experiment::store::write_atomic(&out.join(file), text.as_bytes())
    };
    write("sweep.csv", sweep_csv(res, spec, scores))?;
    write("readings.csv", readings_csv(res, spec, scores))?;
    write("sensitivity.csv", sensitivity_csv(res, scores))
}
