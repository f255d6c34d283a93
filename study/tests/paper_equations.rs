//! The paper's eq. (1) as printed (docs/model.md, section 10): each hand
//! derivation against its computation.

use gearpair::core::dynamics::{N_STATE, TG, TP};
use gearpair::core::{Model, Params, T_IN_RATED};
use gearpair_study::paper_equations::*;

fn pair() -> (Model, PaperPair) {
    let m = Model::new(&Params::default()).unwrap();
    let sp = PaperPair::new(&m, T_IN_RATED);
    (m, sp)
}

#[test]
fn printed_delta_is_not_invariant_under_a_rigid_rotation() {
    let (m, sp) = pair();
    let phi = 2.0 * std::f64::consts::PI / 33.0;
    let q = sp.rigid_rotation(phi);
    // The model's delta (base radii as levers) does not see the rotation ...
    let mut y = [0.0; N_STATE];
    y[TP] = q[2];
    y[TG] = q[5];
    assert!(m.dte(&y).abs() < 1e-15, "model's delta {}", m.dte(&y));
    // ... the printed one (radii of curvature as levers) sees s theta_p (1 + r_bp/r_bg).
    let static_deflection = sp.static_force_base() / sp.k_mean;
    for s in [sp.s_path.0, 0.5 * sp.s_path.0, 0.5 * sp.s_path.1, sp.s_path.1] {
        let hand = s * phi * (1.0 + sp.r_bp / sp.r_bg);
        let got = sp.delta_printed(&q, s, 0.0);
        assert!((got - hand).abs() < 1e-12 * hand.abs(), "s = {s}: {got} vs {hand}");
        assert!(got.abs() > 100.0 * static_deflection, "one mesh cycle's rotation dwarfs the deflection: {got}");
    }
    assert!(sp.delta_printed(&q, 0.0, 0.0).abs() < 1e-15, "at the pitch point the levers agree");
}

#[test]
fn printed_torque_balance_triples_the_static_mesh_force() {
    let (_, sp) = pair();
    // T_p / (r_bp tan a) against T_p / r_bp: 59.3 kN against 21.6 kN (the paper's pair, 2340.7 N m).
    let printed = sp.static_force_printed(0.0);
    assert!((printed - T_IN_RATED / (sp.r_bp * sp.alpha.tan())).abs() < 1e-9 * printed);
    assert!((printed / 1e3 - 59.25).abs() < 0.05, "{printed}");
    assert!((sp.static_force_base() / 1e3 - 21.566).abs() < 0.001);
    assert!((printed / sp.static_force_base() - 1.0 / sp.alpha.tan()).abs() < 1e-12);
}

#[test]
fn random_contact_position_drives_a_random_walk_of_the_rigid_rotation() {
    let (_, sp) = pair();
    // sigma_omega(T) = gain sigma_s sqrt(noise.dt T) for Gaussian samples
    // every noise.dt, linear in between (the variance of their integral).
    let closed = |t: f64| sp.rigid_gain() * sp.sigma_s * (sp.noise_dt * t).sqrt();
    let mc: Vec<f64> = [0.25, 1.0, 4.0].iter().map(|&t| sp.rigid_speed_rms(WALK_SEEDS, t)).collect();
    for (t, v) in [0.25, 1.0, 4.0].iter().zip(&mc) {
        assert!((v / closed(*t) - 1.0).abs() < 0.15, "T = {t}: {v} rad/s against {}", closed(*t));
    }
    // Not stationary: the speed's spread doubles for each fourfold record length.
    assert!((mc[1] / mc[0] - 2.0).abs() < 0.3 && (mc[2] / mc[1] - 2.0).abs() < 0.3, "{mc:?}");
}

#[test]
fn rk4_limit_and_the_papers_step() {
    let (m, sp) = pair();
    assert!((rk4_gain(RK4_IMAGINARY_LIMIT) - 1.0).abs() < 1e-12);
    assert!(rk4_gain(0.99 * RK4_IMAGINARY_LIMIT) < 1.0 && rk4_gain(1.01 * RK4_IMAGINARY_LIMIT) > 1.0);
    // Just inside the limit at the mean stiffness, outside at the double-contact peak.
    let h = PAPER_STEP;
    assert!(sp.highest_mode(sp.k_mean, 0.0, 0.0) * h < RK4_IMAGINARY_LIMIT);
    assert!(sp.highest_mode(sp.k_max, 0.0, 0.0) * h > RK4_IMAGINARY_LIMIT);
    // The undamped printed equations with mu_0 as printed: the paper's step
    // diverges, steps that resolve the mesh mode stay bounded and agree.
    let omega = Params::default().omega0;
    assert!(sp.free_growth(&m, omega, h, 1.0, sp.mu0, false).is_infinite());
    let fine = [1e-5, 5e-6].map(|hh| sp.free_growth(&m, omega, hh, 1.0, sp.mu0, false));
    assert!(fine.iter().all(|g| *g < 10.0) && (fine[0] / fine[1] - 1.0).abs() < 0.05, "{fine:?}");
}

#[test]
fn without_damping_sigma_has_no_steady_value() {
    let p = Params::default();
    let (damped, undamped) = damped_and_undamped(&p, T_IN_RATED).unwrap();
    let spread = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max) / v.iter().cloned().fold(f64::INFINITY, f64::min) - 1.0;
    // The model's damping: the same sigma over every record length (to 1 %) ...
    assert!(spread(&damped) < 0.01, "damped {damped:?}");
    // ... none: the start-up transient never decays; sigma is many times
    // larger and changes with the record length.
    assert!(undamped.iter().zip(&damped).all(|(u, d)| *u > 5.0 * d), "{undamped:?} vs {damped:?}");
    assert!(spread(&undamped) > 0.1, "undamped {undamped:?}");
}
