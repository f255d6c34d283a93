//! Realisations batched in vector lanes: [`LANES`] runs of one model (each
//! with its own seed, state, inputs and noise cache) advanced together, each
//! lane bitwise equal to its own scalar run ([`Simulation::advance_to`]).
//!
//! The state is held structure-of-arrays, one `[f64; LANES]` per state
//! component. The batch repeatedly takes one RK4 (sub)step of every lane
//! that still has grid steps to take: each lane's (sub)step is exactly the
//! next piece its scalar run takes (the scalar split of
//! [`super::integrator::rk4_step`] at pair entry and exit and at the noise
//! samples, decided per lane from that lane's state), so the lanes need not
//! break their steps at the same instants; a lane that has reached the end
//! of the advance (or diverged) is masked. The right-hand side runs in two
//! parts: once per piece and lane, in scalar code, what the piece's frame
//! fixes and what indexes (the teeth in mesh and their pitch deviations,
//! the noise segments); then, for each of the four stages, across the
//! lanes through the f64x4 type `F4`, the arithmetic, with contact loss,
//! the back flank and a lane's pair count as per-lane blends and the
//! stiffness table gathered per lane. Every expression is the scalar one,
//! term for term and in the same order (Rust never contracts to a fused
//! multiply-add by itself; square root and division are correctly rounded
//! in every lane), so each lane is bitwise its scalar run. `F4` has two
//! implementations of the same code: AVX intrinsics, in a function
//! compiled for AVX2 and chosen at run time by `is_x86_feature_detected!`
//! (as the scalar grid loop's AVX2 copy is), and plain `[f64; LANES]`
//! arrays, the portable build. [`BatchPath`] selects; without AVX2 the
//! default path is the scalar one.
//!
//! The general path of the right-hand side (tooth faults, the friction
//! direction ablations; [`crate::with_path`]) is not batched: a batch of
//! such a model advances its lanes one after the other on the scalar path.

use super::dynamics::*;
use super::error::SimError;
use super::excitation::{NoiseCache, Realisation, Source, COS_POLY, SIN_POLY};
use super::geometry::MAX_PAIRS;
use super::integrator::{next_break_at, plausible, GridEnd, SimState, Simulation, CHECK_EVERY, MAX_SUBSTEPS};
use super::params::DriveMode;
use super::stiffness::N_TAB;
use std::ops::{Add, Div, Mul, Neg, Sub};
use std::sync::Arc;

/// Realisations per batch: four f64 lanes of an AVX2 register.
pub const LANES: usize = 4;

/// One value per lane.
type Lanes = [f64; LANES];

/// A state per lane, structure-of-arrays: component i of lane l is `[i][l]`.
type LaneState = [Lanes; N_STATE];

/// How a batch advances its lanes. Every path gives bitwise the same lanes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BatchPath {
    /// The batched integrator compiled for AVX2 when the CPU has it
    /// (f64x4), else [`BatchPath::Scalar`].
    #[default]
    Vector,
    /// The batched integrator compiled for the target's baseline (SSE2 on
    /// x86-64), on any CPU.
    Portable,
    /// Each lane's scalar run, one lane after the other.
    Scalar,
}

impl BatchPath {
    /// Every path, with the name [`BatchPath::parse`] takes.
    pub const ALL: [(BatchPath, &'static str); 3] =
        [(BatchPath::Vector, "vector"), (BatchPath::Portable, "portable"), (BatchPath::Scalar, "scalar")];

    /// The path's name: "vector", "portable" or "scalar".
    pub fn name(self) -> &'static str {
        BatchPath::ALL.iter().find(|(p, _)| *p == self).map_or("vector", |(_, n)| n)
    }

    /// The names of every path, for messages: "vector, portable, scalar".
    pub fn names() -> String {
        BatchPath::ALL.map(|(_, n)| n).join(", ")
    }

    /// The path named `name` (see [`BatchPath::ALL`]); None for another name.
    pub fn parse(name: &str) -> Option<BatchPath> {
        BatchPath::ALL.iter().find(|(_, n)| *n == name).map(|(p, _)| *p)
    }

    /// Whether this path runs the batched integrator on this CPU: the
    /// vector path without AVX2 is the scalar one (the portable build is
    /// slower than the scalar runs, see docs/performance.md).
    pub fn batched(self) -> bool {
        match self {
            BatchPath::Vector => avx2(),
            BatchPath::Portable => true,
            BatchPath::Scalar => false,
        }
    }
}

/// Whether the CPU has AVX2.
fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Why runs cannot form a batch.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BatchError {
    #[error("a batch holds 1 to {LANES} runs, not {0}")]
    Lanes(usize),
    #[error("the runs of a batch share one model (one Arc<Model>); run {0} has another")]
    Models(usize),
}

/// Up to [`LANES`] runs of one model advanced together.
#[derive(Clone, Debug)]
pub struct SimBatch {
    sims: Vec<Simulation>,
    path: BatchPath,
}

impl SimBatch {
    /// A batch of the runs `sims` (1 to [`LANES`] of them, of one model).
    pub fn new(sims: Vec<Simulation>, path: BatchPath) -> Result<SimBatch, BatchError> {
        if sims.is_empty() || sims.len() > LANES {
            return Err(BatchError::Lanes(sims.len()));
        }
        if let Some(i) = sims.iter().position(|s| !Arc::ptr_eq(&s.model, &sims[0].model)) {
            return Err(BatchError::Models(i));
        }
        Ok(SimBatch { sims, path })
    }

    /// Runs of realisations `seeds` (1 to [`LANES`]) of `model`, as
    /// [`Simulation::new`] starts each.
    pub fn from_seeds(model: &Arc<Model>, seeds: &[u32], t0: f64, inputs: Inputs, path: BatchPath) -> Result<SimBatch, BatchError> {
        SimBatch::new(seeds.iter().map(|&s| Simulation::new(Arc::clone(model), s, t0, inputs)).collect(), path)
    }

    /// The runs, one per lane.
    pub fn lanes(&self) -> &[Simulation] {
        &self.sims
    }

    /// The runs, one per lane.
    pub fn into_lanes(self) -> Vec<Simulation> {
        self.sims
    }

    /// The path the batch advances on.
    pub fn path(&self) -> BatchPath {
        self.path
    }

    /// [`Simulation::advance_to`] of every lane to the time since the start
    /// `tau_end` (s): the outcome of each lane (Ok for the lanes beyond
    /// [`SimBatch::lanes`]). A lane that fails keeps the state it had.
    pub fn advance_to(&mut self, tau_end: f64) -> [Result<(), SimError>; LANES] {
        self.advance_lanes(tau_end, [true; LANES])
    }

    /// [`SimBatch::advance_to`] of the lanes where `live` is true; the
    /// others stay as they are and report Ok.
    pub fn advance_lanes(&mut self, tau_end: f64, live: [bool; LANES]) -> [Result<(), SimError>; LANES] {
        let mut out: [Result<(), SimError>; LANES] = std::array::from_fn(|_| Ok(()));
        let n = self.sims.len();
        let live: [bool; LANES] = std::array::from_fn(|l| l < n && live[l]);
        let model = Arc::clone(&self.sims[0].model);
        if !self.path.batched() || model.general_path() {
            for l in (0..n).filter(|&l| live[l]) {
                out[l] = self.sims[l].advance_to(tau_end);
            }
            return out;
        }
        let end = GridEnd::snapped(tau_end, model.params.h);
        let mut go = [false; LANES];
        for l in (0..n).filter(|&l| live[l]) {
            match self.sims[l].advance_check(&end) {
                Ok(()) => go[l] = true,
                Err(e) => out[l] = Err(e),
            }
        }
        // Lanes beyond the runs (and those not going) copy a run and take no step.
        let pick = |l: usize| l.min(n - 1);
        let saved: [SimState; LANES] = std::array::from_fn(|l| self.sims[pick(l)].state);
        let mut sts = saved;
        let mut noise: [NoiseCache; LANES] = std::array::from_fn(|l| self.sims[pick(l)].noise);
        let k_end: [u64; LANES] = std::array::from_fn(|l| if go[l] { end.k } else { sts[l].k });
        let grid = {
            let rs: [&Realisation; LANES] = std::array::from_fn(|l| &self.sims[pick(l)].realisation);
            grid_steps_lanes(self.path, &model, &rs, &mut sts, &mut noise, &k_end)
        };
        for l in (0..n).filter(|&l| go[l]) {
            let sim = &mut self.sims[l];
            sim.state = sts[l];
            sim.noise = noise[l];
            if let Err(e) = sim.advance_finish(end, grid[l]) {
                sim.state = saved[l];
                out[l] = Err(e);
            }
        }
        out
    }
}

/// The grid steps of every lane up to its `k_end`, on `path` (never
/// [`BatchPath::Scalar`] here).
fn grid_steps_lanes(
    path: BatchPath,
    m: &Model,
    rs: &[&Realisation; LANES],
    sts: &mut [SimState; LANES],
    noise: &mut [NoiseCache; LANES],
    k_end: &[u64; LANES],
) -> [Result<(), f64>; LANES] {
    #[cfg(target_arch = "x86_64")]
    if path == BatchPath::Vector && avx2() {
        // SAFETY: the CPU supports AVX2 (checked just above), the one
        // requirement of a `target_feature(enable = "avx2")` function.
        return unsafe { grid_steps_lanes_avx2(m, rs, sts, noise, k_end) };
    }
    let _ = path;
    grid_steps_lanes_body::<Plain>(m, rs, sts, noise, k_end)
}

/// [`grid_steps_lanes_body`] compiled for AVX2 (its lanes' loops become
/// f64x4 operations; AVX2 does not enable FMA, and Rust does not contract).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn grid_steps_lanes_avx2(
    m: &Model,
    rs: &[&Realisation; LANES],
    sts: &mut [SimState; LANES],
    noise: &mut [NoiseCache; LANES],
    k_end: &[u64; LANES],
) -> [Result<(), f64>; LANES] {
    grid_steps_lanes_body::<avx::Avx>(m, rs, sts, noise, k_end)
}

/// Lane `l` of a lane state.
#[inline(always)]
fn lane(y: &LaneState, l: usize) -> State {
    std::array::from_fn(|i| y[i][l])
}

/// The grid steps of each lane from its grid index to its `k_end`, with
/// the scalar run's divergence check every [`CHECK_EVERY`] grid steps (Err:
/// the grid time by which the lane diverged; its state is then the
/// diverged one, as the scalar run's is before its caller restores).
#[inline(always)]
fn grid_steps_lanes_body<V: F4>(
    m: &Model,
    rs: &[&Realisation; LANES],
    sts: &mut [SimState; LANES],
    noise: &mut [NoiseCache; LANES],
    k_end: &[u64; LANES],
) -> [Result<(), f64>; LANES] {
    let h = m.params.h;
    let eps = 1e-9 * h;
    let mut out = [Ok(()); LANES];
    let k_start: [u64; LANES] = std::array::from_fn(|l| sts[l].k);
    let mut active: [bool; LANES] = std::array::from_fn(|l| sts[l].k < k_end[l]);
    let mut y: LaneState = std::array::from_fn(|i| std::array::from_fn(|l| sts[l].y[i]));
    let ramps: [InputRamp; LANES] = std::array::from_fn(|l| sts[l].inputs);
    // The grid step in progress of each lane: the time of its next piece,
    // what is left of the step, the pieces taken.
    let mut t_a: Lanes = std::array::from_fn(|l| sts[l].k as f64 * h);
    let mut left = [h; LANES];
    let mut sub = [0usize; LANES];
    while active.iter().any(|&a| a) {
        // Each lane's next piece, as `rk4_step` chooses it.
        let mut piece = [h; LANES];
        let mut frames = [Frame { cycle: 0, cycles: 0.0, n_pairs: 0, sample: 0, sample_f: 0.0 }; LANES];
        for l in 0..LANES {
            let (theta_p, omega_p) = (y[TP][l], y[WP][l]);
            if active[l] {
                piece[l] = if sub[l] < MAX_SUBSTEPS {
                    let tau = next_break_at(m, t_a[l], theta_p, omega_p, eps).min(left[l]);
                    if left[l] - tau <= eps {
                        left[l]
                    } else {
                        tau
                    }
                } else {
                    left[l]
                };
            }
            let mid = 0.5 * piece[l];
            frames[l] = m.frame_at(t_a[l] + mid, theta_p + omega_p * mid);
        }
        let y_new = rk4_frozen_lanes::<V>(m, rs, &ramps, &t_a, &y, &piece, noise, &frames);
        let act = V::mask(&active);
        for i in 0..N_STATE {
            y[i] = V::select(act, V::load(&y_new[i]), V::load(&y[i])).get();
        }
        for l in 0..LANES {
            if !active[l] {
                continue;
            }
            if piece[l] != left[l] {
                t_a[l] += piece[l];
                left[l] -= piece[l];
                sub[l] += 1;
                continue;
            }
            let k = sts[l].k + 1;
            sts[l].k = k;
            if k == k_end[l] {
                active[l] = false;
            } else if (k - k_start[l]).is_multiple_of(CHECK_EVERY) && !plausible(m, &lane(&y, l)) {
                out[l] = Err(k as f64 * h);
                active[l] = false;
            } else {
                t_a[l] = k as f64 * h;
                left[l] = h;
                sub[l] = 0;
            }
        }
    }
    for l in (0..LANES).filter(|&l| k_start[l] < k_end[l]) {
        sts[l].y = lane(&y, l);
    }
    out
}

/// [`super::integrator::rk4_frozen`] of every lane: one classical RK4 step
/// of size `h[l]` from (t\[l\], y\[l\]) on the smooth piece `frames[l]`.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the hot path, as rk4_frozen's
fn rk4_frozen_lanes<V: F4>(
    m: &Model,
    rs: &[&Realisation; LANES],
    ramps: &[InputRamp; LANES],
    t: &Lanes,
    y: &LaneState,
    h: &Lanes,
    noise: &mut [NoiseCache; LANES],
    frames: &[Frame; LANES],
) -> LaneState {
    let pc = piece_lanes(m, rs, noise, frames);
    let f = |t: &Lanes, y: &LaneState| {
        let u: [Inputs; LANES] = std::array::from_fn(|l| ramps[l].at(t[l]));
        rhs_lanes::<V>(m, &pc, t, y, &u)
    };
    let (tv, hv, half) = (V::load(t), V::load(h), V::splat(0.5));
    let k1 = f(t, y);
    let t_half = (tv + half * hv).get();
    let t_end = (tv + hv).get();
    let mut yt = [[0.0; LANES]; N_STATE];
    for i in 0..N_STATE {
        yt[i] = (V::load(&y[i]) + half * hv * V::load(&k1[i])).get();
    }
    let k2 = f(&t_half, &yt);
    for i in 0..N_STATE {
        yt[i] = (V::load(&y[i]) + half * hv * V::load(&k2[i])).get();
    }
    let k3 = f(&t_half, &yt);
    for i in 0..N_STATE {
        yt[i] = (V::load(&y[i]) + hv * V::load(&k3[i])).get();
    }
    let k4 = f(&t_end, &yt);
    let mut out = [[0.0; LANES]; N_STATE];
    let (sixth, two) = (hv / V::splat(6.0), V::splat(2.0));
    for i in 0..N_STATE {
        let (k1, k2, k3, k4) = (V::load(&k1[i]), V::load(&k2[i]), V::load(&k3[i]), V::load(&k4[i]));
        out[i] = (V::load(&y[i]) + sixth * (k1 + two * (k2 + k3) + k4)).get();
    }
    out
}

/// What stays fixed over one piece of each lane, whose right-hand side
/// stays on one frame: the pairs in mesh and the pitch deviations of their
/// teeth (the frame's mesh cycle), and the segment of each random process
/// (the frame's sample), as (g_i, g_(i+1) - g_i).
struct PieceLanes {
    n_pairs: [usize; LANES],
    /// The mask of the lanes that have pair j.
    pair_on: [Lanes; MAX_PAIRS],
    most: usize,
    cycles: Lanes,
    sample_f: Lanes,
    pitch: [bool; LANES],
    dev: [Lanes; MAX_PAIRS],
    te: (Lanes, Lanes),
    friction: (Lanes, Lanes),
    contact: (Lanes, Lanes),
}

/// The [`PieceLanes`] of each lane's frame, per lane (scalar: it indexes).
#[inline(always)]
fn piece_lanes(m: &Model, rs: &[&Realisation; LANES], noise: &mut [NoiseCache; LANES], frames: &[Frame; LANES]) -> PieceLanes {
    let p = &m.params;
    let z = [0.0; LANES];
    let mut pc = PieceLanes {
        n_pairs: [0; LANES],
        pair_on: [z; MAX_PAIRS],
        most: 0,
        cycles: z,
        sample_f: z,
        pitch: [false; LANES],
        dev: [z; MAX_PAIRS],
        te: (z, z),
        friction: (z, z),
        contact: (z, z),
    };
    for l in 0..LANES {
        let (r, fr, nc) = (rs[l], &frames[l], &mut noise[l]);
        pc.n_pairs[l] = fr.n_pairs.min(MAX_PAIRS);
        pc.cycles[l] = fr.cycles;
        pc.sample_f[l] = fr.sample_f;
        pc.pitch[l] = !r.pitch_p.is_empty();
        if pc.pitch[l] {
            // The teeth in mesh are those of the frame's cycle, whatever the phase.
            let c = m.geo.contacts_at(0.0, fr.cycle, fr.n_pairs, true);
            for (j, pair) in c.pairs[..c.n.min(MAX_PAIRS)].iter().enumerate() {
                pc.dev[j][l] = r.pitch_p[pair.tooth_p as usize] + r.pitch_g[pair.tooth_g as usize];
            }
        }
        if p.te_random {
            (pc.te.0[l], pc.te.1[l]) = nc.te.sample(r.seed, Source::Te, fr.sample);
        }
        if p.friction_random {
            (pc.friction.0[l], pc.friction.1[l]) = nc.friction.sample(r.seed, Source::Friction, fr.sample);
        }
        if p.contact_random {
            (pc.contact.0[l], pc.contact.1[l]) = nc.contact.sample(r.seed, Source::Contact, fr.sample);
        }
    }
    pc.most = pc.n_pairs.iter().copied().max().unwrap_or(0);
    pc.pair_on = std::array::from_fn(|j| pc.n_pairs.map(|n| mask_lane(j < n)));
    pc
}

/// floor(x) of every lane as `floor_split` gives it: through i32 lanes
/// (which vectorise) when every |x| < 2^31, else lane by lane.
#[inline(always)]
fn floor_lanes<V: F4>(x: V) -> (V, [i64; LANES]) {
    let xs = x.get();
    if xs.iter().all(|v| v.abs() < 2_147_483_648.0) {
        let (f, i) = x.floor_small();
        (f, i.map(i64::from))
    } else {
        let mut f = [0.0; LANES];
        let mut i = [0i64; LANES];
        for l in 0..LANES {
            (f[l], i[l]) = super::math::floor_split(xs[l]);
        }
        (V::load(&f), i)
    }
}

/// [`Model::rhs_in`] of the common path (not GENERAL) for every lane on
/// its piece `pc`, the derivatives only: the same formulas in the same
/// order (their references are there), with contact loss, the back flank
/// and the pairs a lane has as per-lane selects.
#[inline(always)]
fn rhs_lanes<V: F4>(m: &Model, pc: &PieceLanes, t: &Lanes, y: &LaneState, u: &[Inputs; LANES]) -> LaneState {
    let p = &m.params;
    let g = &m.geo;
    let [sa, ca] = m.n;
    let s = V::splat;
    let yv = |i: usize| V::load(&y[i]);
    let zero = s(0.0);
    // The mesh phase on the frame's cycle (Geometry::contacts_in) and the
    // TE harmonic from it (sin_cos_turns).
    let psi = s(g.pinion.r_b) * yv(TP) - V::load(&pc.cycles) * s(g.p_b);
    let x = psi * s(m.inv_p_b) + s(m.phi_turns);
    let (qf, q) = floor_lanes(s(4.0) * x + s(0.5));
    let (sin_ph, cos_ph) = sin_cos_lanes(x, qf, &q);
    // The excitation on the piece's noise segments (Segment::eval_at).
    let frac = V::load(t) * s(m.inv_noise_dt) - V::load(&pc.sample_f);
    let mut e = s(p.te_mean) + s(p.te_amplitude) * sin_ph;
    let mut de = s(p.te_amplitude) * cos_ph * s(m.zp) * yv(WP);
    let mut xi_e = zero;
    if p.te_random {
        let (g0, dg) = (V::load(&pc.te.0), V::load(&pc.te.1));
        xi_e = s(p.te_sigma) * (g0 + frac * dg);
        e = e + xi_e;
        de = de + s(p.te_sigma) * dg * s(m.inv_noise_dt);
    }
    let mu = if p.friction_random {
        (s(p.mu0) + s(p.mu_sigma) * (V::load(&pc.friction.0) + frac * V::load(&pc.friction.1))).max0()
    } else {
        s(p.mu0)
    };
    let mut xi_s = zero;
    if p.contact_random {
        xi_s = s(p.contact_sigma) * (V::load(&pc.contact.0) + frac * V::load(&pc.contact.1));
        if m.s_from_te {
            xi_s = xi_s + xi_e;
        }
    }
    // Kinematics along the line of action and the friction direction.
    let (dx, dy_) = (yv(XP) - yv(XG), yv(YP) - yv(YG));
    let (dvx, dvy) = (yv(VXP) - yv(VXG), yv(VYP) - yv(VYG));
    let dte = s(sa) * dx + s(ca) * dy_ + s(m.r_bp) * yv(TP) - s(m.r_bg) * yv(TG);
    let d_dte = s(sa) * dvx + s(ca) * dvy + s(m.r_bp) * yv(WP) - s(m.r_bg) * yv(WG);
    let vt_rel = s(ca) * dvx - s(sa) * dvy;
    let d_delta = d_dte + de;
    // The pairs: drive flank, contact loss or back flank per lane.
    let v2 = s(p.v_reg * p.v_reg);
    let tab = &m.k_pair;
    let top = s((N_TAB - 1) as f64);
    let finite = psi.finite();
    let pitch = V::mask(&pc.pitch);
    let (mut p_sum, mut f_sum, mut tq_p, mut tq_g) = (zero, zero, zero, zero);
    for j in 0..pc.most {
        // Position from T1 and the stiffness there (PairTable::at_clamped),
        // the table's two values gathered lane by lane.
        let s_t1 = s(g.s_t1_start) + psi + s(j as f64 * g.p_b);
        let xl = (s_t1 - s(tab.s0)) * s(tab.inv_ds);
        let xl = V::select(xl.lt(zero), zero, xl);
        let xl = V::select(xl.gt(top), top, xl);
        let k = xl.interpolate(&tab.k);
        let delta = V::select(pitch, dte + e + V::load(&pc.dev[j]), dte + e);
        // Drive flank: less the profile modification's separation.
        let (mut delta_d, mut d_delta_d) = (delta, d_delta);
        if m.profile.on {
            let (mut a, mut b, st, wp) = (delta_d.get(), d_delta_d.get(), s_t1.get(), y[WP]);
            for l in 0..LANES {
                let (sep, slope) = m.profile.separation(st[l]);
                a[l] -= sep;
                b[l] -= slope * m.r_bp * wp[l];
            }
            (delta_d, d_delta_d) = (V::load(&a), V::load(&b));
        }
        let c = s(m.beta_mesh) * k;
        let drive = (k * delta_d + c * d_delta_d).max0();
        let back = (k * (delta + s(p.backlash)) + c * d_delta).min0();
        let force = V::select(delta_d.gt(zero), drive, V::select(delta.lt(s(-p.backlash)), back, zero));
        let s_c = s_t1 - s(g.s_t1_pitch) + xi_s;
        let x_p = s(m.arm_p0) + s_c;
        let x_g = s(m.arm_g0) - s_c;
        let v_s = yv(WP) * x_p - yv(WG) * x_g - vt_rel;
        let lambda = v_s / (v_s * v_s + v2).sqrt();
        let fric = lambda * mu * force.abs();
        // A pair of the frame, on a finite phase (Geometry::contacts_at).
        let on = V::load(&pc.pair_on[j]).and(finite);
        p_sum = V::select(on, p_sum + force, p_sum);
        f_sum = V::select(on, f_sum + fric, f_sum);
        tq_p = V::select(on, tq_p + (-force * s(m.r_bp) - fric * x_p), tq_p);
        tq_g = V::select(on, tq_g + (force * s(m.r_bg) + fric * x_g), tq_g);
    }
    // Forces on the wheels and the derivatives.
    let fx = -p_sum * s(sa) + f_sum * s(ca);
    let fy = -p_sum * s(ca) - f_sum * s(sa);
    let cbr = &m.c_bearing;
    let b_xp = s(-p.pinion.k_x) * yv(XP) - s(cbr[0]) * yv(VXP);
    let b_yp = s(-p.pinion.k_y) * yv(YP) - s(cbr[1]) * yv(VYP);
    let b_xg = s(-p.gear.k_x) * yv(XG) - s(cbr[2]) * yv(VXG);
    let b_yg = s(-p.gear.k_y) * yv(YG) - s(cbr[3]) * yv(VYG);
    let (drive, d_tin) = match p.drive_mode {
        DriveMode::Torque => (V::load(&u.map(|u| u.t_in)), zero),
        DriveMode::Speed => {
            let omega_in = V::load(&u.map(|u| u.omega_in));
            (s(p.k_shaft) * (yv(TIN) - yv(TP)) + s(p.c_shaft) * (omega_in - yv(WP)), omega_in)
        }
    };
    let t_load = V::load(&u.map(|u| u.t_load));
    let mut dy = [[0.0; LANES]; N_STATE];
    dy[XP] = y[VXP];
    dy[YP] = y[VYP];
    dy[TP] = y[WP];
    dy[XG] = y[VXG];
    dy[YG] = y[VYG];
    dy[TG] = y[WG];
    dy[VXP] = ((fx + b_xp) * s(m.inv_mp)).get();
    dy[VYP] = ((fy + b_yp) * s(m.inv_mp)).get();
    dy[WP] = ((drive + tq_p) * s(m.inv_ip)).get();
    dy[VXG] = ((-fx + b_xg) * s(m.inv_mg)).get();
    dy[VYG] = ((-fy + b_yg) * s(m.inv_mg)).get();
    dy[WG] = ((tq_g - t_load - s(p.c_load) * (yv(WG) - s(m.omega_g0))) * s(m.inv_ig)).get();
    dy[TIN] = d_tin.get();
    dy
}

/// [`super::excitation::sin_cos_quadrant`] of every lane (the quadrant's swaps and signs as
/// selects).
#[inline(always)]
fn sin_cos_lanes<V: F4>(x: V, qf: V, q: &[i64; LANES]) -> (V, V) {
    let s = V::splat;
    let (sp, cp) = (SIN_POLY, COS_POLY);
    let a = s(std::f64::consts::TAU) * (x - s(0.25) * qf);
    let z = a * a;
    let ps = s(sp[0]) + z * (s(sp[1]) + z * (s(sp[2]) + z * (s(sp[3]) + z * (s(sp[4]) + z * s(sp[5])))));
    let pc = s(cp[0]) + z * (s(cp[1]) + z * (s(cp[2]) + z * (s(cp[3]) + z * (s(cp[4]) + z * s(cp[5])))));
    let sin_a = a + a * z * ps;
    let cos_a = s(1.0) - (s(0.5) * z - z * z * pc);
    let odd = V::mask(&q.map(|q| q & 1 != 0));
    let half = V::mask(&q.map(|q| q & 2 != 0));
    let (sn, cs) = (V::select(odd, cos_a, sin_a), V::select(odd, -sin_a, cos_a));
    (V::select(half, -sn, sn), V::select(half, -cs, cs))
}

/// Four f64 lanes: the arithmetic of the batched right-hand side. Each
/// operation is the IEEE operation of f64 in every lane, as the scalar code
/// does it (no fused multiply-add); masks are lanes of all ones or zeros.
trait F4: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    fn splat(x: f64) -> Self;
    fn load(a: &Lanes) -> Self;
    fn get(self) -> Lanes;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// `f64::max(x, 0.0)` in every lane.
    fn max0(self) -> Self;
    /// `f64::min(x, 0.0)` in every lane.
    fn min0(self) -> Self;
    /// The mask of `self > o` (false where either is NaN).
    fn gt(self, o: Self) -> Self;
    /// The mask of `self < o` (false where either is NaN).
    fn lt(self, o: Self) -> Self;
    fn mask(m: &[bool; LANES]) -> Self;
    /// The mask of the finite lanes.
    fn finite(self) -> Self;
    /// Both masks.
    fn and(self, o: Self) -> Self;
    /// `a` where `m` is set, else `b`.
    fn select(m: Self, a: Self, b: Self) -> Self;
    /// floor(x) of lanes with |x| < 2^31, as f64 and as i32: truncation,
    /// then one down where that rounded up (`floor_split`).
    fn floor_small(self) -> (Self, [i32; LANES]);
    /// The table `k` interpolated at the table positions `self` in
    /// [0, N_TAB - 1] or NaN, as `PairTable::at_clamped` after its clamp:
    /// i = min(x as i32, N_TAB - 2) (NaN: 0), k_i + (x - i) (k_(i+1) - k_i).
    fn interpolate(self, k: &[f64; N_TAB]) -> Self;
}

/// `F4` as four f64 in plain code: the portable build.
#[derive(Clone, Copy)]
struct Plain(Lanes);

/// A mask lane.
#[inline(always)]
fn mask_lane(b: bool) -> f64 {
    f64::from_bits(if b { u64::MAX } else { 0 })
}

macro_rules! plain_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Plain {
            type Output = Plain;
            #[inline(always)]
            fn $f(self, o: Plain) -> Plain {
                Plain(std::array::from_fn(|l| self.0[l] $op o.0[l]))
            }
        }
    };
}
plain_op!(Add, add, +);
plain_op!(Sub, sub, -);
plain_op!(Mul, mul, *);
plain_op!(Div, div, /);

impl Neg for Plain {
    type Output = Plain;
    #[inline(always)]
    fn neg(self) -> Plain {
        Plain(self.0.map(|v| -v))
    }
}

impl F4 for Plain {
    #[inline(always)]
    fn splat(x: f64) -> Plain {
        Plain([x; LANES])
    }
    #[inline(always)]
    fn load(a: &Lanes) -> Plain {
        Plain(*a)
    }
    #[inline(always)]
    fn get(self) -> Lanes {
        self.0
    }
    #[inline(always)]
    fn sqrt(self) -> Plain {
        Plain(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn abs(self) -> Plain {
        Plain(self.0.map(f64::abs))
    }
    #[inline(always)]
    fn max0(self) -> Plain {
        Plain(self.0.map(|v| v.max(0.0)))
    }
    #[inline(always)]
    fn min0(self) -> Plain {
        Plain(self.0.map(|v| v.min(0.0)))
    }
    #[inline(always)]
    fn gt(self, o: Plain) -> Plain {
        Plain(std::array::from_fn(|l| mask_lane(self.0[l] > o.0[l])))
    }
    #[inline(always)]
    fn lt(self, o: Plain) -> Plain {
        Plain(std::array::from_fn(|l| mask_lane(self.0[l] < o.0[l])))
    }
    #[inline(always)]
    fn mask(m: &[bool; LANES]) -> Plain {
        Plain(m.map(mask_lane))
    }
    #[inline(always)]
    fn finite(self) -> Plain {
        Plain(self.0.map(|v| mask_lane(v.is_finite())))
    }
    #[inline(always)]
    fn and(self, o: Plain) -> Plain {
        Plain(std::array::from_fn(|l| f64::from_bits(self.0[l].to_bits() & o.0[l].to_bits())))
    }
    #[inline(always)]
    fn select(m: Plain, a: Plain, b: Plain) -> Plain {
        Plain(std::array::from_fn(|l| if m.0[l].to_bits() != 0 { a.0[l] } else { b.0[l] }))
    }
    #[inline(always)]
    fn floor_small(self) -> (Plain, [i32; LANES]) {
        let i = self.0.map(|x| {
            let t = x as i32;
            t - ((t as f64) > x) as i32
        });
        (Plain(i.map(f64::from)), i)
    }
    #[inline(always)]
    fn interpolate(self, k: &[f64; N_TAB]) -> Plain {
        Plain(self.0.map(|x| {
            let i = (x as i32).min(N_TAB as i32 - 2) as usize;
            let f = x - i as f64;
            k[i] + f * (k[i + 1] - k[i])
        }))
    }
}

/// `F4` as one AVX register (f64x4), only inside the
/// `target_feature(enable = "avx2")` function that the run-time check
/// guards.
#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{mask_lane, Lanes, F4, LANES, N_TAB};
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    #[derive(Clone, Copy)]
    pub(super) struct Avx(__m256d);

    // SAFETY (every `unsafe` below): these are AVX instructions, and an
    // `Avx` exists only in code compiled for AVX2 and run after
    // `is_x86_feature_detected!("avx2")` (grid_steps_lanes); the loads and
    // stores are unaligned ones of whole [f64; 4] arrays.
    macro_rules! avx_op {
        ($tr:ident, $f:ident, $i:ident) => {
            impl $tr for Avx {
                type Output = Avx;
                #[inline(always)]
                fn $f(self, o: Avx) -> Avx {
                    // SAFETY: AVX, in the AVX2 code only (the note above).
                    Avx(unsafe { $i(self.0, o.0) })
                }
            }
        };
    }
    avx_op!(Add, add, _mm256_add_pd);
    avx_op!(Sub, sub, _mm256_sub_pd);
    avx_op!(Mul, mul, _mm256_mul_pd);
    avx_op!(Div, div, _mm256_div_pd);

    impl Neg for Avx {
        type Output = Avx;
        #[inline(always)]
        fn neg(self) -> Avx {
            // The sign bit flipped, as f64's negation.
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    impl F4 for Avx {
        #[inline(always)]
        fn splat(x: f64) -> Avx {
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn load(a: &Lanes) -> Avx {
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }
        #[inline(always)]
        fn get(self) -> Lanes {
            let mut a = [0.0; LANES];
            // SAFETY: AVX, in the AVX2 code only (the note above).
            unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
            a
        }
        #[inline(always)]
        fn sqrt(self) -> Avx {
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn abs(self) -> Avx {
            // The sign bit cleared, as f64::abs.
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn max0(self) -> Avx {
            // x > 0 ? x : 0, NaN giving 0: the scalar build's maxsd of f64::max(x, 0.0).
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_max_pd(self.0, _mm256_setzero_pd()) })
        }
        #[inline(always)]
        fn min0(self) -> Avx {
            // x < 0 ? x : 0, NaN giving 0: the scalar build's minsd of f64::min(x, 0.0).
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_min_pd(self.0, _mm256_setzero_pd()) })
        }
        #[inline(always)]
        fn gt(self, o: Avx) -> Avx {
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0) })
        }
        #[inline(always)]
        fn lt(self, o: Avx) -> Avx {
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0) })
        }
        #[inline(always)]
        fn mask(m: &[bool; LANES]) -> Avx {
            Avx::load(&m.map(mask_lane))
        }
        #[inline(always)]
        fn finite(self) -> Avx {
            // x - x is 0 for a finite x and NaN for an infinite or NaN one.
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_cmp_pd::<_CMP_EQ_OQ>(_mm256_sub_pd(self.0, self.0), _mm256_setzero_pd()) })
        }
        #[inline(always)]
        fn and(self, o: Avx) -> Avx {
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_and_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn select(m: Avx, a: Avx, b: Avx) -> Avx {
            // SAFETY: AVX, in the AVX2 code only (the note above).
            Avx(unsafe { _mm256_blendv_pd(b.0, a.0, m.0) })
        }
        #[inline(always)]
        fn floor_small(self) -> (Avx, [i32; LANES]) {
            let mut i = [0i32; LANES];
            // SAFETY: AVX, in the AVX2 code only (the note above); |x| <
            // 2^31, so the truncation to i32 is exact; the store writes the
            // four i32 of `i`.
            let f = unsafe {
                let t = _mm256_cvtepi32_pd(_mm256_cvttpd_epi32(self.0));
                let up = _mm256_cmp_pd::<_CMP_GT_OQ>(t, self.0);
                let f = _mm256_blendv_pd(t, _mm256_sub_pd(t, _mm256_set1_pd(1.0)), up);
                _mm_storeu_si128(i.as_mut_ptr().cast(), _mm256_cvttpd_epi32(f));
                f
            };
            (Avx(f), i)
        }
        #[inline(always)]
        fn interpolate(self, k: &[f64; N_TAB]) -> Avx {
            // SAFETY: AVX and AVX2, in the AVX2 code only (the note above).
            // The index is clamped to [0, N_TAB - 2] (a NaN's INT_MIN to 0,
            // as `as i32` gives), so both gathers read inside `k`.
            unsafe {
                let i = _mm256_cvttpd_epi32(self.0);
                let i = _mm_min_epi32(_mm_max_epi32(i, _mm_setzero_si128()), _mm_set1_epi32(N_TAB as i32 - 2));
                let lo = _mm256_i32gather_pd::<8>(k.as_ptr(), i);
                let hi = _mm256_i32gather_pd::<8>(k.as_ptr().add(1), i);
                let f = _mm256_sub_pd(self.0, _mm256_cvtepi32_pd(i));
                Avx(_mm256_add_pd(lo, _mm256_mul_pd(f, _mm256_sub_pd(hi, lo))))
            }
        }
    }
}
