//! The two-stage fitness of Section 5.2 (eqs. 27–28) as a pure function of
//! an episode's measurements.

use serde::{Deserialize, Serialize};

/// Weights and constants of eqs. 27–28 (Section 5.2's values by default).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FitnessConfig {
    /// w1: weight of min(torso_x, leftfoot_x, rightfoot_x) in eq. 27.
    pub w1: f64,
    /// w2: weight of S_max in eq. 27.
    pub w2: f64,
    /// w3: weight of T_f in eq. 27.
    pub w3: f64,
    /// w4: weight of torso_x in eq. 28.
    pub w4: f64,
    /// w5: weight of S_max in eq. 28.
    pub w5: f64,
    /// w6: weight of |torso_z| in eq. 28.
    pub w6: f64,
    /// C_add of eq. 28.
    pub c_add: f64,
    /// The value given to an evaluation whose simulation diverged, that ODE
    /// rejected or whose sandbox died: below anything eqs. 27–28 reach for
    /// a 10 s episode (eq. 27 ≥ -w1 × distance fallen back, a few metres).
    pub failure_fitness: f64,
    /// Fig. 16 reading "stay up and move": when set (m), eq. 28 needs the
    /// torso to have moved forward by at least this much (or a step of
    /// `eq28_min_step`); a robot that stays up without it is scored by
    /// eq. 27 with T_f = T_pre. Unset (default): staying up is enough.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eq28_min_forward: Option<f64>,
    /// Fig. 16 reading "stay up and step": when set (m), eq. 28 needs
    /// S_max >= this (or the forward distance of `eq28_min_forward`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eq28_min_step: Option<f64>,
}

impl Default for FitnessConfig {
    fn default() -> Self {
        FitnessConfig {
            w1: 2.0,
            w2: 5.0,
            w3: 1.0,
            w4: 20.0,
            w5: 20.0,
            w6: 5.0,
            c_add: 20.0,
            failure_fitness: -100.0,
            eq28_min_forward: None,
            eq28_min_step: None,
        }
    }
}

/// What one episode measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// Torso x displacement, final − initial (m).
    pub torso_x: f64,
    /// Left foot x displacement (m).
    pub left_foot_x: f64,
    /// Right foot x displacement (m).
    pub right_foot_x: f64,
    /// Torso z displacement (lateral drift, m, signed).
    pub torso_z: f64,
    /// S_max: the largest fore–aft distance |x_left − x_right| between the
    /// two foot centres while the torso was up (m).
    pub s_max: f64,
    /// T_f: how long the torso stayed above y_stable (s).
    pub t_f: f64,
    /// Whether the torso stayed above y_stable for the whole T_pre.
    pub stayed_up: bool,
}

/// Which equation produced a fitness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Branch {
    /// Eq. 27: the robot fell before T_pre.
    Eq27,
    /// Eq. 28: the robot stayed up for T_pre.
    Eq28,
}

impl Branch {
    /// The label used in Evaluation tags and CSVs.
    pub fn label(self) -> &'static str {
        match self {
            Branch::Eq27 => "eq27",
            Branch::Eq28 => "eq28",
        }
    }
}

/// The selection of Fig. 16 (our reading) and the chosen equation.
pub fn fitness(m: &Measurements, w: &FitnessConfig) -> (f64, Branch) {
    let moved = match (w.eq28_min_forward, w.eq28_min_step) {
        (None, None) => true,
        (f, s) => f.is_some_and(|f| m.torso_x >= f) || s.is_some_and(|s| m.s_max >= s),
    };
    if m.stayed_up && moved {
        (
            w.c_add + w.w4 * m.torso_x + w.w5 * m.s_max - w.w6 * m.torso_z.abs(),
            Branch::Eq28,
        )
    } else {
        let min_x = m.torso_x.min(m.left_foot_x).min(m.right_foot_x);
        (w.w1 * min_x + w.w2 * m.s_max + w.w3 * m.t_f, Branch::Eq27)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq27_by_hand() {
        let m = Measurements {
            torso_x: 0.3,
            left_foot_x: 0.1,
            right_foot_x: 0.2,
            torso_z: 0.05,
            s_max: 0.04,
            t_f: 2.5,
            stayed_up: false,
        };
        // 2 * 0.1 + 5 * 0.04 + 1 * 2.5 = 2.9
        let (f, b) = fitness(&m, &FitnessConfig::default());
        assert_eq!(b, Branch::Eq27);
        assert!((f - 2.9).abs() < 1e-12, "{f}");
    }

    #[test]
    fn eq28_by_hand() {
        let m = Measurements {
            torso_x: 1.2,
            left_foot_x: 1.1,
            right_foot_x: 1.3,
            torso_z: -0.1,
            s_max: 0.08,
            t_f: 10.0,
            stayed_up: true,
        };
        // 20 + 20 * 1.2 + 20 * 0.08 - 5 * 0.1 = 45.1
        let (f, b) = fitness(&m, &FitnessConfig::default());
        assert_eq!(b, Branch::Eq28);
        assert!((f - 45.1).abs() < 1e-12, "{f}");
    }

    #[test]
    fn stay_up_and_move_reading() {
        let stand = Measurements {
            torso_x: 0.01,
            left_foot_x: 0.0,
            right_foot_x: 0.02,
            torso_z: 0.0,
            s_max: 0.02,
            t_f: 10.0,
            stayed_up: true,
        };
        let w = FitnessConfig {
            eq28_min_forward: Some(0.1),
            ..FitnessConfig::default()
        };
        // Stayed up but did not move: eq. 27 with T_f = T_pre:
        // 2 * 0 + 5 * 0.02 + 10 = 10.1
        let (f, b) = fitness(&stand, &w);
        assert_eq!(b, Branch::Eq27);
        assert!((f - 10.1).abs() < 1e-12, "{f}");
        // The default reading: eq. 28.
        assert_eq!(fitness(&stand, &FitnessConfig::default()).1, Branch::Eq28);
        // A step of 2 cm is enough when the step rule allows it.
        let w2 = FitnessConfig {
            eq28_min_step: Some(0.02),
            ..w
        };
        assert_eq!(fitness(&stand, &w2).1, Branch::Eq28);
        let moved = Measurements {
            torso_x: 0.2,
            ..stand
        };
        assert_eq!(fitness(&moved, &w).1, Branch::Eq28);
    }
}
