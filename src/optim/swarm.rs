//! The shared swarm core: positions, velocities, personal bests, local best
//! through a topology, global best, best so far, counters, velocity clamping
//! and bound handling. The five methods differ only in [`Rule`], which picks
//! an [`Update`] (see `rules.rs`) and its two attractors.

use super::config::{
    BoundHandling, EBest, InitialVelocity, NepsoRule, SwarmOptions, Topology, VelocityClamp,
    WhenFull,
};
use super::nepso::{KernelBuffers, Repository};
use super::problem::{Bounds, Direction, Evaluation};
use super::rules::{Draws, Update};
use super::solver::{BestSoFar, InnerState, Progress, Solver, SolverState};
use crate::seed::SearchRng;
use serde::{Deserialize, Serialize};

/// The velocity rule of a swarm method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Rule {
    /// Eq. (13).
    Canonical {
        /// Cognition factor.
        c1: f64,
        /// Social factor.
        c2: f64,
    },
    /// Eq. (15).
    Variant1 {
        /// Cognition factor.
        c1: f64,
        /// Social factor.
        c2: f64,
        /// Inertia.
        alpha: f64,
    },
    /// Eq. (16).
    Variant2 {
        /// Cognition factor.
        c1: f64,
        /// Social factor.
        c2: f64,
    },
    /// Eq. (17).
    Variant3,
    /// Eq. (18) with K samples and a repository of size M.
    Nepso {
        /// Sampling number K.
        k: usize,
        /// Repository size M.
        m: usize,
    },
}

/// Reusable buffers: not part of the search state (never serialised, always
/// equal), kept only to avoid allocating in every generation.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    pub(crate) kernel: KernelBuffers,
    pub(crate) q: Vec<f64>,
    pub(crate) base: Vec<f64>,
    pub(crate) sample: Vec<f64>,
    pub(crate) ebest_norm: Vec<f64>,
    pub(crate) ebest: Vec<f64>,
    pub(crate) social: Vec<f64>,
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
    #[serde(with = "super::float_serde::vec")]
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

    /// Index of the best personal best in the ring neighbourhood of `i`
    /// (itself first, then offsets -1, +1, -2, +2, ...; earlier wins ties).
    pub fn ring_best(&self, i: usize, radius: usize) -> usize {
        let n = self.n;
        let mut best = i;
        for r in 1..=radius.min(n / 2) {
            for j in [(i + n - r) % n, (i + r) % n] {
                if self
                    .direction
                    .better(self.pbest_value[j], self.pbest_value[best])
                {
                    best = j;
                }
            }
        }
        best
    }
}

/// Clamp one velocity component.
#[inline]
pub fn clamp_velocity(v: f64, clamp: VelocityClamp, width: f64) -> f64 {
    match clamp {
        VelocityClamp::None => v,
        VelocityClamp::Fraction(f) => {
            let vmax = f * width;
            v.clamp(-vmax, vmax)
        }
    }
}

/// Bring one component back into `[lo, hi]` after `x += v`. A non-finite
/// velocity (overflow of an unlimited, diverging rule) is set to zero first,
/// and a non-finite position is clipped, so no NaN ever enters the state.
#[inline]
pub fn handle_bound<D: Draws>(
    mode: BoundHandling,
    x: &mut f64,
    v: &mut f64,
    lo: f64,
    hi: f64,
    rng: &mut D,
) {
    if !v.is_finite() {
        *v = 0.0;
    }
    if x.is_nan() {
        *x = lo + 0.5 * (hi - lo);
        *v = 0.0;
        return;
    }
    match mode {
        // Branch-free: whether a particle hits the wall is data-dependent
        // and would be mispredicted.
        BoundHandling::Clip => *x = x.clamp(lo, hi),
        BoundHandling::ClipZeroVelocity => {
            let outside = *x < lo || *x > hi;
            *x = x.clamp(lo, hi);
            *v = if outside { 0.0 } else { *v };
        }
        BoundHandling::Reflect => {
            if *x >= lo && *x <= hi {
                return;
            }
            if !x.is_finite() {
                *x = x.clamp(lo, hi);
                *v = -*v;
                return;
            }
            let w = hi - lo;
            let t = (*x - lo) / w;
            let k = t.floor();
            let frac = t - k;
            // An odd number of mirrorings flips the direction of travel.
            let odd = (k.rem_euclid(2.0)) == 1.0;
            let y = if odd { 1.0 - frac } else { frac };
            *x = (lo + y * w).clamp(lo, hi);
            *v = -*v;
        }
        BoundHandling::Random => {
            if *x < lo || *x > hi {
                *x = lo + rng.uniform01() * (hi - lo);
            }
        }
    }
}

/// A swarm method: the shared core plus one [`Rule`].
#[derive(Debug, Clone)]
pub struct SwarmSolver {
    rule: Rule,
    n: usize,
    total_asks: usize,
    options: SwarmOptions,
}

impl SwarmSolver {
    /// A solver with `n` particles and `total_asks` generations in all
    /// (initial swarm included).
    pub fn new(rule: Rule, n: usize, total_asks: usize, options: SwarmOptions) -> Self {
        SwarmSolver {
            rule,
            n,
            total_asks,
            options,
        }
    }

    /// The rule.
    pub fn rule(&self) -> Rule {
        self.rule
    }

    /// The swarm state inside a solver state.
    pub fn swarm(state: &SolverState) -> &SwarmState {
        match &state.inner {
            InnerState::Swarm(s) => s,
            other => panic!("swarm solver given a foreign state: {other:?}"),
        }
    }

    fn swarm_mut(state: &mut SolverState) -> &mut SwarmState {
        match &mut state.inner {
            InnerState::Swarm(s) => s,
            other => panic!("swarm solver given a foreign state: {other:?}"),
        }
    }

    /// The initial swarm: positions uniform in the box, velocities per
    /// `initial_velocity`.
    pub fn init_swarm<D: Draws>(
        &self,
        bounds: &Bounds,
        direction: Direction,
        rng: &mut D,
    ) -> SwarmState {
        let dim = bounds.dim();
        let n = self.n;
        let lower = bounds.lower().to_vec();
        let upper = bounds.upper().to_vec();
        let mut positions = Vec::with_capacity(n * dim);
        for _ in 0..n {
            for d in 0..dim {
                positions.push(lower[d] + rng.uniform01() * (upper[d] - lower[d]));
            }
        }
        let mut velocities = vec![0.0; n * dim];
        if self.options.initial_velocity == InitialVelocity::Uniform {
            let f = match self.options.velocity_clamp {
                VelocityClamp::None => 1.0,
                VelocityClamp::Fraction(f) => f,
            };
            for i in 0..n {
                for d in 0..dim {
                    let w = upper[d] - lower[d];
                    velocities[i * dim + d] = f * w * (2.0 * rng.uniform01() - 1.0);
                }
            }
        }
        let repository = match self.rule {
            Rule::Nepso { m, .. } => Some(Repository::new(dim, m)),
            _ => None,
        };
        SwarmState {
            dim,
            n,
            pbest: positions.clone(),
            positions,
            velocities,
            pbest_value: vec![direction.worst(); n],
            gbest: 0,
            lower,
            upper,
            direction,
            asked: 0,
            pending: false,
            switched: false,
            repository,
            scratch: Scratch::default(),
        }
    }

    /// One application of the rule to every particle (velocity, clamp,
    /// move, bounds). Pure in `(state, rng)`.
    pub fn step<D: Draws>(&self, s: &mut SwarmState, rng: &mut D) {
        let dim = s.dim;
        let o = &self.options;
        let mut scratch = std::mem::take(&mut s.scratch);
        scratch.social.resize(dim, 0.0);
        scratch.sample.resize(dim, 0.0);
        scratch.ebest_norm.resize(dim, 0.0);
        scratch.ebest.resize(dim, 0.0);

        // NEPSO: which equation, and the kernel coefficients once per step.
        let mut nepso_k = None;
        if let (Rule::Nepso { k, .. }, Some(repo)) = (self.rule, &s.repository) {
            if repo.is_full() && o.when_full == WhenFull::SwitchEq17 {
                s.switched = true;
            }
            if !s.switched && !repo.is_empty() {
                repo.kernel_coefficients(o.bandwidth, o.bandwidth_h, &mut scratch.q);
                repo.prepare(&scratch.q, &mut scratch.base);
                nepso_k = Some(k);
            }
        }
        let update = match self.rule {
            Rule::Canonical { c1, c2 } => Update::canonical(c1, c2, o.random_draw),
            Rule::Variant1 { c1, c2, alpha } => Update::variant1(c1, c2, alpha, o.random_draw),
            Rule::Variant2 { c1, c2 } => Update::variant2(c1, c2, o.random_draw),
            Rule::Variant3 => Update::gaussian(o.random_draw),
            Rule::Nepso { .. } if nepso_k.is_some() => Update::nepso(o.random_draw),
            // Switched (or nothing finite in the repository yet): eq. (17).
            Rule::Nepso { .. } => Update::gaussian(o.random_draw),
        };

        // Eq. (18) as printed, or eq. (17) with the e_best term added.
        let eq18 = nepso_k.is_some() && o.nepso_rule == NepsoRule::Eq18;
        let plus_ebest = nepso_k.is_some() && o.nepso_rule == NepsoRule::Eq17PlusEbest;
        let mut ebest_valid = false;
        for i in 0..s.n {
            // e_best: once per swarm (at particle 0) or for every particle.
            if let Some(k) = nepso_k {
                if i == 0 || o.e_best == EBest::PerParticle {
                    let repo = s.repository.as_ref().expect("nepso has a repository");
                    ebest_valid = repo
                        .estimated_best(
                            k,
                            o.sampling,
                            s.direction,
                            &scratch.q,
                            &scratch.base,
                            rng,
                            &mut scratch.kernel,
                            &mut scratch.ebest_norm,
                        )
                        .is_some();
                    for d in 0..dim {
                        scratch.ebest[d] =
                            s.lower[d] + scratch.ebest_norm[d] * (s.upper[d] - s.lower[d]);
                    }
                }
            }
            // The two attractors of this rule.
            let g = s.gbest;
            let (a_idx, b_is_ebest, b_idx) = match self.rule {
                Rule::Canonical { .. } | Rule::Variant1 { .. } => {
                    let l = match o.topology {
                        Topology::Ring => s.ring_best(i, o.ring_radius),
                        Topology::Global => g,
                    };
                    (i, false, l)
                }
                Rule::Variant2 { .. } | Rule::Variant3 => (i, false, g),
                Rule::Nepso { .. } if eq18 && ebest_valid => (g, true, 0),
                // eq. (17) (repository empty, switched, or eq17_plus_ebest).
                Rule::Nepso { .. } => (i, false, g),
            };
            scratch.social.clear();
            if b_is_ebest {
                scratch.social.extend_from_slice(&scratch.ebest);
            } else {
                scratch.social.extend_from_slice(s.pbest_of(b_idx));
            }
            let (x, rest) = (i * dim, (i + 1) * dim);
            let a = &s.pbest[a_idx * dim..(a_idx + 1) * dim];
            update.apply(
                &mut s.velocities[x..rest],
                &s.positions[x..rest],
                a,
                &scratch.social,
                rng,
            );
            if plus_ebest && ebest_valid {
                update.add_term(
                    &mut s.velocities[x..rest],
                    &s.positions[x..rest],
                    &scratch.ebest,
                    rng,
                );
            }
            for d in 0..dim {
                let w = s.upper[d] - s.lower[d];
                let v = &mut s.velocities[x + d];
                *v = clamp_velocity(*v, o.velocity_clamp, w);
                let p = &mut s.positions[x + d];
                *p += *v;
                handle_bound(o.bounds, p, v, s.lower[d], s.upper[d], rng);
            }
        }
        s.scratch = scratch;
    }

    /// Absorb the evaluations of the current positions.
    pub fn absorb(s: &mut SwarmState, values: &[f64]) {
        let dim = s.dim;
        for (i, &raw) in values.iter().enumerate() {
            let v = sanitize(raw, s.direction);
            if s.direction.better(v, s.pbest_value[i]) {
                s.pbest_value[i] = v;
                let (a, b) = (i * dim, (i + 1) * dim);
                s.pbest[a..b].copy_from_slice(&s.positions[a..b]);
            }
            if let Some(repo) = s.repository.as_mut() {
                let x = &s.positions[i * dim..(i + 1) * dim];
                let norm = &mut s.scratch.sample;
                norm.clear();
                for ((&xd, &lo), &hi) in x.iter().zip(&s.lower).zip(&s.upper) {
                    norm.push((xd - lo) / (hi - lo));
                }
                repo.push(norm, v);
            }
        }
        for i in 0..s.n {
            if s.direction.better(s.pbest_value[i], s.pbest_value[s.gbest]) {
                s.gbest = i;
            }
        }
    }
}

/// A non-finite value becomes [`Direction::worst`].
#[inline]
pub fn sanitize(v: f64, direction: Direction) -> f64 {
    if v.is_finite() {
        v
    } else {
        direction.worst()
    }
}

/// Update the best-so-far of `progress` with generation `positions` (flat,
/// particle-major) and their evaluations, and count them.
pub fn update_progress(
    progress: &mut Progress,
    direction: Direction,
    dim: usize,
    positions: &[f64],
    evaluations: Vec<Evaluation>,
) {
    progress.generation += 1;
    progress.evaluations += evaluations.len();
    for (i, mut e) in evaluations.into_iter().enumerate() {
        e.value = sanitize(e.value, direction);
        let better = match &progress.best {
            None => true,
            Some(b) => direction.better(e.value, b.evaluation.value),
        };
        if better {
            progress.best = Some(BestSoFar {
                position: positions[i * dim..(i + 1) * dim].to_vec(),
                evaluation: e,
            });
        }
    }
}

impl Solver for SwarmSolver {
    fn init(&self, bounds: &Bounds, direction: Direction, rng: &mut SearchRng) -> SolverState {
        SolverState {
            progress: Progress {
                generation: 0,
                evaluations: 0,
                best: None,
            },
            inner: InnerState::Swarm(self.init_swarm(bounds, direction, rng)),
        }
    }

    fn ask(&self, state: &mut SolverState, rng: &mut SearchRng) -> Vec<Vec<f64>> {
        let s = Self::swarm_mut(state);
        assert!(!s.pending, "ask called twice without tell");
        if s.asked > 0 {
            self.step(s, rng);
        }
        s.asked += 1;
        s.pending = true;
        s.positions.chunks(s.dim).map(|c| c.to_vec()).collect()
    }

    fn tell(&self, state: &mut SolverState, evaluations: Vec<Evaluation>, _rng: &mut SearchRng) {
        let SolverState { progress, inner } = state;
        let s = match inner {
            InnerState::Swarm(s) => s,
            other => panic!("swarm solver given a foreign state: {other:?}"),
        };
        assert!(s.pending, "tell called without ask");
        assert_eq!(
            evaluations.len(),
            s.n,
            "tell needs one evaluation per asked position"
        );
        let values: Vec<f64> = evaluations.iter().map(|e| e.value).collect();
        Self::absorb(s, &values);
        s.pending = false;
        update_progress(progress, s.direction, s.dim, &s.positions, evaluations);
    }

    fn is_done(&self, state: &SolverState) -> bool {
        state.progress.generation >= self.total_asks
    }
}
