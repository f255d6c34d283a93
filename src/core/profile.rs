//! Profile modification: tip relief of the pinion and of the gear (ISO 21771
//! terms), as a separation of each tooth pair along the line of action that
//! depends on where the pair is in contact.
//!
//! A tip relief removes material from the involute towards the tip. Measured
//! along the profile normal, which for an involute is the line of action, it
//! is a gap C(s) between the mating flanks of a pair in contact at s: the
//! pair touches only when the rigid-body approach exceeds the gap, and then
//! carries k_i (delta_i - C(s_i)) (docs/model.md, section 2b). Load sharing,
//! the loaded contact ratio and the transmission error follow from that
//! contact law; nothing is added as a harmonic.
//!
//! The start of relief is given as the **length of relief L_Ca along the path
//! of contact**, measured from the end of the path at that wheel's tip: the
//! pinion's tip is at the end of contact s_E, the gear's at the start s_A.
//! With x the distance into the relieved zone over L_Ca (0 at the start of
//! relief, 1 at the tip), the relief is
//! - linear: C = C_a x;
//! - parabolic: C = C_a x^2
//!   (ISO 21771:2007, profile modifications: tip relief C_a, length of tip
//!   relief L_Ca, linear and progressive (parabolic) forms; Harris 1958, Proc.
//!   IMechE 172, "Dynamic loads on the teeth of spur gears": relief as a
//!   separation along the line of action; "long" relief spans the whole
//!   double-contact zone, L_Ca = (eps_alpha - 1) p_b).
//!
//! Tip relief on a wheel's tip is, seen from the mating wheel, a relief at
//! its root; a root relief of the mating wheel over the same stretch of the
//! path adds to it, so tip relief on both wheels covers every separation a
//! profile modification of the pair can give along the line of action.

use super::geometry::{Geometry, PairContact, MAX_PAIRS};
use super::params::Params;
use super::stiffness::PairTable;
use thiserror::Error;

pub use super::error::ProfileError;
pub use super::params::{ReliefShape, TipRelief};

/// One wheel's relief on the line of action, ready for the right-hand side.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Side {
    /// C_a \[m\].
    c_a: f64,
    /// Start of relief as a position from T1 \[m\].
    s_t1_start: f64,
    /// Direction into the relieved zone over its length, +-1 / L_Ca [1/m].
    dir_over_l: f64,
    parabolic: bool,
}

impl Side {
    fn new(r: &TipRelief, wheel: &'static str, tip_s_t1: f64, inward: f64, g_alpha: f64) -> Result<Side, ProfileError> {
        if r.l_a > g_alpha {
            return Err(ProfileError::LengthBeyondPath { wheel, l_a: r.l_a, g_alpha });
        }
        if r.c_a > 0.0 && r.l_a <= 0.0 {
            return Err(ProfileError::ZeroLength { wheel, c_a: r.c_a, g_alpha });
        }
        let on = r.c_a > 0.0;
        Ok(Side {
            c_a: r.c_a,
            s_t1_start: tip_s_t1 - inward * r.l_a,
            dir_over_l: if on { inward / r.l_a } else { 0.0 },
            parabolic: r.shape == ReliefShape::Parabolic,
        })
    }

    /// C(s_t1) \[m\] and dC/ds_t1 [-].
    #[inline(always)]
    fn at(&self, s_t1: f64) -> (f64, f64) {
        let x = (s_t1 - self.s_t1_start) * self.dir_over_l;
        if x <= 0.0 {
            (0.0, 0.0)
        } else if self.parabolic {
            (self.c_a * x * x, 2.0 * self.c_a * x * self.dir_over_l)
        } else {
            (self.c_a * x, self.c_a * self.dir_over_l)
        }
    }
}

/// The pair's profile modification: the separation C(s) = C_p(s) + C_g(s)
/// of a tooth pair in contact at s along the line of action.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    /// Any relief set (C_a > 0 on either wheel); when false the separation is
    /// 0 everywhere and the right-hand side skips it.
    pub on: bool,
    pinion: Side,
    gear: Side,
}

impl Profile {
    /// The modifications of `p` on the pair's path of contact; checks that
    /// each relief fits (0 <= L_Ca <= g_alpha, L_Ca > 0 where C_a > 0).
    pub fn new(g: &Geometry, p: &Params) -> Result<Profile, ProfileError> {
        let pinion = Side::new(&p.pinion.tip_relief, "pinion", g.s_t1_end, 1.0, g.g_alpha)?;
        let gear = Side::new(&p.gear.tip_relief, "gear", g.s_t1_start, -1.0, g.g_alpha)?;
        Ok(Profile { on: pinion.c_a > 0.0 || gear.c_a > 0.0, pinion, gear })
    }

    /// Separation C(s_t1) \[m\] of a pair in contact at `s_t1` from T1 and its
    /// slope dC/ds_t1 [-].
    #[inline(always)]
    pub fn separation(&self, s_t1: f64) -> (f64, f64) {
        let (cp, dp) = self.pinion.at(s_t1);
        let (cg, dg) = self.gear.at(s_t1);
        (cp + cg, dp + dg)
    }
}

/// Loaded static transmission error at one pinion position.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StaticPoint {
    /// Position within the mesh cycle psi in [0, p_b) \[m\].
    pub psi: f64,
    /// Static transmission error: the rigid-body approach along the line of
    /// action r_bp theta_p - r_bg theta_g (tooth deflection plus separation
    /// of the loaded pairs) \[m\].
    pub te: f64,
    /// Pairs in the geometric contact zone.
    pub n_pairs: usize,
    /// Pairs that carry load.
    pub n_loaded: usize,
    /// Contact position of each pair from the pitch point \[m\] (n_pairs valid).
    pub s: [f64; MAX_PAIRS],
    /// Normal load of each pair \[N\] (n_pairs valid).
    pub load: [f64; MAX_PAIRS],
    /// Stiffness of each pair [N/m] (n_pairs valid).
    pub k: [f64; MAX_PAIRS],
}

/// The quasi-static contact solution over one mesh cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticTe {
    /// Drive torque on the pinion [N m].
    pub t_in: f64,
    /// Total normal load W = T_in / r_bp \[N\].
    pub w: f64,
    /// One point per pinion position, psi = (i + 1/2) p_b / n.
    pub points: Vec<StaticPoint>,
}

impl StaticTe {
    /// Peak-to-peak of the static TE over the cycle \[m\].
    pub fn peak_to_peak(&self) -> f64 {
        let (lo, hi) = self.points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| (lo.min(q.te), hi.max(q.te)));
        hi - lo
    }

    /// Mean static TE over the cycle \[m\].
    pub fn mean(&self) -> f64 {
        self.points.iter().map(|q| q.te).sum::<f64>() / self.points.len() as f64
    }

    /// Loaded contact ratio: the mean number of pairs carrying load over the
    /// cycle (the unloaded, unmodified pair gives eps_alpha) [-].
    pub fn loaded_contact_ratio(&self) -> f64 {
        self.points.iter().map(|q| q.n_loaded as f64).sum::<f64>() / self.points.len() as f64
    }

    /// Largest load on one pair over the cycle \[N\].
    pub fn max_pair_load(&self) -> f64 {
        self.points.iter().flat_map(|q| q.load[..q.n_pairs].iter().copied()).fold(0.0, f64::max)
    }
}

/// Bad arguments of [`static_te`].
#[derive(Clone, Debug, PartialEq, Error)]
pub enum StaticTeError {
    #[error("drive torque {0} N m: the static transmission error needs a finite torque >= 0 (drive flank)")]
    Torque(f64),
    #[error("{0} points per mesh cycle: at least 1 is needed")]
    Points(usize),
}

/// Approach delta \[m\] of a mesh whose pairs have stiffness `k` [N/m] and
/// separation `c` \[m\] under the normal load `w` \[N\] >= 0:
/// sum_i k_i max(0, delta - c_i) = w. The loaded set is the pairs with the
/// smallest separations; with m of them loaded,
/// delta = (w + sum_{i<m} k_i c_i) / sum_{i<m} k_i, the first m for which
/// delta <= c_m. Returns delta and the loads k_i max(0, delta - c_i).
pub fn contact_solution(k: &[f64], c: &[f64], w: f64) -> (f64, [f64; MAX_PAIRS]) {
    let n = k.len().min(MAX_PAIRS);
    let mut order: [usize; MAX_PAIRS] = std::array::from_fn(|i| i);
    order[..n].sort_by(|&a, &b| c[a].total_cmp(&c[b]));
    let (mut sk, mut skc, mut delta) = (0.0, 0.0, f64::NAN);
    for m in 0..n {
        let i = order[m];
        sk += k[i];
        skc += k[i] * c[i];
        delta = (w + skc) / sk;
        if m + 1 == n || delta <= c[order[m + 1]] {
            break;
        }
    }
    let mut load = [0.0; MAX_PAIRS];
    for i in 0..n {
        load[i] = k[i] * (delta - c[i]).max(0.0);
    }
    (delta, load)
}

/// Loaded static transmission error of the pair at drive torque `t_in`
/// [N m] over one mesh cycle, at `n` pinion positions: the quasi-static
/// contact solution of [`contact_solution`] with the single-pair stiffness
/// k_i(s) and the separations C(s) of the profile modification, the wheels'
/// supports rigid and every random source and the TE harmonic off (the
/// supports' deflection under the constant load shifts the TE by a constant
/// and does not change its peak-to-peak).
pub fn static_te(g: &Geometry, k_pair: &PairTable, profile: &Profile, t_in: f64, n: usize) -> Result<StaticTe, StaticTeError> {
    static_te_with(g, profile, t_in, n, 0, |pc| k_pair.at(pc.s_t1))
}

/// [`static_te`] over mesh cycle `cycle` (the pinion's roll distance from
/// cycle p_b to (cycle + 1) p_b), with the pair stiffness `k` of each pair
/// in mesh (which depends on its teeth where a tooth is faulty, see
/// [`super::fault`]).
pub fn static_te_with(
    g: &Geometry,
    profile: &Profile,
    t_in: f64,
    n: usize,
    cycle: i64,
    k_of: impl Fn(&PairContact) -> f64,
) -> Result<StaticTe, StaticTeError> {
    if !(t_in.is_finite() && t_in >= 0.0) {
        return Err(StaticTeError::Torque(t_in));
    }
    if n == 0 {
        return Err(StaticTeError::Points(n));
    }
    let w = t_in / g.pinion.r_b;
    let points = (0..n)
        .map(|i| {
            let psi = (i as f64 + 0.5) / n as f64 * g.p_b;
            // The phase as the dynamic model's contacts compute it from the angle psi / r_bp.
            let c = g.contacts_at(g.pinion.r_b * (psi / g.pinion.r_b), cycle, usize::MAX, true);
            let (mut k, mut sep, mut s) = ([0.0; MAX_PAIRS], [0.0; MAX_PAIRS], [0.0; MAX_PAIRS]);
            for (j, pc) in c.pairs[..c.n].iter().enumerate() {
                k[j] = k_of(pc);
                sep[j] = profile.separation(pc.s_t1).0;
                s[j] = g.s_from_t1(pc.s_t1);
            }
            let (te, load) = contact_solution(&k[..c.n], &sep[..c.n], w);
            let n_loaded = load[..c.n].iter().filter(|&&l| l > 0.0).count();
            StaticPoint { psi, te, n_pairs: c.n, n_loaded, s, load, k }
        })
        .collect();
    Ok(StaticTe { t_in, w, points })
}
