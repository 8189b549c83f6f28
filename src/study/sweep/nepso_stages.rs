//! The later stages of the screen of NEPSO's own open points (the
//! design was fixed before the runs in docs/study-cpg.md, "NEPSO's
//! own open points on the robot"): from the walk ranking of the readings
//! finished so far,
//!
//! * stage 2: the [`STAGE2_TOP`] best readings with each of the other
//!   bandwidths of [`BANDWIDTHS`];
//! * stage 3: the [`STAGE3_TOP`] best readings of stages 1–2 with K =
//!   [`STAGE3_K`];
//! * then the confirmation's readings on block C
//!   (`scenarios/cpg-study/nepso-confirm.toml`): the [`CONFIRM_FITTING`]
//!   best with a Tables 6–9 fit of at most [`TABLE69_FIT_MARK`], and the
//!   best regardless of fit if it is not among them (`base` is the
//!   confirmation's own base reading).
//!
//! The cases are printed as `[[sweep.cases]]` TOML (`nepso sweep ...
//! --next-stage`) and pasted into the sweep file unchanged. A reading is
//! described by its effective NEPSO fields (not by its overrides), so
//! `base` is treated like any other reading.

use super::folders::FolderReading;
use super::spec::RankBy;
use super::table11::{ranking, ReadingScore, TABLE69_FIT_MARK};
use crate::experiment::budget::TABLE10_K;
use crate::experiment::scenario::{method_path, option_path};
use crate::optim::options::{Bandwidth, EBest, NepsoRule, Sampling, WhenFull};
use crate::optim::{Algorithm, OptionName, SwarmOptions};
use std::fmt::Write as _;

/// How many stage-1 readings get the other bandwidths.
pub(crate) const STAGE2_TOP: usize = 8;
/// How many readings of stages 1–2 get K = [`STAGE3_K`].
pub(crate) const STAGE3_TOP: usize = 12;
/// Stage 3's K (Table 10's is [`TABLE10_K`], the screen's until stage 3).
pub(crate) const STAGE3_K: usize = 30;
/// How many readings with a Tables 6–9 fit of at most
/// [`TABLE69_FIT_MARK`] the confirmation takes.
pub(crate) const CONFIRM_FITTING: usize = 3;
/// The screen's bandwidths: `fixed` h values, then the two rules.
pub(crate) const BANDWIDTHS: [(Bandwidth, f64); 6] = [
    (Bandwidth::Fixed, 0.05),
    (Bandwidth::Fixed, 0.1),
    (Bandwidth::Fixed, 0.2),
    (Bandwidth::Fixed, 0.4),
    (Bandwidth::Scott, 0.1),
    (Bandwidth::Silverman, 0.1),
];

/// One reading's NEPSO fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NepsoFields {
    /// `sampling`.
    pub sampling: Sampling,
    /// `bandwidth`.
    pub bandwidth: Bandwidth,
    /// `bandwidth_h` (read with `fixed` only).
    pub h: f64,
    /// `e_best`.
    pub e_best: EBest,
    /// `when_full` (the rule pair: `keep_eq18` goes with `eq18`,
    /// `switch_eq17` with `eq17_plus_ebest`).
    pub when_full: WhenFull,
    /// `nepso_rule`.
    pub rule: NepsoRule,
    /// NEPSO's K.
    pub k: usize,
}

fn label<T: serde::Serialize>(v: &T) -> String {
    match toml::Value::try_from(v) {
        Ok(toml::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(_) => String::new(),
    }
}

impl NepsoFields {
    /// The fields of a reading's scenario (`None` without NEPSO).
    pub(crate) fn of(r: &FolderReading) -> Option<Self> {
        let m = r
            .methods
            .iter()
            .find(|m| m.config.algorithm == Algorithm::Nepso)?;
        let o: &SwarmOptions = &r.exp.scenario().interpretation;
        Some(NepsoFields {
            sampling: o.sampling,
            bandwidth: o.bandwidth,
            h: o.bandwidth_h,
            e_best: o.e_best,
            when_full: o.when_full,
            rule: o.nepso_rule,
            k: m.config.k.unwrap_or(crate::optim::config::TABLE5_K),
        })
    }

    /// The bandwidth's part of a name: `fixed0.1`, `scott`, `silverman`.
    pub(crate) fn bandwidth_label(&self) -> String {
        match self.bandwidth {
            Bandwidth::Fixed => format!("fixed{}", self.h),
            b => label(&b),
        }
    }

    /// The reading's name: `sampling-bandwidth-e_best-when_full`, plus
    /// `-kK` when K is not Table 10's [`TABLE10_K`].
    pub(crate) fn name(&self) -> String {
        let mut n = format!(
            "{}-{}-{}-{}",
            label(&self.sampling),
            self.bandwidth_label(),
            label(&self.e_best),
            label(&self.when_full)
        );
        if self.k != TABLE10_K {
            let _ = write!(n, "-k{}", self.k);
        }
        n
    }

    /// The case as `[[sweep.cases]]` TOML.
    pub(crate) fn case(&self) -> String {
        let mut s = format!(
            "\n[[sweep.cases]]\nname = {}\n",
            toml::Value::from(self.name())
        );
        let text = |v: String| toml::Value::from(v);
        let fields = [
            (OptionName::Sampling, text(label(&self.sampling))),
            (OptionName::Bandwidth, text(label(&self.bandwidth))),
            (OptionName::BandwidthH, toml::Value::Float(self.h)),
            (OptionName::EBest, text(label(&self.e_best))),
            (OptionName::WhenFull, text(label(&self.when_full))),
            (OptionName::NepsoRule, text(label(&self.rule))),
        ];
        for (o, v) in fields {
            let _ = writeln!(s, "{} = {v}", toml::Value::from(option_path(o)));
        }
        if self.k != TABLE10_K {
            let key = toml::Value::from(method_path("nepso", "k"));
            let _ = writeln!(s, "{key} = {}", self.k);
        }
        s
    }
}

/// Whether the screen's last stage (K = [`STAGE3_K`]) is in the sweep: then
/// [`next_stage`] prints the confirmation's cases, which need the readings'
/// Tables 6–9 fits in the scores.
pub(crate) fn last_stage_is_in(readings: &[FolderReading]) -> bool {
    readings
        .iter()
        .filter_map(NepsoFields::of)
        .any(|f| f.k != TABLE10_K)
}

/// The next stage's cases from the ranking of the finished readings; after
/// the last stage, the confirmation's cases (see [`confirmation`]).
pub(crate) fn next_stage(readings: &[FolderReading], scores: &[ReadingScore]) -> String {
    let fields = |name: &str| {
        readings
            .iter()
            .find(|r| r.spec.name == name)
            .and_then(NepsoFields::of)
    };
    let all: Vec<NepsoFields> = readings.iter().filter_map(NepsoFields::of).collect();
    let ranked: Vec<NepsoFields> = ranking(scores, RankBy::WalkShape)
        .into_iter()
        .filter_map(|i| fields(&scores[i].reading))
        .collect();
    let stage1 =
        |f: &NepsoFields| (f.bandwidth, f.h) == (Bandwidth::Fixed, 0.1) && f.k == TABLE10_K;
    let mut s = String::new();
    if last_stage_is_in(readings) {
        s.push_str(&confirmation(readings, scores));
    } else if all.iter().any(|f| !stage1(f)) {
        let _ = writeln!(
            s,
            "# Stage 3 of the NEPSO screen (`nepso sweep ... --next-stage`): K = {STAGE3_K} for \
             the {STAGE3_TOP} best of {} readings of stages 1-2.",
            ranked.len()
        );
        for f in ranked.iter().take(STAGE3_TOP) {
            s.push_str(&NepsoFields { k: STAGE3_K, ..*f }.case());
        }
    } else {
        let _ = writeln!(
            s,
            "# Stage 2 of the NEPSO screen (`nepso sweep ... --next-stage`): the other \
             bandwidths for the {STAGE2_TOP} best of {} stage-1 readings.",
            ranked.len()
        );
        for f in ranked.iter().filter(|f| stage1(f)).take(STAGE2_TOP) {
            for &(bandwidth, h) in BANDWIDTHS.iter() {
                if (bandwidth, h) == (f.bandwidth, f.h) {
                    continue;
                }
                s.push_str(&NepsoFields { bandwidth, h, ..*f }.case());
            }
        }
    }
    s
}

/// The indices into `scores` that the confirmation takes, in the order
/// [`confirmation`] prints them, each with why: `"fit"` or `"best
/// regardless of fit"`.
pub(crate) fn confirmation_picks(scores: &[ReadingScore]) -> Vec<(usize, &'static str)> {
    let order = ranking(scores, RankBy::WalkShape);
    let fits = |i: usize| scores[i].table69_fit.is_some_and(|f| f <= TABLE69_FIT_MARK);
    let mut picked: Vec<(usize, &'static str)> = order
        .iter()
        .copied()
        .filter(|&i| fits(i))
        .take(CONFIRM_FITTING)
        .map(|i| (i, "fit"))
        .collect();
    if let Some(&first) = order.first() {
        if !picked.iter().any(|&(i, _)| i == first) {
            picked.push((first, "best regardless of fit"));
        }
    }
    picked
}

/// The confirmation's cases, by the rule written before the screen ran
/// (docs/study-cpg.md, "The protocol"): in the walk ranking, the
/// [`CONFIRM_FITTING`] best readings whose Tables 6–9 fit is at most
/// [`TABLE69_FIT_MARK`], then the best regardless of fit if it is not among
/// them. `base` is never printed: the confirmation sweep runs it as its own
/// base reading. A reading without a computed fit counts as not fitting.
pub(crate) fn confirmation(readings: &[FolderReading], scores: &[ReadingScore]) -> String {
    let order = ranking(scores, RankBy::WalkShape);
    let picked = confirmation_picks(scores);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The confirmation's readings (`nepso sweep ... --next-stage` after stage 3), from \
         the walk ranking of {} readings: the {CONFIRM_FITTING} best with table69_fit <= \
         {TABLE69_FIT_MARK}, and the best regardless of fit; `base` is the confirmation's own.",
        scores.len()
    );
    for (i, why) in picked {
        let r = &scores[i];
        let rank = order.iter().position(|&j| j == i).map_or(0, |p| p + 1);
        let fit = r
            .table69_fit
            .map_or_else(|| "none".to_string(), |f| format!("{f:.3}"));
        let _ = write!(
            s,
            "\n# rank {rank} ({why}): `{}`, walk_shape {:.3}, table69_fit {fit}",
            r.reading,
            r.walk_shape()
        );
        if r.reading == "base" {
            s.push_str(" -- the confirmation's base reading\n");
            continue;
        }
        match readings
            .iter()
            .find(|x| x.spec.name == r.reading)
            .and_then(NepsoFields::of)
        {
            Some(f) => s.push_str(&f.case()),
            None => s.push_str(" -- no NEPSO in this reading\n"),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_cases_spell_the_fields() {
        let f = NepsoFields {
            sampling: Sampling::AroundEntries,
            bandwidth: Bandwidth::Fixed,
            h: 0.05,
            e_best: EBest::PerParticle,
            when_full: WhenFull::SwitchEq17,
            rule: NepsoRule::Eq17PlusEbest,
            k: 10,
        };
        assert_eq!(
            f.name(),
            "around_entries-fixed0.05-per_particle-switch_eq17"
        );
        let g = NepsoFields {
            bandwidth: Bandwidth::Silverman,
            k: 30,
            ..f
        };
        assert_eq!(
            g.name(),
            "around_entries-silverman-per_particle-switch_eq17-k30"
        );
        let case = g.case();
        assert!(
            case.contains("\"interpretation.bandwidth\" = \"silverman\""),
            "{case}"
        );
        assert!(case.contains("\"interpretation.nepso_rule\" = \"eq17_plus_ebest\""));
        assert!(case.contains("\"methods.nepso.k\" = 30"));
        // The case parses back as a TOML table with the same fields.
        let t: toml::Table = toml::from_str(&case.replace("[[sweep.cases]]", "")).unwrap();
        assert_eq!(t["interpretation.bandwidth_h"].as_float(), Some(0.05));
    }

    fn score(name: &str, fit: Option<f64>) -> ReadingScore {
        ReadingScore {
            reading: name.into(),
            fields: String::new(),
            profile: "custom".into(),
            methods: Vec::new(),
            table69_fit: fit,
        }
    }

    #[test]
    fn the_confirmation_takes_three_fitting_readings_and_the_leader() {
        // No runs: every key of the ranking ties, so it is by name (a, b, ...).
        let scores = vec![
            score("d", Some(0.2)),
            score("a", Some(0.5)),
            score("c", None),
            score("b", Some(0.3)),
            score("f", Some(0.1)),
            score("e", Some(TABLE69_FIT_MARK)),
        ];
        let names = |p: Vec<(usize, &str)>| -> Vec<(String, String)> {
            p.into_iter()
                .map(|(i, w)| (scores[i].reading.clone(), w.to_string()))
                .collect()
        };
        // b, d and e fit (0.35 is in); f fits but ranks fourth; a leads
        // without fitting; c has no fit and does not count as fitting.
        assert_eq!(
            names(confirmation_picks(&scores)),
            [
                ("b", "fit"),
                ("d", "fit"),
                ("e", "fit"),
                ("a", "best regardless of fit")
            ]
            .map(|(a, b)| (a.to_string(), b.to_string()))
        );
        // A fitting leader is not taken twice.
        let fitting: Vec<ReadingScore> = scores.iter().skip(3).cloned().collect();
        let picks = confirmation_picks(&fitting);
        assert_eq!(picks.len(), 3);
        assert!(picks.iter().all(|&(_, w)| w == "fit"));
    }
}
