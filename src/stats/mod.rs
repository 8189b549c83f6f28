//! Statistics of final best values: the description `summary.csv` prints,
//! and the paired comparison of two methods run on the same seeds
//! (`experiment.seeding = "paired"`): the mean difference, its standard
//! error, and the two-sided Wilcoxon signed-rank p-value; two independent
//! samples in [`two_sample`] (Fisher's exact test, Mann–Whitney U, power);
//! success counts in [`proportions`] (exact McNemar on paired seeds, the
//! Wilson interval).

pub mod proportions;
pub mod two_sample;

pub use proportions::{mcnemar_exact_greater, wilson_interval};

pub use two_sample::{
    fisher_detectable_rate, fisher_exact_greater, fisher_power, mann_whitney_greater,
};

/// Mean, sample standard deviation, median, min and max of a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Describe {
    /// Sample size.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1); `None` for n < 2.
    pub std: Option<f64>,
    /// Median (mean of the two middle values for even n).
    pub median: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

impl Describe {
    /// Describe `values` (NaN for an empty sample).
    pub fn of(values: &[f64]) -> Self {
        let n = values.len();
        if n == 0 {
            return Describe {
                n,
                mean: f64::NAN,
                std: None,
                median: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
            };
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let std = (n > 1).then(|| {
            (values.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt()
        });
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            (v[n / 2 - 1] + v[n / 2]) / 2.0
        };
        Describe {
            n,
            mean,
            std,
            median,
            min: v[0],
            max: v[n - 1],
        }
    }
}

/// The paired comparison of `a` against `b` (run r of one against run r of
/// the other).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Paired {
    /// Number of pairs.
    pub n: usize,
    /// Mean of `a_r - b_r`.
    pub mean_diff: f64,
    /// Standard error of that mean, `sd / sqrt(n)` (NaN for n < 2).
    pub se: f64,
    /// Two-sided Wilcoxon signed-rank p-value (see [`wilcoxon_signed_rank`]).
    pub p_wilcoxon: f64,
}

/// Compare `a` with `b` pair by pair. Panics if the lengths differ (a
/// programming error: pairs come from the same runs).
pub fn paired(a: &[f64], b: &[f64]) -> Paired {
    assert_eq!(a.len(), b.len(), "paired samples need equal lengths");
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let desc = Describe::of(&d);
    let n = d.len();
    Paired {
        n,
        mean_diff: desc.mean,
        se: desc.std.map_or(f64::NAN, |s| s / (n as f64).sqrt()),
        p_wilcoxon: wilcoxon_signed_rank(&d),
    }
}

/// Two-sided p-value of the Wilcoxon signed-rank test of the differences
/// `d` against a symmetric distribution about 0.
///
/// Zero differences are dropped (Wilcoxon's convention, as SciPy's
/// `zero_method="wilcox"`); tied |d| get average ranks. The statistic W+ is
/// referred to the normal approximation with the tie correction of the
/// variance and a continuity correction of 0.5:
/// `z = (|W+ - n(n+1)/4| - 0.5) / sqrt(n(n+1)(2n+1)/24 - sum(t^3 - t)/48)`,
/// `p = 2 (1 - Phi(z))`. Good for n >= 20 pairs, the sizes this project
/// uses. Non-finite differences are ranked by their sign as the largest.
/// Returns 1 when no difference is non-zero.
pub fn wilcoxon_signed_rank(d: &[f64]) -> f64 {
    let mut nz: Vec<f64> = d
        .iter()
        .copied()
        .filter(|x| *x != 0.0 && !x.is_nan())
        .collect();
    let n = nz.len();
    if n == 0 {
        return 1.0;
    }
    nz.sort_by(|x, y| x.abs().total_cmp(&y.abs()));
    let mut w_plus = 0.0;
    let mut tie_term = 0.0;
    let mut i = 0;
    while i < n {
        let mut j = i + 1;
        while j < n && nz[j].abs() == nz[i].abs() {
            j += 1;
        }
        // Ranks i+1 ..= j share their average.
        let rank = (i + 1 + j) as f64 / 2.0;
        let t = (j - i) as f64;
        tie_term += t * t * t - t;
        w_plus += rank * nz[i..j].iter().filter(|x| **x > 0.0).count() as f64;
        i = j;
    }
    let nf = n as f64;
    let mean = nf * (nf + 1.0) / 4.0;
    let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - tie_term / 48.0;
    if var <= 0.0 {
        return 1.0;
    }
    let z = ((w_plus - mean).abs() - 0.5).max(0.0) / var.sqrt();
    (2.0 * normal_sf(z)).min(1.0)
}

/// The upper tail `1 - Phi(z)` of the standard normal distribution.
pub fn normal_sf(z: f64) -> f64 {
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// The complementary error function, by the Chebyshev fit of Numerical
/// Recipes (`erfcc`, fractional error below 1.2e-7 everywhere): enough for
/// p-values, which are reported to 3 significant digits.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn describe_by_hand() {
        let d = Describe::of(&[3.0, 1.0, 2.0, 10.0]);
        assert_eq!(d.n, 4);
        assert_eq!(d.mean, 4.0);
        assert_eq!(d.median, 2.5);
        assert_eq!((d.min, d.max), (1.0, 10.0));
        // sum of squares about 4: 1 + 9 + 4 + 36 = 50; 50 / 3.
        assert!((d.std.unwrap() - (50.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(Describe::of(&[5.0]).std, None);
    }

    #[test]
    fn erfc_known_values() {
        // erfc(0) = 1, erfc(1) = 0.157299207..., erfc(-1) = 1.842700792...
        assert!((erfc(0.0) - 1.0).abs() < 2e-7);
        assert!((erfc(1.0) - 0.157_299_207_050_285).abs() < 1e-7);
        assert!((erfc(-1.0) - 1.842_700_792_949_715).abs() < 1e-7);
        // Phi(1.959964) = 0.975.
        assert!((normal_sf(1.959_964) - 0.025).abs() < 1e-6);
    }

    #[test]
    fn wilcoxon_by_hand() {
        // d = 1..=10, all positive: W+ = 55, mean 27.5, var 10*11*21/24 =
        // 96.25; z = (27.5 - 0.5) / 9.8107 = 2.7521; p = 2 (1 - Phi) = 0.00592.
        let d: Vec<f64> = (1..=10).map(f64::from).collect();
        let p = wilcoxon_signed_rank(&d);
        assert!((p - 0.005_92).abs() < 2e-5, "{p}");
        // Symmetric: the p-value of -d is the same.
        assert_eq!(
            p,
            wilcoxon_signed_rank(&d.iter().map(|x| -x).collect::<Vec<_>>())
        );
        // Balanced signs: W+ = 1+4+5+8+9 (=27) vs mean 27.5: p near 1.
        let d = [1.0, -2.0, -3.0, 4.0, 5.0, -6.0, -7.0, 8.0, 9.0, -10.0];
        assert!(wilcoxon_signed_rank(&d) > 0.9);
        // Zeros are dropped; nothing left -> 1.
        assert_eq!(wilcoxon_signed_rank(&[0.0, 0.0]), 1.0);
        // Ties: d = [1, 1, -1, 2, 2, 2]: ranks of |d| = 2,2,2,5,5,5; W+ = 2+2+15 = 19;
        // n = 6, mean 10.5, var = 6*7*13/24 - (24 + 24)/48 = 22.75 - 1 = 21.75;
        // z = (8.5 - 0.5)/4.6637 = 1.7154; p = 0.0863.
        let p = wilcoxon_signed_rank(&[1.0, 1.0, -1.0, 2.0, 2.0, 2.0]);
        assert!((p - 0.0863).abs() < 2e-4, "{p}");
    }

    #[test]
    fn paired_by_hand() {
        let a = [1.0, 2.0, 3.0, 4.0];
        let b = [0.5, 2.5, 1.0, 4.0];
        // d = 0.5, -0.5, 2, 0: mean 0.5; sd = sqrt((0 + 1 + 2.25 + 0.25)/3).
        let p = paired(&a, &b);
        assert_eq!(p.n, 4);
        assert!((p.mean_diff - 0.5).abs() < 1e-15);
        assert!((p.se - (3.5f64 / 3.0).sqrt() / 2.0).abs() < 1e-15);
        assert!(p.p_wilcoxon > 0.0 && p.p_wilcoxon <= 1.0);
    }
}
