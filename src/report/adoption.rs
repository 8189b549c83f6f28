//! The adoption's summary as Markdown (its tables and the decision:
//! [`crate::study::sweep::adoption`]).

use crate::stats::Describe;
use crate::study::sweep::adoption::rule::{self, candidate_passes, claims_at_alpha};
use crate::study::sweep::adoption::tables::{candidates, context_rows};
use crate::study::sweep::adoption::Adoption;
use std::fmt::Write as _;

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

fn p_cell(p: Option<f64>) -> String {
    match p {
        Some(p) if p < 0.0001 => "< 0.0001".into(),
        Some(p) => format!("{p:.4}"),
        None => "–".into(),
    }
}

/// The summary: each candidate's table and tests, the functions, the
/// context rows, the decision.
pub fn markdown(a: &Adoption) -> String {
    let mut s = String::new();
    for (name, score) in candidates(a) {
        let Some(score) = score else {
            let _ = writeln!(s, "`{name}`: no finished runs yet\n");
            continue;
        };
        let tests = rule::pso_tests(score);
        let _ = writeln!(
            s,
            "`{name}` ({} of {} seeds): {}\n\n| method | eq. 28 | walks | median final | T1 p (Fisher) | T2 p (Mann–Whitney) | both reject |\n|---|---|---|---|---|---|---|",
            score.seeds(),
            a.runs,
            if candidate_passes(&tests) { "passes" } else { "does not pass" }
        );
        for m in &score.methods {
            let t = tests.iter().find(|t| t.method == m.method);
            let _ = writeln!(
                s,
                "| {} | {}/{} | {} | {:.2} | {} | {} | {} |",
                m.method,
                m.eq28_runs(),
                m.runs.len(),
                m.walk_runs(),
                Describe::of(&m.finals()).median,
                p_cell(t.and_then(|t| t.t1_p)),
                p_cell(t.and_then(|t| t.t2_p)),
                t.map_or("–", |t| yes(t.passes()))
            );
        }
        s.push('\n');
    }
    if !a.fits.is_empty() {
        s.push_str("Tables 6–9 (the functions block):\n\n| reading | fit | claims at p < 0.05 |\n|---|---|---|\n");
        for f in &a.fits {
            let _ = writeln!(
                s,
                "| {} | {:.3} | {} |",
                f.reading,
                f.fit,
                claims_at_alpha(f)
            );
        }
        s.push('\n');
    }
    s.push_str("Context (not in the paper, in no test):\n\n| method | source | seeds | eq. 28 | walks | median final |\n|---|---|---|---|---|---|\n");
    for (source, r) in context_rows(a) {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.2} |",
            r.score.method,
            source,
            r.score.runs.len(),
            r.score.eq28_runs(),
            r.score.walk_runs(),
            Describe::of(&r.score.finals()).median
        );
    }
    let _ = writeln!(
        s,
        "\nDecision: {}",
        a.decision().sentence(&a.spec.first, &a.spec.second)
    );
    s
}
