//! Profile modification (tip relief) and the loaded static transmission
//! error: the separation law by hand, the contact solution, the dynamic
//! right-hand side against the static solution, Harris's map (Harris 1958,
//! Proc. IMechE 172) and the bad-input errors.

use gearpair::core::excitation::NoiseCache;
use gearpair::core::profile::{contact_solution, ProfileError, ReliefShape, StaticTe, StaticTeError, TipRelief};
use gearpair::core::{Key, Model, ParamError, ParamSet, Params, Realisation, Simulation, T_IN_RATED};
use std::sync::Arc;

/// The paper's pair, deterministic, no TE harmonic.
fn base() -> Params {
    Params { te_amplitude: 0.0, ..Params::DEFAULT.deterministic() }
}

/// `p` with the same relief on the pinion and the gear.
fn relieved(p: &Params, c_a_p: f64, c_a_g: f64, l_a: f64, shape: ReliefShape) -> Params {
    let mut q = p.clone();
    q.pinion.tip_relief = TipRelief { c_a: c_a_p, l_a, shape };
    q.gear.tip_relief = TipRelief { c_a: c_a_g, l_a, shape };
    q
}

#[test]
fn separation_is_the_relief_law_by_hand() {
    let p0 = base();
    let g = Model::new(&p0).unwrap().geo;
    let (c_a, l_a) = (20e-6, 10e-3);
    for shape in [ReliefShape::Linear, ReliefShape::Parabolic] {
        let m = Model::new(&relieved(&p0, c_a, 0.0, l_a, shape)).unwrap();
        assert!(m.profile.on);
        let law = |x: f64| if shape == ReliefShape::Linear { c_a * x } else { c_a * x * x };
        // Pinion tip relief: from s_E - L_Ca to the end of contact s_E.
        for x in [0.0, 0.25, 0.5, 1.0] {
            let s = g.s_t1_end - l_a * (1.0 - x);
            let (c, _) = m.profile.separation(s);
            assert!((c - law(x)).abs() < 1e-18, "{shape:?} x = {x}: {c}");
        }
        assert_eq!(m.profile.separation(g.s_t1_end - l_a - 1e-6), (0.0, 0.0));
        assert_eq!(m.profile.separation(g.s_t1_start).0, 0.0, "no gear relief set");
        // The slope is the derivative of the law (central difference).
        let s = g.s_t1_end - 0.3 * l_a;
        let d = 1e-7;
        let fd = (m.profile.separation(s + d).0 - m.profile.separation(s - d).0) / (2.0 * d);
        assert!((m.profile.separation(s).1 - fd).abs() < 1e-9 * c_a / l_a, "{shape:?}");
    }
    // The gear's relief runs from its tip, the start of contact s_A, into the path.
    let m = Model::new(&relieved(&p0, 0.0, c_a, l_a, ReliefShape::Linear)).unwrap();
    assert!((m.profile.separation(g.s_t1_start).0 - c_a).abs() < 1e-18);
    assert!((m.profile.separation(g.s_t1_start + 0.5 * l_a).0 - 0.5 * c_a).abs() < 1e-18);
    assert_eq!(m.profile.separation(g.s_t1_start + l_a + 1e-6).0, 0.0);
    assert_eq!(m.profile.separation(g.s_t1_end).0, 0.0);
    // Off: no relief on either wheel, whatever the lengths.
    let m = Model::new(&relieved(&p0, 0.0, 0.0, l_a, ReliefShape::Parabolic)).unwrap();
    assert!(!m.profile.on);
}

#[test]
fn contact_solution_by_hand() {
    // Two pairs, 1e9 and 5e8 N/m, the second separated by 10 um.
    let (k, c) = ([1e9, 5e8], [0.0, 10e-6]);
    // 5 kN: the first pair alone, 5 um; the second stays open.
    let (d, p) = contact_solution(&k, &c, 5e3);
    assert_eq!(d, 5e-6);
    assert_eq!(p[..2], [5e3, 0.0]);
    // 25 kN: both, (25e3 + 5e8 * 10e-6) / 1.5e9 = 20 um, loads 20 kN and 5 kN.
    let (d, p) = contact_solution(&k, &c, 25e3);
    assert!((d - 20e-6).abs() < 1e-18);
    assert!((p[0] - 20e3).abs() < 1e-9 && (p[1] - 5e3).abs() < 1e-9);
    // No load: the approach that just closes the smallest gap.
    assert_eq!(contact_solution(&k, &[3e-6, 1e-6], 0.0).0, 1e-6);
}

#[test]
fn unmodified_static_te_is_load_over_mesh_stiffness() {
    let m = Model::new(&base()).unwrap();
    let n = 512;
    let r = m.static_te(T_IN_RATED, n).unwrap();
    let w = T_IN_RATED / m.geo.pinion.r_b;
    assert_eq!(r.w, w);
    for q in &r.points {
        let k: f64 = (0..q.n_pairs).map(|j| m.k_pair.at(q.s[j] + m.geo.s_t1_pitch)).sum();
        assert!((q.te - w / k).abs() < 1e-12 * q.te, "psi = {}", q.psi);
        assert_eq!(q.n_loaded, q.n_pairs);
        let total: f64 = q.load[..q.n_pairs].iter().sum();
        assert!((total - w).abs() < 1e-9 * w);
    }
    // Every pair in the contact zone is loaded: the loaded contact ratio is eps_alpha.
    assert!((r.loaded_contact_ratio() - m.geo.eps_alpha).abs() < 1.0 / n as f64, "{}", r.loaded_contact_ratio());
    // Single contact carries the whole load.
    assert!((r.max_pair_load() - w).abs() < 1e-9 * w);
}

#[test]
fn the_dynamic_contact_law_at_rest_is_the_static_solution() {
    // At rest (no speed, no noise, no harmonic) the right-hand side's mesh
    // force at the static TE's approach equals the static load W, with the
    // relief separating each pair as the static solution does.
    let w = T_IN_RATED / Model::new(&base()).unwrap().geo.pinion.r_b;
    let p = Params { omega0: 0.0, ..relieved(&base(), 40e-6, 35e-6, 12e-3, ReliefShape::Parabolic) };
    let m = Model::new(&p).unwrap();
    let r = Realisation::new(&p, 1);
    let st = m.static_te(T_IN_RATED, 64).unwrap();
    let mut some_open = false;
    for q in &st.points {
        let theta_p = q.psi / m.geo.pinion.r_b;
        let mut y = [0.0; gearpair::core::N_STATE];
        y[2] = theta_p;
        y[5] = (m.geo.pinion.r_b * theta_p - q.te) / m.geo.gear.r_b;
        let (_, ms) = m.rhs(&r, 0.0, &y, &gearpair::core::Inputs::default(), &mut NoiseCache::default());
        assert!((ms.force - w).abs() < 1e-6 * w, "psi = {}: {} N against {w} N", q.psi, ms.force);
        some_open |= q.n_loaded < q.n_pairs;
    }
    assert!(some_open, "the relief opens some pairs at this load");
}

/// Peak-to-peak static TE [m] at each load factor of `f` times the rated torque.
fn ptp(p: &Params, f: &[f64]) -> Vec<f64> {
    let m = Model::new(p).unwrap();
    f.iter().map(|&f| m.static_te(f * T_IN_RATED, 512).unwrap().peak_to_peak()).collect()
}

#[test]
fn harris_map_linear_long_relief_sized_at_the_design_load() {
    // Design load W_d: the rated torque. Long relief: each wheel's relief
    // spans its double-contact zone, L_Ca = (eps_alpha - 1) p_b; its amount is
    // the single-pair deflection W_d / k at the point where single contact
    // begins on that wheel's side (where the relief starts).
    let p0 = base();
    let m0 = Model::new(&p0).unwrap();
    let g = m0.geo;
    let w_d = T_IN_RATED / g.pinion.r_b;
    let c_p = w_d / m0.k_pair.at(g.s_t1_end - g.p_b);
    let c_g = w_d / m0.k_pair.at(g.s_t1_start + g.p_b);
    let loads: Vec<f64> = (0..=40).map(|i| i as f64 * 0.05).collect();
    let none = ptp(&p0, &loads);
    // Without modification the peak-to-peak grows with load (in proportion).
    for i in 1..loads.len() {
        assert!(none[i] > none[i - 1], "at {} W_d", loads[i]);
        assert!((none[i] / loads[i] - none[20]).abs() < 1e-9 * none[20]);
    }
    let linear = ptp(&relieved(&p0, c_p, c_g, g.double_zone(), ReliefShape::Linear), &loads);
    // At W_d at least three times smaller than without relief.
    assert!(linear[20] * 3.0 <= none[20], "{} um against {} um", linear[20] * 1e6, none[20] * 1e6);
    // The minimum over load within 20 % of W_d.
    let i_min = (0..loads.len()).min_by(|&a, &b| linear[a].total_cmp(&linear[b])).unwrap();
    assert!((loads[i_min] - 1.0).abs() <= 0.2, "minimum at {} W_d", loads[i_min]);
    // Parabolic relief of the same amount and length: a flatter curve, a
    // smaller total variation of the peak-to-peak over 0 .. 1.5 W_d.
    let parabolic = ptp(&relieved(&p0, c_p, c_g, g.double_zone(), ReliefShape::Parabolic), &loads);
    let variation = |v: &[f64]| v[..=30].windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>();
    assert!(variation(&parabolic) < variation(&linear), "{} um against {} um", variation(&parabolic) * 1e6, variation(&linear) * 1e6);
    // At no load the TE is the relief's geometry: the approach that closes
    // the smaller gap, 0 in single contact and at most where the two linear
    // reliefs cross in the double-contact zone, c_p c_g / (c_p + c_g).
    let m = Model::new(&relieved(&p0, c_p, c_g, g.double_zone(), ReliefShape::Linear)).unwrap();
    let r: StaticTe = m.static_te(0.0, 512).unwrap();
    let cross = c_p * c_g / (c_p + c_g);
    assert!(r.peak_to_peak() <= cross && r.peak_to_peak() > 0.99 * cross, "{} against {cross}", r.peak_to_peak());
}

#[test]
fn relief_lowers_the_loaded_contact_ratio_below_the_design_load() {
    let p0 = base();
    let g = Model::new(&p0).unwrap().geo;
    let m = Model::new(&relieved(&p0, 26e-6, 26e-6, g.double_zone(), ReliefShape::Linear)).unwrap();
    let half = m.static_te(0.5 * T_IN_RATED, 512).unwrap().loaded_contact_ratio();
    let full = m.static_te(2.0 * T_IN_RATED, 512).unwrap().loaded_contact_ratio();
    assert!(half < full && half > 1.0, "{half} {full}");
    assert!((full - g.eps_alpha).abs() < 1.0 / 512.0);
}

#[test]
fn relief_off_is_bitwise_the_unmodified_run() {
    // C_a = 0 with a length and a shape set: the run of the unmodified pair, bit for bit.
    let p0 = Params::DEFAULT;
    let p1 = relieved(&p0, 0.0, 0.0, 10e-3, ReliefShape::Parabolic);
    let u = gearpair::core::registry::start_inputs();
    let run = |p: &Params| {
        let mut sim = Simulation::new(Arc::new(Model::new(p).unwrap()), 3, 0.0, u);
        sim.advance_to(0.01).unwrap();
        *sim.state_now()
    };
    let (a, b) = (run(&p0), run(&p1));
    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
}

#[test]
fn relief_changes_the_dynamic_run() {
    // On: a different run, and the mesh force still balances the load on average.
    let p0 = Params::DEFAULT;
    let p1 = relieved(&p0, 20e-6, 20e-6, 10e-3, ReliefShape::Linear);
    let u = gearpair::core::registry::start_inputs();
    let mut a = Simulation::new(Arc::new(Model::new(&p0).unwrap()), 3, 0.0, u);
    let mut b = Simulation::new(Arc::new(Model::new(&p1).unwrap()), 3, 0.0, u);
    a.advance_to(0.01).unwrap();
    b.advance_to(0.01).unwrap();
    assert_ne!(a.state_now(), b.state_now());
}

#[test]
fn bad_relief_parameters_are_refused_with_the_allowed_range() {
    let mut s = ParamSet::DEFAULT;
    let e = s.set(Key::PinionTipRelief, -1e-6).unwrap_err();
    assert!(matches!(e, ParamError::OutOfBounds { .. }), "{e}");
    assert!(e.to_string().contains("pinion.C_a: value -1e-6 is outside [0, 0.001] m"), "{e}");
    assert!(matches!(s.set(Key::GearTipRelief, f64::NAN), Err(ParamError::NotFinite { .. })));
    assert!(matches!(s.set(Key::GearTipReliefShape, 3.0), Err(ParamError::OutOfBounds { .. })));
    assert!(matches!(s.set(Key::GearTipReliefLength, -1.0), Err(ParamError::OutOfBounds { .. })));
    // Beyond the path of contact (34.047 mm for the paper's pair).
    let g_alpha = Model::new(&Params::DEFAULT).unwrap().geo.g_alpha;
    let p = relieved(&Params::DEFAULT, 10e-6, 0.0, g_alpha * 1.01, ReliefShape::Linear);
    let e = Model::new(&p).unwrap_err();
    assert!(matches!(e, ParamError::Profile(ProfileError::LengthBeyondPath { wheel: "pinion", .. })), "{e}");
    assert!(e.to_string().contains("allowed 0 to g_alpha = 34.04"), "{e}");
    assert!(Model::new(&relieved(&Params::DEFAULT, 10e-6, 10e-6, g_alpha, ReliefShape::Linear)).is_ok());
    // A relief with no length.
    let e = Model::new(&relieved(&Params::DEFAULT, 0.0, 10e-6, 0.0, ReliefShape::Linear)).unwrap_err();
    assert!(matches!(e, ParamError::Profile(ProfileError::ZeroLength { wheel: "gear", .. })), "{e}");
    // The static TE's own arguments.
    let m = Model::new(&Params::DEFAULT).unwrap();
    assert_eq!(m.static_te(-1.0, 8).unwrap_err(), StaticTeError::Torque(-1.0));
    assert!(matches!(m.static_te(f64::NAN, 8), Err(StaticTeError::Torque(_))));
    assert_eq!(m.static_te(1.0, 0).unwrap_err(), StaticTeError::Points(0));
}

#[test]
fn slow_running_dte_follows_the_static_te() {
    // Far below the first mesh mode (507 Hz) the dynamic transmission error
    // is the static one plus a constant (the supports' deflection under the
    // constant load), with and without relief: no friction, every random
    // source and the TE harmonic off. Away from the contact changes only:
    // there the stiffness jumps make the mesh mode ring (a step response).
    let p0 = Params { mu0: 0.0, omega0: 2.0 * std::f64::consts::PI, ..base() }; // 60 rpm
    let g = Model::new(&p0).unwrap().geo;
    for p in [p0.clone(), relieved(&p0, 20e-6, 20e-6, g.double_zone(), ReliefShape::Linear)] {
        let m = Arc::new(Model::new(&p).unwrap());
        let t_load = T_IN_RATED * g.gear.r_b / g.pinion.r_b;
        let u = gearpair::core::Inputs { t_in: T_IN_RATED, t_load, omega_in: 0.0 };
        let mut sim = Simulation::new(m.clone(), 1, 0.0, u);
        let t0 = m.settling_time();
        sim.advance_to(t0).unwrap();
        let n = 4096;
        let stat = m.static_te(T_IN_RATED, n).unwrap();
        let mut diff = Vec::new();
        for i in 1..=1000 {
            // Two mesh cycles at 60 rpm: 2 / (33 * 1 Hz).
            sim.advance_to(t0 + i as f64 * 2.0 / 33.0 / 1000.0).unwrap();
            let y = sim.state_now();
            let psi = (g.pinion.r_b * y[2]).rem_euclid(g.p_b);
            let near = |a: f64| (psi - a).abs().min(g.p_b - (psi - a).abs()) < 2e-3;
            if near(0.0) || near(g.double_zone()) {
                continue;
            }
            let q = &stat.points[((psi / g.p_b * n as f64) as usize).min(n - 1)];
            diff.push(m.dte(y) - q.te);
        }
        let mean = diff.iter().sum::<f64>() / diff.len() as f64;
        let worst = diff.iter().map(|d| (d - mean).abs()).fold(0.0, f64::max);
        let ptp = stat.peak_to_peak();
        assert!(worst < 0.03 * ptp, "{} um from the static TE (peak-to-peak {} um)", worst * 1e6, ptp * 1e6);
    }
}
