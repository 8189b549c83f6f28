//! The CPG parameter vector: the 21 parameters of Table 2 (in its order)
//! followed by the five phase parameters designed for Table 3.
//!
//! Reading (see `docs/interpretations/biped.md`, `params.*`):
//! * `center_tau1`: tau1 of every oscillator (only the centre has one, and
//!   oscillators must share a frequency to phase-lock);
//! * `center_c`: the centre oscillator's tonic input c;
//! * `center_u01`: the coupling weight h_c of eqs. 6–7 (centre → joints);
//! * `<group>_c`: the joint oscillator's tonic input (its amplitude);
//! * `<group>_left`, `<group>_right`: the output weights of neuron 1 and
//!   neuron 2 in eq. 5 (`y = left [x1]+ + right [x2]+`), or per-side gains
//!   under `output = "side_gains"`;
//! * `<group>_offset`: a constant added to the target angle (rad);
//! * `gamma_<group>`: gamma of eqs. 6–7 for that joint group (left leg;
//!   the right leg mirrors it, see the network).

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Which tau1 range the search uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Tau1Range {
    /// Table 2: 0.02–0.8 s.
    #[default]
    Paper,
    /// 0.04–0.2 s, where the walking probe found walkers.
    Narrow,
}

impl Tau1Range {
    /// The interval.
    pub fn interval(self) -> (f64, f64) {
        match self {
            Tau1Range::Paper => (0.02, 0.8),
            Tau1Range::Narrow => (0.04, 0.2),
        }
    }
}

/// One component of the parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// Its name in parameter files and CSV headers.
    pub name: &'static str,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// What it does in the model.
    pub meaning: &'static str,
}

/// The joint groups, in Table 2 order: hip roll ("Hip"), hip pitch
/// ("Hip2"), knee pitch, ankle roll ("Ankle1"), ankle pitch ("Ankle2").
pub const GROUPS: [&str; 5] = ["hip", "hip2", "knee", "ankle1", "ankle2"];

/// Number of components: 21 (Table 2) + 5 (phase, Table 3 as designed).
pub const DIM: usize = 26;

/// Per-joint-group parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointParams {
    /// Tonic input c of the joint oscillator.
    pub c: f64,
    /// "left u01": weight of neuron 1 (or the left gain).
    pub left: f64,
    /// "right u01": weight of neuron 2 (or the right gain).
    pub right: f64,
    /// "offset u01" (0 for groups without an offset row).
    pub offset: f64,
    /// Phase parameter gamma of eqs. 6–7.
    pub gamma: f64,
}

/// The decoded parameter vector.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CpgParams {
    /// tau1 of every oscillator (s).
    pub tau1: f64,
    /// Tonic input of the centre oscillator.
    pub center_c: f64,
    /// Coupling weight h_c (Centre "u01").
    pub center_u01: f64,
    /// The five joint groups in [`GROUPS`] order.
    pub joints: [JointParams; 5],
}

/// Whether group `g` (index into [`GROUPS`]) has an offset row in Table 2.
pub fn has_offset(g: usize) -> bool {
    matches!(g, 1 | 2 | 4)
}

/// The parameter space: names, ranges and meanings of all components.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpace {
    specs: Vec<ParamSpec>,
}

impl ParamSpace {
    /// The space with the given tau1 range.
    pub fn new(tau1: Tau1Range) -> Self {
        let (tl, tu) = tau1.interval();
        let mut s = vec![
            ParamSpec {
                name: "center_tau1",
                lower: tl,
                upper: tu,
                meaning: "tau1 of every oscillator (s); tau2 = tau2_ratio * tau1",
            },
            ParamSpec {
                name: "center_c",
                lower: 0.0,
                upper: 1.5 * PI,
                meaning: "tonic input c of the centre oscillator",
            },
            ParamSpec {
                name: "center_u01",
                lower: 0.0,
                upper: 1.0,
                meaning: "coupling weight h_c of eqs. 6-7 (centre -> joint oscillators)",
            },
        ];
        let c_upper = [0.3 * PI, 1.5 * PI, 0.5 * PI, 0.3 * PI, 1.5 * PI];
        let offset_range = [
            (0.0, 0.0),
            (-PI / 2.0, PI / 2.0),
            (-PI / 2.0, 0.0),
            (0.0, 0.0),
            (-PI / 2.0, PI / 2.0),
        ];
        let names: [[&str; 4]; 5] = [
            ["hip_c", "hip_left", "hip_right", ""],
            ["hip2_c", "hip2_left", "hip2_right", "hip2_offset"],
            ["knee_c", "knee_left", "knee_right", "knee_offset"],
            ["ankle1_c", "ankle1_left", "ankle1_right", ""],
            ["ankle2_c", "ankle2_left", "ankle2_right", "ankle2_offset"],
        ];
        for g in 0..5 {
            s.push(ParamSpec {
                name: names[g][0],
                lower: 0.0,
                upper: c_upper[g],
                meaning: "tonic input c of the joint oscillator (sets its amplitude)",
            });
            s.push(ParamSpec {
                name: names[g][1],
                lower: -1.0,
                upper: 1.0,
                meaning: "output weight of neuron 1 (left leg: [x1]+; right leg mirrored)",
            });
            s.push(ParamSpec {
                name: names[g][2],
                lower: -1.0,
                upper: 1.0,
                meaning: "output weight of neuron 2 (left leg: [x2]+; right leg mirrored)",
            });
            if has_offset(g) {
                s.push(ParamSpec {
                    name: names[g][3],
                    lower: offset_range[g].0,
                    upper: offset_range[g].1,
                    meaning: "constant added to the target angle (rad)",
                });
            }
        }
        for name in [
            "gamma_hip",
            "gamma_hip2",
            "gamma_knee",
            "gamma_ankle1",
            "gamma_ankle2",
        ] {
            s.push(ParamSpec {
                name,
                lower: 0.0,
                upper: 1.0,
                meaning: "phase parameter gamma of eqs. 6-7 (left leg; right leg uses the mirrored neurons)",
            });
        }
        debug_assert_eq!(s.len(), DIM);
        ParamSpace { specs: s }
    }

    /// All components in vector order.
    pub fn specs(&self) -> &[ParamSpec] {
        &self.specs
    }

    /// The names in vector order.
    pub fn names(&self) -> Vec<String> {
        self.specs.iter().map(|s| s.name.to_string()).collect()
    }

    /// Lower corner.
    pub fn lower(&self) -> Vec<f64> {
        self.specs.iter().map(|s| s.lower).collect()
    }

    /// Upper corner.
    pub fn upper(&self) -> Vec<f64> {
        self.specs.iter().map(|s| s.upper).collect()
    }

    /// The vector of named values in this space's order: every name must
    /// be known, every component given once, and every value finite (a NaN
    /// or an infinity is reported as not finite: it is there, but no
    /// episode can use it). The error says which name is wrong and how.
    pub fn vector_from_named(&self, named: &[(String, f64)]) -> Result<Vec<f64>, String> {
        let mut x: Vec<Option<f64>> = vec![None; self.specs().len()];
        for (n, v) in named {
            let i = self.index(n).ok_or_else(|| {
                format!(
                    "unknown parameter `{n}` (known: {})",
                    self.names().join(", ")
                )
            })?;
            if x[i].is_some() {
                return Err(format!("parameter `{n}` given twice"));
            }
            if !v.is_finite() {
                return Err(format!("parameter `{n}` is {v}, which is not finite"));
            }
            x[i] = Some(*v);
        }
        x.iter()
            .zip(self.specs())
            .map(|(v, s)| v.ok_or_else(|| format!("parameter `{}` missing", s.name)))
            .collect()
    }

    /// Index of a component by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.specs.iter().position(|s| s.name == name)
    }

    /// The first component of `x` outside its range, as a message.
    pub fn check(&self, x: &[f64]) -> Result<(), String> {
        if x.len() != self.specs.len() {
            return Err(format!(
                "expected {} parameters, got {}",
                self.specs.len(),
                x.len()
            ));
        }
        for (v, s) in x.iter().zip(&self.specs) {
            if !(v.is_finite() && *v >= s.lower && *v <= s.upper) {
                return Err(format!(
                    "parameter `{}` = {v} is outside [{}, {}]",
                    s.name, s.lower, s.upper
                ));
            }
        }
        Ok(())
    }

    /// Decode a vector (no range check; see [`ParamSpace::check`]).
    pub fn decode(&self, x: &[f64]) -> CpgParams {
        assert_eq!(x.len(), DIM, "parameter vector length");
        let mut p = CpgParams {
            tau1: x[0],
            center_c: x[1],
            center_u01: x[2],
            ..CpgParams::default()
        };
        let mut i = 3;
        for g in 0..5 {
            let j = &mut p.joints[g];
            j.c = x[i];
            j.left = x[i + 1];
            j.right = x[i + 2];
            i += 3;
            if has_offset(g) {
                j.offset = x[i];
                i += 1;
            }
        }
        for g in 0..5 {
            p.joints[g].gamma = x[i + g];
        }
        p
    }

    /// Encode parameters as a vector (inverse of [`ParamSpace::decode`]).
    pub fn encode(&self, p: &CpgParams) -> Vec<f64> {
        let mut x = vec![p.tau1, p.center_c, p.center_u01];
        for (g, j) in p.joints.iter().enumerate() {
            x.extend([j.c, j.left, j.right]);
            if has_offset(g) {
                x.push(j.offset);
            }
        }
        x.extend(p.joints.iter().map(|j| j.gamma));
        x
    }
}
