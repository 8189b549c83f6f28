//! One Matsuoka neural oscillator (eqs. 1–5, with the coupling of eqs. 6–7
//! entering as an external inhibition per neuron).

use serde::{Deserialize, Serialize};

/// The constants the paper does not give (tau2, beta, omega), as a ratio
/// to tau1 where a ratio keeps the oscillator's shape independent of its
/// speed. See `docs/interpretations/biped.md` (`cpg.*`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MatsuokaConstants {
    /// tau2 = `tau2_ratio` × tau1 (adaptation time constant).
    pub tau2_ratio: f64,
    /// Self-inhibition (adaptation) weight beta.
    pub beta: f64,
    /// Mutual-inhibition weight omega.
    pub omega: f64,
}

impl Default for MatsuokaConstants {
    fn default() -> Self {
        // Williamson-style values inside Matsuoka's oscillation region
        // 1 + tau1/tau2 < omega < 1 + beta (here 1.5 < 2.5 < 3.5).
        MatsuokaConstants {
            tau2_ratio: 2.0,
            beta: 2.5,
            omega: 2.5,
        }
    }
}

impl MatsuokaConstants {
    /// Whether Matsuoka's condition for a stable oscillation holds:
    /// `1 + tau1/tau2 < omega < 1 + beta`.
    pub fn oscillates(&self) -> bool {
        self.tau2_ratio > 0.0
            && self.omega > 1.0 + 1.0 / self.tau2_ratio
            && self.omega < 1.0 + self.beta
    }
}

/// The state (x1, x2, v1, v2) of one oscillator.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OscState {
    /// Membrane state of neuron 1.
    pub x1: f64,
    /// Membrane state of neuron 2.
    pub x2: f64,
    /// Adaptation state of neuron 1.
    pub v1: f64,
    /// Adaptation state of neuron 2.
    pub v2: f64,
}

/// `[u]+ = max(u, 0)`.
#[inline]
pub fn pos(u: f64) -> f64 {
    if u > 0.0 {
        u
    } else {
        0.0
    }
}

impl OscState {
    /// Time derivative for time constant `tau1`, tonic input `c` and the
    /// external inhibitions `g1`, `g2` (already weighted: the bracketed sums
    /// of eqs. 6–7).
    #[inline]
    fn deriv(&self, k: &MatsuokaConstants, tau1: f64, c: f64, g1: f64, g2: f64) -> OscState {
        let tau2 = k.tau2_ratio * tau1;
        let p1 = pos(self.x1);
        let p2 = pos(self.x2);
        OscState {
            x1: (-self.x1 - k.beta * self.v1 - k.omega * p2 - g1 + c) / tau1,
            x2: (-self.x2 - k.beta * self.v2 - k.omega * p1 - g2 + c) / tau1,
            v1: (-self.v1 + p1) / tau2,
            v2: (-self.v2 + p2) / tau2,
        }
    }

    #[inline]
    fn add(&self, d: &OscState, h: f64) -> OscState {
        OscState {
            x1: self.x1 + h * d.x1,
            x2: self.x2 + h * d.x2,
            v1: self.v1 + h * d.v1,
            v2: self.v2 + h * d.v2,
        }
    }

    /// The state with its two neurons exchanged (x1 ↔ x2, v1 ↔ v2).
    #[inline]
    pub fn exchanged(&self) -> OscState {
        OscState {
            x1: self.x2,
            x2: self.x1,
            v1: self.v2,
            v2: self.v1,
        }
    }

    /// `[x1]+`.
    #[inline]
    pub fn p1(&self) -> f64 {
        pos(self.x1)
    }

    /// `[x2]+`.
    #[inline]
    pub fn p2(&self) -> f64 {
        pos(self.x2)
    }
}

/// One classical RK4 step of length `h` with the inputs held constant over
/// the step (the coupling inputs are sampled at the step's start: a
/// zero-order hold, which keeps the network update a fixed, explicit order).
#[inline]
pub fn rk4_step(
    s: &OscState,
    k: &MatsuokaConstants,
    tau1: f64,
    c: f64,
    g1: f64,
    g2: f64,
    h: f64,
) -> OscState {
    let k1 = s.deriv(k, tau1, c, g1, g2);
    let k2 = s.add(&k1, h / 2.0).deriv(k, tau1, c, g1, g2);
    let k3 = s.add(&k2, h / 2.0).deriv(k, tau1, c, g1, g2);
    let k4 = s.add(&k3, h).deriv(k, tau1, c, g1, g2);
    OscState {
        x1: s.x1 + h / 6.0 * (k1.x1 + 2.0 * k2.x1 + 2.0 * k3.x1 + k4.x1),
        x2: s.x2 + h / 6.0 * (k1.x2 + 2.0 * k2.x2 + 2.0 * k3.x2 + k4.x2),
        v1: s.v1 + h / 6.0 * (k1.v1 + 2.0 * k2.v1 + 2.0 * k3.v1 + k4.v1),
        v2: s.v2 + h / 6.0 * (k1.v2 + 2.0 * k2.v2 + 2.0 * k3.v2 + k4.v2),
    }
}

/// Period and peak-to-peak amplitude of `[x1]+ - [x2]+` of a free
/// oscillator, measured from zero up-crossings after a transient.
/// Returns `None` when it does not oscillate.
pub fn measure_free(
    k: &MatsuokaConstants,
    tau1: f64,
    c: f64,
    h: f64,
    duration: f64,
) -> Option<(f64, f64)> {
    let mut s = OscState {
        x1: 0.1 * c.max(1e-3),
        ..OscState::default()
    };
    let n = (duration / h).round() as usize;
    let settle = n / 2;
    let three_q = n - n / 4;
    // Peak-to-peak in the third and the last quarter: a damped oscillation
    // shrinks between them, a limit cycle does not.
    let (mut lo3, mut hi3) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut prev = s.p1() - s.p2();
    let mut crossings = Vec::new();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        s = rk4_step(&s, k, tau1, c, 0.0, 0.0, h);
        let y = s.p1() - s.p2();
        if i >= settle && i < three_q {
            lo3 = lo3.min(y);
            hi3 = hi3.max(y);
        }
        if i >= three_q {
            lo = lo.min(y);
            hi = hi.max(y);
        }
        if i >= settle && prev <= 0.0 && y > 0.0 {
            // Linear interpolation of the crossing time.
            let t = (i as f64 + prev / (prev - y)) * h;
            crossings.push(t);
        }
        prev = y;
    }
    if crossings.len() < 3 || hi - lo <= 1e-9 || hi - lo < 0.99 * (hi3 - lo3) {
        return None;
    }
    let periods = crossings.len() - 1;
    let period = (crossings[periods] - crossings[0]) / periods as f64;
    Some((period, hi - lo))
}
