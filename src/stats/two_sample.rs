//! Two independent samples (unpaired seeds: one method's runs against
//! another's on the same seed block): Fisher's exact test of two success
//! counts, the Mann–Whitney U test of two samples of values, and the power
//! of the Fisher design.
//!
//! Every p-value here is exact: Fisher's by summing the hypergeometric
//! tail in integers, Mann–Whitney's by counting the subsets of the pooled
//! mid-ranks (the permutation distribution conditional on the ties), so
//! small samples (2–20 seeds) get the true p-value, not an approximation.

/// `n` choose `k`, exact in `u128` for the sizes used here (n ≤ 120);
/// `None` when it would overflow.
pub fn choose(n: u64, k: u64) -> Option<u128> {
    if k > n {
        return Some(0);
    }
    let k = k.min(n - k);
    let mut c: u128 = 1;
    for i in 0..k {
        // c * (n - i) / (i + 1) is exact at every step (a binomial coefficient).
        c = c.checked_mul(u128::from(n - i))? / u128::from(i + 1);
    }
    Some(c)
}

/// One-sided Fisher exact test: the probability, with the margins fixed,
/// that the first group has `a` or more successes, when group 1 has `a` of
/// `n1` and group 2 `b` of `n2`. Small p: group 1's success rate is higher.
///
/// `P(X >= a)` with X hypergeometric (N = n1 + n2, K = a + b successes,
/// n1 draws): `sum_{x >= a} C(K, x) C(N - K, n1 - x) / C(N, n1)`.
/// Panics if `a > n1` or `b > n2` (counts come from the samples) or if
/// `n1 + n2 > 120` (exact integers would overflow; not a size this
/// project uses).
pub fn fisher_exact_greater(a: u64, n1: u64, b: u64, n2: u64) -> f64 {
    assert!(a <= n1 && b <= n2, "a count larger than its sample");
    let n = n1 + n2;
    assert!(
        n <= 120,
        "Fisher's exact test: samples too large ({n} > 120)"
    );
    let k = a + b;
    let total = choose(n, n1).expect("n <= 120 fits");
    let mut tail: u128 = 0;
    for x in a..=k.min(n1) {
        let ways = choose(k, x).expect("fits") * choose(n - k, n1 - x).expect("fits");
        tail += ways;
    }
    (tail as f64 / total as f64).min(1.0)
}

/// One-sided Mann–Whitney U test that `x` tends to be larger than `y`:
/// the exact permutation p-value `P(R >= r_obs)` of the rank sum R of
/// `x`'s values among the pooled, mid-ranked sample (ties share their
/// average rank; the distribution is conditional on them). Also returns
/// U = r_obs − n1 (n1 + 1) / 2, the number of (x, y) pairs with x > y plus
/// half the ties. NaN values are ranked below everything (a failed run).
///
/// Returns `(U, p)`; `p = 1` when a sample is empty. Samples up to 200
/// values in all (the counts are kept as `f64`, exact up to 2^53 and
/// accurate to rounding beyond).
pub fn mann_whitney_greater(x: &[f64], y: &[f64]) -> (f64, f64) {
    let (n1, n2) = (x.len(), y.len());
    if n1 == 0 || n2 == 0 {
        return (f64::NAN, 1.0);
    }
    let n = n1 + n2;
    assert!(n <= 200, "Mann–Whitney: samples too large ({n} > 200)");
    let key = |v: f64| if v.is_nan() { f64::NEG_INFINITY } else { v };
    let mut pooled: Vec<(f64, bool)> = x
        .iter()
        .map(|&v| (key(v), true))
        .chain(y.iter().map(|&v| (key(v), false)))
        .collect();
    pooled.sort_by(|p, q| p.0.total_cmp(&q.0));
    // Twice the mid-ranks, so that they are integers.
    let mut rank2 = vec![0usize; n];
    let mut i = 0;
    while i < n {
        let mut j = i + 1;
        while j < n && pooled[j].0 == pooled[i].0 {
            j += 1;
        }
        // Ranks i+1 ..= j share (i + 1 + j) / 2; twice that is an integer.
        for r in &mut rank2[i..j] {
            *r = i + 1 + j;
        }
        i = j;
    }
    let observed: usize = (0..n).filter(|&k| pooled[k].1).map(|k| rank2[k]).sum();
    // ways[k][s]: subsets of size k of the pooled items with 2 × rank sum s.
    let max_sum: usize = rank2.iter().sum();
    let mut ways = vec![vec![0.0f64; max_sum + 1]; n1 + 1];
    ways[0][0] = 1.0;
    for &r in &rank2 {
        for k in (1..=n1).rev() {
            let (lower, upper) = ways.split_at_mut(k);
            let (from, to) = (&lower[k - 1], &mut upper[0]);
            for s in (r..=max_sum).rev() {
                to[s] += from[s - r];
            }
        }
    }
    let all: f64 = ways[n1].iter().sum();
    let tail: f64 = ways[n1][observed..].iter().sum();
    let u = observed as f64 / 2.0 - (n1 * (n1 + 1)) as f64 / 2.0;
    (u, (tail / all).min(1.0))
}

/// The probability that the one-sided Fisher test of `n1` trials at success
/// rate `p1` against `n2` trials at rate `p0` gives p < `alpha`: the power
/// of the design, by summing over every pair of outcomes.
pub fn fisher_power(n1: u64, p1: f64, n2: u64, p0: f64, alpha: f64) -> f64 {
    let binom = |n: u64, p: f64, k: u64| -> f64 {
        choose(n, k).expect("fits") as f64 * p.powi(k as i32) * (1.0 - p).powi((n - k) as i32)
    };
    let mut power = 0.0;
    for a in 0..=n1 {
        let pa = binom(n1, p1, a);
        if pa == 0.0 {
            continue;
        }
        for b in 0..=n2 {
            if fisher_exact_greater(a, n1, b, n2) < alpha {
                power += pa * binom(n2, p0, b);
            }
        }
    }
    power
}

/// The smallest rate `p1 >= p0` (on a grid of 0.001) at which
/// [`fisher_power`] reaches `target`; `None` if even `p1 = 1` does not.
pub fn fisher_detectable_rate(n1: u64, n2: u64, p0: f64, alpha: f64, target: f64) -> Option<f64> {
    let start = (p0 * 1000.0).round() as u32;
    (start..=1000)
        .map(|k| f64::from(k) / 1000.0)
        .find(|&p1| fisher_power(n1, p1, n2, p0, alpha) >= target)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choose_by_hand() {
        assert_eq!(choose(5, 2), Some(10));
        assert_eq!(choose(40, 20), Some(137_846_528_820));
        assert_eq!(choose(3, 5), Some(0));
        assert_eq!(choose(6, 0), Some(1));
    }

    #[test]
    fn fisher_by_hand() {
        // 3 of 3 against 0 of 3: only the observed table has X >= 3:
        // C(3,3) C(3,0) / C(6,3) = 1/20.
        assert!((fisher_exact_greater(3, 3, 0, 3) - 0.05).abs() < 1e-15);
        // 2 of 4 against 1 of 4: K = 3, N = 8:
        // (C(3,2) C(5,2) + C(3,3) C(5,1)) / C(8,4) = (30 + 5) / 70 = 0.5.
        assert!((fisher_exact_greater(2, 4, 1, 4) - 0.5).abs() < 1e-15);
        // 5 of 20 against 0 of 20: C(20,5) / C(40,5) = 15504 / 658008.
        let p = fisher_exact_greater(5, 20, 0, 20);
        assert!((p - 15504.0 / 658_008.0).abs() < 1e-15, "{p}");
        // 4 of 20 against 0 of 20 is not enough at 0.05: 4845 / 91390.
        let p = fisher_exact_greater(4, 20, 0, 20);
        assert!((p - 4845.0 / 91_390.0).abs() < 1e-15, "{p}");
        // No successes at all: p = 1; group 1 worse: p near 1.
        assert_eq!(fisher_exact_greater(0, 20, 0, 20), 1.0);
        assert!(fisher_exact_greater(0, 20, 10, 20) > 0.999);
    }

    #[test]
    fn mann_whitney_by_hand() {
        // x = [3, 4] above y = [1, 2]: U = 4, and only 1 of the C(4,2) = 6
        // rank pairs reaches the observed sum 3 + 4: p = 1/6.
        let (u, p) = mann_whitney_greater(&[3.0, 4.0], &[1.0, 2.0]);
        assert_eq!(u, 4.0);
        assert!((p - 1.0 / 6.0).abs() < 1e-15);
        // A tie: x = [2, 3], y = [1, 2]. Mid-ranks 1, 2.5, 2.5, 4; x's sum
        // 6.5; the pairs' sums 3.5, 3.5, 5, 5, 6.5, 6.5: p = 2/6; U = 3.5.
        let (u, p) = mann_whitney_greater(&[2.0, 3.0], &[1.0, 2.0]);
        assert_eq!(u, 3.5);
        assert!((p - 1.0 / 3.0).abs() < 1e-15);
        // The other way round every subset sum is >= the smallest: p = 1.
        let (u, p) = mann_whitney_greater(&[1.0, 2.0], &[3.0, 4.0]);
        assert_eq!((u, p), (0.0, 1.0));
        // All equal: every subset has the same sum, p = 1.
        assert_eq!(mann_whitney_greater(&[5.0; 3], &[5.0; 3]).1, 1.0);
        // x = 1..=5 above y = 6..=10 reversed: the extreme of C(10,5) = 252.
        let x: Vec<f64> = (6..=10).map(f64::from).collect();
        let y: Vec<f64> = (1..=5).map(f64::from).collect();
        let (u, p) = mann_whitney_greater(&x, &y);
        assert_eq!(u, 25.0);
        assert!((p - 1.0 / 252.0).abs() < 1e-15);
        // A NaN (failed run) ranks lowest.
        let (_, p) = mann_whitney_greater(&[1.0], &[f64::NAN]);
        assert!((p - 0.5).abs() < 1e-15);
    }

    #[test]
    fn fisher_power_by_hand() {
        // p0 = 0: the PSOs never succeed, so the test rejects iff NEPSO has
        // at least 5 of 20 (5 gives 0.0236, 4 gives 0.053, above):
        // power = P(Bin(20, p1) >= 5).
        let p1 = 0.3f64;
        let below: f64 = (0..5)
            .map(|k| {
                choose(20, k).unwrap() as f64 * p1.powi(k as i32) * (1.0 - p1).powi(20 - k as i32)
            })
            .sum();
        let pw = fisher_power(20, p1, 20, 0.0, 0.05);
        assert!((pw - (1.0 - below)).abs() < 1e-12, "{pw}");
        // No difference: the power is the size, at most alpha.
        assert!(fisher_power(20, 0.4, 20, 0.4, 0.05) <= 0.05);
        assert!((fisher_power(20, 1.0, 20, 0.0, 0.05) - 1.0).abs() < 1e-12);
        // The detectable rate against p0 = 0 lies where that power crosses 0.8.
        let r = fisher_detectable_rate(20, 20, 0.0, 0.05, 0.8).unwrap();
        assert!(fisher_power(20, r, 20, 0.0, 0.05) >= 0.8);
        assert!(fisher_power(20, r - 0.001, 20, 0.0, 0.05) < 0.8);
    }
}
