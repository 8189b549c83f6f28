//! The screen's CSV tables: the score table and the power table.

use super::score::{ranking, ReadingScore};
use crate::experiment::csv_text::{field, num, opt};
use crate::stats::{fisher_detectable_rate, Describe};
use crate::study::sweep::spec::RankBy;
use std::fmt::Write as _;

/// The score table: one row per (reading, method), readings in rank order.
pub fn table_csv(scores: &[ReadingScore], rank: RankBy) -> String {
    let mut s = String::from(
        "rank,reading,fields,profile,method,seeds,eq28_runs,median_final,mean_final,min_final,max_final,\
         first_eq28_generation_median,best_torso_x,best_s_max,paper_value,fisher_p,mannwhitney_p,\
         mcnemar_p,shape,baselines_under_eq27,table11_fit,walk_runs,walk_shape,fisher_walk_p,\
         table69_fit\n",
    );
    for (place, &i) in ranking(scores, rank).iter().enumerate() {
        let r = &scores[i];
        for m in &r.methods {
            let d = Describe::of(&m.finals());
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                place + 1,
                field(&r.reading),
                field(&r.fields),
                r.profile,
                field(&m.method),
                m.runs.len(),
                m.eq28_runs(),
                num(d.median),
                num(d.mean),
                num(d.min),
                num(d.max),
                opt(m.first_eq28_median()),
                opt(m.best_gait.map(|g| g.0)),
                opt(m.best_gait.map(|g| g.1)),
                opt(m.paper),
                opt(r.fisher_p(m)),
                opt(r.mannwhitney_p(m)),
                opt(r.mcnemar_p(m)),
                num(r.shape()),
                r.baselines_under_eq27(),
                num(r.table11_fit()),
                m.walk_runs(),
                num(r.walk_shape()),
                opt(r.fisher_walk_p(m)),
                opt(r.table69_fit),
            );
        }
    }
    s
}

/// The power of `n` against `n` seeds: per PSO eq. 28 rate `p0`, the
/// smallest NEPSO rate detected by the one-sided Fisher test at p < 0.05
/// with probability 0.8, as CSV (`seeds,p0,p1_detectable,difference`).
pub fn power_csv(n: usize) -> String {
    let mut s = String::from("seeds,p0,p1_detectable,difference\n");
    for k in 0..=10 {
        let p0 = f64::from(k) / 20.0;
        let p1 = fisher_detectable_rate(n as u64, n as u64, p0, 0.05, 0.8);
        let _ = writeln!(
            s,
            "{n},{p0},{},{}",
            opt(p1),
            opt(p1.map(|p| ((p - p0) * 1000.0).round() / 1000.0))
        );
    }
    s
}
