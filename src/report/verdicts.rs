//! "What reproduces": each claim of the paper, the committed full result
//! that tests it (its folder and number) and the verdict, computed from the
//! committed CSVs of `results/` every time it is printed (`nepso report
//! --verdicts`, and at the end of `nepso reproduce`), so the table cannot
//! drift from them. The rules that turn numbers into verdicts are the
//! studies' own, fixed before their runs (docs/study-numerical.md,
//! docs/study-cpg.md).

use super::load::{load_folder, CsvTable};
use crate::study::sweep::table11::{TABLE69_FIT_MARK, WALK_METRES};
use anyhow::Result;
use std::fmt::Write as _;
use std::path::Path;

/// The significance level of the pre-registered tests.
const ALPHA: f64 = 0.05;

/// One claim and what the committed results say of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The paper's claim.
    pub claim: String,
    /// The committed result: its file, relative to the results folder.
    pub source: String,
    /// The numbers read from it.
    pub measured: String,
    /// The verdict.
    pub verdict: String,
}

fn missing(claim: &str, source: &str) -> Verdict {
    Verdict {
        claim: claim.into(),
        source: source.into(),
        measured: "no committed result".into(),
        verdict: "–".into(),
    }
}

fn p_text(p: Option<f64>) -> String {
    match p {
        Some(p) if p < 0.001 => "p < 0.001".into(),
        Some(p) => format!("p = {p:.3}"),
        None => "p –".into(),
    }
}

/// The numerical study's claims, from its confirmation block: `base` is
/// the literal profile, rank 1 the paper-fit one.
fn numerical(results: &Path, out: &mut Vec<Verdict>) -> Result<()> {
    const FILE: &str = "study/confirmation/readings.csv";
    let claims = [
        ("Tables 6 and 8: the printed means", ""),
        (
            "Table 6: NEPSO has the best mean on Rosenbrock",
            "rosenbrock_nepso_best",
        ),
        (
            "Table 7: NEPSO and variant 3 solve Sphere",
            "sphere_nepso_and_v3_solve",
        ),
        (
            "Table 8: NEPSO has the best mean on Griewank",
            "griewank_nepso_best",
        ),
        (
            "Table 9: NEPSO has the best mean on Rastrigin",
            "rastrigin_nepso_best",
        ),
    ];
    let path = results.join(FILE);
    if !path.exists() {
        out.extend(claims.iter().map(|(c, _)| missing(c, FILE)));
        return Ok(());
    }
    let t = CsvTable::load(&path)?;
    let (Some(lit), Some(fit)) = (
        t.rows_where("reading", "base")?.first().copied(),
        t.rows_where("rank", "1")?.first().copied(),
    ) else {
        out.extend(claims.iter().map(|(c, _)| missing(c, FILE)));
        return Ok(());
    };
    let (fl, ff) = (t.num(lit, "fit"), t.num(fit, "fit"));
    let f = |v: Option<f64>| v.map_or("–".into(), |x| format!("{x:.3}"));
    out.push(Verdict {
        claim: claims[0].0.into(),
        source: FILE.into(),
        measured: format!(
            "fit (RMS log10 error over the 10 printed means): literal {}, paper-fit {}",
            f(fl),
            f(ff)
        ),
        verdict: if ff.is_some_and(|x| x <= TABLE69_FIT_MARK) {
            format!("reproduced under the paper-fit reading (fit ≤ {TABLE69_FIT_MARK})")
        } else {
            "not reproduced".into()
        },
    });
    for (claim, col) in &claims[1..] {
        let holds = |row: &[String]| t.text(row, col) == "true";
        let p = |row: &[String]| t.num(row, &format!("{col}_p"));
        let cell = |row: &[String]| {
            let yes = if holds(row) { "yes" } else { "no" };
            match p(row) {
                Some(_) => format!("{yes} ({})", p_text(p(row))),
                None => yes.to_string(),
            }
        };
        out.push(Verdict {
            claim: (*claim).into(),
            source: FILE.into(),
            measured: format!("literal: {}; paper-fit: {}", cell(lit), cell(fit)),
            verdict: match (holds(lit), holds(fit)) {
                (true, true) => "holds under both readings".into(),
                (false, true) => "holds under the paper-fit reading only".into(),
                (true, false) => "holds under the literal reading only".into(),
                (false, false) => "not reproduced".into(),
            },
        });
    }
    Ok(())
}

/// Table 11 from the Table 11 confirmation (block B): the rank-1 reading is
/// the paper-fit robot.
fn table11(results: &Path, out: &mut Vec<Verdict>) -> Result<()> {
    const FILE: &str = "cpg-study/confirmation.csv";
    let claims = [
        "Table 11: NEPSO reaches eq. 28 more reliably than the PSOs",
        "Table 11: only NEPSO reaches eq. 28",
    ];
    let path = results.join(FILE);
    if !path.exists() {
        out.extend(claims.iter().map(|c| missing(c, FILE)));
        return Ok(());
    }
    let t = CsvTable::load(&path)?;
    let rows = t.rows_where("rank", "1")?;
    let Some(nepso) = rows.iter().find(|r| t.text(r, "method") == "NEPSO") else {
        out.extend(claims.iter().map(|c| missing(c, FILE)));
        return Ok(());
    };
    let reading = t.text(nepso, "reading").to_string();
    let seeds = t.text(nepso, "seeds").to_string();
    let count = |r: &[String]| t.text(r, "eq28_runs").to_string();
    let psos: Vec<&&Vec<String>> = rows
        .iter()
        .filter(|r| t.text(r, "method") != "NEPSO")
        .collect();
    let ps: Vec<Option<f64>> = psos.iter().map(|r| t.num(r, "fisher_p")).collect();
    let worst = ps.iter().flatten().copied().fold(0.0, f64::max);
    let all = !ps.is_empty() && ps.iter().all(|p| p.is_some_and(|p| p < ALPHA));
    let counts: Vec<String> = psos.iter().map(|r| count(r)).collect();
    out.push(Verdict {
        claim: claims[0].into(),
        source: FILE.into(),
        measured: format!(
            "`{reading}`, {seeds} seeds: NEPSO {} in eq. 28, the PSOs {} (one-sided Fisher, largest {})",
            count(nepso),
            counts.join(", "),
            p_text(Some(worst))
        ),
        verdict: if all {
            format!("reproduced under `{reading}` (the paper-fit robot)")
        } else {
            "not reproduced".into()
        },
    });
    let shape = t.num(nepso, "shape");
    out.push(Verdict {
        claim: claims[1].into(),
        source: FILE.into(),
        measured: format!(
            "the PSOs reach eq. 28 in {} of {seeds} seeds (shape {})",
            counts.join(", "),
            shape.map_or("–".into(), |s| format!("{s:+.2}"))
        ),
        verdict: if shape == Some(1.0) {
            "reproduced".into()
        } else {
            "not reproduced".into()
        },
    });
    Ok(())
}

/// Fig. 17's order: NEPSO's search ends above every PSO's. From the
/// adoption on block D (docs/study-cpg.md, "Adoption on block D: the
/// decision"): the first candidate, in the rule's fixed sequence, whose
/// NEPSO row passes and decides, with its one-sided Mann–Whitney test (T2)
/// against each PSO; without one, the order is not reproduced.
fn fig17_order(results: &Path, out: &mut Vec<Verdict>) -> Result<()> {
    const CLAIM: &str = "Fig. 17: NEPSO's search ends above every PSO's";
    const FILE: &str = "cpg-study/adoption.csv";
    let path = results.join(FILE);
    if !path.exists() {
        out.push(missing(CLAIM, FILE));
        return Ok(());
    }
    let t = CsvTable::load(&path)?;
    let nepso = t.rows_where("method", "NEPSO")?;
    let adopted = nepso
        .iter()
        .find(|r| t.text(r, "passes") == "yes" && t.text(r, "decides") == "yes");
    let shown = adopted.or(nepso.first());
    let Some(n) = shown else {
        out.push(missing(CLAIM, FILE));
        return Ok(());
    };
    let candidate = t.text(n, "candidate").to_string();
    let psos: Vec<&Vec<String>> = t
        .rows_where("candidate", &candidate)?
        .into_iter()
        .filter(|r| t.text(r, "method") != "NEPSO")
        .collect();
    let median = |r: &[String]| {
        t.num(r, "median_final")
            .map_or("–".into(), |m| format!("{m:.2}"))
    };
    let worst = psos
        .iter()
        .map(|r| t.num(r, "mannwhitney_p"))
        .try_fold(0.0_f64, |w, p| p.map(|p| w.max(p)));
    out.push(Verdict {
        claim: CLAIM.into(),
        source: FILE.into(),
        measured: format!(
            "`{candidate}` (block D, {} seeds): NEPSO's median final {}, the PSOs' {} \
             (one-sided Mann–Whitney, largest {})",
            t.text(n, "seeds"),
            median(n),
            psos.iter()
                .map(|r| median(r))
                .collect::<Vec<_>>()
                .join(", "),
            p_text(worst)
        ),
        verdict: if adopted.is_some() {
            format!(
                "reproduced under the adopted NEPSO reading `{candidate}` (the paper-fit robot)"
            )
        } else {
            "not reproduced: no candidate passes".into()
        },
    });
    Ok(())
}

/// Fig. 17: NEPSO's gait walks (47.9 is a walk of about 1.4 m). From the
/// NEPSO confirmation (block C) when it is committed, else from the
/// paper-fit robot's block-B search.
fn walk(results: &Path, out: &mut Vec<Verdict>) -> Result<()> {
    const CLAIM: &str = "Fig. 17 / Table 11: NEPSO's search walks (47.9)";
    const CONFIRM: &str = "cpg-study/nepso-confirmation.csv";
    const BLOCK_B: &str = "cpg-study/confirmation.csv";
    if results.join(CONFIRM).exists() {
        let t = CsvTable::load(&results.join(CONFIRM))?;
        if let Some(v) = confirmation_verdict(&t, CLAIM, CONFIRM)? {
            out.push(v);
            return Ok(());
        }
    }
    let path = results.join(BLOCK_B);
    if !path.exists() {
        out.push(missing(CLAIM, BLOCK_B));
        return Ok(());
    }
    let t = CsvTable::load(&path)?;
    let rows = t.rows_where("rank", "1")?;
    let Some(n) = rows.iter().find(|r| t.text(r, "method") == "NEPSO") else {
        out.push(missing(CLAIM, BLOCK_B));
        return Ok(());
    };
    let dist = t
        .num(n, "best_torso_x")
        .zip(t.num(n, "best_s_max"))
        .map(|(x, s)| x + s);
    let walks = dist.is_some_and(|d| d >= WALK_METRES);
    let mut measured = format!(
        "`{}`: NEPSO's median {:.2}, best {:.2}, its best gait's torso_x + S_max {}",
        t.text(n, "reading"),
        t.num(n, "median_final").unwrap_or(f64::NAN),
        t.num(n, "max_final").unwrap_or(f64::NAN),
        dist.map_or("–".into(), |d| format!("{d:.2} m"))
    );
    let screen = screen_leader(results)?;
    if let Some(s) = &screen {
        measured.push_str(&format!("; {s}"));
    }
    out.push(Verdict {
        claim: CLAIM.into(),
        source: BLOCK_B.into(),
        measured,
        verdict: match (walks, screen.is_some()) {
            (true, _) => "NEPSO's best gait walks".into(),
            (false, false) => {
                format!("not reproduced: NEPSO's gaits stand (a walk needs ≥ {WALK_METRES} m)")
            }
            (false, true) => format!(
                "not reproduced by the robot's NEPSO: its gaits stand (a walk needs ≥ \
                 {WALK_METRES} m); NEPSO's own readings are screened, not yet confirmed"
            ),
        },
    });
    Ok(())
}

/// One reading of the NEPSO confirmation under the written pass rule
/// (docs/study-cpg.md): NEPSO's walk count above every PSO's with one-sided
/// Fisher p < [`ALPHA`] against each, and a Tables 6–9 fit of at most
/// [`TABLE69_FIT_MARK`].
struct ConfirmedReading {
    rank: usize,
    reading: String,
    walks: String,
    seeds: String,
    pso_walks: Vec<String>,
    /// The largest of the four Fisher p (None if one is missing).
    max_p: Option<f64>,
    fit: Option<f64>,
}

impl ConfirmedReading {
    fn passes(&self) -> bool {
        self.max_p.is_some_and(|p| p < ALPHA) && self.fit.is_some_and(|f| f <= TABLE69_FIT_MARK)
    }
}

/// The Fig. 17 verdict from the confirmation's table: the best-ranked
/// reading that passes, else rank 1. Also said, not decisive: whether the
/// pass holds at `ALPHA / m` (Bonferroni over the table's m readings).
fn confirmation_verdict(t: &CsvTable, claim: &str, source: &str) -> Result<Option<Verdict>> {
    let mut ranks: Vec<usize> = t
        .rows
        .iter()
        .filter_map(|r| t.text(r, "rank").parse().ok())
        .collect();
    ranks.sort_unstable();
    ranks.dedup();
    let mut readings = Vec::new();
    for rank in ranks {
        let rows = t.rows_where("rank", &rank.to_string())?;
        let Some(n) = rows.iter().find(|r| t.text(r, "method") == "NEPSO") else {
            continue;
        };
        let psos: Vec<&&Vec<String>> = rows
            .iter()
            .filter(|r| t.text(r, "method") != "NEPSO")
            .collect();
        let ps: Option<Vec<f64>> = psos.iter().map(|r| t.num(r, "fisher_walk_p")).collect();
        readings.push(ConfirmedReading {
            rank,
            reading: t.text(n, "reading").into(),
            walks: t.text(n, "walk_runs").into(),
            seeds: t.text(n, "seeds").into(),
            pso_walks: psos.iter().map(|r| t.text(r, "walk_runs").into()).collect(),
            max_p: ps
                .filter(|ps| !ps.is_empty())
                .map(|ps| ps.into_iter().fold(0.0, f64::max)),
            fit: t.num(n, "table69_fit"),
        });
    }
    let m = readings.len();
    let Some(r) = readings
        .iter()
        .find(|r| r.passes())
        .or_else(|| readings.first())
    else {
        return Ok(None);
    };
    let mut measured = format!(
        "{} `{}` (rank {} of {m} readings): NEPSO walks in {} of {} seeds, the PSOs in {}; \
         largest Fisher {}; Tables 6–9 fit {}",
        if r.passes() {
            "passing reading"
        } else {
            "best reading"
        },
        r.reading,
        r.rank,
        r.walks,
        r.seeds,
        r.pso_walks.join(", "),
        p_text(r.max_p),
        r.fit.map_or("–".into(), |f| format!("{f:.3}"))
    );
    let verdict = if r.passes() {
        let strict = r.max_p.is_some_and(|p| p < ALPHA / m as f64);
        let _ = write!(
            measured,
            "; at {ALPHA}/{m} (Bonferroni over the readings) it {}",
            if strict { "holds" } else { "does not hold" }
        );
        "reproduced under that NEPSO reading".to_string()
    } else {
        format!("not reproduced: none of the {m} readings passes")
    };
    Ok(Some(Verdict {
        claim: claim.into(),
        source: source.into(),
        measured,
        verdict,
    }))
}

/// The leader of the screen of NEPSO's readings (block A), while its
/// confirmation is not committed: "screen (block A): `reading` walks in
/// a of n seeds, Tables 6–9 fit f".
fn screen_leader(results: &Path) -> Result<Option<String>> {
    const SCREEN: &str = "cpg-study/nepso-readings.csv";
    if !results.join(SCREEN).exists() {
        return Ok(None);
    }
    let t = CsvTable::load(&results.join(SCREEN))?;
    let rows = t.rows_where("rank", "1")?;
    let Some(n) = rows.iter().find(|r| t.text(r, "method") == "NEPSO") else {
        return Ok(None);
    };
    Ok(Some(format!(
        "screen of NEPSO's readings ({SCREEN}, block A): the leader `{}` walks in {} of {} seeds, \
         Tables 6–9 fit {}",
        t.text(n, "reading"),
        t.text(n, "walk_runs"),
        t.text(n, "seeds"),
        t.num(n, "table69_fit")
            .map_or("–".into(), |f| format!("{f:.3}"))
    )))
}

/// The time claim (Table 8: NEPSO 3.5 times canonical PSO), from the
/// paper-fit profile's Griewank run (wall-clock, a shared machine).
fn time(results: &Path, out: &mut Vec<Verdict>) -> Result<()> {
    const CLAIM: &str = "Table 8: NEPSO takes more time than the PSOs (3.5× canonical)";
    const DIR: &str = "paper-fit/table8-griewank";
    if !results.join(DIR).join("summary.csv").exists() {
        out.push(missing(CLAIM, DIR));
        return Ok(());
    }
    let f = load_folder(&results.join(DIR))?;
    let t = |m: &str| {
        f.rows
            .iter()
            .find(|r| r.method == m)
            .and_then(|r| r.mean_time_us)
    };
    let ratio = t("NEPSO").zip(t("Canonical PSO")).map(|(a, b)| a / b);
    out.push(Verdict {
        claim: CLAIM.into(),
        source: format!("{DIR}/summary.csv"),
        measured: ratio.map_or("no timing".into(), |r| {
            format!("NEPSO / canonical PSO = {r:.2}× (wall-clock per run)")
        }),
        verdict: match ratio {
            Some(r) if r > 1.0 => "as claimed, qualitatively".into(),
            Some(_) => "not reproduced".into(),
            None => "–".into(),
        },
    });
    Ok(())
}

/// Every verdict, from the committed results under `results`.
pub fn verdicts(results: &Path) -> Result<Vec<Verdict>> {
    let mut v = Vec::new();
    numerical(results, &mut v)?;
    table11(results, &mut v)?;
    fig17_order(results, &mut v)?;
    walk(results, &mut v)?;
    time(results, &mut v)?;
    Ok(v)
}

/// The verdicts as a Markdown table; `link` prefixes each source (the path
/// from the page that shows it to the results folder).
pub fn verdicts_markdown(v: &[Verdict], link: &str) -> String {
    let mut s = String::from(
        "| the paper's claim | committed result | measured | verdict |\n|---|---|---|---|\n",
    );
    for x in v {
        let _ = writeln!(
            s,
            "| {} | [{}]({link}{}) | {} | **{}** |",
            x.claim, x.source, x.source, x.measured, x.verdict
        );
    }
    s
}

/// The verdicts for a terminal: one block per claim.
pub fn verdicts_text(v: &[Verdict], results: &Path) -> String {
    let mut s = format!(
        "What reproduces (the committed full results in {}/, not this run):\n",
        results.display()
    );
    for x in v {
        let _ = writeln!(
            s,
            "  * {}\n      {}: {}\n      -> {}",
            x.claim, x.source, x.measured, x.verdict
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: &[&str]) -> CsvTable {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let mut text =
            String::from("rank,reading,method,seeds,walk_runs,fisher_walk_p,table69_fit\n");
        for r in rows {
            text.push_str(r);
            text.push('\n');
        }
        std::fs::write(&path, text).unwrap();
        CsvTable::load(&path).unwrap()
    }

    /// Rank 1 walks most but fits badly; rank 2 passes; rank 3 fails Fisher.
    fn three() -> Vec<&'static str> {
        vec![
            "1,leader,NEPSO,20,9,,0.500",
            "1,leader,V2,20,1,0.004,",
            "1,leader,V3,20,0,0.001,",
            "2,fits,NEPSO,20,7,,0.300",
            "2,fits,V2,20,1,0.02,",
            "2,fits,V3,20,0,0.004,",
            "3,base,NEPSO,20,2,,0.760",
            "3,base,V2,20,1,0.5,",
            "3,base,V3,20,0,0.24,",
        ]
    }

    #[test]
    fn the_confirmation_verdict_takes_the_best_passing_reading() {
        let v = confirmation_verdict(&table(&three()), "c", "s")
            .unwrap()
            .unwrap();
        assert_eq!(v.verdict, "reproduced under that NEPSO reading");
        assert!(
            v.measured
                .starts_with("passing reading `fits` (rank 2 of 3 readings)"),
            "{}",
            v.measured
        );
        // 0.02 is not below 0.05 / 3.
        assert!(v.measured.ends_with("it does not hold"), "{}", v.measured);
    }

    #[test]
    fn without_a_passing_reading_rank_one_is_reported() {
        let mut rows = three();
        rows[4] = "2,fits,V2,20,1,0.06,";
        let v = confirmation_verdict(&table(&rows), "c", "s")
            .unwrap()
            .unwrap();
        assert_eq!(v.verdict, "not reproduced: none of the 3 readings passes");
        assert!(
            v.measured.starts_with("best reading `leader` (rank 1 of 3"),
            "{}",
            v.measured
        );
        // A missing p counts as no pass.
        let mut rows = three();
        rows[4] = "2,fits,V2,20,1,,";
        let v = confirmation_verdict(&table(&rows), "c", "s")
            .unwrap()
            .unwrap();
        assert!(v.verdict.starts_with("not reproduced"));
    }

    /// An adoption table under `results/cpg-study/adoption.csv` of a temp
    /// folder, and the Fig. 17 order verdict read from it.
    fn order_verdict(rows: &[&str]) -> Verdict {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("cpg-study")).unwrap();
        let mut text = String::from(
            "candidate,method,seeds,eq28_runs,walk_runs,median_final,fisher_p,mannwhitney_p,\
             table69_fit,passes,decides\n",
        );
        for r in rows {
            text.push_str(r);
            text.push('\n');
        }
        std::fs::write(dir.path().join("cpg-study/adoption.csv"), text).unwrap();
        let mut v = Vec::new();
        fig17_order(dir.path(), &mut v).unwrap();
        v.pop().unwrap()
    }

    #[test]
    fn the_order_verdict_is_the_first_adopted_candidate() {
        let rows = [
            "A,V3,30,18,2,22.0,0.002,0.009,0.27,yes,yes",
            "A,NEPSO,30,28,2,27.6,,,0.27,yes,yes",
            "B,V3,30,13,2,1.8,0.003,0.00001,0.27,no,yes",
            "B,NEPSO,30,24,8,33.0,,,0.27,no,yes",
        ];
        let v = order_verdict(&rows);
        assert_eq!(
            v.verdict,
            "reproduced under the adopted NEPSO reading `A` (the paper-fit robot)"
        );
        assert!(
            v.measured.ends_with("NEPSO's median final 27.60, the PSOs' 22.00 (one-sided Mann–Whitney, largest p = 0.009)"),
            "{}",
            v.measured
        );
        // A fails; B passes but decides nothing (the sequence stopped at A).
        let rows = [
            "A,V3,30,18,2,22.0,0.002,0.09,0.27,no,yes",
            "A,NEPSO,30,28,2,27.6,,,0.27,no,yes",
            "B,V3,30,13,2,1.8,0.003,0.00001,0.27,yes,no",
            "B,NEPSO,30,24,8,33.0,,,0.27,yes,no",
        ];
        let v = order_verdict(&rows);
        assert_eq!(v.verdict, "not reproduced: no candidate passes");
        assert!(
            v.measured.starts_with("`A` (block D, 30 seeds)"),
            "{}",
            v.measured
        );
    }
}
