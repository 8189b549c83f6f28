//! The CPG network: a centre oscillator and one oscillator per joint (five
//! per leg), each joint oscillator inhibited by the centre's two neurons
//! mixed by its gamma (eqs. 6–7).
//!
//! Symmetry: the right leg's oscillator of a group is the left one with its
//! two neurons exchanged (gamma → 1 − gamma in eqs. 6–7 and the initial
//! state exchanged), so `x1_right(t) = x2_left(t)` exactly; on the limit
//! cycle that is the left pattern shifted by half a period, i.e. the legs
//! alternate with "the same parameter value symmetrically".
//!
//! Integrator: classical RK4 with step `h` (the physics step by default),
//! the centre's outputs held over the step as the joints' inputs.

use super::oscillator::{rk4_step, MatsuokaConstants, OscState};
use super::params::CpgParams;
use serde::{Deserialize, Serialize};

/// The joints in target order: left leg then right leg, each
/// hip roll, hip pitch, knee, ankle roll, ankle pitch.
pub const JOINTS: [&str; 10] = [
    "l_hip_roll",
    "l_hip_pitch",
    "l_knee",
    "l_ankle_roll",
    "l_ankle_pitch",
    "r_hip_roll",
    "r_hip_pitch",
    "r_knee",
    "r_ankle_roll",
    "r_ankle_pitch",
];

/// How a joint oscillator's neurons become a target angle (eq. 5 and the
/// "left"/"right" rows of Table 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OutputMapping {
    /// `theta = left [x1]+ + right [x2]+ + offset` for both legs (the right
    /// leg's neurons are the mirrored ones). Eq. 5's "+" read literally,
    /// with the two weights deciding the sign.
    #[default]
    NeuronWeights,
    /// `theta_side = gain_side ([x1]+ - [x2]+) + offset`: the usual
    /// Matsuoka output, "left"/"right" as per-side gains.
    SideGainsDifference,
    /// `theta_side = gain_side ([x1]+ + [x2]+) + offset`: eq. 5 as printed.
    SideGainsSum,
}

/// CPG settings that are not searched.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CpgConfig {
    /// tau2/tau1, beta, omega (a nested `constants` table).
    pub constants: MatsuokaConstants,
    /// Output mapping.
    pub output: OutputMapping,
    /// h_c = `h_c_scale` × `center_u01`.
    pub h_c_scale: f64,
    /// Initial x1 of the centre and left-leg oscillators (x2 for the right
    /// leg); all other states start at zero. A nonzero start is needed:
    /// x1 = x2 is an invariant set on which nothing oscillates.
    pub initial_x: f64,
    /// Seconds the network runs on its own before the episode starts (the
    /// CPG's initial state read as "already on its rhythm"); 0 (default)
    /// starts the episode at the initial state above.
    #[serde(skip_serializing_if = "is_zero")]
    pub warmup: f64,
}

impl Default for CpgConfig {
    fn default() -> Self {
        CpgConfig {
            constants: MatsuokaConstants::default(),
            output: OutputMapping::default(),
            h_c_scale: 1.0,
            initial_x: 0.1,
            warmup: 0.0,
        }
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The running network.
#[derive(Debug, Clone)]
pub struct CpgNetwork {
    cfg: CpgConfig,
    p: CpgParams,
    center: OscState,
    /// Left joints 0..5, right joints 5..10 (see [`JOINTS`]).
    joints: [OscState; 10],
}

impl CpgNetwork {
    /// A network at its initial state.
    pub fn new(cfg: CpgConfig, p: CpgParams) -> Self {
        let a = cfg.initial_x;
        let left = OscState {
            x1: a,
            ..OscState::default()
        };
        let right = OscState {
            x2: a,
            ..OscState::default()
        };
        let mut joints = [left; 10];
        for j in joints.iter_mut().skip(5) {
            *j = right;
        }
        CpgNetwork {
            cfg,
            p,
            center: left,
            joints,
        }
    }

    /// The centre oscillator's state.
    pub fn center(&self) -> &OscState {
        &self.center
    }

    /// A joint oscillator's state (index into [`JOINTS`]).
    pub fn joint(&self, i: usize) -> &OscState {
        &self.joints[i]
    }

    /// Advance by `h` seconds.
    pub fn step(&mut self, h: f64) {
        let k = &self.cfg.constants;
        let tau1 = self.p.tau1;
        let hc = self.cfg.h_c_scale * self.p.center_u01;
        let (a, b) = (self.center.p1(), self.center.p2());
        self.center = rk4_step(&self.center, k, tau1, self.p.center_c, 0.0, 0.0, h);
        let (left, right) = self.joints.split_at_mut(5);
        for ((s, r), jp) in left.iter_mut().zip(right).zip(&self.p.joints) {
            let g = jp.gamma;
            let g1 = hc * g * a + hc * (1.0 - g) * b;
            let g2 = hc * g * b + hc * (1.0 - g) * a;
            *s = rk4_step(s, k, tau1, jp.c, g1, g2, h);
            // The right leg's oscillator is this one with its neurons
            // exchanged: its inputs are (g2, g1) (gamma -> 1 - gamma by
            // exchanging the centre's neurons), its start is the exchanged
            // state, and rk4_step treats both neurons with the same
            // operations. So the exchange is its RK4 step bit for bit, at
            // half the cost (tests/biped_cpg.rs integrates it in full).
            *r = s.exchanged();
        }
    }

    /// The ten target angles (rad), in [`JOINTS`] order.
    pub fn targets(&self) -> [f64; 10] {
        let mut t = [0.0; 10];
        for (i, ti) in t.iter_mut().enumerate() {
            let jp = &self.p.joints[i % 5];
            let s = &self.joints[i];
            let right_leg = i >= 5;
            *ti = jp.offset
                + match self.cfg.output {
                    OutputMapping::NeuronWeights => jp.left * s.p1() + jp.right * s.p2(),
                    OutputMapping::SideGainsDifference => {
                        (if right_leg { jp.right } else { jp.left }) * (s.p1() - s.p2())
                    }
                    OutputMapping::SideGainsSum => {
                        (if right_leg { jp.right } else { jp.left }) * (s.p1() + s.p2())
                    }
                };
        }
        t
    }
}
