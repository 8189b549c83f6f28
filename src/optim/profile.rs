//! The two named readings of the optimisers (issue 8's study of Tables
//! 6–9, docs/study-numerical.md), in one place:
//!
//! * [`Profile::Literal`]: the paper as printed, with the documented
//!   defaults for everything it leaves open (variant 1's α = 1.66);
//! * [`Profile::PaperFit`]: the reading that fits Tables 6 and 8 best,
//!   selected on seed block 1001 and confirmed on block 2002 (RMS log10
//!   error 0.293 against the literal's 1.091): asynchronous best updates,
//!   Vmax = half the range, reflecting bounds, uniform initial velocities,
//!   the random swarm as generation 0, NEPSO's eq. 17 plus the e_best term
//!   once its repository is full, and variant 1's α = 0.66.
//!
//! `tests/profiles.rs` checks that each profile is the confirmed sweep
//! reading it names.

use super::options::{
    BoundHandling, InitialSwarm, InitialVelocity, NepsoRule, SwarmOptions, UpdateOrder,
    VelocityClamp, WhenFull,
};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A named reading of the optimisers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Profile {
    /// The paper as printed; the documented defaults elsewhere.
    Literal,
    /// The best confirmed fit to Tables 6 and 8.
    PaperFit,
}

impl Profile {
    /// Both profiles.
    pub const ALL: [Profile; 2] = [Profile::Literal, Profile::PaperFit];

    /// Its name in scenario files: `literal` or `paper-fit`.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Literal => "literal",
            Profile::PaperFit => "paper-fit",
        }
    }

    /// The interpretation options of the profile.
    pub fn options(self) -> SwarmOptions {
        match self {
            Profile::Literal => SwarmOptions::default(),
            Profile::PaperFit => SwarmOptions {
                update: UpdateOrder::Asynchronous,
                velocity_clamp: VelocityClamp::Fraction(0.5),
                bounds: BoundHandling::Reflect,
                initial_velocity: InitialVelocity::Uniform,
                initial_swarm: InitialSwarm::Extra,
                when_full: WhenFull::SwitchEq17,
                nepso_rule: NepsoRule::Eq17PlusEbest,
                ..SwarmOptions::default()
            },
        }
    }

    /// Variant 1's inertia α when a method leaves it out: 1.66 as printed
    /// (literal), 0.66 (paper-fit: the misprint reading that fits Table 8).
    pub fn variant1_alpha(self) -> f64 {
        match self {
            Profile::Literal => 1.66,
            Profile::PaperFit => 0.66,
        }
    }

    /// The profile whose options are exactly `o`, if any.
    pub fn identify(o: &SwarmOptions) -> Option<Profile> {
        Profile::ALL.into_iter().find(|p| p.options() == *o)
    }
}

impl fmt::Display for Profile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Profile {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Profile::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("unknown profile `{s}`; allowed: \"literal\", \"paper-fit\""))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_identify() {
        for p in Profile::ALL {
            assert_eq!(p.name().parse::<Profile>(), Ok(p));
            assert_eq!(Profile::identify(&p.options()), Some(p));
        }
        assert!("paper_fit".parse::<Profile>().is_err());
        let custom = SwarmOptions {
            ring_radius: 2,
            ..SwarmOptions::default()
        };
        assert_eq!(Profile::identify(&custom), None);
    }
}
