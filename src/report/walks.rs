//! The walk table of `nepso report --walks` as Markdown (the score:
//! [`crate::study::walks`]).

use crate::stats::two_sample::fisher_exact_greater;
use crate::study::sweep::table11::WALK_METRES;
use crate::study::walks::MethodWalks;
use std::fmt::Write as _;

/// The largest pooled sample [`fisher_exact_greater`] takes.
const FISHER_MAX_N: usize = 120;

/// The table of `rows` and the one-sided Fisher tests of their walk counts
/// (the row walks more often than the column), as Markdown.
pub fn walks_markdown(rows: &[MethodWalks]) -> String {
    let mut s = format!(
        "| # | folder | method | runs | in eq. 28 | walks (torso_x + S_max ≥ {WALK_METRES} m) | \
         median torso_x + S_max |\n|---|---|---|---|---|---|---|\n"
    );
    for (i, r) in rows.iter().enumerate() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.2} m |",
            i + 1,
            r.folder,
            r.score.method,
            r.score.runs.len(),
            r.score.eq28_runs(),
            r.score.walk_runs(),
            r.score.median_walk_distance()
        );
    }
    if rows.len() > 1 {
        s.push_str("\nOne-sided Fisher exact test of the walk counts, p that row # walks more often than column #:\n\n|   |");
        for j in 0..rows.len() {
            let _ = write!(s, " {} |", j + 1);
        }
        s.push_str("\n|---|");
        s.push_str(&"---|".repeat(rows.len()));
        s.push('\n');
        for (i, a) in rows.iter().enumerate() {
            let _ = write!(s, "| {} |", i + 1);
            for (j, b) in rows.iter().enumerate() {
                if i == j {
                    s.push_str(" – |");
                } else if a.score.runs.len() + b.score.runs.len() > FISHER_MAX_N {
                    s.push_str(" (n > 120) |");
                } else {
                    let (a, b) = (&a.score, &b.score);
                    let p = fisher_exact_greater(
                        a.walk_runs() as u64,
                        a.runs.len() as u64,
                        b.walk_runs() as u64,
                        b.runs.len() as u64,
                    );
                    let _ = write!(s, " {p:.3} |");
                }
            }
            s.push('\n');
        }
    }
    s
}
