//! Single-pair mesh stiffness k_i(s): the potential energy method and
//! ISO 6336-1 method B, tabulated on the path of contact at set-up.
//!
//! Potential energy method (per tooth, integrals over the load section angle
//! alpha from -alpha_1 to alpha_2):
//! - bending, shear, axial compression: Yang & Lin (1987), Tian (2004),
//!   Wu, Zuo & Parey (2008, Mech. Mach. Theory 43:1007);
//! - the segment between root and base circle when r_f < r_b: Chen & Shao
//!   (2011, Mech. Mach. Theory 46:1097), Liang et al. (2014);
//! - fillet-foundation: Sainsot, Velex & Duverger (2004, J. Mech. Des. 126:748);
//! - Hertz: k_h = pi E b / (4 (1 - nu^2)) (Yang & Lin 1987).
//!
//! One pair: 1/k_i = 1/k_h + sum over both teeth of (1/k_b + 1/k_s + 1/k_a + 1/k_f).
//! The mesh stiffness is the sum of k_i over the pairs in contact.

use super::geometry::{Geometry, Wheel};
use super::math::{asin, cos, sin, tan};
use super::params::{Params, StiffnessModel};

/// Number of points of the stiffness table over the path of contact.
pub const N_TAB: usize = 513;

/// Number of Gauss-Legendre points of the tooth-compliance integrals.
const NG: usize = 24;

/// Gauss-Legendre nodes and weights on [-1, 1].
#[derive(Clone, Copy, Debug)]
pub struct Quadrature {
    x: [f64; NG],
    w: [f64; NG],
}

impl Quadrature {
    /// The NG-point rule (Newton on P_n).
    pub fn new() -> Quadrature {
        let (x, w) = gauss_legendre::<NG>();
        Quadrature { x, w }
    }

    /// The nodes and weights on [-1, 1] (for the cracked tooth's integrals, core::crack).
    pub(super) fn rule(&self) -> (&[f64; NG], &[f64; NG]) {
        (&self.x, &self.w)
    }
}

impl Default for Quadrature {
    fn default() -> Self {
        Quadrature::new()
    }
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n).
fn gauss_legendre<const N: usize>() -> ([f64; N], [f64; N]) {
    let mut x = [0.0; N];
    let mut w = [0.0; N];
    let n = N as f64;
    for i in 0..N {
        let mut t = cos(std::f64::consts::PI * (i as f64 + 0.75) / (n + 0.5));
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, t);
            for k in 2..=N {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * t * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (t * p1 - p0) / (t * t - 1.0);
            let dt = p1 / dp;
            t -= dt;
            if dt.abs() < 1e-16 {
                break;
            }
        }
        x[i] = t;
        w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
    }
    (x, w)
}

/// Compliances of one tooth loaded at load angle alpha_1 \[rad\], each in m/N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToothCompliance {
    /// Bending 1/k_b.
    pub bending: f64,
    /// Shear 1/k_s.
    pub shear: f64,
    /// Axial compression 1/k_a.
    pub axial: f64,
    /// Fillet foundation 1/k_f.
    pub fillet: f64,
}

impl ToothCompliance {
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.fillet
    }
}

/// Sainsot et al. (2004), Table: coefficients A..F of L*, M*, P*, Q*.
const SAINSOT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],
];

/// X* = A/theta_f^2 + B h_f^2 + C h_f/theta_f + D/theta_f + E h_f + F.
fn sainsot_coef(c: &[f64; 6], h_f: f64, theta_f: f64) -> f64 {
    c[0] / (theta_f * theta_f) + c[1] * h_f * h_f + c[2] * h_f / theta_f + c[3] / theta_f + c[4] * h_f + c[5]
}

/// Compliances of tooth `w` at load angle `alpha1` \[rad\] (potential energy method).
/// `e` Young's modulus \[Pa\], `nu` Poisson's ratio, `b` face width \[m\], `r_hub` bore radius \[m\].
pub fn tooth_compliance(q: &Quadrature, w: &Wheel, alpha1: f64, e: f64, nu: f64, b: f64, r_hub: f64) -> ToothCompliance {
    let (xg, wg) = (&q.x, &q.w);
    let a2 = w.alpha2;
    let (c1, s1) = (cos(alpha1), sin(alpha1));
    // Integration from -alpha1 to alpha2; if the root circle lies above the
    // base circle the tooth is cut at the root: alpha_5 = alpha2 - sqrt((r_f/r_b)^2 - 1)
    // is the roll parameter where the involute reaches the root (see docs/model.md).
    let lower = -alpha1;
    let upper = if w.r_f > w.r_b { a2 - ((w.r_f / w.r_b).powi(2) - 1.0).sqrt() } else { a2 };
    let (mid, half) = ((upper + lower) / 2.0, (upper - lower) / 2.0);
    let (mut ib, mut is, mut ia) = (0.0, 0.0, 0.0);
    for i in 0..NG {
        let a = mid + half * xg[i];
        let (ca, sa) = (cos(a), sin(a));
        let d = a2 - a;
        let hx = sa + d * ca; // h_x / r_b
        let dx = d * ca; // dx / (r_b d alpha)
        let mom = 1.0 + c1 * (d * sa - ca);
        ib += wg[i] * 3.0 * mom * mom * dx / (2.0 * e * b * hx.powi(3));
        is += wg[i] * 1.2 * (1.0 + nu) * dx * c1 * c1 / (e * b * hx);
        ia += wg[i] * dx * s1 * s1 / (2.0 * e * b * hx);
    }
    let (mut bending, mut shear, mut axial) = (ib * half, is * half, ia * half);
    if w.r_f < w.r_b {
        let [sb, ss, sa] = root_segment_compliance(w, alpha1, e, nu, b);
        bending += sb;
        shear += ss;
        axial += sa;
    }
    ToothCompliance { bending, shear, axial, fillet: fillet_compliance(w, alpha1, e, b, r_hub) }
}

/// Chen & Shao (2011, Mech. Mach. Theory 46:1097): the bending, shear and
/// axial compliances [m/N] of the straight segment from the base to the root
/// circle (half height r_b sin(alpha_2)) of tooth `w`, loaded at `alpha1`
/// \[rad\]; only for r_f < r_b.
pub(super) fn root_segment_compliance(w: &Wheel, alpha1: f64, e: f64, nu: f64, b: f64) -> [f64; 3] {
    let a2 = w.alpha2;
    let (c1, s1) = (cos(alpha1), sin(alpha1));
    let alpha3 = asin(w.r_b * sin(a2) / w.r_f);
    let d1 = w.r_b * cos(a2) - w.r_f * cos(alpha3);
    let s2 = sin(a2);
    [
        ((1.0 - (w.r_f / w.r_b) * c1 * cos(alpha3)).powi(3) - (1.0 - c1 * cos(a2)).powi(3)) / (2.0 * e * b * c1 * s2.powi(3)),
        1.2 * (1.0 + nu) * c1 * c1 * d1 / (e * b * w.r_b * s2),
        s1 * s1 * d1 / (2.0 * e * b * w.r_b * s2),
    ]
}

/// Sainsot, Velex & Duverger (2004): the fillet-foundation compliance 1/k_f
/// [m/N] of tooth `w` loaded at `alpha1` \[rad\].
pub(super) fn fillet_compliance(w: &Wheel, alpha1: f64, e: f64, b: f64, r_hub: f64) -> f64 {
    let c1 = cos(alpha1);
    let h_f = w.r_f / r_hub;
    let theta_f = w.theta_f;
    let s_f = 2.0 * w.r_f * theta_f;
    let u_f = w.r_b / c1 - w.r_f;
    let [l, m, p, q] = SAINSOT.map(|c| sainsot_coef(&c, h_f, theta_f));
    c1 * c1 / (e * b) * (l * (u_f / s_f).powi(2) + m * (u_f / s_f) + p * (1.0 + q * tan(alpha1).powi(2)))
}

/// Hertzian compliance 1/k_h = 4 (1 - nu^2) / (pi E b) [m/N] (Yang & Lin 1987).
pub fn hertz_compliance(e: f64, nu: f64, b: f64) -> f64 {
    4.0 * (1.0 - nu * nu) / (std::f64::consts::PI * e * b)
}

/// Single-pair stiffness by the potential energy method at the contact
/// position `s_t1` from T1 \[m\] -> [N/m].
pub fn pe_pair_stiffness(q: &Quadrature, g: &Geometry, p: &Params, s_t1: f64) -> f64 {
    // Load angles (the gear's runs the other way along the line of action).
    let a1p = s_t1 / g.pinion.r_b - g.pinion.alpha2;
    let a1g = (g.l_t1t2 - s_t1) / g.gear.r_b - g.gear.alpha2;
    let cp = tooth_compliance(q, &g.pinion, a1p, p.e_mod, p.nu, p.b, p.pinion.r_hub);
    let cg = tooth_compliance(q, &g.gear, a1g, p.e_mod, p.nu, p.b, p.gear.r_hub);
    1.0 / (hertz_compliance(p.e_mod, p.nu, p.b) + cp.total() + cg.total())
}

/// ISO 6336-1:2019 clause 9 (tooth stiffness, method B): single stiffness c' and mesh stiffness
/// c_gamma_alpha, both in N/(mm um), for a solid spur pair (beta = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsoStiffness {
    /// Theoretical single stiffness c'_th = 1/q' [N/(mm um)].
    pub c_th: f64,
    /// Single stiffness c' = c'_th C_M C_R C_B [N/(mm um)].
    pub c_single: f64,
    /// Mesh stiffness c_gamma_alpha = c' (0.75 eps_alpha + 0.25) [N/(mm um)].
    pub c_gamma_alpha: f64,
}

/// ISO 6336-1 method B for the pair; index 1 is the wheel with fewer teeth.
pub fn iso6336(g: &Geometry, p: &Params) -> IsoStiffness {
    let (w1, w2) = if g.pinion.z <= g.gear.z { (&g.pinion, &g.gear) } else { (&g.gear, &g.pinion) };
    let (z1, z2, x1, x2) = (w1.z as f64, w2.z as f64, w1.x, w2.x);
    let c = [0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182];
    let q = c[0] + c[1] / z1 + c[2] / z2 + c[3] * x1 + c[4] * x1 / z1 + c[5] * x2 + c[6] * x2 / z2 + c[7] * x1 * x1 + c[8] * x2 * x2;
    let c_th = 1.0 / q;
    let c_m = 0.8;
    let c_r = 1.0;
    let c_b = (1.0 + 0.5 * (1.2 - p.h_f)) * (1.0 - 0.02 * (20.0 - p.alpha0.to_degrees()));
    let c_single = c_th * c_m * c_r * c_b;
    IsoStiffness { c_th, c_single, c_gamma_alpha: c_single * (0.75 * g.eps_alpha + 0.25) }
}

/// Single-pair stiffness tabulated on N_TAB equidistant points of the path of
/// contact [s_t1_start, s_t1_end]; zero outside.
#[derive(Clone, Debug, PartialEq)]
pub struct PairTable {
    // The batched right-hand side (super::batch) interpolates the table itself.
    pub(super) s0: f64,
    ds: f64,
    pub(super) inv_ds: f64,
    pub(super) k: [f64; N_TAB],
}

impl PairTable {
    /// Tabulates the chosen model for the pair.
    pub fn new(g: &Geometry, p: &Params) -> PairTable {
        let s0 = g.s_t1_start;
        let ds = g.g_alpha / (N_TAB - 1) as f64;
        let mut k = [0.0; N_TAB];
        match p.stiffness_model {
            StiffnessModel::PotentialEnergy => {
                let q = Quadrature::new();
                for (i, ki) in k.iter_mut().enumerate() {
                    *ki = pe_pair_stiffness(&q, g, p, s0 + i as f64 * ds);
                }
            }
            StiffnessModel::Iso6336 => {
                // c' b in single contact; in the double-contact zones each pair
                // carries k_d/2, with k_d chosen so that the mean mesh stiffness
                // equals c_gamma_alpha b: k_s (2 - eps) + k_d (eps - 1) = c_ga b.
                let iso = iso6336(g, p);
                let to_si = 1e9 * p.b; // N/(mm um) * b[mm] = N/um; *1e6 -> N/m
                let k_s = iso.c_single * to_si;
                let k_mean = iso.c_gamma_alpha * to_si;
                let eps = g.eps_alpha;
                let dz = g.double_zone();
                let k_pair_double = if eps > 1.0 && eps < 2.0 { 0.5 * (k_mean - k_s * (2.0 - eps)) / (eps - 1.0) } else { k_mean / eps };
                for (i, ki) in k.iter_mut().enumerate() {
                    let x = i as f64 * ds; // from the start of contact
                    let in_double = x < dz || x > g.g_alpha - dz;
                    *ki = if eps >= 2.0 {
                        k_mean / eps
                    } else if in_double {
                        k_pair_double
                    } else {
                        k_s
                    };
                }
            }
        }
        PairTable { s0, ds, inv_ds: 1.0 / ds, k }
    }

    /// The table of `k(s_t1)` [N/m] on the nodes of [`PairTable::new`]: the
    /// pair stiffness of a faulty tooth (core::fault).
    pub fn from_fn(g: &Geometry, k_of: impl Fn(f64) -> f64) -> PairTable {
        let s0 = g.s_t1_start;
        let ds = g.g_alpha / (N_TAB - 1) as f64;
        let k = std::array::from_fn(|i| k_of(s0 + i as f64 * ds));
        PairTable { s0, ds, inv_ds: 1.0 / ds, k }
    }

    /// k_i at contact position `s_t1` from T1 \[m\] -> [N/m] (linear interpolation).
    #[inline(always)]
    pub fn at(&self, s_t1: f64) -> f64 {
        let x = (s_t1 - self.s0) * self.inv_ds;
        if !(0.0..=(N_TAB - 1) as f64).contains(&x) {
            return 0.0;
        }
        let i = (x as usize).min(N_TAB - 2);
        let f = x - i as f64;
        self.k[i] + f * (self.k[i + 1] - self.k[i])
    }

    /// k_i at `s_t1` \[m\] -> [N/m], holding the end values beyond the path of
    /// contact: for a step that keeps the pairs in mesh fixed (see
    /// [`crate::core::dynamics::Frame`]), whose stages may overshoot an end
    /// of the path by a rounding-sized amount.
    #[inline(always)]
    pub fn at_clamped(&self, s_t1: f64) -> f64 {
        let x = ((s_t1 - self.s0) * self.inv_ds).clamp(0.0, (N_TAB - 1) as f64);
        let i = (x as usize).min(N_TAB - 2);
        let f = x - i as f64;
        self.k[i] + f * (self.k[i + 1] - self.k[i])
    }

    /// Table step \[m\].
    pub fn ds(&self) -> f64 {
        self.ds
    }

    /// The tabulated values [N/m].
    pub fn values(&self) -> &[f64; N_TAB] {
        &self.k
    }
}

/// Mesh stiffness sum_i k_i over the pairs in contact at position psi within
/// the mesh cycle \[m\] -> [N/m].
pub fn mesh_stiffness_at(g: &Geometry, tab: &PairTable, psi: f64) -> f64 {
    let c = g.contacts(psi / g.pinion.r_b);
    c.pairs[..c.n].iter().map(|pc| tab.at(pc.s_t1)).sum()
}

/// Mean mesh stiffness over one mesh cycle [N/m] (midpoint rule, 4096 points).
pub fn mean_mesh_stiffness(g: &Geometry, tab: &PairTable) -> f64 {
    const N: usize = 4096;
    (0..N).map(|i| mesh_stiffness_at(g, tab, (i as f64 + 0.5) / N as f64 * g.p_b)).sum::<f64>() / N as f64
}
