//! Number formatting and ranking shared by every table of the report.

/// `x` with 4 significant digits: fixed notation for `1e-3 <= |x| < 1e5`,
/// scientific (`1.234e-5`) otherwise; `0`, `inf`, `-inf`, `NaN` as such.
/// One rule for every cell, so columns compare at a glance.
pub(crate) fn sig4(x: f64) -> String {
    if x.is_nan() {
        return "NaN".to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        // Digits after the point so that 4 significant digits remain; the
        // exponent is taken after rounding (9.99995 -> "10.00", not "9.9999").
        let rounded: f64 = format!("{x:.3e}").parse().unwrap_or(x);
        let exp = rounded.abs().log10().floor() as i32;
        let decimals = (3 - exp).max(0) as usize;
        format!("{rounded:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// An optional number: [`sig4`], or `–` when absent.
pub(crate) fn opt4(x: Option<f64>) -> String {
    x.map(sig4).unwrap_or_else(|| "–".to_string())
}

/// Competition ranks ("1224") of `values`, smaller is better: equal values
/// share the best rank of their group, the next value skips the shared
/// places. NaN ranks last (after every number), NaNs tie with each other.
pub(crate) fn competition_ranks(values: &[f64]) -> Vec<usize> {
    // (is NaN, value) ordered lexicographically: every number before NaN.
    let less = |w: f64, v: f64| match (w.is_nan(), v.is_nan()) {
        (false, true) => true,
        (true, _) => false,
        (false, false) => w < v,
    };
    values
        .iter()
        .map(|&v| values.iter().filter(|&&w| less(w, v)).count() + 1)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sig4_cases() {
        assert_eq!(sig4(0.0), "0");
        assert_eq!(sig4(1.0), "1.000");
        assert_eq!(sig4(23.71134), "23.71");
        assert_eq!(sig4(0.00233984), "0.002340");
        assert_eq!(sig4(9.99995), "10.00");
        assert_eq!(sig4(2219.701), "2220");
        assert_eq!(sig4(0.0002), "2.000e-4");
        assert_eq!(sig4(-1.5e7), "-1.500e7");
        assert_eq!(sig4(f64::INFINITY), "inf");
    }

    #[test]
    fn ranks_with_ties_and_nan() {
        assert_eq!(competition_ranks(&[3.0, 1.0, 1.0, 2.0]), vec![4, 1, 1, 3]);
        assert_eq!(
            competition_ranks(&[f64::NAN, 1.0, f64::INFINITY]),
            vec![3, 1, 2]
        );
    }
}
