//! The interpretation options shared by the swarm methods (`[interpretation]`
//! of a scenario): every place where Sections 3–4 of the paper leave the
//! implementation open, as a named field with a documented default (see
//! `docs/interpretations/optim.md`). Pure data: the solvers read it, the
//! configuration layer validates it.

use serde::{Deserialize, Serialize};

/// How a position component that leaves the box is brought back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundHandling {
    /// Clip the position to the box; keep the velocity.
    Clip,
    /// Clip the position and set that velocity component to zero.
    ClipZeroVelocity,
    /// Mirror the position at the bound (repeatedly, so it lands inside)
    /// and reverse that velocity component.
    Reflect,
    /// Redraw that component uniformly in its interval; keep the velocity.
    Random,
}

/// A velocity limit per component, as a fraction of the box width.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ClampRepr", into = "ClampRepr")]
pub enum VelocityClamp {
    /// No limit.
    None,
    /// |v_d| <= fraction * (upper_d - lower_d).
    Fraction(f64),
}

/// Scenario spelling of [`VelocityClamp`]: `"none"` or a positive number.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum ClampRepr {
    Name(String),
    Fraction(f64),
}

impl TryFrom<ClampRepr> for VelocityClamp {
    type Error = String;
    fn try_from(r: ClampRepr) -> Result<Self, String> {
        match r {
            ClampRepr::Name(s) if s == "none" => Ok(VelocityClamp::None),
            ClampRepr::Name(s) => Err(format!(
                "velocity_clamp: got \"{s}\"; allowed: \"none\" or a number > 0 (fraction of the range)"
            )),
            ClampRepr::Fraction(f) if f.is_finite() && f > 0.0 => Ok(VelocityClamp::Fraction(f)),
            ClampRepr::Fraction(f) => Err(format!(
                "velocity_clamp: got {f}; allowed: \"none\" or a finite number > 0"
            )),
        }
    }
}

impl From<VelocityClamp> for ClampRepr {
    fn from(v: VelocityClamp) -> Self {
        match v {
            VelocityClamp::None => ClampRepr::Name("none".into()),
            VelocityClamp::Fraction(f) => ClampRepr::Fraction(f),
        }
    }
}

/// The neighbourhood that defines the local best of eqs. (13) and (15).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Topology {
    /// Ring of particle indices, `ring_radius` neighbours on each side.
    Ring,
    /// Everyone (the local best is then the global best).
    Global,
}

/// How random factors are drawn: per dimension or once per particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RandomDraw {
    /// A fresh factor for every component (phi and |randn| are vectors).
    PerDimension,
    /// One factor per particle and term, shared by its components.
    PerParticle,
}

/// NEPSO kernel bandwidth rule (on coordinates normalised to [0, 1]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bandwidth {
    /// `h = bandwidth_h` in every dimension.
    Fixed,
    /// Scott's rule per dimension on the repository: `sigma_d n^(-1/(d+4))`.
    Scott,
    /// Silverman's rule: `(4/(d+2))^(1/(d+4)) sigma_d n^(-1/(d+4))`.
    Silverman,
}

/// Where NEPSO draws its K positions (eq. 19).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sampling {
    /// Uniform in the search box.
    Uniform,
    /// A random repository entry plus Gaussian noise of the bandwidth, clipped.
    AroundEntries,
    /// Uniform in the bounding box of the repository's entries.
    BoundingBox,
    /// K repository entries drawn uniformly (with replacement): e_best is
    /// then "selected from the experience repository" (Section 4.2) by its
    /// smoothed value, like a tournament selection (Section 4.3).
    Entries,
}

/// Whether e_best is estimated once per generation or per particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EBest {
    /// One set of K samples and one e_best shared by the swarm.
    PerSwarm,
    /// K fresh samples and an e_best for each particle.
    PerParticle,
}

/// What NEPSO does once the repository holds M entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WhenFull {
    /// Keep eq. (18); the repository keeps the last M evaluations (FIFO).
    KeepEq18,
    /// Switch to eq. (17) (the Gaussian swarm) for the rest of the run.
    SwitchEq17,
}

/// Which velocity rule NEPSO uses while the repository is in use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NepsoRule {
    /// Eq. (18) as printed: `|randn| (gbest - X) + |randn| (e_best - X)`.
    Eq18,
    /// Eq. (17) with the e_best term added ("based on ... (17) and the
    /// e_best term is added to it"): `|randn| (pbest - X) + |randn| (gbest - X)
    /// + |randn| (e_best - X)`.
    Eq17PlusEbest,
}

/// Whether the initial (random) swarm uses one generation of the budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialSwarm {
    /// The initial swarm is generation 1: a budget of G means G asks.
    Counts,
    /// The initial swarm is extra: a budget of G means G + 1 asks.
    Extra,
}

/// How the initial velocities are set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialVelocity {
    /// All zero.
    Zero,
    /// Uniform in `[-w_d, w_d] * vfrac` where `vfrac` is the clamp fraction
    /// (or 1 without a clamp) and `w_d` the box width.
    Uniform,
}

/// When the bests are updated: after the whole swarm moved, or after each
/// particle (the classic PSO code of the paper's time).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum UpdateOrder {
    /// Every particle moves from the bests of the previous generation, then
    /// the whole swarm is evaluated (one ask returns all N positions).
    #[default]
    Synchronous,
    /// Kennedy and Eberhart's loop: a particle moves, is evaluated, and
    /// updates its pbest and the gbest (lbest) at once, so later particles
    /// of the same iteration follow the improved bests. One ask returns
    /// ONE position; a generation is N ask/tell pairs.
    Asynchronous,
}

/// Interpretation options shared by the swarm methods of a scenario.
/// Every field has a default, so an empty `[interpretation]` table is valid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SwarmOptions {
    /// Bound handling; default `clip`.
    pub bounds: BoundHandling,
    /// Velocity limit; default `0.2` of the width. Not 0.5 (Vmax = Xmax): with
    /// clipping, a particle on a wall moving at exactly Vmax = half the width
    /// lands exactly on the centre of the box, which is the optimum of
    /// Sphere, Griewank and Rastrigin (an artefact, see the docs).
    pub velocity_clamp: VelocityClamp,
    /// Local-best neighbourhood; default `ring`.
    pub topology: Topology,
    /// Ring neighbours on each side; default 1.
    pub ring_radius: usize,
    /// Per-dimension or per-particle phi and |randn|; default `per_dimension`.
    pub random_draw: RandomDraw,
    /// Initial velocities; default `zero`.
    pub initial_velocity: InitialVelocity,
    /// Initial swarm counts as a generation; default `counts`.
    pub initial_swarm: InitialSwarm,
    /// NEPSO bandwidth rule; default `fixed`.
    pub bandwidth: Bandwidth,
    /// NEPSO fixed bandwidth on normalised coordinates; default 0.1.
    pub bandwidth_h: f64,
    /// NEPSO sampling domain; default `uniform`.
    pub sampling: Sampling,
    /// NEPSO e_best per swarm or per particle; default `per_swarm`.
    pub e_best: EBest,
    /// NEPSO once the repository is full; default `keep_eq18`.
    pub when_full: WhenFull,
    /// NEPSO's velocity rule; default `eq18`.
    pub nepso_rule: NepsoRule,
    /// Synchronous or asynchronous best updates; default `synchronous`.
    /// Left out of the serialisation at its default, so the content hash of
    /// every scenario written before the option existed is unchanged.
    #[serde(skip_serializing_if = "is_synchronous")]
    pub update: UpdateOrder,
}

/// A field of [`SwarmOptions`], by name: what an option error is about. The
/// optimiser knows its options by these names only; the scenario layer
/// spells them as keys of its `[interpretation]` table
/// (`crate::experiment::scenario::option_path` with the `cli` feature).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum OptionName {
    /// [`SwarmOptions::bounds`].
    Bounds,
    /// [`SwarmOptions::velocity_clamp`].
    VelocityClamp,
    /// [`SwarmOptions::topology`].
    Topology,
    /// [`SwarmOptions::ring_radius`].
    RingRadius,
    /// [`SwarmOptions::random_draw`].
    RandomDraw,
    /// [`SwarmOptions::initial_velocity`].
    InitialVelocity,
    /// [`SwarmOptions::initial_swarm`].
    InitialSwarm,
    /// [`SwarmOptions::bandwidth`].
    Bandwidth,
    /// [`SwarmOptions::bandwidth_h`].
    BandwidthH,
    /// [`SwarmOptions::sampling`].
    Sampling,
    /// [`SwarmOptions::e_best`].
    EBest,
    /// [`SwarmOptions::when_full`].
    WhenFull,
    /// [`SwarmOptions::nepso_rule`].
    NepsoRule,
    /// [`SwarmOptions::update`].
    Update,
}

impl OptionName {
    /// Every option, in [`SwarmOptions`]' field order.
    pub const ALL: [OptionName; 14] = [
        OptionName::Bounds,
        OptionName::VelocityClamp,
        OptionName::Topology,
        OptionName::RingRadius,
        OptionName::RandomDraw,
        OptionName::InitialVelocity,
        OptionName::InitialSwarm,
        OptionName::Bandwidth,
        OptionName::BandwidthH,
        OptionName::Sampling,
        OptionName::EBest,
        OptionName::WhenFull,
        OptionName::NepsoRule,
        OptionName::Update,
    ];

    /// Its name as a field (and a serialised key) of [`SwarmOptions`].
    pub fn name(self) -> &'static str {
        match self {
            OptionName::Bounds => "bounds",
            OptionName::VelocityClamp => "velocity_clamp",
            OptionName::Topology => "topology",
            OptionName::RingRadius => "ring_radius",
            OptionName::RandomDraw => "random_draw",
            OptionName::InitialVelocity => "initial_velocity",
            OptionName::InitialSwarm => "initial_swarm",
            OptionName::Bandwidth => "bandwidth",
            OptionName::BandwidthH => "bandwidth_h",
            OptionName::Sampling => "sampling",
            OptionName::EBest => "e_best",
            OptionName::WhenFull => "when_full",
            OptionName::NepsoRule => "nepso_rule",
            OptionName::Update => "update",
        }
    }
}

impl std::fmt::Display for OptionName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

fn is_synchronous(u: &UpdateOrder) -> bool {
    *u == UpdateOrder::Synchronous
}

impl Default for SwarmOptions {
    fn default() -> Self {
        SwarmOptions {
            bounds: BoundHandling::Clip,
            velocity_clamp: VelocityClamp::Fraction(0.2),
            topology: Topology::Ring,
            ring_radius: 1,
            random_draw: RandomDraw::PerDimension,
            initial_velocity: InitialVelocity::Zero,
            initial_swarm: InitialSwarm::Counts,
            bandwidth: Bandwidth::Fixed,
            bandwidth_h: 0.1,
            sampling: Sampling::Uniform,
            e_best: EBest::PerSwarm,
            when_full: WhenFull::KeepEq18,
            nepso_rule: NepsoRule::Eq18,
            update: UpdateOrder::Synchronous,
        }
    }
}

impl SwarmOptions {
    /// Number of asks a budget of `generations` allows.
    pub fn total_asks(&self, generations: usize) -> usize {
        match self.initial_swarm {
            InitialSwarm::Counts => generations,
            InitialSwarm::Extra => generations + 1,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_option_names_are_the_fields_of_swarm_options() {
        let o = SwarmOptions {
            update: UpdateOrder::Asynchronous,
            ..SwarmOptions::default()
        };
        let json = serde_json::to_value(&o).unwrap();
        let keys: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        let mut names: Vec<&str> = OptionName::ALL.iter().map(|o| o.name()).collect();
        let mut sorted = keys.clone();
        sorted.sort_unstable();
        names.sort_unstable();
        assert_eq!(
            names, sorted,
            "a field of SwarmOptions has no OptionName, or the reverse"
        );
    }

    use super::*;

    #[test]
    fn options_parse_from_toml_with_defaults() {
        let o: SwarmOptions = toml::from_str("").unwrap();
        assert_eq!(o, SwarmOptions::default());
        let o: SwarmOptions = toml::from_str(
            "bounds = \"reflect\"\nvelocity_clamp = \"none\"\nsampling = \"around_entries\"\ne_best = \"per_particle\"",
        )
        .unwrap();
        assert_eq!(o.bounds, BoundHandling::Reflect);
        assert_eq!(o.velocity_clamp, VelocityClamp::None);
        assert_eq!(o.sampling, Sampling::AroundEntries);
        assert_eq!(o.e_best, EBest::PerParticle);
        let o: SwarmOptions = toml::from_str("velocity_clamp = 0.2").unwrap();
        assert_eq!(o.velocity_clamp, VelocityClamp::Fraction(0.2));
        assert!(toml::from_str::<SwarmOptions>("velocity_clamp = -1.0").is_err());
        assert!(toml::from_str::<SwarmOptions>("velocity_clamp = \"big\"").is_err());
        assert!(toml::from_str::<SwarmOptions>("bogus = 1").is_err());
        // Round trip through TOML.
        let o = SwarmOptions::default();
        let s = toml::to_string(&o).unwrap();
        assert_eq!(toml::from_str::<SwarmOptions>(&s).unwrap(), o);
    }
}
