//! The Matsuoka oscillator (eqs. 1–5) and the phase-coupled network (eqs. 6–7).
//! STUB: the biped work replaces this file.
