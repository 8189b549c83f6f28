//! The Table 11 score of a folder sweep of the biped (the score
//! was fixed before the runs in docs/study-cpg.md, "Table 11 by its own
//! protocol"):
//!
//! * `shape` = NEPSO's fraction of runs whose final best is in eq. 28 (its
//!   branch tag) minus the largest such fraction among the other methods
//!   (Table 11: 1 − 0 = 1);
//! * `baselines_under_eq27` = how many of the other methods have their
//!   median run(s) in eq. 27 (Table 11: 4);
//! * `table11_fit` = RMS of log10(median) − log10(paper) over the methods
//!   with a paper value, a median below [`FIT_FLOOR`] counted as that floor;
//! * ranking: shape, then baselines_under_eq27 (both higher first), then
//!   table11_fit (lower first).
//!
//! Only the runs finished for *every* method of a reading are used, so the
//! methods of a row are compared on the same seeds; the `seeds` column says
//! how many. Per method row it also gives the one-sided Fisher exact test
//! of NEPSO's eq. 28 count against that method's, the one-sided
//! Mann–Whitney test of NEPSO's final values against that method's, and
//! (the seeds being paired) the exact McNemar test of the eq. 28 outcomes
//! seed by seed.
//!
//! By job: `score` (the scores and the ranking), `replay` (a reading's
//! runs from its folders, replayed), `figure` (Fig. 17 and the rate
//! figures' groups), `table` (the CSV tables), `stages` (the screen's
//! next stages). The Markdown table is [`crate::report::table11`].

pub(crate) mod figure;
pub(crate) mod replay;
pub mod score;
pub(crate) mod stages;
pub(crate) mod table;

pub use figure::*;
pub use replay::*;
pub use score::*;
pub use stages::*;
pub use table::*;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::Profile;
    use crate::study::sweep::RankBy;

    fn run(value: f64, eq28: bool) -> RunEnd {
        RunEnd {
            value,
            eq28,
            first_eq28: eq28.then_some(7),
            gait: None,
        }
    }

    fn method(name: &str, nepso: bool, runs: Vec<RunEnd>, paper: f64) -> MethodScore {
        MethodScore {
            method: name.into(),
            is_nepso: nepso,
            runs,
            paper: Some(paper),
            best_gait: None,
        }
    }

    /// A made-up reading: NEPSO 2 of 2 in eq. 28; canonical 1 of 2;
    /// variant 3 none.
    fn reading() -> ReadingScore {
        ReadingScore {
            reading: "r".into(),
            fields: "biped.control.kv=1".into(),
            profile: "literal".into(),
            methods: vec![
                method("C", false, vec![run(3.0, false), run(25.0, true)], 3.0),
                method("V3", false, vec![run(5.0, false), run(6.0, false)], 6.0),
                method("N", true, vec![run(30.0, true), run(50.0, true)], 40.0),
            ],
            table69_fit: None,
        }
    }

    #[test]
    fn walk_groups_count_walks_and_read_the_paper_by_its_value() {
        let mut r = reading();
        r.methods[0].paper = Some(9.3);
        r.methods[2].paper = Some(47.92);
        // NEPSO's second run walks (1.2 m); its first only stands (0.3 m).
        r.methods[2].runs[0].gait = Some((0.2, 0.1));
        r.methods[2].runs[1].gait = Some((0.9, 0.3));
        let g = walk_groups(std::slice::from_ref(&r), 5, RankBy::WalkShape);
        assert_eq!(g.len(), 2);
        let paper: Vec<u64> = g[0].bars.iter().map(|b| b.1).collect();
        assert_eq!(paper, [0, 0, 1]);
        let counts: Vec<(u64, u64)> = g[1].bars.iter().map(|b| (b.1, b.2)).collect();
        assert_eq!(counts, [(0, 2), (0, 2), (1, 2)]);
        // The eq. 28 figure of the same reading counts both NEPSO runs.
        let e = rate_groups(std::slice::from_ref(&r), 5, RankBy::WalkShape);
        assert_eq!(e[1].bars[2].1, 2);
        assert_eq!(PAPER_WALK_ABOVE, 40.0);
    }

    #[test]
    fn scores_by_hand() {
        let r = reading();
        assert_eq!(r.seeds(), 2);
        // 1 - max(0.5, 0).
        assert_eq!(r.shape(), 0.5);
        // C's two median runs are 3 (eq27) and 25 (eq28): not all eq27.
        // V3's are 5 and 6, both eq27: counted.
        assert_eq!(r.baselines_under_eq27(), 1);
        // medians 14, 5.5, 40 against 3, 6, 40.
        let e = [
            (14.0f64.log10() - 3.0f64.log10()),
            (5.5f64.log10() - 6.0f64.log10()),
            0.0,
        ];
        let want = ((e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) / 3.0).sqrt();
        assert!((r.table11_fit() - want).abs() < 1e-15);
        // Fisher: 2 of 2 against 0 of 2 = C(2,2)/C(4,2) = 1/6.
        let v3 = &r.methods[1];
        assert!((r.fisher_p(v3).unwrap() - 1.0 / 6.0).abs() < 1e-15);
        assert!((r.mannwhitney_p(v3).unwrap() - 1.0 / 6.0).abs() < 1e-15);
        assert_eq!(r.fisher_p(&r.methods[2]), None);
        // McNemar, seed by seed: against V3 both seeds go to NEPSO (1/4);
        // against C only seed 0 does (C stood on seed 1 too): 1/2.
        assert_eq!(r.mcnemar_p(v3), Some(0.25));
        assert_eq!(r.mcnemar_p(&r.methods[0]), Some(0.5));
        assert_eq!(r.mcnemar_p(&r.methods[2]), None);
        assert_eq!(r.methods[2].first_eq28_median(), Some(7.0));
        assert_eq!(r.methods[1].first_eq28_median(), None);
    }

    #[test]
    fn a_negative_median_is_floored_and_odd_medians_use_the_middle_run() {
        let mut r = reading();
        r.methods[1].runs = vec![run(-2.0, false), run(-1.0, false), run(30.0, true)];
        assert!(r.methods[1].median_under_eq27());
        let fit = r.table11_fit();
        assert!(fit.is_finite());
        // The middle run in eq. 28: not under eq. 27.
        r.methods[1].runs = vec![run(-2.0, false), run(21.0, true), run(30.0, true)];
        assert!(!r.methods[1].median_under_eq27());
    }

    #[test]
    fn ranking_follows_shape_then_baselines_then_fit() {
        let a = reading();
        let mut b = reading();
        b.reading = "b".into();
        // b: NEPSO 1 of 2: shape 0.
        b.methods[2].runs[0] = run(3.0, false);
        let mut c = reading();
        c.reading = "c".into();
        // c: same shape as a, canonical's median runs both eq27: 2 baselines.
        c.methods[0].runs = vec![run(3.0, false), run(4.0, false)];
        let scores = vec![a, b, c];
        // c has shape 1 (no PSO reached eq. 28) and is first.
        assert_eq!(ranking(&scores, RankBy::Table11Shape), vec![2, 0, 1]);
        let csv = table_csv(&scores, RankBy::Table11Shape);
        let first_row = csv.lines().nth(1).unwrap();
        assert!(first_row.starts_with("1,c,biped.control.kv=1,literal,C,2,0,"));
        assert_eq!(csv.lines().count(), 1 + 3 * 3);
    }

    #[test]
    fn paper_fit_overrides_make_the_profile() {
        let mut t = toml::Table::new();
        let mut alpha = None;
        for (k, v) in paper_fit_overrides() {
            match k.strip_prefix("interpretation.") {
                Some(key) => {
                    t.insert(key.to_string(), v);
                }
                None => alpha = Some((k, v)),
            }
        }
        let o: crate::optim::SwarmOptions = t.try_into().unwrap();
        assert_eq!(o, Profile::PaperFit.options());
        assert_eq!(
            alpha,
            Some(("methods.variant1.alpha".into(), toml::Value::Float(0.66)))
        );
        assert!(is_single("control.kv=1.0"));
        assert!(!is_single("base@paper-fit"));
        assert!(!is_single("a=1+b=2"));
    }

    #[test]
    fn power_table_starts_at_the_hand_value() {
        let csv = power_csv(20);
        let row = csv.lines().nth(1).unwrap();
        let p1: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
        // Against p0 = 0 the test needs 5 of 20: P(Bin(20, p1) >= 5) >= 0.8.
        assert!(p1 > 0.3 && p1 < 0.4, "{p1}");
    }
}
