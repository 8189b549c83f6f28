//! The paper's Table 12 (NEPSO's best CPG parameters, 21 values printed to
//! 6 decimals in Table 2's row order) and the plausible ways of reading
//! them onto this project's parameter vector. Table 2's row labels are
//! garbled, so which value drives what is itself an interpretation
//! (`docs/interpretations/biped.md`, "Table 12 mappings").

use super::params::ParamSpace;
use std::f64::consts::PI;

/// Table 12 as printed, in Table 2's order (`ParamSpace` names 0..21).
pub const PRINTED: [f64; 21] = [
    0.024135, 0.0, 0.0, 0.011863, -0.878168, -0.030273, 0.114678, 0.079189, 0.872256, 0.066414,
    0.010830, -0.039831, 0.020860, 0.146311, 0.035207, -0.062312, 0.279817, 0.001000, 0.068465,
    0.007761, 0.014332,
];

/// Table 13 (the phase parameters) has no values in the text: 0.5 each.
pub const GAMMA: f64 = 0.5;

/// A reading of Table 12's 21 values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Table12Mapping {
    /// The values onto Table 2's rows as grouped in `params.rs`.
    Printed,
    /// The knee's sign convention reversed (the paper's knee may flex
    /// positive: its printed offset +0.146 lies outside −π/2..0): knee
    /// offset, left and right negated.
    KneeFlipped,
    /// The tonic inputs c printed in units of π (Table 2 gives their ranges
    /// in π): every `*_c` times π.
    CTimesPi,
    /// Both of the above.
    CTimesPiKneeFlipped,
    /// Each group's "left" and "right" values exchanged.
    LeftRightSwapped,
}

impl Table12Mapping {
    /// Every mapping, in a fixed order.
    pub const ALL: [Table12Mapping; 5] = [
        Table12Mapping::Printed,
        Table12Mapping::KneeFlipped,
        Table12Mapping::CTimesPi,
        Table12Mapping::CTimesPiKneeFlipped,
        Table12Mapping::LeftRightSwapped,
    ];

    /// Its name in CSVs.
    pub fn name(self) -> &'static str {
        match self {
            Table12Mapping::Printed => "printed",
            Table12Mapping::KneeFlipped => "knee_flipped",
            Table12Mapping::CTimesPi => "c_times_pi",
            Table12Mapping::CTimesPiKneeFlipped => "c_times_pi_knee_flipped",
            Table12Mapping::LeftRightSwapped => "left_right_swapped",
        }
    }

    /// The 26-component vector (the 5 gammas = [`GAMMA`]) in `space`'s
    /// order. Values may lie outside their ranges (Table 12's knee offset
    /// does under `Printed`); the caller evaluates them unchecked.
    pub fn vector(self, space: &ParamSpace) -> Vec<f64> {
        let names = space.names();
        let mut x: Vec<f64> = PRINTED.to_vec();
        x.resize(names.len(), GAMMA);
        let at = |n: &str| names.iter().position(|m| m == n).expect("a Table 2 name");
        let flip_knee = matches!(
            self,
            Table12Mapping::KneeFlipped | Table12Mapping::CTimesPiKneeFlipped
        );
        let c_pi = matches!(
            self,
            Table12Mapping::CTimesPi | Table12Mapping::CTimesPiKneeFlipped
        );
        if flip_knee {
            for n in ["knee_offset", "knee_left", "knee_right"] {
                x[at(n)] = -x[at(n)];
            }
        }
        if c_pi {
            for (i, n) in names.iter().enumerate() {
                if n.ends_with("_c") {
                    x[i] *= PI;
                }
            }
        }
        if self == Table12Mapping::LeftRightSwapped {
            for g in super::params::GROUPS {
                let (l, r) = (at(&format!("{g}_left")), at(&format!("{g}_right")));
                x.swap(l, r);
            }
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpg::Tau1Range;

    #[test]
    fn printed_matches_the_gait_file_order() {
        let s = ParamSpace::new(Tau1Range::Paper);
        let x = Table12Mapping::Printed.vector(&s);
        assert_eq!(x.len(), 26);
        assert_eq!(x[s.index("knee_offset").unwrap()], 0.146311);
        assert_eq!(x[s.index("ankle2_offset").unwrap()], 0.014332);
        assert_eq!(x[s.index("gamma_knee").unwrap()], 0.5);
        let k = Table12Mapping::KneeFlipped.vector(&s);
        assert_eq!(k[s.index("knee_offset").unwrap()], -0.146311);
        let c = Table12Mapping::CTimesPi.vector(&s);
        assert_eq!(c[s.index("hip2_c").unwrap()], 0.114678 * PI);
        assert_eq!(c[s.index("hip2_left").unwrap()], 0.079189);
        let w = Table12Mapping::LeftRightSwapped.vector(&s);
        assert_eq!(w[s.index("hip_left").unwrap()], -0.030273);
        // Every mapping is a different vector.
        for (i, a) in Table12Mapping::ALL.iter().enumerate() {
            for b in &Table12Mapping::ALL[i + 1..] {
                assert_ne!(a.vector(&s), b.vector(&s), "{a:?} {b:?}");
            }
        }
    }
}
