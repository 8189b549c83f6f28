//! What a swarm run carries between steps (serialised in checkpoints), and
//! the scratch buffers a step reuses (never serialised).

use super::super::nepso::{KernelBuffers, Repository};
use super::super::problem::Direction;
use serde::{Deserialize, Serialize};

/// The per-sweep choices of the asynchronous update, fixed at particle 0
/// and serialised so that a checkpoint taken mid-sweep resumes exactly.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SweepPlan {
    /// Whether NEPSO's eq. (18) (or eq17_plus_ebest) is in force.
    pub eq18_active: bool,
    /// The per-swarm e_best of this sweep (box coordinates), if one exists.
    pub ebest: Option<Vec<f64>>,
    /// Every factor draw of the sweep, drawn at particle 0 right after the
    /// e_best, when they are the sweep's only draws (see
    /// [`SwarmSolver::step_one`](super::SwarmSolver::step_one)). Absent in checkpoints from before they
    /// were pre-drawn: the particles then draw their own, from where the
    /// generator was left, which gives the same numbers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub factors: Option<SweepFactors>,
}

/// The raw factor draws of one asynchronous sweep, particle-major (`u1[j]`
/// then `u2[j]` in the stream's order, `per` pairs per particle).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SweepFactors {
    /// The first factor's raw draws.
    pub u1: Vec<f64>,
    /// The second factor's raw draws.
    pub u2: Vec<f64>,
}

/// Reusable buffers: not part of the search state (never serialised, always
/// equal, not cloned), kept only to avoid allocating in every generation.
/// Boxed, so that a step takes them out of the state and puts them back by
/// moving a pointer: the asynchronous update does that once per particle,
/// and moving, resetting and dropping the whole set of buffers there cost
/// several per cent of a run.
#[derive(Debug, Default)]
pub struct Scratch(Option<Box<Buffers>>);

impl Scratch {
    /// The buffers, taken out (new ones the first time).
    pub(super) fn take(&mut self) -> Box<Buffers> {
        self.0.take().unwrap_or_default()
    }

    /// Put the buffers back.
    pub(super) fn put(&mut self, buffers: Box<Buffers>) {
        self.0 = Some(buffers);
    }

    /// The buffers, if any were made.
    pub(super) fn get(&self) -> Option<&Buffers> {
        self.0.as_deref()
    }

    /// The buffers, in place.
    pub(super) fn get_mut(&mut self) -> &mut Buffers {
        self.0.get_or_insert_with(Default::default)
    }
}

impl Clone for Scratch {
    /// A clone starts with its own, empty buffers.
    fn clone(&self) -> Self {
        Scratch(None)
    }
}

/// The buffers of [`Scratch`].
#[derive(Debug, Clone, Default)]
pub(crate) struct Buffers {
    pub(crate) kernel: KernelBuffers,
    pub(crate) q: Vec<f64>,
    pub(crate) base: Vec<f64>,
    pub(crate) sample: Vec<f64>,
    pub(crate) ebest_norm: Vec<f64>,
    pub(crate) ebest: Vec<f64>,
    /// The kernel estimate of the e_best in `ebest_norm`, when the last
    /// step drew one (read by observers only, never by the search).
    pub(crate) ebest_estimate: Option<f64>,
    /// Per-dimension velocity limit `fraction * width` (empty: no clamp).
    pub(crate) vmax: Vec<f64>,
    /// A step's raw factor draws, drawn before any particle moves.
    pub(crate) u1: Vec<f64>,
    pub(crate) u2: Vec<f64>,
    /// The flat swarm's attractor rows and tiled limits.
    pub(crate) flat: FlatRows,
}

/// The rows a move of the whole flat swarm reads besides its own
/// ([`SwarmSolver::move_swarm`]): the attractors, gathered per step, and
/// the box and velocity limits, one copy per particle.
#[derive(Debug, Clone, Default)]
pub(crate) struct FlatRows {
    /// Attractor `a` of every particle (not read when it is the particle's
    /// own pbest: the pbests are then used in place).
    pub(super) a: Vec<f64>,
    /// Attractor `b` of every particle.
    pub(super) b: Vec<f64>,
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
    pub(super) vmax: Vec<f64>,
}

impl FlatRows {
    /// Tile `lower`, `upper` and `vmax` `n` times, unless the tiles already
    /// hold exactly these rows (the box and the limits of a state never
    /// change, so this runs once per state). Only this function writes the
    /// tiles, always `n` copies of one row, so checking the length and the
    /// first copy is enough.
    #[inline]
    pub(super) fn tile(&mut self, lower: &[f64], upper: &[f64], vmax: &[f64], n: usize) {
        let same = |tiles: &[f64], row: &[f64]| {
            tiles.len() == n * row.len()
                && tiles
                    .iter()
                    .zip(row)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
        };
        for (tiles, row) in [
            (&mut self.lower, lower),
            (&mut self.upper, upper),
            (&mut self.vmax, vmax),
        ] {
            if !same(tiles, row) {
                fill_shared(tiles, n, row);
            }
        }
    }
}

impl PartialEq for Scratch {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// The state of a swarm. Vectors of particles are flat, particle-major
/// (`i * dim + d`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwarmState {
    /// Dimension D.
    pub dim: usize,
    /// Swarm size N.
    pub n: usize,
    /// Lower corner of the box.
    pub lower: Vec<f64>,
    /// Upper corner of the box.
    pub upper: Vec<f64>,
    /// Minimise or maximise.
    pub direction: Direction,
    /// Positions X(t).
    pub positions: Vec<f64>,
    /// Velocities V(t).
    pub velocities: Vec<f64>,
    /// Personal best positions.
    pub pbest: Vec<f64>,
    /// Personal best values ([`Direction::worst`] until evaluated).
    #[serde(with = "crate::optim::float_serde::vec")]
    pub pbest_value: Vec<f64>,
    /// Index of the particle whose pbest is the global best.
    pub gbest: usize,
    /// Number of asks so far.
    pub asked: usize,
    /// Whether an ask awaits its tell.
    pub pending: bool,
    /// Whether NEPSO has switched to eq. (17) (`when_full = "switch_eq17"`).
    pub switched: bool,
    /// NEPSO's experience repository.
    pub repository: Option<Repository>,
    /// `update = "asynchronous"`: the next particle of the current sweep.
    #[serde(default)]
    pub cursor: usize,
    /// `update = "asynchronous"`: the plan fixed at particle 0 of the sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepPlan>,
    /// Buffers.
    #[serde(skip)]
    pub scratch: Scratch,
}

impl SwarmState {
    /// Position of particle `i`.
    pub fn position(&self, i: usize) -> &[f64] {
        &self.positions[i * self.dim..(i + 1) * self.dim]
    }
    /// Personal best of particle `i`.
    pub fn pbest_of(&self, i: usize) -> &[f64] {
        &self.pbest[i * self.dim..(i + 1) * self.dim]
    }
    /// The global best position.
    pub fn gbest_position(&self) -> &[f64] {
        self.pbest_of(self.gbest)
    }

    /// NEPSO's estimated best position of the last step, normalised to the
    /// unit box, with its kernel estimate (eq. 22): `None` for the other
    /// rules, once eq. (17) is in force, and after a resume until the next
    /// step. With e_best per particle, the last particle's. For observers
    /// (`nepso run --trace`); the search never reads it.
    pub fn last_ebest(&self) -> Option<(&[f64], f64)> {
        let b = self.scratch.get()?;
        b.ebest_estimate.map(|e| (b.ebest_norm.as_slice(), e))
    }

    /// Index of the best personal best in the ring neighbourhood of `i`
    /// (itself first, then offsets -1, +1, -2, +2, ...; earlier wins ties).
    #[inline]
    pub fn ring_best(&self, i: usize, radius: usize) -> usize {
        match self.direction {
            Direction::Minimize => self.ring_best_by(i, radius, |a, b| a < b),
            Direction::Maximize => self.ring_best_by(i, radius, |a, b| a > b),
        }
    }

    /// [`SwarmState::ring_best`] with the direction's strict `better` fixed.
    /// Written with selects, not branches: which neighbour wins is data,
    /// and a mispredicted branch per neighbour cost more than the compare.
    #[inline(always)]
    fn ring_best_by(&self, i: usize, radius: usize, better: impl Fn(f64, f64) -> bool) -> usize {
        let n = self.n;
        let values = &self.pbest_value[..n];
        let (mut best, mut best_value) = (i, values[i]);
        for r in 1..=radius.min(n / 2) {
            // (i - r) mod n and (i + r) mod n without a division (r <= n / 2).
            let left = if i >= r { i - r } else { i + n - r };
            let right = if i + r < n { i + r } else { i + r - n };
            for j in [left, right] {
                let take = better(values[j], best_value);
                let mask = (take as usize).wrapping_neg();
                best ^= (best ^ j) & mask;
                best_value = if take { values[j] } else { best_value };
            }
        }
        best
    }
}

/// `n` copies of `row` into `dst`: the row once, then doubled (a few long
/// copies instead of `n` short ones).
pub(super) fn fill_shared(dst: &mut Vec<f64>, n: usize, row: &[f64]) {
    let nd = n * row.len();
    dst.resize(nd, 0.0);
    if nd == 0 {
        return;
    }
    dst[..row.len()].copy_from_slice(row);
    let mut len = row.len();
    while len < nd {
        let c = len.min(nd - len);
        dst.copy_within(0..c, len);
        len += c;
    }
}
