//! FMU life cycle through the C API: physically checked outputs, equality
//! with the core's native run, communication-step independence, input ramps
//! and the speed-driven mode.

// Independent reference values from the platform's libm (these tests run on
// linux64); the model itself takes its functions from core::math.
#![allow(clippy::disallowed_methods)]

mod common;
use common::*;
use gearpair::core::registry::{of, Access, Causality, Key, Kind};
use gearpair::core::Outputs;
use gearpair::core::{Inputs, ParamSet, Params, Simulation};

const Z_P: f64 = 33.0;
const Z_G: f64 = 26.0;

fn r_bp() -> f64 {
    0.5 * 7e-3 * Z_P * 20f64.to_radians().cos()
}

/// The bits of every output, computed from native outputs through the registry.
fn native_bits(o: &Outputs) -> Vec<u64> {
    let mut r = Vec::new();
    let mut i = Vec::new();
    for v in of(Causality::Output) {
        let Access::Output(f) = v.access else { unreachable!() };
        match v.kind {
            Kind::Real => r.push(f(o).to_bits()),
            _ => i.push(f(o) as i32 as u32 as u64),
        }
    }
    r.extend(i);
    r
}

#[test]
fn full_life_cycle_physics() {
    let fmu = Fmu::new("life");
    assert_eq!(fmu.setup(0.0, Some(0.1)), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK);
    let omega0 = 2000.0 * std::f64::consts::PI / 30.0;
    // Right after initialization: static equilibrium at 2000 rpm.
    assert_eq!(fmu.real("pinion.omega"), omega0);
    let ratio0 = fmu.real("gear.omega") / fmu.real("pinion.omega");
    assert!((ratio0 - Z_P / Z_G).abs() < 1e-12, "initial ratio {ratio0}");
    assert!(fmu.real("mesh.force") > 0.9 * 2340.7 / r_bp(), "initial force {}", fmu.real("mesh.force"));
    assert_eq!(fmu.real("shaft.torque"), 2340.7);
    assert!((fmu.real("mesh.f") - 1100.0).abs() < 1e-9);

    let names = ["pinion.omega", "gear.omega", "mesh.force", "pinion.theta", "gear.theta"];
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let (mut sum_wp, mut sum_wg, mut sum_f, mut n) = (0.0, 0.0, 0.0, 0.0);
    let mut contact_ok = true;
    run(&fmu, 1e-4, 1000, |i, _| {
        let v = fmu.get_real(&vrs);
        if i > 500 {
            sum_wp += v[0];
            sum_wg += v[1];
            sum_f += v[2];
            n += 1.0;
        }
        contact_ok &= fmu.get_int(&[vr("mesh.n_pairs")])[0] >= 1;
    });
    assert!(contact_ok);
    let ratio = sum_wg / sum_wp;
    assert!((ratio - Z_P / Z_G).abs() < 1e-3, "mean speed ratio {ratio}, expected {}", Z_P / Z_G);
    // The mean normal force carries the drive torque: T_in / r_bp, less the
    // share of the torque the friction moments take (mu0 = 0.109: a few percent).
    let f_static = 2340.7 / r_bp();
    let rel = sum_f / n / f_static - 1.0;
    assert!(rel.abs() < 0.03, "mean mesh force {} N vs T_in/r_bp = {f_static} N ({rel:+.4})", sum_f / n);
    // Standalone the FMU stays at 2000 rpm: T_load balances T_in on average;
    // the random torques make the speed wander a little (seed 1: +0.3 % at 0.1 s).
    let w_mean = sum_wp / n;
    assert!((w_mean / omega0 - 1.0).abs() < 5e-3, "mean pinion speed {w_mean} rad/s drifted from {omega0}");
    let t_end = fmu.get_real(&vrs);
    assert!((t_end[3] - omega0 * 0.1).abs() < 0.01 * omega0 * 0.1, "pinion angle {}", t_end[3]);
    // Past the stop time: rejected.
    fmu.assert_error(fmu.step(0.1, 1e-4), "stop time");
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.setup(0.0, Some(0.01)), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK);
    run(&fmu, 1e-3, 10, |_, _| {});
    assert_eq!(fmu.terminate(), OK);
    // Outputs remain readable after termination.
    assert!(fmu.real("pinion.omega") > 0.0);
}

/// Runs the FMU and the core side by side and compares every output bitwise.
fn compare_with_native(set: impl Fn(&Fmu), params: &ParamSet, inputs: Inputs, dt: f64, n: usize) {
    let fmu = Fmu::new("native");
    set(&fmu);
    fmu.init();
    let mut sim = Simulation::from_params(&params.params, params.seed, 0.0, inputs).unwrap();
    assert_eq!(fmu.snapshot_bits(), native_bits(&sim.outputs()), "after initialization");
    run(&fmu, dt, n, |i, t| {
        sim.advance_to(t).unwrap();
        assert_eq!(fmu.snapshot_bits(), native_bits(&sim.outputs()), "step {i} at t = {t}");
    });
}

#[test]
fn c_api_equals_native_core_run() {
    let t = table();
    compare_with_native(|_| {}, &ParamSet::DEFAULT, t.start_inputs, 1e-4, 200);

    // Other parameters and inputs, set through the API.
    let mut p = ParamSet::DEFAULT;
    p.set(Key::Seed, 42.0).unwrap();
    p.set(Key::MeshModel, 2.0).unwrap();
    p.set(Key::TeSigma, 1.5e-6).unwrap();
    p.set(Key::FrictionRandom, 0.0).unwrap();
    p.set(Key::PinionKy, 5e8).unwrap();
    let u = Inputs { t_in: 1500.0, t_load: 1100.0, omega_in: 150.0 };
    compare_with_native(
        |f| {
            assert_eq!(f.set_int(&[vr("seed"), vr("mesh.model")], &[42, 2]), OK);
            assert_eq!(f.set_real(&[vr("te.sigma"), vr("pinion.k_y")], &[1.5e-6, 5e8]), OK);
            assert_eq!(f.set_bool(&[vr("friction.random")], &[0]), OK);
            assert_eq!(f.set_real(&[vr("T_in"), vr("T_load"), vr("init.omega")], &[1500.0, 1100.0, 150.0]), OK);
        },
        &{
            let mut q = p.clone();
            q.params.omega0 = 150.0;
            q
        },
        Inputs { omega_in: t.start_inputs.omega_in, ..u },
        3e-4,
        60,
    );
}

#[test]
fn communication_step_does_not_change_results() {
    let fine = Fmu::new("fine");
    let coarse = Fmu::new("coarse");
    fine.init();
    coarse.init();
    let fine_bits = bits_every(&fine, 1e-4, 300, 10);
    // 1e-3 steps between the same communication points 10 j * 1e-4.
    let mut t = 0.0;
    for j in 1..=30 {
        let next = (10 * j) as f64 * 1e-4;
        assert_eq!(coarse.step(t, next - t), OK);
        t = next;
        assert_eq!(coarse.snapshot_bits(), fine_bits[j - 1], "t = {t}");
    }
    // A variable step size is fine too, and lands on the same grid states.
    let var = Fmu::new("variable");
    var.init();
    let mut t = 0.0;
    for (k, next) in [3e-5, 1e-3, 1.7e-3, 2e-3, 3e-3].into_iter().enumerate() {
        assert_eq!(var.step(t, next - t), OK, "{k}");
        t = next;
    }
    assert_eq!(var.snapshot_bits(), fine_bits[2]);
}

#[test]
fn input_derivatives_ramp_like_the_core() {
    let fmu = Fmu::new("ramp");
    fmu.init();
    let t = table();
    let u0 = t.start_inputs;
    let mut sim = Simulation::from_params(&Params::default(), ParamSet::DEFAULT.seed, 0.0, u0).unwrap();
    run(&fmu, 1e-4, 50, |_, t| sim.advance_to(t).unwrap());
    // From t = 5 ms: T_in = 2500 + 2e4 (t - 5 ms), T_load ramps down.
    assert_eq!(fmu.set_real(&[vr("T_in")], &[2500.0]), OK);
    let vrs = [vr("T_in"), vr("T_load")];
    let st = unsafe { (fmu.api().fmi2SetRealInputDerivatives)(fmu.c, vrs.as_ptr(), 2, [1, 1].as_ptr(), [2e4, -1e3].as_ptr()) };
    assert_eq!(st, OK);
    let u = Inputs { t_in: 2500.0, ..u0 };
    sim.set_input_ramp(u, Inputs { t_in: 2e4, t_load: -1e3, omega_in: 0.0 }).unwrap();
    let mut t_c = 50.0 * 1e-4;
    for i in 51..=100 {
        let next = i as f64 * 1e-4;
        assert_eq!(fmu.step(t_c, next - t_c), OK);
        t_c = next;
        sim.advance_to(t_c).unwrap();
        assert_eq!(fmu.snapshot_bits(), native_bits(&sim.outputs()), "t = {t_c}");
    }
    // The input reads back as the ramp's current value; shaft.torque follows it.
    let t_in = fmu.real("T_in");
    assert!((t_in - (2500.0 + 2e4 * 5e-3)).abs() < 1e-9, "T_in {t_in}");
    assert_eq!(fmu.real("shaft.torque"), t_in);
    // Order 2 is not supported.
    let st = unsafe { (fmu.api().fmi2SetRealInputDerivatives)(fmu.c, vrs.as_ptr(), 1, [2].as_ptr(), [1.0].as_ptr()) };
    fmu.assert_error(st, "order 2");
}

#[test]
fn deterministic_run_stays_at_2000_rpm() {
    let fmu = Fmu::new("deterministic");
    let switches = [vr("te.random"), vr("friction.random"), vr("contact.random")];
    assert_eq!(fmu.set_bool(&switches, &[0, 0, 0]), OK);
    fmu.init();
    let omega0 = 2000.0 * std::f64::consts::PI / 30.0;
    // Mean over each 10 ms (11 mesh periods; the mesh vibration averages out).
    // The quasi-static balance of T_load leaves about 0.15 N m of net torque:
    // +0.05 % in 0.1 s.
    let mut sum = 0.0;
    run(&fmu, 1e-4, 1000, |i, _| {
        sum += fmu.real("pinion.omega");
        if i % 100 == 0 {
            let dev = sum / 100.0 / omega0 - 1.0;
            assert!(dev.abs() < 1e-3, "mean pinion speed off 2000 rpm by {dev} before {} ms", i / 10);
            sum = 0.0;
        }
    });
}

#[test]
fn speed_driven_mode_holds_the_operating_point() {
    let fmu = Fmu::new("speed");
    assert_eq!(fmu.set_int(&[vr("drive.mode")], &[2]), OK);
    fmu.init();
    let omega0 = 2000.0 * std::f64::consts::PI / 30.0;
    let (mut sw, mut st, mut n) = (0.0, 0.0, 0.0);
    run(&fmu, 1e-4, 1000, |i, _| {
        if i > 500 {
            sw += fmu.real("pinion.omega");
            st += fmu.real("shaft.torque");
            n += 1.0;
        }
    });
    assert!((sw / n / omega0 - 1.0).abs() < 1e-3, "mean pinion speed {}", sw / n);
    // The shaft carries the torque that T_load balances (2340.7 N m).
    assert!((st / n / 2340.7 - 1.0).abs() < 0.03, "mean shaft torque {}", st / n);
}
