//! The Table 11 screen's ranking as Markdown (the scores:
//! [`crate::study::sweep::table11`]).

use crate::stats::Describe;
use crate::study::sweep::spec::RankBy;
use crate::study::sweep::table11::{ranking, ReadingScore, TABLE69_FIT_MARK};
use std::fmt::Write as _;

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
