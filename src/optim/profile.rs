//! The two named readings of the optimisers (the study of Tables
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
//!
//! A scenario names its profile in its `[interpretation]` table
//! (`profile = "paper-fit"`); [`InterpretationSpec`] is that table as
//! written, and [`InterpretationSpec::resolve`] turns it into the
//! [`SwarmOptions`] in force: the profile's options, then every field set
//! beside it. A scenario that names no profile is literal (so every file
//! written before profiles existed keeps its meaning and its content
//! hash); the library's convenience constructors and the Python package
//! default to [`Profile::default`], paper-fit.

use super::options::{
    Bandwidth, BoundHandling, EBest, InitialSwarm, InitialVelocity, NepsoRule, RandomDraw,
    Sampling, SwarmOptions, Topology, UpdateOrder, VelocityClamp, WhenFull,
};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A named reading of the optimisers.
///
/// The default is [`Profile::PaperFit`]: a user of the optimiser who asks
/// for "NEPSO" gets the reading that reproduces the paper's tables best
/// (docs/interpretations/optim.md, "Profiles"). Scenario files are the
/// exception: one without `profile` is literal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Profile {
    /// The paper as printed; the documented defaults elsewhere.
    Literal,
    /// The best confirmed fit to Tables 6 and 8.
    #[default]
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

/// Declares [`InterpretationSpec`] with one optional field per
/// [`SwarmOptions`] field, and the overlay that copies the fields that are
/// set: one list, so the two cannot drift apart (a field of the spec that
/// `SwarmOptions` lacks does not compile; the reverse fails the test
/// `every_option_can_be_set_beside_a_profile`).
macro_rules! interpretation_spec {
    ($($(#[$doc:meta])* $field:ident: $ty:ty,)*) => {
        /// The `[interpretation]` table as written: an optional `profile`
        /// and any field of [`SwarmOptions`]. The fields set override the
        /// profile's ([`InterpretationSpec::resolve`]).
        #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct InterpretationSpec {
            /// The named reading the other fields start from.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub profile: Option<Profile>,
            $(
                $(#[$doc])*
                #[serde(default, skip_serializing_if = "Option::is_none")]
                pub $field: Option<$ty>,
            )*
        }

        impl InterpretationSpec {
            /// Copy every field that is set onto `o`.
            fn overlay(&self, o: &mut SwarmOptions) {
                $(
                    if let Some(v) = &self.$field {
                        o.$field = v.clone();
                    }
                )*
            }
        }

        /// Every field of `o` set, no profile: the table that spells `o`
        /// out in full (`SwarmOptions` leaves `update` out at its default).
        impl From<&SwarmOptions> for InterpretationSpec {
            fn from(o: &SwarmOptions) -> Self {
                InterpretationSpec {
                    profile: None,
                    $($field: Some(o.$field.clone()),)*
                }
            }
        }
    };
}

interpretation_spec! {
    /// [`SwarmOptions::bounds`].
    bounds: BoundHandling,
    /// [`SwarmOptions::velocity_clamp`].
    velocity_clamp: VelocityClamp,
    /// [`SwarmOptions::topology`].
    topology: Topology,
    /// [`SwarmOptions::ring_radius`].
    ring_radius: usize,
    /// [`SwarmOptions::random_draw`].
    random_draw: RandomDraw,
    /// [`SwarmOptions::initial_velocity`].
    initial_velocity: InitialVelocity,
    /// [`SwarmOptions::initial_swarm`].
    initial_swarm: InitialSwarm,
    /// [`SwarmOptions::bandwidth`].
    bandwidth: Bandwidth,
    /// [`SwarmOptions::bandwidth_h`].
    bandwidth_h: f64,
    /// [`SwarmOptions::sampling`].
    sampling: Sampling,
    /// [`SwarmOptions::e_best`].
    e_best: EBest,
    /// [`SwarmOptions::when_full`].
    when_full: WhenFull,
    /// [`SwarmOptions::nepso_rule`].
    nepso_rule: NepsoRule,
    /// [`SwarmOptions::update`].
    update: UpdateOrder,
}

impl InterpretationSpec {
    /// The profile in force and the options: the named profile (`default`
    /// when the table names none), then every field set beside it.
    pub fn resolve(&self, default: Profile) -> (Profile, SwarmOptions) {
        let profile = self.profile.unwrap_or(default);
        let mut o = profile.options();
        self.overlay(&mut o);
        (profile, o)
    }

    /// Name `profile` unless the table already names one; two different
    /// names are an error (the caller's argument and the table's field
    /// would contradict each other).
    pub fn set_profile(&mut self, profile: Profile) -> Result<(), String> {
        match self.profile {
            Some(p) if p != profile => Err(format!(
                "profile: `{profile}` given, but the interpretation names `{p}`; name it once"
            )),
            _ => {
                self.profile = Some(profile);
                Ok(())
            }
        }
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

    #[test]
    fn every_option_can_be_set_beside_a_profile() {
        // Every field of SwarmOptions, each away from at least one
        // profile's value (so the overlay is seen to copy it).
        let o = SwarmOptions {
            bounds: BoundHandling::Random,
            velocity_clamp: VelocityClamp::Fraction(0.3),
            topology: Topology::Global,
            ring_radius: 3,
            random_draw: RandomDraw::PerParticle,
            initial_velocity: InitialVelocity::Zero,
            initial_swarm: InitialSwarm::Counts,
            bandwidth: Bandwidth::Scott,
            bandwidth_h: 0.25,
            sampling: Sampling::Entries,
            e_best: EBest::PerParticle,
            when_full: WhenFull::KeepEq18,
            nepso_rule: NepsoRule::Eq18,
            update: UpdateOrder::Asynchronous,
        };
        let json = serde_json::to_value(&o).unwrap();
        assert_eq!(
            json.as_object().unwrap().len(),
            14,
            "a field was added: list it"
        );
        let spec: InterpretationSpec = serde_json::from_value(json).unwrap();
        assert_eq!(spec, InterpretationSpec::from(&o));
        for p in Profile::ALL {
            assert_eq!(spec.resolve(p), (p, o.clone()));
            let full = serde_json::to_value(InterpretationSpec::from(&p.options())).unwrap();
            assert_eq!(
                full.as_object().unwrap().len(),
                14,
                "every field, update included"
            );
        }
        // Fields left out keep the profile's value.
        let spec: InterpretationSpec =
            toml::from_str("profile = \"paper-fit\"\nbounds = \"clip\"").unwrap();
        let (p, got) = spec.resolve(Profile::Literal);
        assert_eq!(p, Profile::PaperFit);
        let want = SwarmOptions {
            bounds: BoundHandling::Clip,
            ..Profile::PaperFit.options()
        };
        assert_eq!(got, want);
        assert!(toml::from_str::<InterpretationSpec>("profile = \"paper_fit\"").is_err());
        assert!(toml::from_str::<InterpretationSpec>("bogus = 1").is_err());
    }

    #[test]
    fn a_profile_named_twice_must_agree() {
        let mut s = InterpretationSpec::default();
        assert_eq!(s.resolve(Profile::Literal).0, Profile::Literal);
        s.set_profile(Profile::PaperFit).unwrap();
        s.set_profile(Profile::PaperFit).unwrap();
        assert_eq!(s.resolve(Profile::Literal).0, Profile::PaperFit);
        let e = s.set_profile(Profile::Literal).unwrap_err();
        assert!(
            e.contains("`literal` given") && e.contains("names `paper-fit`"),
            "{e}"
        );
    }
}
