//! Geometry and mesh stiffness of the paper's pair against hand calculations
//! and ISO 6336-1.

// Independent reference values from the platform's libm (these tests run on
// linux64); the model itself takes its functions from core::math.
#![allow(clippy::disallowed_methods)]
// The tests change parameters one at a time from the defaults, as a user would.
#![allow(clippy::field_reassign_with_default)]

use gearpair::core::geometry::{inv, inv_inverse, Geometry};
use gearpair::core::stiffness::{iso6336, mean_mesh_stiffness, mesh_stiffness_at, PairTable};
use gearpair::core::{Model, Params, StiffnessModel};
use std::f64::consts::PI;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn paper_pair_path_of_contact_by_hand() {
    let g = Geometry::new(&Params::default()).unwrap();
    // Hand calculation, m = 7 mm, z = 33/26, alpha = 20 deg, standard teeth:
    // r_p = 115.5 mm, r_g = 91 mm, r_bp = 115.5 cos20 = 108.5347 mm,
    // r_bg = 85.5122 mm, r_ap = 122.5 mm, r_ag = 98 mm, a = 206.5 mm.
    let c20 = 20f64.to_radians().cos();
    let s20 = 20f64.to_radians().sin();
    let (r_bp, r_bg) = (0.1155 * c20, 0.091 * c20);
    assert!(close(g.pinion.r_b, r_bp, 1e-12) && close(g.gear.r_b, r_bg, 1e-12));
    assert!(close(g.a_w, 0.2065, 1e-12));
    assert!(close(g.alpha_w, 20f64.to_radians(), 1e-12));
    // p_b = pi m cos(alpha) = 20.6649 mm
    assert!(close(g.p_b, PI * 0.007 * c20, 1e-12));
    assert!((g.p_b - 20.6649e-3).abs() < 1e-7);
    // Path of contact: sqrt(r_ap^2 - r_bp^2) + sqrt(r_ag^2 - r_bg^2) - a sin(alpha)
    // = 56.802 + 47.872 - 70.627 = 34.047 mm; eps = 1.6476.
    let g_alpha = (0.1225f64.powi(2) - r_bp * r_bp).sqrt() + (0.098f64.powi(2) - r_bg * r_bg).sqrt() - 0.2065 * s20;
    assert!(close(g.g_alpha, g_alpha, 1e-12));
    assert!((g.g_alpha - 34.047e-3).abs() < 1e-6, "g_alpha = {}", g.g_alpha);
    assert!((g.eps_alpha - 1.6476).abs() < 1e-4, "eps = {}", g.eps_alpha);
    // Pitch point at r_bp tan(alpha) = 39.503 mm from T1; roots below the base circles.
    assert!((g.s_t1_pitch - 39.503e-3).abs() < 1e-6);
    assert!(g.pinion.r_f < g.pinion.r_b && g.gear.r_f < g.gear.r_b);
    assert!(close(g.pinion.r_f, 0.1155 - 1.25 * 0.007, 1e-12));
}

#[test]
fn involute_function_inverts() {
    for deg in [10.0, 20.0, 25.0, 35.0] {
        let a = f64::to_radians(deg);
        assert!((inv_inverse(inv(a)) - a).abs() < 1e-13);
    }
}

#[test]
fn profile_shift_gives_the_working_pressure_angle() {
    let mut p = Params::default();
    p.pinion.x_shift = 0.3;
    p.gear.x_shift = 0.2;
    let g = Geometry::new(&p).unwrap();
    // inv(alpha_w) = inv(alpha0) + 2 tan(alpha0) (x1 + x2) / (z1 + z2)
    let rhs = inv(p.alpha0) + 2.0 * p.alpha0.tan() * 0.5 / 59.0;
    assert!((inv(g.alpha_w) - rhs).abs() < 1e-15);
    assert!(g.alpha_w > p.alpha0 && g.a_w > 0.2065);
    // a_w cos(alpha_w) = a cos(alpha0): the base circles do not change.
    assert!(close(g.a_w * g.alpha_w.cos(), 0.2065 * p.alpha0.cos(), 1e-12));
}

#[test]
fn contacts_alternate_between_one_and_two_pairs() {
    let g = Geometry::new(&Params::default()).unwrap();
    let n = 10_000;
    let mut double = 0;
    for i in 0..n {
        let psi = (i as f64 + 0.5) / n as f64 * g.p_b;
        let c = g.contacts(psi / g.pinion.r_b + 7.0 * 2.0 * PI); // seven turns on
        assert!(c.n == 1 || c.n == 2);
        for pc in &c.pairs[..c.n] {
            assert!(pc.s_t1 >= g.s_t1_start - 1e-12 && pc.s_t1 <= g.s_t1_end + 1e-12);
        }
        if c.n == 2 {
            double += 1;
            assert!((c.pairs[1].s_t1 - c.pairs[0].s_t1 - g.p_b).abs() < 1e-12);
        }
    }
    // Fraction of the cycle in double contact = eps - 1.
    assert!(((double as f64 / n as f64) - (g.eps_alpha - 1.0)).abs() < 2e-4);
}

#[test]
fn tooth_indices_follow_the_rotation() {
    let g = Geometry::new(&Params::default()).unwrap();
    // One pinion turn = z_p mesh cycles: the pinion tooth in contact comes back.
    let c0 = g.contacts(0.1);
    let c1 = g.contacts(0.1 + 2.0 * PI);
    assert_eq!(c0.pairs[0].tooth_p, c1.pairs[0].tooth_p);
    assert_eq!((c1.pairs[0].tooth_g + 26 - c0.pairs[0].tooth_g) % 26, 33 % 26);
    // The next cycle brings the next pair of teeth.
    let c2 = g.contacts(0.1 + g.p_b / g.pinion.r_b);
    assert_eq!(c2.pairs[0].tooth_p, (c0.pairs[0].tooth_p + 1) % 33);
}

#[test]
fn bad_geometry_is_rejected_with_a_reason() {
    let mut p = Params::default();
    p.h_a = 0.5; // contact ratio below 1
    let e = Geometry::new(&p).unwrap_err();
    assert!(matches!(e, gearpair::core::ParamError::ContactRatio { .. }) && e.to_string().contains("contact ratio"), "{e}");
    let mut p = Params::default();
    p.pinion.z = 12;
    p.gear.z = 12;
    p.h_a = 1.5;
    assert!(Geometry::new(&p).is_err());
    let mut p = Params::default();
    p.module = f64::NAN;
    assert!(Geometry::new(&p).is_err());
}

#[test]
fn potential_energy_mesh_stiffness_within_15_percent_of_iso6336() {
    let p = Params::default();
    let m = Model::new(&p).unwrap();
    let iso = iso6336(&m.geo, &p);
    // ISO 6336-1 method B by hand: q' = 0.04723 + 0.15551/26 + 0.25791/33
    // (index 1 = fewer teeth), c'_th = 1/q' = 16.386, C_B = 0.975,
    // c' = 16.386 * 0.8 * 0.975 = 12.781 N/(mm um), c_ga = c'(0.75 eps + 0.25).
    let q = 0.04723 + 0.15551 / 26.0 + 0.25791 / 33.0;
    assert!(close(iso.c_th, 1.0 / q, 1e-12));
    assert!((iso.c_single - 12.781).abs() < 1e-3);
    let c_ga_b = iso.c_gamma_alpha * 69.0 * 1e6; // N/(mm um) * mm -> N/um -> N/m
    assert!((c_ga_b - 1.3102e9).abs() < 1e6, "{c_ga_b}");
    let ratio = m.k_mean / c_ga_b;
    assert!((0.85..=1.15).contains(&ratio), "k_mean {} vs ISO {} (ratio {ratio})", m.k_mean, c_ga_b);
    // Static deflection of order 15-25 um at the rated torque.
    let f_n = 2340.7 / m.geo.pinion.r_b;
    let d = f_n / m.k_mean;
    assert!((15e-6..25e-6).contains(&d), "static deflection {d}");
}

#[test]
fn single_pair_stiffness_is_largest_mid_path_and_double_contact_is_stiffer() {
    let p = Params::default();
    let g = Geometry::new(&p).unwrap();
    let tab = PairTable::new(&g, &p);
    let k = tab.values();
    let kmax = k.iter().cloned().fold(0.0, f64::max);
    assert!(k[0] < 0.8 * kmax && k[k.len() - 1] < 0.8 * kmax);
    // Single-pair values of order 1e9 N/m (c' b ~ 0.9e9 by ISO).
    assert!((5e8..2e9).contains(&kmax));
    // Double contact (psi near 0) is stiffer than single contact (psi near p_b).
    let k_double = mesh_stiffness_at(&g, &tab, 0.1 * g.double_zone());
    let k_single = mesh_stiffness_at(&g, &tab, g.double_zone() + 0.5 * (g.p_b - g.double_zone()));
    assert!(k_double > 1.4 * k_single, "{k_double} {k_single}");
}

#[test]
fn iso_option_reproduces_c_single_and_c_gamma_alpha() {
    let mut p = Params::default();
    p.stiffness_model = StiffnessModel::Iso6336;
    let m = Model::new(&p).unwrap();
    let iso = iso6336(&m.geo, &p);
    let to_si = 1e9 * p.b;
    assert!(close(m.k_mean, iso.c_gamma_alpha * to_si, 2e-3), "{} {}", m.k_mean, iso.c_gamma_alpha * to_si);
    let g = &m.geo;
    let k_single = mesh_stiffness_at(g, &m.k_pair, g.double_zone() + 0.5 * (g.p_b - g.double_zone()));
    assert!(close(k_single, iso.c_single * to_si, 1e-12));
    assert!(close(mean_mesh_stiffness(g, &m.k_pair), m.k_mean, 1e-12));
}

#[test]
fn stiffer_hub_means_stiffer_mesh() {
    // Sainsot's fillet-foundation compliance grows with h_f = r_f / r_hub.
    let mut p = Params::default();
    let k0 = Model::new(&p).unwrap().k_mean;
    p.pinion.r_hub *= 2.0;
    p.gear.r_hub *= 2.0;
    let k1 = Model::new(&p).unwrap().k_mean;
    assert!(k1 > 1.05 * k0, "{k0} {k1}");
}
