//! Root crack: the compliances of a cracked tooth by the potential energy
//! method of Tian (2004, MSc thesis, University of Alberta) as published by
//! Wu, Zuo & Parey (2008, J. Sound Vib. 317:608-624), in its case of a crack
//! whose tip has not passed the tooth centreline.
//!
//! The crack starts at the root point of the tooth's flank (in Wu et al.'s
//! tooth, which begins at the base circle, where the involute meets it), runs straight
//! into the tooth at the crack angle nu to the tooth centreline, and has the
//! depth q along its path. Its tip lies at the distance
//!
//!   h_q = h_0 - q sin(nu)
//!
//! from the centreline, h_0 being the half thickness at the root point. Tian's
//! assumption: the material on the cracked side beyond the line through the
//! tip parallel to the centreline carries no stress, so a section of half
//! thickness h_x keeps, on the cracked side, h_c = min(h_x, h_q): its height
//! is h_q + h_x where h_x > h_q (from the root up to the section g_c where
//! h_x = h_q), and 2 h_x above. With I_x = (h_q + h_x)^3 L / 12 and
//! A_x = (h_q + h_x) L there, the bending, shear and axial energies of the
//! cracked part are the healthy integrals of core::stiffness with 2 h_x
//! replaced by h_q + h_x.
//!
//! Where the model leaves Wu et al.'s paper (docs/model.md, "Root crack"):
//! - the tooth of core::stiffness also has, when r_f < r_b, the straight
//!   segment from the base to the root circle (Chen & Shao 2011, Mech. Mach.
//!   Theory 46:1097) of half thickness r_b sin(alpha_2) = h_0 > h_q: it lies
//!   between the crack's start and the root, and by the same assumption keeps
//!   the height h_q + h_0; its compliances scale by 2 h_0 / (h_q + h_0)
//!   (shear, axial) and its cube (bending), the section being constant;
//!   when r_f > r_b, h_0 is the half thickness where the involute meets the
//!   root circle;
//! - the fillet-foundation compliance (Sainsot et al. 2004), which Wu et al.
//!   do not have, is the healthy tooth's: it is the deflection of the wheel
//!   body below the root circle, which the crack, inside the tooth, does not
//!   change in this beam model;
//! - q = 0 is the healthy tooth, bitwise ([`tooth_compliance`]). The limit
//!   q -> 0+ is not quite it: h_c = min(h_x, h_0) cuts the involute's bulge
//!   above h_0 on the flank the crack starts from (a part of the model,
//!   measured in tests/core_crack.rs).

use super::error::CrackError;
use super::geometry::Wheel;
use super::math::{cos, sin};
use super::stiffness::{fillet_compliance, root_segment_compliance, tooth_compliance, Quadrature, ToothCompliance};

/// A straight root crack of one tooth (Wu, Zuo & Parey 2008).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crack {
    /// Crack depth q: the length of the crack along its path from the root
    /// point of the flank \[m\]; 0 is no crack.
    pub q: f64,
    /// Crack angle nu between the crack path and the tooth centreline \[rad\],
    /// in (0, pi/2].
    pub nu: f64,
}

impl Crack {
    /// The crack on tooth `w`, if the model supports it: nu in (0, pi/2] and
    /// q in [0, [`crack_depth_limit`]].
    pub fn validate(&self, w: &Wheel) -> Result<(), CrackError> {
        let nu = self.nu;
        if !(nu > 0.0 && nu <= std::f64::consts::FRAC_PI_2) {
            return Err(CrackError::AngleOutOfRange { nu });
        }
        let limit = crack_depth_limit(w, nu);
        if !self.q.is_finite() {
            return Err(CrackError::DepthNotFinite { q: self.q, limit });
        }
        if !(0.0..=limit).contains(&self.q) {
            return Err(CrackError::DepthOutOfRange { q: self.q, limit, nu });
        }
        Ok(())
    }
}

/// The end of the integration (the root of the modelled involute) as a load
/// section angle \[rad\]: alpha_2, or alpha_5 = alpha_2 - sqrt((r_f/r_b)^2 - 1)
/// when the root circle lies above the base circle (core::stiffness).
fn root_angle(w: &Wheel) -> f64 {
    if w.r_f > w.r_b {
        w.alpha2 - ((w.r_f / w.r_b).powi(2) - 1.0).sqrt()
    } else {
        w.alpha2
    }
}

/// Half thickness h_x / r_b of the section at load section angle `a` \[rad\]:
/// sin(a) + (alpha_2 - a) cos(a) (core::stiffness).
fn half_thickness(a2: f64, a: f64) -> f64 {
    sin(a) + (a2 - a) * cos(a)
}

/// Half thickness h_0 of tooth `w` at the root point where the crack starts
/// \[m\]: r_b sin(alpha_2) (the base circle, and the straight segment below
/// it) when r_f <= r_b, else that of the involute at the root circle.
pub fn root_half_thickness(w: &Wheel) -> f64 {
    w.r_b * half_thickness(w.alpha2, root_angle(w))
}

/// The deepest crack the model supports at crack angle `nu` \[rad\] in
/// (0, pi/2] on tooth `w` \[m\]: q_max = h_0 / sin(nu), where the crack tip
/// reaches the tooth centreline (h_q = 0; Wu et al. 2008's case 1 ends there).
pub fn crack_depth_limit(w: &Wheel, nu: f64) -> f64 {
    root_half_thickness(w) / sin(nu)
}

/// Bending, shear and axial compliances [m/N] of the part [lo, hi] of the
/// tooth (load section angles, rad) for a load at `alpha1`, with the section
/// height h_t(a) = `h_c` + h_x(a) (in units of r_b) where `h_c` is Some (the
/// cracked part; Wu et al. 2008) and 2 h_x(a) where it is None:
/// 1/k_b = int 12 M^2 dx / (E L h_t^3), 1/k_s = int 2.4 (1 + nu) cos^2(alpha_1) dx / (E L h_t),
/// 1/k_a = int sin^2(alpha_1) dx / (E L h_t), dx = (alpha_2 - a) cos(a) da
/// and M = 1 + cos(alpha_1)((alpha_2 - a) sin(a) - cos(a)).
#[allow(clippy::too_many_arguments)] // the integral's own symbols
fn beam_integrals(q: &Quadrature, a2: f64, alpha1: f64, lo: f64, hi: f64, e: f64, nu: f64, b: f64, h_c: Option<f64>) -> [f64; 3] {
    let (xg, wg) = q.rule();
    let (c1, s1) = (cos(alpha1), sin(alpha1));
    let (mid, half) = ((hi + lo) / 2.0, (hi - lo) / 2.0);
    let (mut ib, mut is, mut ia) = (0.0, 0.0, 0.0);
    for (x, wi) in xg.iter().zip(wg) {
        let a = mid + half * x;
        let (ca, sa) = (cos(a), sin(a));
        let d = a2 - a;
        let hx = sa + d * ca;
        let ht = match h_c {
            Some(h) => h + hx,
            None => 2.0 * hx,
        };
        let dx = d * ca;
        let mom = 1.0 + c1 * (d * sa - ca);
        ib += wi * 12.0 * mom * mom * dx / (e * b * ht.powi(3));
        is += wi * 2.4 * (1.0 + nu) * c1 * c1 * dx / (e * b * ht);
        ia += wi * s1 * s1 * dx / (e * b * ht);
    }
    [ib * half, is * half, ia * half]
}

/// The load section angle a_g \[rad\] of the section g_c where the half
/// thickness h_x falls to the crack tip's h_q, between the load at `lower`
/// and the tooth's widest section a = 0 (h_x = alpha_2 r_b); `lower` itself
/// when h_x >= h_q all the way up to the load (Wu et al. 2008's alpha_g:
/// the load then lies within the cracked part). Bisection: h_x rises
/// strictly from the load down to a = 0.
fn crack_section_angle(a2: f64, lower: f64, hq_r: f64) -> f64 {
    if half_thickness(a2, lower) >= hq_r {
        return lower;
    }
    let (mut lo, mut hi) = (lower, 0.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if half_thickness(a2, mid) < hq_r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// Compliances of tooth `w` with the root crack `crack`, loaded at load
/// angle `alpha1` \[rad\] (arguments as [`tooth_compliance`]: `e` Young's
/// modulus \[Pa\], `nu` Poisson's ratio, `b` face width \[m\], `r_hub` bore
/// radius \[m\]), each in m/N: the potential energy method of Tian (2004) and
/// Wu, Zuo & Parey (2008; see the module's text). `crack` must
/// pass [`Crack::validate`] for `w`; q = 0 gives [`tooth_compliance`]
/// bitwise.
#[allow(clippy::too_many_arguments)] // tooth_compliance's arguments and the crack
pub fn cracked_tooth_compliance(
    q: &Quadrature,
    w: &Wheel,
    alpha1: f64,
    e: f64,
    nu: f64,
    b: f64,
    r_hub: f64,
    crack: &Crack,
) -> ToothCompliance {
    if crack.q == 0.0 {
        return tooth_compliance(q, w, alpha1, e, nu, b, r_hub);
    }
    let a2 = w.alpha2;
    let lower = -alpha1;
    let upper = root_angle(w);
    let h0_r = half_thickness(a2, upper);
    // h_q / r_b = h_0 / r_b - (q / r_b) sin(nu) (Wu et al. 2008).
    let hq_r = h0_r - crack.q / w.r_b * sin(crack.nu);
    let a_g = crack_section_angle(a2, lower, hq_r);
    let healthy = beam_integrals(q, a2, alpha1, lower, a_g, e, nu, b, None);
    let cracked = beam_integrals(q, a2, alpha1, a_g, upper, e, nu, b, Some(hq_r));
    let mut c = [healthy[0] + cracked[0], healthy[1] + cracked[1], healthy[2] + cracked[2]];
    if w.r_f < w.r_b {
        // The straight segment below the crack's start, half thickness h_0:
        // height 2 h_0 -> h_q + h_0.
        let ratio = 2.0 * h0_r / (hq_r + h0_r);
        let seg = root_segment_compliance(w, alpha1, e, nu, b);
        c[0] += seg[0] * ratio.powi(3);
        c[1] += seg[1] * ratio;
        c[2] += seg[2] * ratio;
    }
    ToothCompliance { bending: c[0], shear: c[1], axial: c[2], fillet: fillet_compliance(w, alpha1, e, b, r_hub) }
}
