//! One step of a swarm rule: the attractors, the velocity, its clamp, the
//! move and the bounds, particle by particle or the whole flat swarm at
//! once; NEPSO's plan and e_best. Pure functions of (state, draws).

use super::super::options::VelocityClamp;
use super::super::options::{BoundHandling, EBest, NepsoRule, RandomDraw, Topology, WhenFull};
use super::super::rules::{Draws, Rule, Update};
use super::state::{fill_shared, Buffers, FlatRows, SwarmState, SweepFactors, SweepPlan};
use super::SwarmSolver;

/// The row of an attractor as [`SwarmSolver::attractors`] names it: pbest
/// row `j`, or the e_best for `None`.
#[inline(always)]
fn attractor_row<'a>(
    pbest: &'a [f64],
    dim: usize,
    j: Option<usize>,
    ebest: Option<&'a [f64]>,
) -> &'a [f64] {
    match (j, ebest) {
        (Some(j), _) => &pbest[j * dim..(j + 1) * dim],
        (None, Some(e)) => e,
        (None, None) => unreachable!("attractors gives e_best only when there is one"),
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
#[inline(always)]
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

/// Clamp, move and bound every component of one particle after its new
/// velocity: per component [`clamp_velocity`] (with the limits `vmax`
/// precomputed), `x += v`, then [`handle_bound`], in dimension order (so a
/// `random` bound draws in the same order as before). Inlined into one copy
/// per bound mode, so the mode is a constant inside the loop.
#[inline(always)]
fn finish<D: Draws>(
    mode: BoundHandling,
    vmax: Option<&[f64]>,
    v: &mut [f64],
    x: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    rng: &mut D,
) {
    let n = x.len();
    let (v, lower, upper) = (&mut v[..n], &lower[..n], &upper[..n]);
    if mode == BoundHandling::Clip {
        // The common case without draws, as selects (no branch, no early
        // return), so the loop vectorises: the same values as
        // `clamp_velocity` and `handle_bound` give.
        match vmax {
            Some(vmax) => {
                let vmax = &vmax[..n];
                for d in 0..n {
                    let vd = clamp_select(v[d], -vmax[d], vmax[d]);
                    clip_one(vd, &mut x[d], &mut v[d], lower[d], upper[d]);
                }
            }
            None => {
                for d in 0..n {
                    clip_one(v[d], &mut x[d], &mut v[d], lower[d], upper[d]);
                }
            }
        }
        return;
    }
    match vmax {
        Some(vmax) => {
            let vmax = &vmax[..n];
            for d in 0..n {
                let mut vd = v[d].clamp(-vmax[d], vmax[d]);
                let mut xd = x[d] + vd;
                handle_bound(mode, &mut xd, &mut vd, lower[d], upper[d], rng);
                x[d] = xd;
                v[d] = vd;
            }
        }
        None => {
            for d in 0..n {
                let mut vd = v[d];
                let mut xd = x[d] + vd;
                handle_bound(mode, &mut xd, &mut vd, lower[d], upper[d], rng);
                x[d] = xd;
                v[d] = vd;
            }
        }
    }
}

/// One component under `bounds = "clip"`: `x += v`, then [`handle_bound`]'s
/// clip, written as selects.
#[inline(always)]
fn clip_one(vd: f64, x: &mut f64, v: &mut f64, lo: f64, hi: f64) {
    let xd = *x + vd;
    let vd = if vd.is_finite() { vd } else { 0.0 };
    let nan = xd.is_nan();
    *x = if nan {
        lo + 0.5 * (hi - lo)
    } else {
        clamp_select(xd, lo, hi)
    };
    *v = if nan { 0.0 } else { vd };
}

/// `x.clamp(lo, hi)` for `lo <= hi` without the check (the callers'
/// bounds are ordered): the same value, NaN included.
#[inline(always)]
fn clamp_select(x: f64, lo: f64, hi: f64) -> f64 {
    let y = if x < lo { lo } else { x };
    if y > hi {
        hi
    } else {
        y
    }
}

impl SwarmSolver {
    /// NEPSO's choice for one sweep over the swarm: its K while eq. (18) is
    /// in force (the kernel coefficients are then ready in `scratch`), `None`
    /// for eq. (17) and for the other rules.
    pub(super) fn plan(&self, s: &mut SwarmState, scratch: &mut Buffers) -> Option<usize> {
        scratch.ebest_estimate = None;
        let o = &self.options;
        let mut nepso_k = None;
        if let (Rule::Nepso { k, .. }, Some(repo)) = (self.rule, s.repository.as_mut()) {
            if repo.is_full() && o.when_full == WhenFull::SwitchEq17 {
                s.switched = true;
            }
            if !s.switched && !repo.is_empty() {
                repo.kernel_coefficients(o.bandwidth, o.bandwidth_h, &mut scratch.q);
                repo.prepare_cached(&scratch.q, &mut scratch.base);
                nepso_k = Some(k);
            }
        }
        nepso_k
    }

    /// Whether the only draws of a synchronous step are the rule's two
    /// factors per component (or per particle), particle after particle,
    /// after at most one e_best: then they can all be drawn first. Not so
    /// with `bounds = "random"` (a draw per wall hit), an e_best per
    /// particle, or `eq17_plus_ebest` (a third factor per particle).
    pub(super) fn factors_are_the_only_draws(&self) -> bool {
        let o = &self.options;
        let nepso = matches!(self.rule, Rule::Nepso { .. });
        o.bounds != BoundHandling::Random
            && !(nepso
                && (o.e_best == EBest::PerParticle || o.nepso_rule == NepsoRule::Eq17PlusEbest))
    }

    /// The update of the rule (`eq18`: NEPSO's eq. (18) is in force).
    pub(super) fn update(&self, eq18: bool) -> Update {
        let o = &self.options;
        match self.rule {
            Rule::Canonical { c1, c2 } => Update::canonical(c1, c2, o.random_draw),
            Rule::Variant1 { c1, c2, alpha } => Update::variant1(c1, c2, alpha, o.random_draw),
            Rule::Variant2 { c1, c2 } => Update::variant2(c1, c2, o.random_draw),
            Rule::Variant3 => Update::gaussian(o.random_draw),
            Rule::Nepso { .. } if eq18 => Update::nepso(o.random_draw),
            // Switched (or nothing finite in the repository yet): eq. (17).
            Rule::Nepso { .. } => Update::gaussian(o.random_draw),
        }
    }

    /// Draw e_best into `scratch.ebest` (box coordinates); whether one exists.
    pub(super) fn draw_ebest<D: Draws>(
        &self,
        s: &SwarmState,
        k: usize,
        scratch: &mut Buffers,
        rng: &mut D,
    ) -> bool {
        let dim = s.dim;
        scratch.ebest_norm.resize(dim, 0.0);
        scratch.ebest.resize(dim, 0.0);
        let repo = s.repository.as_ref().expect("nepso has a repository");
        scratch.ebest_estimate = repo.estimated_best(
            k,
            self.options.sampling,
            s.direction,
            &scratch.q,
            &scratch.base,
            rng,
            &mut scratch.kernel,
            &mut scratch.ebest_norm,
        );
        let valid = scratch.ebest_estimate.is_some();
        for d in 0..dim {
            scratch.ebest[d] = s.lower[d] + scratch.ebest_norm[d] * (s.upper[d] - s.lower[d]);
        }
        valid
    }

    /// Move particle `i`: its new velocity from its attractors, the clamp,
    /// the move and the bounds. `ebest` is used when `ebest_valid` and
    /// eq. (18) is in force. `vmax` is the per-dimension velocity limit
    /// (empty: none). `drawn` holds this particle's factor draws when the
    /// step drew them beforehand (else they are drawn here). The attractors
    /// are read in place (no copy), and the rule's and the bound handling's
    /// choices are made once per particle, outside the loops over
    /// dimensions.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn move_particle<D: Draws>(
        &self,
        s: &mut SwarmState,
        i: usize,
        eq18_active: bool,
        ebest: Option<&[f64]>,
        vmax: &[f64],
        drawn: Option<(&[f64], &[f64])>,
        rng: &mut D,
    ) {
        let dim = s.dim;
        let o = &self.options;
        let update = self.update(eq18_active);
        // Eq. (18) as printed, or eq. (17) with the e_best term added.
        let eq18 = eq18_active && o.nepso_rule == NepsoRule::Eq18;
        let plus_ebest = eq18_active && o.nepso_rule == NepsoRule::Eq17PlusEbest;
        let (a_idx, b_idx) = self.attractors(s, i, eq18, ebest.is_some());
        let SwarmState {
            positions,
            velocities,
            pbest,
            lower,
            upper,
            ..
        } = s;
        let a = &pbest[a_idx * dim..(a_idx + 1) * dim];
        let b = attractor_row(pbest, dim, b_idx, ebest);
        let v = &mut velocities[i * dim..(i + 1) * dim];
        let x = &mut positions[i * dim..(i + 1) * dim];
        match drawn {
            Some((u1, u2)) => update.apply_drawn(v, x, a, b, u1, u2),
            None => update.apply(v, x, a, b, rng),
        }
        if let (true, Some(e)) = (plus_ebest, ebest) {
            update.add_term(v, x, e, rng);
        }
        let vmax = (!vmax.is_empty()).then_some(vmax);
        // One loop per bound mode: the mode is a constant inside each.
        match o.bounds {
            BoundHandling::Clip => finish(BoundHandling::Clip, vmax, v, x, lower, upper, rng),
            BoundHandling::ClipZeroVelocity => finish(
                BoundHandling::ClipZeroVelocity,
                vmax,
                v,
                x,
                lower,
                upper,
                rng,
            ),
            BoundHandling::Reflect => finish(BoundHandling::Reflect, vmax, v, x, lower, upper, rng),
            BoundHandling::Random => finish(BoundHandling::Random, vmax, v, x, lower, upper, rng),
        }
    }

    /// The two attractors of particle `i` under this rule: the pbest row of
    /// `a` and that of `b`, or `None` for `b` = e_best (eq. (18) in force and
    /// an e_best drawn).
    #[inline(always)]
    pub(super) fn attractors(
        &self,
        s: &SwarmState,
        i: usize,
        eq18: bool,
        has_ebest: bool,
    ) -> (usize, Option<usize>) {
        let g = s.gbest;
        match self.rule {
            Rule::Canonical { .. } | Rule::Variant1 { .. } => {
                let l = match self.options.topology {
                    Topology::Ring => s.ring_best(i, self.options.ring_radius),
                    Topology::Global => g,
                };
                (i, Some(l))
            }
            Rule::Variant2 { .. } | Rule::Variant3 => (i, Some(g)),
            Rule::Nepso { .. } if eq18 && has_ebest => (g, None),
            // eq. (17) (repository empty, switched, or eq17_plus_ebest).
            Rule::Nepso { .. } => (i, Some(g)),
        }
    }

    /// Whether [`SwarmSolver::attractors`] gives every particle the same
    /// `a` and the same `b`: `a` is the gbest under eq. (18) with an e_best
    /// (otherwise each particle's own pbest), and `b` is shared except for
    /// a ring's lbest. `tests/optim_draw_paths.rs` fails if the two disagree.
    #[inline(always)]
    pub(super) fn shared_attractors(&self, eq18: bool, has_ebest: bool) -> (bool, bool) {
        let a = matches!(self.rule, Rule::Nepso { .. }) && eq18 && has_ebest;
        let b = !(matches!(self.rule, Rule::Canonical { .. } | Rule::Variant1 { .. })
            && self.options.topology == Topology::Ring);
        (a, b)
    }

    /// Every particle's move of [`SwarmSolver::step_drawn_first`] as one
    /// pass over the flat swarm, when the factors are drawn per component
    /// and the bounds clip (Table 5's setting): the attractor rows are
    /// gathered first, the box and velocity limits tiled once per state, so
    /// the loops run over all `n * dim` components with no per-particle
    /// overhead. Each component gets the same operations as in
    /// [`SwarmSolver::move_particle`], and no particle's move reads another
    /// one's position or velocity, so the bits are the same. Returns `false`
    /// (and does nothing) in any other setting.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn move_swarm<D: Draws>(
        &self,
        s: &mut SwarmState,
        eq18_active: bool,
        ebest: Option<&[f64]>,
        flat: &mut FlatRows,
        vmax: &[f64],
        (u1, u2): (&[f64], &[f64]),
        rng: &mut D,
    ) -> bool {
        let o = &self.options;
        let update = self.update(eq18_active);
        let plus_ebest = eq18_active && o.nepso_rule == NepsoRule::Eq17PlusEbest;
        if update.draw != RandomDraw::PerDimension || o.bounds != BoundHandling::Clip || plus_ebest
        {
            return false;
        }
        let (n, dim) = (s.n, s.dim);
        let nd = n * dim;
        let eq18 = eq18_active && o.nepso_rule == NepsoRule::Eq18;
        let row = |j: Option<usize>| attractor_row(&s.pbest, dim, j, ebest);
        let (a_shared, b_shared) = self.shared_attractors(eq18, ebest.is_some());
        let (a0, b0) = self.attractors(s, 0, eq18, ebest.is_some());
        // `a` is otherwise each particle's own pbest, read in place.
        if a_shared {
            fill_shared(&mut flat.a, n, row(Some(a0)));
        }
        if b_shared {
            fill_shared(&mut flat.b, n, row(b0));
        } else {
            flat.b.resize(nd, 0.0);
            for i in 0..n {
                let (_, b_idx) = self.attractors(s, i, eq18, ebest.is_some());
                flat.b[i * dim..(i + 1) * dim].copy_from_slice(row(b_idx));
            }
        }
        flat.tile(&s.lower, &s.upper, vmax, n);
        let SwarmState {
            positions,
            velocities,
            pbest,
            ..
        } = s;
        let a = if a_shared { &flat.a[..] } else { &pbest[..nd] };
        let (v, x) = (&mut velocities[..nd], &mut positions[..nd]);
        update.apply_drawn(v, x, a, &flat.b, &u1[..nd], &u2[..nd]);
        let vmax = (!vmax.is_empty()).then_some(&flat.vmax[..]);
        finish(
            BoundHandling::Clip,
            vmax,
            v,
            x,
            &flat.lower,
            &flat.upper,
            rng,
        );
        true
    }

    /// The per-dimension velocity limits of this solver's clamp for the box
    /// of `s` into `vmax` (left empty without a clamp): the same products
    /// [`clamp_velocity`] forms, computed once per step instead of once per
    /// component.
    pub(super) fn velocity_limits(&self, s: &SwarmState, vmax: &mut Vec<f64>) {
        vmax.clear();
        if let VelocityClamp::Fraction(f) = self.options.velocity_clamp {
            vmax.extend(s.lower.iter().zip(&s.upper).map(|(lo, hi)| f * (hi - lo)));
        }
    }

    /// One synchronous application of the rule to every particle (velocity,
    /// clamp, move, bounds), all from the bests of the last generation.
    /// Pure in `(state, rng)`.
    pub fn step<D: Draws>(&self, s: &mut SwarmState, rng: &mut D) {
        let mut scratch = s.scratch.take();
        self.velocity_limits(s, &mut scratch.vmax);
        let nepso_k = self.plan(s, &mut scratch);
        let mut ebest_valid = false;
        for i in 0..s.n {
            // e_best: once per swarm (at particle 0) or for every particle.
            if let Some(k) = nepso_k {
                if i == 0 || self.options.e_best == EBest::PerParticle {
                    ebest_valid = self.draw_ebest(s, k, &mut scratch, rng);
                }
            }
            let ebest = ebest_valid.then_some(scratch.ebest.as_slice());
            self.move_particle(s, i, nepso_k.is_some(), ebest, &scratch.vmax, None, rng);
        }
        s.scratch.put(scratch);
    }

    /// [`SwarmSolver::step`] with every draw of the step made first, in the
    /// same order, when the rule's factors are its only draws (not so with
    /// `bounds = "random"`, an e_best per particle or `eq17_plus_ebest`;
    /// then it is `step`): the per-swarm e_best, then every factor,
    /// particle by particle, then the arithmetic. The same bits as `step`; faster with a source that
    /// fills many draws at once ([`WideStream`](crate::seed::WideStream)). Pure in `(state, rng)`.
    #[inline(always)]
    pub fn step_drawn_first<D: Draws>(&self, s: &mut SwarmState, rng: &mut D) {
        if !self.factors_are_the_only_draws() {
            self.step(s, rng);
            return;
        }
        let mut scratch = s.scratch.take();
        self.velocity_limits(s, &mut scratch.vmax);
        let nepso_k = self.plan(s, &mut scratch);
        let ebest_valid = match nepso_k {
            Some(k) => self.draw_ebest(s, k, &mut scratch, rng),
            None => false,
        };
        let update = self.update(nepso_k.is_some());
        let per = self.pairs_per_particle(s);
        let (u1, u2) = self.draw_every_factor(s, update, &mut scratch, rng);
        let ebest = ebest_valid.then_some(scratch.ebest.as_slice());
        let eq18 = nepso_k.is_some();
        let drawn = (&u1[..], &u2[..]);
        if !self.move_swarm(s, eq18, ebest, &mut scratch.flat, &scratch.vmax, drawn, rng) {
            for i in 0..s.n {
                let r = i * per..(i + 1) * per;
                let drawn = Some((&u1[r.clone()], &u2[r]));
                self.move_particle(s, i, eq18, ebest, &scratch.vmax, drawn, rng);
            }
        }
        (scratch.u1, scratch.u2) = (u1, u2);
        s.scratch.put(scratch);
    }

    /// One asynchronous move of particle `s.cursor` (`update =
    /// "asynchronous"`), from the bests as they are now: every particle told
    /// before it in this sweep has already updated its pbest and the gbest.
    /// At particle 0 the sweep's plan is fixed (NEPSO's switch, eq. (18) in
    /// force, and a per-swarm e_best), and kept in the serialised state so
    /// that a checkpoint taken mid-sweep resumes exactly. Pure in `(state, rng)`.
    ///
    /// When the factors are the sweep's only draws (as for
    /// [`SwarmSolver::step_drawn_first`]), particle 0 draws all of them
    /// after the e_best, in the order the particles would have drawn them,
    /// into the plan; the later particles draw nothing. Every particle gets
    /// the same numbers as drawing its own, and the generator ends the
    /// sweep in the same state (mid-sweep it is further on, and the plan
    /// holds the rest).
    #[inline(always)]
    pub fn step_one<D: Draws>(&self, s: &mut SwarmState, rng: &mut D) {
        let i = s.cursor;
        let mut scratch = s.scratch.take();
        self.velocity_limits(s, &mut scratch.vmax);
        if i == 0 {
            let nepso_k = self.plan(s, &mut scratch);
            let mut sweep = SweepPlan {
                eq18_active: nepso_k.is_some(),
                ebest: None,
                factors: None,
            };
            if let (Some(k), EBest::PerSwarm) = (nepso_k, self.options.e_best) {
                if self.draw_ebest(s, k, &mut scratch, rng) {
                    sweep.ebest = Some(scratch.ebest.clone());
                }
            }
            if self.factors_are_the_only_draws() {
                let update = self.update(sweep.eq18_active);
                let (u1, u2) = self.draw_every_factor(s, update, &mut scratch, rng);
                sweep.factors = Some(SweepFactors { u1, u2 });
            }
            s.sweep = Some(sweep);
        }
        let eq18_active = s.sweep.as_ref().is_some_and(|p| p.eq18_active);
        // This particle's e_best: its own (per particle), or the sweep's,
        // copied into a buffer (no allocation per particle).
        let mut has_ebest = false;
        if let (Rule::Nepso { k, .. }, true, EBest::PerParticle) =
            (self.rule, eq18_active, self.options.e_best)
        {
            // A fresh e_best from the repository as it is now.
            let o = &self.options;
            let repo = s.repository.as_mut().expect("nepso has a repository");
            repo.kernel_coefficients(o.bandwidth, o.bandwidth_h, &mut scratch.q);
            repo.prepare_cached(&scratch.q, &mut scratch.base);
            has_ebest = self.draw_ebest(s, k, &mut scratch, rng);
        } else if let Some(e) = s.sweep.as_ref().and_then(|p| p.ebest.as_ref()) {
            scratch.ebest.clear();
            scratch.ebest.extend_from_slice(e);
            has_ebest = true;
        }
        let ebest = has_ebest.then_some(scratch.ebest.as_slice());
        let factors = s.sweep.as_mut().and_then(|p| p.factors.take());
        let per = self.pairs_per_particle(s);
        let drawn = factors.as_ref().map(|f| {
            let r = i * per..(i + 1) * per;
            (&f.u1[r.clone()], &f.u2[r])
        });
        self.move_particle(s, i, eq18_active, ebest, &scratch.vmax, drawn, rng);
        if let (Some(p), Some(f)) = (s.sweep.as_mut(), factors) {
            p.factors = Some(f);
        }
        s.scratch.put(scratch);
    }

    /// Every particle's factor draws for one step or sweep, particle after
    /// particle, into the scratch's buffers (taken out; the caller gives
    /// them back). Inlined into the step, where its loops meet the draws.
    #[inline(always)]
    pub(super) fn draw_every_factor<D: Draws>(
        &self,
        s: &SwarmState,
        update: Update,
        scratch: &mut Buffers,
        rng: &mut D,
    ) -> (Vec<f64>, Vec<f64>) {
        let per = self.pairs_per_particle(s);
        let (mut u1, mut u2) = (
            std::mem::take(&mut scratch.u1),
            std::mem::take(&mut scratch.u2),
        );
        u1.resize(s.n * per, 0.0);
        u2.resize(s.n * per, 0.0);
        update.draw_factors(rng, &mut u1, &mut u2);
        (u1, u2)
    }

    /// Factor pairs per particle: one per component, or one.
    pub(super) fn pairs_per_particle(&self, s: &SwarmState) -> usize {
        match self.options.random_draw {
            RandomDraw::PerDimension => s.dim,
            RandomDraw::PerParticle => 1,
        }
    }
}
