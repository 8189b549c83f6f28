//! One episode: the CPG drives the PD controllers for up to T_pre seconds;
//! the torso and feet are measured after every step.
//!
//! Per step k (time t_k = k dt): targets from the CPG state at t_k; joint
//! angles and rates read; PD torques (eq. 8) clamped and added; one physics
//! step; the CPG advanced to t_{k+1}; the torso height checked. The episode
//! ends at T_pre or at the first step whose torso centre is below y_stable
//! (a fall: T_f is that step's time).

use super::config::{BipedConfig, FallCriterion, Stepper};
use super::fitness::Measurements;
use super::model::{body, joint_torques, Robot, WorldSettings};
use super::trajectory::{Trajectory, TrajectoryRow};
use crate::cpg::{CpgNetwork, CpgParams};
use crate::ode::SurfaceParams;
use serde::{Deserialize, Serialize};

/// Why an episode produced no measurements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
pub enum EpisodeError {
    /// ODE rejected the model or a torque (a wrapper [`crate::ode::OdeError`]).
    #[error("ODE rejected the model: {0}")]
    Rejected(String),
    /// The simulation diverged (a wrapper [`crate::ode::StepError`]).
    #[error("simulation diverged at t = {time} s: {reason}")]
    Diverged {
        /// Simulated time of the failing step.
        time: f64,
        /// The wrapper's message.
        reason: String,
    },
    /// The CPG produced a non-finite target.
    #[error("CPG target not finite at t = {0} s")]
    CpgNotFinite(f64),
    /// A joint came apart by more than `sim.joint_separation_limit`.
    #[error(
        "joints came apart at t = {time} s: joint error {separation} m above the limit {limit} m"
    )]
    Separated {
        /// Simulated time of the step.
        time: f64,
        /// The largest joint error after it (m).
        separation: f64,
        /// `sim.joint_separation_limit` (m).
        limit: f64,
    },
}

impl EpisodeError {
    /// A short tag for Evaluation labels.
    pub fn tag(&self) -> &'static str {
        match self {
            EpisodeError::Rejected(_) => "failed:rejected",
            EpisodeError::Diverged { .. } => "failed:diverged",
            EpisodeError::CpgNotFinite(_) => "failed:cpg",
            EpisodeError::Separated { .. } => "failed:separated",
        }
    }
}

/// World settings from the configuration.
pub fn world_settings(cfg: &BipedConfig) -> WorldSettings {
    let s = &cfg.sim;
    WorldSettings {
        gravity: s.gravity,
        erp: s.erp,
        cfm: s.cfm,
        surface: SurfaceParams {
            mu: s.mu,
            soft_erp: Some(s.soft_erp),
            soft_cfm: Some(s.soft_cfm),
            bounce: None,
            max_contacts: s.max_contacts,
        },
    }
}

/// PD torque of eq. 8 with damping and the limit.
#[inline]
pub fn pd_torque(kp: f64, kv: f64, limit: f64, target: f64, angle: f64, rate: f64) -> f64 {
    (kp * (target - angle) - kv * rate).clamp(-limit, limit)
}

/// Run one episode; `traj`, if given, receives a row every step.
pub fn run_episode(
    cfg: &BipedConfig,
    p: &CpgParams,
    traj: Option<&mut Trajectory>,
) -> Result<Measurements, EpisodeError> {
    run_episode_logged(cfg, p, traj, None)
}

/// [`run_episode`], also logging the per-joint torques applied at every
/// step (for the parity test with the C reference).
pub fn run_episode_logged(
    cfg: &BipedConfig,
    p: &CpgParams,
    mut traj: Option<&mut Trajectory>,
    mut torque_log: Option<&mut Vec<[[f64; 2]; 6]>>,
) -> Result<Measurements, EpisodeError> {
    let spec = cfg.model.spec();
    let mut robot = Robot::build(&spec, &world_settings(cfg))
        .map_err(|e| EpisodeError::Rejected(e.to_string()))?;
    let mut net = CpgNetwork::new(cfg.cpg, *p);
    let dt = cfg.sim.dt;
    warm_up(&mut net, cfg);
    let fall = FallCheck::new(&robot, cfg);
    let steps = (cfg.sim.t_pre / dt).round() as u64;
    let pos = |r: &Robot, b: usize| r.world.position(r.bodies[b]);
    let torso0 = pos(&robot, body::WAIST);
    let lf0 = pos(&robot, body::L_FOOT);
    let rf0 = pos(&robot, body::R_FOOT);
    let mut s_max = (lf0[0] - rf0[0]).abs();
    let mut t_f = 0.0;
    let mut stayed_up = true;
    if let Some(t) = traj.as_deref_mut() {
        let (a, _) = robot.dof_state();
        t.push(TrajectoryRow::capture(&robot, 0.0, a, net.targets(), 0));
    }
    for k in 0..steps {
        let per_joint = control(cfg, &net, &robot, k)?;
        if let Some(log) = torque_log.as_deref_mut() {
            log.push(per_joint);
        }
        robot
            .apply_joint_torques(&per_joint)
            .map_err(|e| EpisodeError::Rejected(e.to_string()))?;
        let time = (k + 1) as f64 * dt;
        advance(&mut robot, cfg, time)?;
        net.step(dt);
        let lf = pos(&robot, body::L_FOOT);
        let rf = pos(&robot, body::R_FOOT);
        if let Some(t) = traj.as_deref_mut() {
            let (a, _) = robot.dof_state();
            t.push(TrajectoryRow::capture(
                &robot,
                time,
                a,
                net.targets(),
                robot.world.contact_count(),
            ));
        }
        if fall.fallen(&robot, cfg) {
            stayed_up = false;
            t_f = time;
            break;
        }
        s_max = s_max.max((lf[0] - rf[0]).abs());
        t_f = time;
    }
    let torso = pos(&robot, body::WAIST);
    let lf = pos(&robot, body::L_FOOT);
    let rf = pos(&robot, body::R_FOOT);
    Ok(Measurements {
        torso_x: torso[0] - torso0[0],
        left_foot_x: lf[0] - lf0[0],
        right_foot_x: rf[0] - rf0[0],
        torso_z: torso[2] - torso0[2],
        s_max,
        t_f,
        stayed_up,
    })
}

/// The CPG's warm-up (`cpg.warmup` seconds) before the robot moves.
fn warm_up(net: &mut CpgNetwork, cfg: &BipedConfig) {
    let dt = cfg.sim.dt;
    if cfg.cpg.warmup > 0.0 {
        for _ in 0..(cfg.cpg.warmup / dt).round() as u64 {
            net.step(dt);
        }
    }
}

/// Step `k`'s joint torques: the CPG's targets (scaled by the start-up
/// ramp), PD control (eq. 8) with the torque limit, per joint.
fn control(
    cfg: &BipedConfig,
    net: &CpgNetwork,
    robot: &Robot,
    k: u64,
) -> Result<[[f64; 2]; 6], EpisodeError> {
    let dt = cfg.sim.dt;
    let c = &cfg.control;
    let mut targets = net.targets();
    if c.ramp > 0.0 {
        let f = (k as f64 * dt / c.ramp).min(1.0);
        for t in targets.iter_mut() {
            *t *= f;
        }
    }
    if targets.iter().any(|v| !v.is_finite()) {
        return Err(EpisodeError::CpgNotFinite(k as f64 * dt));
    }
    let (angles, rates) = robot.dof_state();
    let mut torques = [0.0; 10];
    for i in 0..10 {
        torques[i] = pd_torque(c.kp, c.kv, c.torque_limit, targets[i], angles[i], rates[i]);
    }
    Ok(joint_torques(&torques))
}

/// One simulation step to `time`, then the joint-error guard
/// (`sim.joint_separation_limit`, off at 0).
fn advance(robot: &mut Robot, cfg: &BipedConfig, time: f64) -> Result<(), EpisodeError> {
    let dt = cfg.sim.dt;
    let stepped = match cfg.sim.stepper {
        Stepper::World => robot.world.step(dt),
        Stepper::Quick => robot.world.quick_step(dt, cfg.sim.quick_iterations),
    };
    stepped.map_err(|e| EpisodeError::Diverged {
        time,
        reason: e.to_string(),
    })?;
    let limit = cfg.sim.joint_separation_limit;
    if limit > 0.0 {
        let separation = robot.joint_separation();
        if separation > limit {
            return Err(EpisodeError::Separated {
                time,
                separation,
                limit,
            });
        }
    }
    Ok(())
}

/// The fall criterion of `sim.fall`, with what it compares against.
struct FallCheck {
    /// Every body's height at the start (`any_link`).
    heights0: Vec<f64>,
    /// How far the torso stands above `y_stable` at the start.
    margin: f64,
}

impl FallCheck {
    fn new(robot: &Robot, cfg: &BipedConfig) -> Self {
        FallCheck {
            heights0: robot
                .bodies
                .iter()
                .map(|&b| robot.world.position(b)[1])
                .collect(),
            margin: cfg.model.torso_height() - cfg.sim.y_stable,
        }
    }

    /// Whether the robot has fallen now.
    fn fallen(&self, robot: &Robot, cfg: &BipedConfig) -> bool {
        match cfg.sim.fall {
            FallCriterion::Torso => {
                robot.world.position(robot.bodies[body::WAIST])[1] < cfg.sim.y_stable
            }
            FallCriterion::Hip => {
                let hip = 0.5 * (robot.anchor(0)[1] + robot.anchor(3)[1]);
                hip < cfg.sim.y_stable - cfg.model.torso_above_hip
            }
            FallCriterion::AnyLink => robot
                .bodies
                .iter()
                .zip(&self.heights0)
                .any(|(&b, &h0)| robot.world.position(b)[1] < h0 - self.margin),
        }
    }
}
