//! The `[biped]` scenario table. Every field has a documented default, so
//! an empty table is a complete configuration.

use super::fitness::FitnessConfig;
use super::model::ModelConfig;
use crate::cpg::{CpgConfig, Tau1Range};
use serde::{Deserialize, Serialize};

/// The longest episode, in steps (`sim.t_pre / sim.dt`): 1000 s at the
/// default 1 ms step. An evaluation's recorded trajectory holds a row per
/// step (about 0.5 GB at this length), and one episode of it takes minutes.
pub const MAX_EPISODE_STEPS: f64 = 1_000_000.0;

/// The most perturbed copies of one replay (`nepso evaluate --perturb N`)
/// and the most episodes of the robust objective (`biped.robust.episodes`):
/// each copy is a whole episode (about 0.15 s of CPU at the default 10 s),
/// so this is about 25 CPU minutes, and a typo of a few digits is refused
/// instead of running for days.
pub const MAX_COPIES: usize = 10_000;

/// The message when `n` copies are more than [`MAX_COPIES`]: the one
/// check of `--perturb` and `robust.episodes`.
pub fn copies_over(n: usize) -> Option<String> {
    (n > MAX_COPIES).then(|| crate::optim::limits::over(n, MAX_COPIES))
}

/// Which ODE stepper advances the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Stepper {
    /// `dWorldStep`: exact LCP, deterministic.
    #[default]
    World,
    /// `dWorldQuickStep` with `quick_iterations` (<= 8 for determinism).
    Quick,
}

/// Which point must stay above y_stable (the fall criterion; the paper
/// only says the robot must not fall below y_stable "in the y axis
/// direction").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FallCriterion {
    /// The waist's centre below `y_stable` (default).
    #[default]
    Torso,
    /// The midpoint of the two hip joints below `y_stable - torso_above_hip`
    /// (the same standing margin, measured at the hips: tilting the waist
    /// does not count as falling).
    Hip,
    /// Any body's centre (waist, thighs, shanks, feet) more than the standing
    /// margin `torso_height - y_stable` below its initial height.
    AnyLink,
}

/// Whether a value is its type's default (to keep new fields out of the
/// serialised scenario, so content hashes of existing scenarios do not
/// change).
pub(crate) fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// PD control of eq. 8, read as `tau = kp (theta_t - theta) - kv dtheta`
/// (kv >= 0 damps; the paper prints `+ kv dtheta` with its sign open),
/// clamped to `[-torque_limit, torque_limit]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlConfig {
    /// Position gain (N m / rad).
    pub kp: f64,
    /// Velocity gain (N m s / rad), a damping.
    pub kv: f64,
    /// Torque limit (N m).
    pub torque_limit: f64,
    /// Start-up ramp (s): the CPG targets are scaled by `min(1, t / ramp)`,
    /// so the robot starts from its straight standing pose and blends into
    /// the pattern. 0 (default) applies the CPG targets from the first step.
    #[serde(skip_serializing_if = "is_default")]
    pub ramp: f64,
}

impl Default for ControlConfig {
    fn default() -> Self {
        ControlConfig {
            kp: 20.0,
            kv: 0.1,
            torque_limit: 3.0,
            ramp: 0.0,
        }
    }
}

/// Simulation settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Physics step (s); the CPG is integrated with the same step.
    pub dt: f64,
    /// Stepper.
    pub stepper: Stepper,
    /// QuickStep iterations (1..=8: more draws from ODE's global RNG).
    pub quick_iterations: u32,
    /// Gravity magnitude along −y (m/s²).
    pub gravity: f64,
    /// World ERP.
    pub erp: f64,
    /// World CFM.
    pub cfm: f64,
    /// Contact friction coefficient.
    pub mu: f64,
    /// Contact soft ERP.
    pub soft_erp: f64,
    /// Contact soft CFM.
    pub soft_cfm: f64,
    /// Contact points per geom pair.
    pub max_contacts: usize,
    /// T_pre: episode length (s).
    pub t_pre: f64,
    /// y_stable: the torso (waist centre) must stay above this height (m).
    pub y_stable: f64,
    /// Which point must stay above `y_stable` (see [`FallCriterion`]).
    #[serde(skip_serializing_if = "is_default")]
    pub fall: FallCriterion,
    /// The joint-error guard (m): an episode whose largest joint error
    /// ([`crate::biped::model::Robot::joint_separation`]) exceeds it after
    /// a step fails as `failed:separated`, with the failure fitness. 0
    /// (the default) means no check, as before the guard existed, so
    /// existing scenarios and their records are unchanged. At dt = 1 ms the
    /// joints hold; at dt = 5–10 ms the links of good-looking gaits come
    /// apart by decimetres to metres (docs/study-cpg.md), and a limit such
    /// as 0.01 turns those into failures instead of inflated fitness.
    #[serde(skip_serializing_if = "is_default")]
    pub joint_separation_limit: f64,
}

impl SimConfig {
    /// The message when an episode would be longer than
    /// [`MAX_EPISODE_STEPS`] (`t_pre / dt`): the one check of the scenario
    /// files, `nepso evaluate` and the Python package.
    pub fn steps_over(&self) -> Option<String> {
        let steps = self.t_pre / self.dt;
        (self.dt > 0.0 && steps.is_finite() && steps > MAX_EPISODE_STEPS).then(|| {
            format!(
                "t_pre / dt = {} / {} = {steps:.0} steps is above the maximum \
                 {MAX_EPISODE_STEPS} (see the limits in docs/running.md)",
                self.t_pre, self.dt
            )
        })
    }
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt: 0.001,
            stepper: Stepper::World,
            quick_iterations: 8,
            gravity: 9.81,
            erp: 0.2,
            cfm: 1e-5,
            mu: 1.0,
            soft_erp: 0.2,
            soft_cfm: 1e-4,
            max_contacts: 4,
            t_pre: 10.0,
            y_stable: 0.27,
            fall: FallCriterion::Torso,
            joint_separation_limit: 0.0,
        }
    }
}

/// Everything a scenario says about the robot, its simulation, the CPG
/// mapping and the fitness (`[biped]` table, with sub-tables `cpg`,
/// `model`, `control`, `sim`, `fitness`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BipedConfig {
    /// The tau1 search range: `paper` (0.02–0.8) or `narrow` (0.04–0.2).
    pub tau1_range: Tau1Range,
    /// Oscillator constants and the output mapping.
    pub cpg: CpgConfig,
    /// Geometry and masses (Table 1).
    pub model: ModelConfig,
    /// PD control (eq. 8).
    pub control: ControlConfig,
    /// Simulation.
    pub sim: SimConfig,
    /// Weights of eqs. 27–28.
    pub fitness: FitnessConfig,
    /// Run each evaluation in a child process (`crate::sandbox::isolated`);
    /// `false` runs in-process (faster, but an ODE abort ends the process).
    pub isolate: bool,
    /// The robust objective (off by default): a candidate's fitness is the
    /// mean or a quantile over K perturbed episodes.
    #[serde(skip_serializing_if = "is_default")]
    pub robust: RobustConfig,
}

/// How a robust fitness aggregates its K episodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Aggregate {
    /// The mean fitness.
    #[default]
    Mean,
    /// The lower quantile `robust.quantile` (e.g. 0.25), by the nearest-rank
    /// rule on the sorted K values.
    Quantile,
}

/// `[biped.robust]`: the fitness of a candidate x is the mean (or a
/// quantile) of the fitness of K episodes with parameters
/// `clip(x_i (1 + rel z_ki))`. The `z_k` are common random numbers: drawn
/// once from `seed`, the same for every candidate of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobustConfig {
    /// K, the perturbed episodes per candidate; 0 (default) = the nominal
    /// fitness of one episode.
    pub episodes: usize,
    /// R, the relative perturbation.
    pub rel: f64,
    /// Mean or quantile.
    pub aggregate: Aggregate,
    /// The quantile for `aggregate = "quantile"`, in [0, 1].
    pub quantile: f64,
    /// The seed of the common random numbers. A scenario sets it, or the
    /// experiment derives it from the scenario seed.
    pub seed: Option<u64>,
}

impl Default for RobustConfig {
    fn default() -> Self {
        RobustConfig {
            episodes: 0,
            rel: 0.01,
            aggregate: Aggregate::Mean,
            quantile: 0.25,
            seed: None,
        }
    }
}

impl Default for BipedConfig {
    fn default() -> Self {
        BipedConfig {
            tau1_range: Tau1Range::default(),
            cpg: CpgConfig::default(),
            model: ModelConfig::default(),
            control: ControlConfig::default(),
            sim: SimConfig::default(),
            fitness: FitnessConfig::default(),
            isolate: true,
            robust: RobustConfig::default(),
        }
    }
}

impl BipedConfig {
    /// Check every value; the error names the first bad field.
    pub fn validate(&self) -> Result<(), (String, String)> {
        self.model.validate()?;
        self.check_ranges()?;
        self.check_sim()?;
        self.check_cpg_and_control()?;
        self.check_robust_and_fitness()
    }

    /// The numbers that must be positive, non-negative or in [0, 1].
    fn check_ranges(&self) -> Result<(), (String, String)> {
        let s = &self.sim;
        let positive = [
            ("sim.dt", s.dt),
            ("sim.gravity", s.gravity),
            ("sim.t_pre", s.t_pre),
            ("cpg.constants.tau2_ratio", self.cpg.constants.tau2_ratio),
        ];
        for (n, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((n.into(), format!("{v} must be finite and > 0")));
            }
        }
        let non_negative = [
            ("control.kp", self.control.kp),
            ("control.kv", self.control.kv),
            ("control.torque_limit", self.control.torque_limit),
            ("sim.mu", s.mu),
            ("sim.cfm", s.cfm),
            ("sim.soft_cfm", s.soft_cfm),
            ("sim.joint_separation_limit", s.joint_separation_limit),
            ("cpg.constants.beta", self.cpg.constants.beta),
            ("cpg.constants.omega", self.cpg.constants.omega),
            ("cpg.h_c_scale", self.cpg.h_c_scale),
        ];
        for (n, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err((n.into(), format!("{v} must be finite and >= 0")));
            }
        }
        for (n, v) in [("sim.erp", s.erp), ("sim.soft_erp", s.soft_erp)] {
            if !(0.0..=1.0).contains(&v) {
                return Err((n.into(), format!("{v} must lie in [0, 1]")));
            }
        }
        Ok(())
    }

    /// The simulation's step, length, stepper, contacts, y_stable and fall.
    fn check_sim(&self) -> Result<(), (String, String)> {
        let s = &self.sim;
        if s.dt > 0.01 {
            return Err((
                "sim.dt".into(),
                format!("{} s is too coarse (<= 0.01)", s.dt),
            ));
        }
        if let Some(msg) = s.steps_over() {
            return Err(("sim.t_pre".into(), msg));
        }
        if s.stepper == Stepper::Quick && !(1..=8).contains(&s.quick_iterations) {
            return Err((
                "sim.quick_iterations".into(),
                format!(
                    "{} must lie in 1..=8 (more iterations draw from ODE's global RNG: not reproducible)",
                    s.quick_iterations
                ),
            ));
        }
        if !(1..=64).contains(&s.max_contacts) {
            return Err(("sim.max_contacts".into(), "must lie in 1..=64".into()));
        }
        if !(s.y_stable.is_finite() && s.y_stable < self.model.torso_height()) {
            return Err((
                "sim.y_stable".into(),
                format!(
                    "{} must be below the standing torso height {}",
                    s.y_stable,
                    self.model.torso_height()
                ),
            ));
        }
        if s.fall == FallCriterion::Hip
            && s.y_stable - self.model.torso_above_hip >= self.model.hip_height()
        {
            return Err((
                "sim.fall".into(),
                "`hip`: y_stable - torso_above_hip must be below the standing hip height".into(),
            ));
        }
        Ok(())
    }

    /// The CPG's initial state and warm-up, the control's ramp.
    fn check_cpg_and_control(&self) -> Result<(), (String, String)> {
        if !self.cpg.initial_x.is_finite() {
            return Err(("cpg.initial_x".into(), "must be finite".into()));
        }
        for (n, v, max) in [
            ("cpg.warmup", self.cpg.warmup, 100.0),
            ("control.ramp", self.control.ramp, 100.0),
        ] {
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err((n.into(), format!("{v} must lie in [0, {max}] s")));
            }
        }
        Ok(())
    }

    /// The robust objective and the fitness weights.
    fn check_robust_and_fitness(&self) -> Result<(), (String, String)> {
        let r = &self.robust;
        if let Some(msg) = copies_over(r.episodes) {
            return Err(("robust.episodes".into(), msg));
        }
        if !(r.rel.is_finite() && (0.0..=1.0).contains(&r.rel)) {
            return Err(("robust.rel".into(), format!("{} must lie in [0, 1]", r.rel)));
        }
        if !(0.0..=1.0).contains(&r.quantile) {
            return Err((
                "robust.quantile".into(),
                format!("{} must lie in [0, 1]", r.quantile),
            ));
        }
        let f = &self.fitness;
        for (n, v) in [
            ("fitness.w1", f.w1),
            ("fitness.w2", f.w2),
            ("fitness.w3", f.w3),
            ("fitness.w4", f.w4),
            ("fitness.w5", f.w5),
            ("fitness.w6", f.w6),
            ("fitness.c_add", f.c_add),
            ("fitness.failure_fitness", f.failure_fitness),
            (
                "fitness.eq28_min_forward",
                f.eq28_min_forward.unwrap_or(0.0),
            ),
            ("fitness.eq28_min_step", f.eq28_min_step.unwrap_or(0.0)),
        ] {
            if !v.is_finite() {
                return Err((n.into(), "must be finite".into()));
            }
        }
        Ok(())
    }
}
