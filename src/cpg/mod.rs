//! The Matsuoka oscillator (eqs. 1–5), the phase-coupled network (eqs. 6–7)
//! and the named CPG parameter vector (Tables 2–3).

pub mod network;
pub mod oscillator;
pub mod params;
pub mod table12;

pub use network::{CpgConfig, CpgNetwork, OutputMapping, JOINTS};
pub use oscillator::{MatsuokaConstants, OscState};
pub use params::{CpgParams, ParamSpace, ParamSpec, Tau1Range};
