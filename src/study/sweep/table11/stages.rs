//! The Table 11 screen's next stages: the paper-fit copies of the best
//! single readings and the pairs of the best ones, printed by `nepso sweep
//! --next-stage`.

use super::score::{ranking, ReadingScore};
use crate::experiment::scenario::{method_path, INTERPRETATION};
use crate::optim::Profile;
use crate::study::sweep::folders::FolderReading;
use crate::study::sweep::spec::RankBy;
use std::fmt::Write as _;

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
        .map(|(k, val)| (format!("{INTERPRETATION}.{k}"), val))
        .collect();
    v.push((
        method_path("variant1", "alpha"),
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
