//! Equations of motion and integrator: statics, energy balance of friction,
//! RK4 order, steady running, contact loss, stability limit.

// Independent reference values from the platform's libm (these tests run on
// linux64); the model itself takes its functions from core::math.
#![allow(clippy::disallowed_methods)]
// The tests change parameters one at a time from the defaults, as a user would.
#![allow(clippy::field_reassign_with_default)]

use gearpair::core::dynamics::*;
use gearpair::core::excitation::NoiseCache;
use gearpair::core::integrator::{
    balanced_load_torque, static_equilibrium, static_equilibrium_within, SimState, EQUILIBRIUM_MAX_ITERATIONS,
};
use gearpair::core::*;
use std::sync::Arc;

const T_IN: f64 = T_IN_RATED;

/// The seed of these runs (deterministic ones: any seed gives the same run).
const SEED: u32 = 1;

/// The realisation of `m` these tests use.
fn real(m: &Model) -> Realisation {
    Realisation::new(&m.params, SEED)
}

fn deterministic(mut p: Params) -> Params {
    p.te_random = false;
    p.friction_random = false;
    p.contact_random = false;
    p
}

fn balanced_sim(p: &Params) -> Simulation {
    let t_load = balanced_load_torque(p, T_IN, p.omega0).unwrap();
    Simulation::from_params(p, SEED, 0.0, Inputs { t_in: T_IN, t_load, omega_in: p.omega0 }).unwrap()
}

/// A state at rest in the middle of the single-contact zone, displaced from
/// equilibrium by `dy` (free vibration with no contact change).
fn at_rest_mid_single_zone(m: &Model, u: &InputRamp, dy: &[(usize, f64)]) -> SimState {
    let g = &m.geo;
    let psi = g.double_zone() + 0.5 * (g.p_b - g.double_zone());
    let mut y = static_equilibrium(m, &real(m), 0.0, psi / g.pinion.r_b, 0.0, u).y;
    for &(i, d) in dy {
        y[i] += d;
    }
    SimState { t0: 0.0, k: 0, y, t: 0.0, y_now: y, inputs: *u }
}

#[test]
fn static_compression_at_zero_speed_is_f_n_over_k_m() {
    let mut p = deterministic(Params::default());
    p.te_amplitude = 0.0;
    p.omega0 = 0.0;
    let m = Model::new(&p).unwrap();
    let r_ratio = m.geo.gear.r_b / m.geo.pinion.r_b;
    let u = InputRamp::constant(Inputs { t_in: T_IN, t_load: T_IN * r_ratio, omega_in: 0.0 });
    let st = at_rest_mid_single_zone(&m, &u, &[]);
    let mut noise = NoiseCache::default();
    let (dy, ms) = m.rhs(&real(&m), 0.0, &st.y, &u.u, &mut noise);
    let f_n = T_IN / m.geo.pinion.r_b;
    assert_eq!(ms.n_pairs, 1);
    assert!((ms.force - f_n).abs() < 1e-6 * f_n, "force {} vs {}", ms.force, f_n);
    assert!((ms.dte - f_n / ms.stiffness).abs() < 1e-6 * ms.dte, "dte {} vs F/k {}", ms.dte, f_n / ms.stiffness);
    // Bearings carry the mesh force: |F_b| = F_n on each wheel.
    let fb_p = (ms.bearing[0].powi(2) + ms.bearing[1].powi(2)).sqrt();
    assert!((fb_p - f_n).abs() < 1e-6 * f_n);
    for a in dy[6..12].iter() {
        assert!(a.abs() < 1e-6, "residual acceleration {a}");
    }
    // And it stays there: 20 ms later nothing has moved.
    let mut sim = Simulation::new(Arc::new(m), SEED, 0.0, u.u);
    sim.restore(st);
    sim.advance_to(0.02).unwrap();
    assert!((sim.outputs().mesh.dte - ms.dte).abs() < 1e-9 * ms.dte.abs().max(1e-6) + 1e-12);
}

#[test]
fn friction_power_equals_minus_mu_n_times_sliding_speed() {
    // Friction forces are the difference of two right-hand sides, with mu0 and
    // with mu = 0; their power on both wheels must be -mu N |v_s| (smoothed).
    let p = deterministic(Params::default());
    let m = Model::new(&p).unwrap();
    let mut q = p.clone();
    q.mu0 = 0.0;
    let m0 = Model::new(&q).unwrap();
    let mut sim = balanced_sim(&p);
    let u = sim.inputs().u;
    let (sa, ca) = m.geo.alpha_w.sin_cos();
    let mut checked_single = 0;
    for i in 1..400 {
        sim.advance_to(i as f64 * 2.3e-5).unwrap();
        let y = *sim.state_now();
        let mut nc = NoiseCache::default();
        let (a1, ms) = m.rhs(&real(&m), 0.0, &y, &u, &mut nc);
        let (a0, ms0) = m0.rhs(&real(&m0), 0.0, &y, &u, &mut nc);
        assert_eq!(ms.force, ms0.force);
        let d = |j: usize| a1[j] - a0[j];
        let power = p.pinion.mass * (d(VXP) * y[VXP] + d(VYP) * y[VYP])
            + p.pinion.inertia * d(WP) * y[WP]
            + p.gear.mass * (d(VXG) * y[VXG] + d(VYG) * y[VYG])
            + p.gear.inertia * d(WG) * y[WG];
        assert!(power < 0.0, "friction must dissipate: {power}");
        if ms.n_pairs == 1 {
            // Sliding speed from the kinematics: v_s = omega_p X_p - omega_g X_g - t.(v_p - v_g).
            let s = ms.s;
            let x_p = m.geo.pinion.r_b * m.geo.alpha_w.tan() + s;
            let x_g = m.geo.gear.r_b * m.geo.alpha_w.tan() - s;
            let vt = ca * (y[VXP] - y[VXG]) - sa * (y[VYP] - y[VYG]);
            let v_s = y[WP] * x_p - y[WG] * x_g - vt;
            // At the nominal ratio this is (omega_p + omega_g) s (He et al. 2007).
            let v_rigid = (y[WP] + y[WG]) * s;
            assert!((v_s - v_rigid).abs() < 0.05 * v_rigid.abs() + 0.3, "{v_s} {v_rigid}");
            let lambda = v_s.abs() / (v_s * v_s + p.v_reg * p.v_reg).sqrt();
            let expected = -p.mu0 * ms.force.abs() * v_s.abs() * lambda;
            assert!((power - expected).abs() < 1e-9 * expected.abs(), "{power} vs {expected}");
            checked_single += 1;
        }
    }
    assert!(checked_single > 100);
}

fn error_at(h: f64, h_ref: f64, make: &dyn Fn(f64) -> Simulation, t_end: f64) -> f64 {
    let mut a = make(h);
    let mut b = make(h_ref);
    let mut err: f64 = 0.0;
    for i in 1..=50 {
        let t = i as f64 * t_end / 50.0;
        a.advance_to(t).unwrap();
        b.advance_to(t).unwrap();
        err = err.max((a.outputs().mesh.dte - b.outputs().mesh.dte).abs());
    }
    err
}

#[test]
fn rk4_is_fourth_order_between_contact_changes() {
    // Free vibration at rest in single contact: smooth right-hand side.
    let make = |h: f64| {
        let mut p = deterministic(Params::default());
        p.te_amplitude = 0.0;
        p.omega0 = 0.0;
        p.h = h;
        let m = Model::new(&p).unwrap();
        let r = m.geo.gear.r_b / m.geo.pinion.r_b;
        let u = InputRamp::constant(Inputs { t_in: T_IN, t_load: T_IN * r, omega_in: 0.0 });
        let st = at_rest_mid_single_zone(&m, &u, &[(YP, 2e-6), (TG, 2e-8), (VXG, 1e-3)]);
        let mut sim = Simulation::new(Arc::new(m), SEED, 0.0, u.u);
        sim.restore(st);
        sim
    };
    let e1 = error_at(8e-6, 2.5e-7, &make, 2e-3);
    let e2 = error_at(4e-6, 2.5e-7, &make, 2e-3);
    let order = (e1 / e2).log2();
    assert!((3.5..4.5).contains(&order), "observed order {order} ({e1:e}, {e2:e})");
}

#[test]
fn rk4_keeps_fourth_order_through_stiffness_jumps() {
    // Running: the pair stiffness jumps where a pair enters or leaves contact
    // and the random processes have kinks at their samples. Plain fixed-step
    // RK4 drops to first order there; the steps split at those instants keep
    // fourth order (docs/model.md, section 5).
    let make = |h: f64| {
        let mut p = Params::default();
        p.h = h;
        balanced_sim(&p)
    };
    let e1 = error_at(8e-6, 2.5e-7, &make, 5e-3);
    let e2 = error_at(4e-6, 2.5e-7, &make, 5e-3);
    let order = (e1 / e2).log2();
    assert!((3.3..4.7).contains(&order), "observed order {order} ({e1:e}, {e2:e})");
    // Turning backwards (pairs enter at the other end of the cycle).
    let make_back = |h: f64| {
        let mut p = Params::default();
        p.h = h;
        p.omega0 = -p.omega0;
        balanced_sim(&p)
    };
    let e1 = error_at(8e-6, 2.5e-7, &make_back, 5e-3);
    let e2 = error_at(4e-6, 2.5e-7, &make_back, 5e-3);
    let order = (e1 / e2).log2();
    assert!((3.3..4.7).contains(&order), "backwards: observed order {order} ({e1:e}, {e2:e})");
}

fn mean_speeds(sim: &mut Simulation, t_start: f64, n: usize, dt: f64) -> (f64, f64) {
    sim.advance_to(t_start).unwrap();
    let (mut sum_p, mut sum_g) = (0.0, 0.0);
    for i in 1..=n {
        sim.advance_to(t_start + i as f64 * dt).unwrap();
        let o = sim.outputs();
        sum_p += o.pinion.omega;
        sum_g += o.gear.omega;
    }
    (sum_p / n as f64, sum_g / n as f64)
}

#[test]
fn steady_running_ratio_and_friction_loss() {
    let p = Params::default();
    let mut sim = balanced_sim(&p);
    let (wp, wg) = mean_speeds(&mut sim, 0.02, 3000, 1e-4);
    assert!(((wg / wp) - 33.0 / 26.0).abs() < 1e-4 * 33.0 / 26.0, "ratio {} ({wp} {wg})", wg / wp);
    // Loss: T_load below the ideal T_in r_bg/r_bp by the friction loss, which
    // Ohlendorf's loss factor H_V = pi (1/z1 + 1/z2) (1 - eps + eps1^2 + eps2^2)
    // estimates as mu0 H_V (ISO/TR 14179-2) for equal load sharing in double contact.
    let g = &sim.model().geo;
    let ideal = T_IN * g.gear.r_b / g.pinion.r_b;
    let t_load = balanced_load_torque(&p, T_IN, p.omega0).unwrap();
    let loss = 1.0 - t_load / ideal;
    let eps1 = (g.s_t1_end - g.s_t1_pitch) / g.p_b;
    let eps2 = (g.s_t1_pitch - g.s_t1_start) / g.p_b;
    let h_v = std::f64::consts::PI * (1.0 / 33.0 + 1.0 / 26.0) * (1.0 - g.eps_alpha + eps1 * eps1 + eps2 * eps2);
    let expected = p.mu0 * h_v;
    assert!(loss > 0.0);
    assert!((loss - expected).abs() < 0.1 * expected, "loss {loss} vs mu0 H_V {expected}");
}

#[test]
fn balanced_load_keeps_the_operating_point() {
    // Deterministic: the quasi-static balance leaves a mean torque imbalance
    // below 0.05 % of T_in (the dynamic friction loss differs a little).
    let p = deterministic(Params::default());
    let mut sim = balanced_sim(&p);
    let w0 = sim.outputs().pinion.omega;
    sim.advance_to(0.3).unwrap();
    let accel = (sim.outputs().pinion.omega - w0) / 0.3;
    let j_eq = p.pinion.inertia + p.gear.inertia * (33.0f64 / 26.0).powi(2);
    assert!((accel * j_eq).abs() < 5e-4 * T_IN, "imbalance {} N m", accel * j_eq);
    // Random friction makes the free rotation a random walk; the
    // speed-regulating load (load.c) holds the mean speed.
    let mut p = Params::default();
    p.c_load = 3.0;
    let mut sim = balanced_sim(&p);
    let (wp, _) = mean_speeds(&mut sim, 0.2, 1000, 3e-4);
    assert!((wp - p.omega0).abs() < 1e-3 * p.omega0, "mean pinion speed {wp} vs {}", p.omega0);
}

#[test]
fn contact_loss_and_back_flank_impacts() {
    // Release the rated torque suddenly: the compressed mesh springs back
    // through zero; with a large backlash the teeth separate (contact lost),
    // with a small one the back flanks hit.
    let run = |backlash: f64| {
        let mut p = deterministic(Params::default());
        p.backlash = backlash;
        let mut sim = balanced_sim(&p);
        sim.advance_to(1e-3).unwrap();
        sim.set_inputs(Inputs { t_in: 0.0, t_load: 0.0, omega_in: 0.0 }).unwrap();
        let (mut lost, mut back, mut min_force) = (0, 0, f64::INFINITY);
        for i in 1..=400 {
            sim.advance_to(1e-3 + i as f64 * 5e-6).unwrap();
            let o = sim.outputs();
            match o.mesh.contact {
                0 => {
                    lost += 1;
                    assert_eq!(o.mesh.force, 0.0);
                    assert_eq!(o.mesh.friction, 0.0);
                }
                -1 => back += 1,
                _ => assert!(o.mesh.force > 0.0),
            }
            min_force = min_force.min(o.mesh.force);
        }
        (lost, back, min_force)
    };
    let (lost, back, min_force) = run(1e-2);
    assert!(lost > 0 && back == 0 && min_force >= 0.0, "lost {lost} back {back}");
    let (_, back, min_force) = run(2e-6);
    assert!(back > 0 && min_force < 0.0, "back {back} min force {min_force}");
}

#[test]
fn highest_mode_near_4_khz_and_the_papers_step_diverges() {
    let p = Params::default();
    let m = Model::new(&p).unwrap();
    let f = m.natural_frequencies();
    assert!(f[0] < 1e-3, "rigid-body mode {}", f[0]);
    assert!((3500.0..4500.0).contains(&f[5]), "highest mode {}", f[5]);
    // RK4's stability limit on the imaginary axis is |lambda h| = 2.83.
    let h_max = 2.83 / (2.0 * std::f64::consts::PI * f[5]);
    assert!(h_max < 1.5e-4);
    // The paper's model has no damping: its 0.15 ms step blows up.
    let mut q = p.clone();
    q.h = 1.5e-4;
    q.zeta_mesh = 0.0;
    q.zeta_bearing = 0.0;
    let mut sim = balanced_sim(&q);
    let before = sim.state();
    match sim.advance_to(0.1) {
        Err(SimError::Diverged { .. }) => {}
        other => panic!("the paper's 0.15 ms step should diverge, got {other:?}"),
    }
    assert_eq!(sim.state(), before, "a diverged advance keeps the last good state");
    // The default step is far inside the limit.
    assert!(p.h < 0.1 * h_max);
}

#[test]
fn speed_driven_mode_holds_the_input_speed_and_carries_the_load() {
    let mut p = Params::default();
    p.drive_mode = DriveMode::Speed;
    let t_load = balanced_load_torque(&p, T_IN, p.omega0).unwrap();
    let mut sim = Simulation::from_params(&p, SEED, 0.0, Inputs { t_in: 0.0, t_load, omega_in: p.omega0 }).unwrap();
    sim.advance_to(0.05).unwrap();
    let (mut wp, mut tq, mut n) = (0.0, 0.0, 0.0);
    for i in 1..=2000 {
        sim.advance_to(0.05 + i as f64 * 5e-5).unwrap();
        let o = sim.outputs();
        wp += o.pinion.omega;
        tq += o.mesh.drive_torque;
        n += 1.0;
    }
    assert!((wp / n - p.omega0).abs() < 1e-3 * p.omega0, "{}", wp / n);
    // The shaft carries the torque that the balanced load needs: T_in.
    assert!((tq / n - T_IN).abs() < 0.01 * T_IN, "shaft torque {}", tq / n);
}

#[test]
fn a_torque_imbalance_accelerates_both_inertias_by_newton() {
    let p = deterministic(Params::default());
    let t_bal = balanced_load_torque(&p, T_IN, p.omega0).unwrap();
    let d_t = 200.0; // extra drive torque on the pinion [N m]
    let mut sim = Simulation::from_params(&p, SEED, 0.0, Inputs { t_in: T_IN + d_t, t_load: t_bal, omega_in: 0.0 }).unwrap();
    let w0 = sim.outputs().pinion.omega;
    sim.advance_to(0.1).unwrap();
    let w1 = sim.outputs().pinion.omega;
    let r = 33.0 / 26.0; // omega_g / omega_p
    let j_eq = p.pinion.inertia + p.gear.inertia * r * r;
    let expected = d_t / j_eq;
    let measured = (w1 - w0) / 0.1;
    assert!((measured - expected).abs() < 0.03 * expected, "{measured} vs {expected}");
}

/// The friction force per wheel, torques and power with `friction.direction`
/// = `dir`, from two right-hand sides (mu0 and mu = 0) at one running state in
/// single contact, against the hand values: magnitude mu N lambda(v_s) along
/// `d` on the pinion (-d on the gear), torques -F X_p and +F X_g, power
/// F d.(v_p - v_g) - F (omega_p X_p - omega_g X_g).
fn check_friction_direction(dir: FrictionDirection, d_of: fn(f64, f64) -> [f64; 2]) {
    let mut p = deterministic(Params::default());
    p.friction_direction = dir;
    let m = Model::new(&p).unwrap();
    let m0 = Model::new(&Params { mu0: 0.0, ..p.clone() }).unwrap();
    let mut sim = balanced_sim(&p);
    let u = sim.inputs().u;
    let (sa, ca) = m.geo.alpha_w.sin_cos();
    let d = d_of(sa, ca);
    let (mut checked, mut sliding) = (0, 0.0_f64);
    for i in 1..200 {
        sim.advance_to(i as f64 * 2.3e-5).unwrap();
        let y = *sim.state_now();
        let mut nc = NoiseCache::default();
        let (a1, ms) = m.rhs(&real(&m), 0.0, &y, &u, &mut nc);
        let (a0, _) = m0.rhs(&real(&m0), 0.0, &y, &u, &mut nc);
        if ms.n_pairs != 1 {
            continue;
        }
        let x_p = m.geo.pinion.r_b * m.geo.alpha_w.tan() + ms.s;
        let x_g = m.geo.gear.r_b * m.geo.alpha_w.tan() - ms.s;
        let v_s = y[WP] * x_p - y[WG] * x_g - (ca * (y[VXP] - y[VXG]) - sa * (y[VYP] - y[VYG]));
        let f = p.mu0 * ms.force.abs() * v_s / (v_s * v_s + p.v_reg * p.v_reg).sqrt();
        let got = |j: usize, mass: f64| mass * (a1[j] - a0[j]);
        let want = [
            (got(VXP, p.pinion.mass), f * d[0]),
            (got(VYP, p.pinion.mass), f * d[1]),
            (got(VXG, p.gear.mass), -f * d[0]),
            (got(VYG, p.gear.mass), -f * d[1]),
            (got(WP, p.pinion.inertia), -f * x_p),
            (got(WG, p.gear.inertia), f * x_g),
        ];
        for (j, (g, w)) in want.iter().enumerate() {
            assert!((g - w).abs() < 1e-9 * f.abs() * x_p.max(1.0), "{dir:?} component {j}: {g} vs hand {w}");
        }
        let power: f64 = [VXP, VYP, VXG, VYG, WP, WG].iter().zip(&want).map(|(&j, (g, _))| g * y[j]).sum();
        let hand = f * (d[0] * (y[VXP] - y[VXG]) + d[1] * (y[VYP] - y[VYG])) - f * (y[WP] * x_p - y[WG] * x_g);
        assert!((power - hand).abs() < 1e-9 * hand.abs(), "{dir:?}: power {power} vs hand {hand}");
        sliding = sliding.max(f.abs() / (p.mu0 * ms.force));
        checked += 1;
    }
    assert!(checked > 50, "{checked} single-contact states");
    assert!(sliding > 0.9, "the states reach full sliding: |F| / (mu N) up to {sliding}");
}

#[test]
fn friction_along_the_line_of_action_has_the_hand_force_torques_and_power() {
    check_friction_direction(FrictionDirection::LineOfAction, |sa, ca| [sa, ca]);
}

#[test]
fn friction_as_printed_in_the_paper_has_the_hand_force_torques_and_power() {
    check_friction_direction(FrictionDirection::AsPrinted, |sa, ca| [sa, -ca]);
}

#[test]
fn friction_across_the_line_of_action_is_the_default_and_is_the_tangent() {
    assert_eq!(Params::default().friction_direction, FrictionDirection::Tangent);
    check_friction_direction(FrictionDirection::Tangent, |sa, ca| [ca, -sa]);
}

#[test]
fn light_loads_start_in_contact_and_balance_in_proportion() {
    // A TE harmonic of 5 um exceeds the static deflection below about 30 %
    // of the rated torque: the static equilibrium must still be found in
    // contact, and the balanced load is then proportional to the drive torque
    // (the friction loss is proportional to the normal force). The TE and
    // the mesh damping's response to its rate (c_m E z_p omega = 380 N) open
    // the mesh at the first guess dte = F/k_m there.
    let p = deterministic(Params::default());
    let rated = balanced_load_torque(&p, T_IN, p.omega0).unwrap();
    // Below some 30 N m (1.3 % of rated) the TE's rate times the mesh
    // damping exceeds the static mesh force where the TE grows: the mesh
    // opens there and no quasi-static balance exists. Refused, as is a
    // drive torque that pushes the back flank, not averaged over Newton's
    // last iterates (1 N m gave half the balance, -T_IN gave 0).
    for t_in in [1.0, -T_IN] {
        match balanced_load_torque(&p, t_in, p.omega0) {
            Err(e @ ParamError::NoBalance { failed, positions: 64, .. }) => {
                assert!(failed > 0 && e.to_string().contains("--t-load"), "{e}");
            }
            other => panic!("T_in = {t_in} N m: {other:?}"),
        }
    }
    assert_eq!(balanced_load_torque(&p, 0.0, p.omega0).unwrap(), 0.0, "no drive torque, no load");
    for share in [0.05, 0.1, 0.25, 0.5] {
        let t_load = balanced_load_torque(&p, share * T_IN, p.omega0).unwrap();
        assert!((t_load / (share * rated) - 1.0).abs() < 5e-3, "{share}: {t_load} against {}", share * rated);
        let sim = Simulation::from_params(&p, SEED, 0.0, Inputs { t_in: share * T_IN, t_load, omega_in: p.omega0 }).unwrap();
        let ms = sim.outputs().mesh;
        assert_eq!(ms.contact, 1, "{share}: starts out of contact");
        let f_n = share * T_IN / sim.model().geo.pinion.r_b;
        assert!((ms.force / f_n - 1.0).abs() < 0.02, "{share}: static force {} against {f_n}", ms.force);
    }
}

/// Newton's method at the paper's operating point converges within its
/// limit; held to one iteration it stops short and says so with the
/// residual, and the state it gives is the same as far as it went. A drive
/// torque that opens the mesh into its backlash (-100 N m: its linear
/// estimate p0/k_m is far inside j) has no gradient in the gear angle and
/// no equilibrium in Newton's reach: the run reports it (SimError).
#[test]
fn newton_names_its_residual_when_it_stops_short_of_equilibrium() {
    let p = Params::default();
    let m = Model::new(&p).unwrap();
    let r = real(&m);
    let u = InputRamp::constant(Inputs { t_in: T_IN, t_load: 0.0, omega_in: p.omega0 });
    let full = static_equilibrium(&m, &r, 0.0, 0.0, p.omega0, &u);
    assert_eq!(full.not_converged, None);
    assert_eq!(full, static_equilibrium_within(&m, &r, 0.0, 0.0, p.omega0, &u, EQUILIBRIUM_MAX_ITERATIONS));
    let one = static_equilibrium_within(&m, &r, 0.0, 0.0, p.omega0, &u, 1);
    let nc = one.not_converged.expect("one Newton iteration is not enough from the linear estimate");
    assert_eq!(nc.iterations, 1);
    // The residual is that of the state returned: the pinion's angular
    // acceleration and the bearings' are not zero yet.
    let dy = m.rhs(&r, 0.0, &one.y, &u.u, &mut NoiseCache::default()).0;
    let largest = [dy[VXP], dy[VYP], dy[VXG], dy[VYG], dy[WP]].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    assert_eq!(nc.residual, largest);
    assert!(nc.residual > 0.0);
    assert!(one.converged().is_err() && full.converged() == Ok(full.y));

    let reverse = Inputs { t_in: -100.0, ..u.u };
    let sim = Simulation::new(Arc::new(m.clone()), SEED, 0.0, reverse);
    let Err(SimError::NoEquilibrium { iterations, residual }) = sim.equilibrium() else { panic!("{:?}", sim.equilibrium()) };
    assert!(iterations <= EQUILIBRIUM_MAX_ITERATIONS && residual > 1.0, "{iterations} {residual}");
    assert!(Simulation::new(Arc::new(m), SEED, 0.0, u.u).equilibrium().is_ok());
}
