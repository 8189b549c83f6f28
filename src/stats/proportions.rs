//! Success counts: the exact McNemar test of two methods run on the same
//! seeds (paired runs: run r of both starts from seed r), and the Wilson
//! score interval of one rate, which the Table 11 figure draws.

use super::two_sample::choose;

/// Exact one-sided McNemar test of paired successes: of the seeds where
/// the two methods disagree, `b` went to the first method (it succeeded,
/// the second did not) and `c` to the second. Under the null hypothesis
/// each disagreement is a fair coin, so the p-value is
/// `P(X >= b)` with `X ~ Binomial(b + c, 1/2)`. Small p: the first method
/// succeeds more often on the same seeds. `p = 1` when no seed disagrees.
///
/// Panics if `b + c > 120` (exact integers; not a size this project uses).
pub fn mcnemar_exact_greater(b: u64, c: u64) -> f64 {
    let n = b + c;
    assert!(n <= 120, "McNemar's exact test: {n} discordant pairs > 120");
    if n == 0 {
        return 1.0;
    }
    let tail: u128 = (b..=n).map(|x| choose(n, x).expect("n <= 120 fits")).sum();
    (tail as f64 / 2f64.powi(n as i32)).min(1.0)
}

/// The Wilson score interval of `k` successes in `n` trials at the normal
/// quantile `z` (1.96 for 95 %): `(low, high)`, both in [0, 1]. Unlike the
/// normal interval it is not empty at 0 of n or n of n, which is where the
/// Table 11 rates live. `(0, 1)` when `n = 0`.
pub fn wilson_interval(k: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mcnemar_against_hand_values() {
        // 5 disagreements, all to the first: 1 / 2^5.
        assert_eq!(mcnemar_exact_greater(5, 0), 1.0 / 32.0);
        // 4 of 5 to the first: (C(5,4) + C(5,5)) / 32 = 6 / 32.
        assert_eq!(mcnemar_exact_greater(4, 1), 6.0 / 32.0);
        // All to the second: P(X >= 0) = 1.
        assert_eq!(mcnemar_exact_greater(0, 3), 1.0);
        assert_eq!(mcnemar_exact_greater(0, 0), 1.0);
        // 3 against 3: (C(6,3) + C(6,4) + C(6,5) + C(6,6)) / 64 = 42 / 64.
        assert_eq!(mcnemar_exact_greater(3, 3), 42.0 / 64.0);
    }

    #[test]
    fn wilson_against_hand_values() {
        // 0 of 20 at z = 1.96: low 0, high z^2/n / (1 + z^2/n) = 0.16113...
        let (lo, hi) = wilson_interval(0, 20, 1.96);
        assert_eq!(lo, 0.0);
        let r = 1.96f64 * 1.96 / 20.0;
        assert!((hi - r / (1.0 + r)).abs() < 1e-12, "{hi}");
        assert!((hi - 0.161_13).abs() < 1e-4);
        // 10 of 20: symmetric about 0.5; by hand 0.2993 .. 0.7007.
        let (lo, hi) = wilson_interval(10, 20, 1.96);
        assert!((lo + hi - 1.0).abs() < 1e-12);
        assert!((lo - 0.2993).abs() < 1e-4, "{lo}");
        // n of n mirrors 0 of n.
        let (lo, hi) = wilson_interval(20, 20, 1.96);
        assert_eq!(hi, 1.0);
        assert!((lo - (1.0 - 0.161_13)).abs() < 1e-4);
        assert_eq!(wilson_interval(0, 0, 1.96), (0.0, 1.0));
    }
}
