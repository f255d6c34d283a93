//! Involute spur-pair geometry: radii, working centre distance and pressure
//! angle, path of contact on the line of action, and the tooth pairs in mesh
//! at a given pinion roll angle.
//!
//! Positions on the line of action are measured two ways:
//! - `s_t1`: from the pinion's tangency point T1 (0 at T1, `l_t1t2` at T2);
//! - `s`: from the pitch point C, positive in recess (towards the pinion tip),
//!   so that s = s_t1 - r_bp tan(alpha_w).
//!
//! References: ISO 21771 (involute geometry); Litvin & Fuentes, *Gear
//! Geometry and Applied Theory*, ch. 10 (contact ratio, path of contact).

use super::error::ParamError;
use super::math::{acos, cbrt, cos, floor_split, sin, tan};
use super::params::Params;
use std::f64::consts::PI;

/// Most tooth pairs in contact at once that the model handles (contact ratio < 3).
pub const MAX_PAIRS: usize = 3;

/// Involute function inv(a) = tan(a) - a.
pub fn inv(a: f64) -> f64 {
    tan(a) - a
}

/// Inverse of the involute function by Newton's method (|error| < 1e-15 rad).
pub fn inv_inverse(y: f64) -> f64 {
    // Cheng's starting value is overkill here: pressure angles lie in 5..45 deg.
    let mut a = cbrt(3.0 * y);
    for _ in 0..50 {
        let f = inv(a) - y;
        let df = tan(a).powi(2); // d/da (tan a - a) = tan^2 a
        let step = f / df;
        a -= step;
        if step.abs() < 1e-16 {
            break;
        }
    }
    a
}

/// Geometry of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wheel {
    /// Number of teeth [-].
    pub z: u32,
    /// Profile shift coefficient [-].
    pub x: f64,
    /// Reference (pitch) radius r = m z / 2 \[m\].
    pub r: f64,
    /// Base radius r_b = r cos(alpha0) \[m\].
    pub r_b: f64,
    /// Tip radius r_a = r + m (h_a* + x) \[m\] (no tip shortening).
    pub r_a: f64,
    /// Root radius r_f = r - m (h_f* - x) \[m\].
    pub r_f: f64,
    /// Half tooth angle on the base circle alpha_2 = pi/(2z) + inv(alpha0) + 2 x tan(alpha0)/z \[rad\].
    pub alpha2: f64,
    /// Half angle of the tooth thickness at the root circle theta_f (from the
    /// generating rack, Sainsot et al. 2004) \[rad\].
    pub theta_f: f64,
}

/// Geometry of the pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub pinion: Wheel,
    pub gear: Wheel,
    /// Module \[m\].
    pub m: f64,
    /// Standard pressure angle alpha0 \[rad\].
    pub alpha0: f64,
    /// Working pressure angle alpha_w \[rad\].
    pub alpha_w: f64,
    /// Working centre distance a_w \[m\].
    pub a_w: f64,
    /// Base pitch p_b = pi m cos(alpha0) \[m\].
    pub p_b: f64,
    /// Distance T1T2 = a_w sin(alpha_w) between the tangency points \[m\].
    pub l_t1t2: f64,
    /// Pitch point from T1: r_bp tan(alpha_w) \[m\].
    pub s_t1_pitch: f64,
    /// Start of contact (gear tip) from T1 \[m\].
    pub s_t1_start: f64,
    /// End of contact (pinion tip) from T1 \[m\].
    pub s_t1_end: f64,
    /// Length of the path of contact g_alpha \[m\].
    pub g_alpha: f64,
    /// Transverse contact ratio eps_alpha = g_alpha / p_b [-].
    pub eps_alpha: f64,
}

/// One tooth pair in mesh.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PairContact {
    /// Nominal contact position from T1 \[m\].
    pub s_t1: f64,
    /// Index of the pinion tooth (0..z_p).
    pub tooth_p: u32,
    /// Index of the gear tooth (0..z_g).
    pub tooth_g: u32,
}

/// The tooth pairs in mesh at one pinion angle; `n` of `pairs` are valid.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Contacts {
    pub n: usize,
    pub pairs: [PairContact; MAX_PAIRS],
    /// Position within the mesh cycle psi in [0, p_b) \[m\].
    pub psi: f64,
}

impl Wheel {
    fn new(p: &Params, z: u32, x: f64) -> Wheel {
        let m = p.module;
        let r = m * z as f64 / 2.0;
        let zf = z as f64;
        Wheel {
            z,
            x,
            r,
            r_b: r * cos(p.alpha0),
            r_a: r + m * (p.h_a + x),
            r_f: r - m * (p.h_f - x),
            alpha2: PI / (2.0 * zf) + inv(p.alpha0) + 2.0 * x * tan(p.alpha0) / zf,
            // Sainsot, Velex & Duverger (2004), from the generating rack with
            // addendum h_fP = h_f* m and tip radius rho_fP = rho* m; a profile
            // shift x widens the root by 2 x tan(alpha0) (in units of m).
            theta_f: (PI / 2.0 + 2.0 * (p.h_f - p.rho_f) * tan(p.alpha0) + 2.0 * p.rho_f / cos(p.alpha0) + 2.0 * x * tan(p.alpha0)) / zf,
        }
    }
}

impl Geometry {
    /// Computes the geometry and checks that the pair meshes: no tip
    /// interference, contact ratio between 1 and `MAX_PAIRS`.
    pub fn new(p: &Params) -> Result<Geometry, ParamError> {
        p.validate()?;
        let pin = Wheel::new(p, p.pinion.z, p.pinion.x_shift);
        let gear = Wheel::new(p, p.gear.z, p.gear.x_shift);
        let (zp, zg) = (pin.z as f64, gear.z as f64);
        // Working pressure angle: inv(alpha_w) = inv(alpha0) + 2 tan(alpha0) (x_p + x_g)/(z_p + z_g).
        let alpha_w = inv_inverse(inv(p.alpha0) + 2.0 * tan(p.alpha0) * (pin.x + gear.x) / (zp + zg));
        let a_w = (pin.r + gear.r) * cos(p.alpha0) / cos(alpha_w);
        let l_t1t2 = a_w * sin(alpha_w);
        let p_b = PI * p.module * cos(p.alpha0);
        let s_t1_end = (pin.r_a.powi(2) - pin.r_b.powi(2)).sqrt();
        let s_t1_start = l_t1t2 - (gear.r_a.powi(2) - gear.r_b.powi(2)).sqrt();
        if s_t1_start <= 0.0 || s_t1_end >= l_t1t2 {
            return Err(ParamError::TipInterference { start: s_t1_start, end: s_t1_end, t1t2: l_t1t2 });
        }
        let g_alpha = s_t1_end - s_t1_start;
        let eps_alpha = g_alpha / p_b;
        if !(1.0..(MAX_PAIRS as f64)).contains(&eps_alpha) {
            return Err(ParamError::ContactRatio { eps: eps_alpha, max: MAX_PAIRS });
        }
        for (w, name) in [(&pin, "pinion"), (&gear, "gear")] {
            // The active profile must lie on the involute, above the base circle
            // and inside the tooth (pointed teeth have a negative tip thickness).
            let alpha_a = acos(w.r_b / w.r_a);
            let half_tip = w.alpha2 - inv(alpha_a);
            if half_tip <= 0.0 {
                return Err(ParamError::PointedTeeth { wheel: name, tip: 2.0 * half_tip * w.r_a });
            }
            if w.r_f <= 0.0 {
                return Err(ParamError::RootRadius { wheel: name });
            }
        }
        Ok(Geometry {
            pinion: pin,
            gear,
            m: p.module,
            alpha0: p.alpha0,
            alpha_w,
            a_w,
            p_b,
            l_t1t2,
            s_t1_pitch: pin.r_b * tan(alpha_w),
            s_t1_start,
            s_t1_end,
            g_alpha,
            eps_alpha,
        })
    }

    /// Signed position from the pitch point s = s_t1 - r_bp tan(alpha_w) \[m\].
    #[inline(always)]
    pub fn s_from_t1(&self, s_t1: f64) -> f64 {
        s_t1 - self.s_t1_pitch
    }

    /// Length of each double-contact zone, (eps_alpha - 1) p_b when 1 < eps < 2 \[m\].
    pub fn double_zone(&self) -> f64 {
        (self.g_alpha - self.p_b).max(0.0)
    }

    /// The pairs in mesh at pinion angle theta_p \[rad\]. The newest pair entered
    /// at the gear tip (s_t1_start) when the roll distance r_bp theta_p passed a
    /// whole number of base pitches; pair j entered j pitches earlier.
    #[inline(always)]
    pub fn contacts(&self, theta_p: f64) -> Contacts {
        self.contacts_with(theta_p, true)
    }

    /// As [`Geometry::contacts`]; the tooth indices are filled in only when
    /// `teeth` is true (they cost an integer division per wheel), 0 otherwise.
    #[inline(always)]
    pub fn contacts_with(&self, theta_p: f64, teeth: bool) -> Contacts {
        let u = self.pinion.r_b * theta_p;
        let (cycles, n_cyc) = floor_split(u / self.p_b);
        self.contacts_in(theta_p, cycles, n_cyc, usize::MAX, teeth)
    }

    /// The pairs in mesh at pinion angle theta_p \[rad\] counted from mesh cycle
    /// `n_cyc` (`cycles` as f64): psi = r_bp theta_p - cycles p_b, and at most
    /// `n_max` pairs. With the cycle and count of [`Geometry::contacts_with`]
    /// this is that function; with those of a nearby angle it continues the
    /// same pairs smoothly across an entry or exit (psi slightly outside
    /// [0, p_b), positions slightly outside the path), which a step between two
    /// contact changes needs (see [`crate::core::dynamics::Frame`]).
    #[inline(always)]
    pub fn contacts_in(&self, theta_p: f64, cycles: f64, n_cyc: i64, n_max: usize, teeth: bool) -> Contacts {
        let u = self.pinion.r_b * theta_p;
        let psi = u - cycles * self.p_b;
        self.contacts_at(psi, n_cyc, n_max, teeth)
    }

    /// The pairs in mesh at the mesh phase `psi` \[m\] of mesh cycle `n_cyc`
    /// (see [`Geometry::contacts_in`]): a function of the phase and the
    /// cycle's whole number only, so the tooth indices, and with them a
    /// tooth fault, repeat exactly every z_p cycles on the pinion and every
    /// z_g cycles on the gear.
    #[inline(always)]
    pub fn contacts_at(&self, psi: f64, n_cyc: i64, n_max: usize, teeth: bool) -> Contacts {
        let mut c = Contacts { n: 0, pairs: [PairContact::default(); MAX_PAIRS], psi };
        if !psi.is_finite() {
            return c; // a diverged state: no contact, the caller reports the divergence
        }
        // Tooth of the newest pair on each wheel; pair j has the one j teeth back.
        let (zp, zg) = (self.pinion.z as i64, self.gear.z as i64);
        let (tp0, tg0) = if teeth { (n_cyc.rem_euclid(zp), n_cyc.rem_euclid(zg)) } else { (0, 0) };
        let natural = n_max == usize::MAX;
        for j in 0..n_max.min(MAX_PAIRS) {
            let s_t1 = self.s_t1_start + psi + j as f64 * self.p_b;
            if natural && s_t1 > self.s_t1_end {
                break;
            }
            let (mut tp, mut tg) = (0, 0);
            if teeth {
                let ji = j as i64;
                tp = if tp0 >= ji { tp0 - ji } else { tp0 - ji + zp };
                tg = if tg0 >= ji { tg0 - ji } else { tg0 - ji + zg };
            }
            c.pairs[j] = PairContact { s_t1, tooth_p: tp as u32, tooth_g: tg as u32 };
            c.n = j + 1;
        }
        c
    }
}
