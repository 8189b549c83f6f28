//! The decision rule of the adoption, as written before the runs
//! (docs/study-cpg.md, "Adoption on block D"): pure functions of the
//! p values, so that the score and `nepso report --verdicts` apply the
//! same rule, and so that it is tested on made-up tables.

use super::super::table11::{ReadingScore, TABLE69_FIT_MARK};
use super::super::table69::FitRow;

/// The level of every test of the protocol.
pub(crate) const ALPHA: f64 = 0.05;

/// A candidate's two tests against one PSO of the same candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct PsoTests {
    /// The PSO's label.
    pub method: String,
    /// T1: one-sided Fisher exact p, NEPSO's eq. 28 count above the PSO's.
    pub t1_p: Option<f64>,
    /// T2: one-sided exact Mann–Whitney p, NEPSO's finals above the PSO's.
    pub t2_p: Option<f64>,
}

fn rejects(p: Option<f64>) -> bool {
    p.is_some_and(|p| p < ALPHA)
}

impl PsoTests {
    /// Both tests reject at [`ALPHA`] (a missing p does not).
    pub fn passes(&self) -> bool {
        rejects(self.t1_p) && rejects(self.t2_p)
    }

    /// The tests that do not reject, in words ("T1 against PSO Variant 3
    /// (p = 0.120)").
    pub fn failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (name, p) in [("T1", self.t1_p), ("T2", self.t2_p)] {
            if !rejects(p) {
                let p = p.map_or("no p".to_string(), |p| format!("p = {p:.3}"));
                out.push(format!("{name} against {} ({p})", self.method));
            }
        }
        out
    }
}

/// The tests of NEPSO against every other method of a candidate's score,
/// in its order.
pub(crate) fn pso_tests(score: &ReadingScore) -> Vec<PsoTests> {
    score
        .methods
        .iter()
        .filter(|m| !m.is_nepso)
        .map(|m| PsoTests {
            method: m.method.clone(),
            t1_p: score.fisher_p(m),
            t2_p: score.mannwhitney_p(m),
        })
        .collect()
}

/// A candidate passes when every test against every PSO rejects (an
/// intersection–union test: no correction).
pub(crate) fn candidate_passes(tests: &[PsoTests]) -> bool {
    !tests.is_empty() && tests.iter().all(PsoTests::passes)
}

/// How many of a fit row's claims hold at p < [`ALPHA`]: a `best` claim
/// when it holds and its largest paired p is below [`ALPHA`]; a `solved`
/// claim (a threshold, no test) when it holds.
pub(crate) fn claims_at_alpha(row: &FitRow) -> usize {
    row.claims
        .iter()
        .filter(|(_, best, holds, p)| *holds && (!*best || *p < ALPHA))
        .count()
}

/// The second candidate passes the functions: its fit is at most
/// [`TABLE69_FIT_MARK`] and at least as many claims hold at p <
/// [`ALPHA`] as under today's profile (`base`) on the same block.
pub(crate) fn functions_pass(candidate: &FitRow, today: &FitRow) -> bool {
    candidate.fit <= TABLE69_FIT_MARK && claims_at_alpha(candidate) >= claims_at_alpha(today)
}

/// What the rule decides.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Decision {
    /// Not every run (or the functions block) is in: nothing is decided.
    Incomplete,
    /// The first candidate fails: nothing changes. The tests that did not
    /// reject.
    Unchanged {
        /// "T1 against PSO Variant 3 (p = 0.120)", ...
        failed: Vec<String>,
    },
    /// Only the first candidate passes: the robot's NEPSO becomes it, the
    /// robot's PSOs keep their fields.
    RobotNepso {
        /// Why the second did not pass ("robot: ...", or "functions").
        second: Vec<String>,
    },
    /// Both pass and the second passes the functions: the second becomes
    /// the profile everywhere.
    OneProfile,
}

/// The fixed sequence: the first candidate at [`ALPHA`]; only if it
/// passes, the second, also at [`ALPHA`], with its functions.
pub(crate) fn decide(first: &[PsoTests], second: &[PsoTests], second_functions: bool) -> Decision {
    if !candidate_passes(first) {
        let failed = if first.is_empty() {
            vec!["no PSO to test against".to_string()]
        } else {
            first.iter().flat_map(PsoTests::failures).collect()
        };
        return Decision::Unchanged { failed };
    }
    let mut why = Vec::new();
    if !candidate_passes(second) {
        why.extend(second.iter().flat_map(PsoTests::failures));
        if second.is_empty() {
            why.push("no PSO to test against".into());
        }
    }
    if !second_functions {
        why.push("the functions (fit or claims)".into());
    }
    if why.is_empty() {
        Decision::OneProfile
    } else {
        Decision::RobotNepso { second: why }
    }
}

impl Decision {
    /// The decision in one sentence, with the candidates' names.
    pub fn sentence(&self, first: &str, second: &str) -> String {
        match self {
            Decision::Incomplete => "not decided: the block is not complete".into(),
            Decision::Unchanged { failed } => format!(
                "`{first}` fails ({}): nothing changes; `{second}` decides nothing",
                failed.join(", ")
            ),
            Decision::RobotNepso { second: why } => format!(
                "`{first}` passes, `{second}` does not ({}): the paper-fit robot's NEPSO becomes \
                 `{first}`'s, the robot's PSOs keep the literal fields",
                why.join(", ")
            ),
            Decision::OneProfile => format!(
                "`{first}` and `{second}` pass, and `{second}` passes the functions: the \
                 paper-fit profile becomes `{second}` everywhere"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(method: &str, t1: f64, t2: f64) -> PsoTests {
        PsoTests {
            method: method.into(),
            t1_p: Some(t1),
            t2_p: Some(t2),
        }
    }

    fn four(worst: (f64, f64)) -> Vec<PsoTests> {
        vec![
            t("Canonical PSO", 0.001, 0.001),
            t("PSO Variant 1", 0.002, 0.0001),
            t("PSO Variant 2", 0.01, 0.02),
            t("PSO Variant 3", worst.0, worst.1),
        ]
    }

    fn fit(value: f64, claims: &[(bool, bool, f64)]) -> FitRow {
        FitRow {
            reading: "r".into(),
            fit: value,
            n_fit: 10,
            claims: claims
                .iter()
                .enumerate()
                .map(|(i, &(best, holds, p))| (format!("c{i}"), best, holds, p))
                .collect(),
        }
    }

    #[test]
    fn a_candidate_passes_only_if_all_eight_tests_reject() {
        assert!(candidate_passes(&four((0.04, 0.049))));
        assert!(!candidate_passes(&four((0.05, 0.01))), "0.05 is not below");
        assert!(!candidate_passes(&four((0.01, 0.2))));
        let mut missing = four((0.01, 0.01));
        missing[0].t2_p = None;
        assert!(!candidate_passes(&missing));
        assert!(!candidate_passes(&[]));
    }

    #[test]
    fn the_sequence_stops_when_the_first_fails() {
        let ok = four((0.01, 0.01));
        let bad = four((0.12, 0.01));
        let d = decide(&bad, &ok, true);
        assert_eq!(
            d,
            Decision::Unchanged {
                failed: vec!["T1 against PSO Variant 3 (p = 0.120)".into()]
            }
        );
        assert!(d.sentence("C1", "C2").contains("C2` decides nothing"));
        assert_eq!(decide(&ok, &ok, true), Decision::OneProfile);
        assert_eq!(
            decide(&ok, &ok, false),
            Decision::RobotNepso {
                second: vec!["the functions (fit or claims)".into()]
            }
        );
        let d = decide(&ok, &four((0.01, 0.3)), true);
        assert_eq!(
            d,
            Decision::RobotNepso {
                second: vec!["T2 against PSO Variant 3 (p = 0.300)".into()]
            }
        );
        assert!(d.sentence("C1", "C2").contains("keep the literal fields"));
    }

    #[test]
    fn the_functions_need_the_fit_and_as_many_claims_as_today() {
        // Today: 2 claims at p < 0.05 (a best at 0.01, the solved one); a
        // best that holds at p = 0.2 does not count.
        let today = fit(
            0.29,
            &[
                (true, true, 0.01),
                (false, true, f64::NAN),
                (true, true, 0.2),
            ],
        );
        assert_eq!(claims_at_alpha(&today), 2);
        let same = fit(
            0.30,
            &[
                (true, true, 0.03),
                (false, true, f64::NAN),
                (true, false, 0.01),
            ],
        );
        assert!(functions_pass(&same, &today));
        let fewer = fit(
            0.30,
            &[
                (true, true, 0.03),
                (false, false, f64::NAN),
                (true, true, 0.06),
            ],
        );
        assert!(!functions_pass(&fewer, &today));
        let far = fit(
            0.351,
            &[
                (true, true, 0.01),
                (false, true, f64::NAN),
                (true, true, 0.01),
            ],
        );
        assert!(!functions_pass(&far, &today));
    }
}
