//! The FMI 3.0 interface's life cycle through the C API: the same physics
//! as the FMI 2.0 interface, bitwise (both drive the same core); the
//! communication step does not matter; fmi3DoStep's flags; the output
//! derivatives of both interfaces are the model's exact ones; what
//! instantiation accepts and refuses.

mod common;
use common::*;
use gearpair::core::registry::{of, Access, Causality, Kind, VARIABLES};
use std::ffi::{c_void, CStr, CString};
use std::ptr;

/// Steps an FMI 2.0 and an FMI 3.0 instance side by side and compares every output bitwise.
fn fmi2_and_fmi3_agree(set2: impl Fn(&Fmu), set3: impl Fn(&Fmu3), dt: f64, n: usize) {
    let f2 = Fmu::new("two");
    let f3 = Fmu3::new("three");
    set2(&f2);
    set3(&f3);
    f2.init();
    f3.init();
    assert_eq!(f3.snapshot_bits(), f2.snapshot_bits(), "after initialization");
    let mut t = 0.0;
    for i in 1..=n {
        let next = i as f64 * dt;
        assert_eq!(f2.step(t, next - t), OK);
        let s = f3.do_step(t, next - t);
        // The FMU's time is its grid's, start + k h: within an ulp of the host's.
        assert!((s.last_successful_time - next).abs() < 1e-15, "{s:?} at {next}");
        assert_eq!(s, Stepped { status: OK, event_handling_needed: false, terminate: false, early_return: false, ..s });
        t = next;
        assert_eq!(f3.snapshot_bits(), f2.snapshot_bits(), "step {i} at t = {t}");
    }
}

#[test]
fn fmi3_outputs_are_bitwise_the_fmi2_outputs() {
    fmi2_and_fmi3_agree(|_| {}, |_| {}, 1e-4, 200);
    // Other parameters and inputs, set through each interface's own setters.
    fmi2_and_fmi3_agree(
        |f| {
            assert_eq!(f.set_int(&[vr("seed"), vr("mesh.model")], &[42, 2]), OK);
            assert_eq!(f.set_real(&[vr("te.sigma"), vr("T_in"), vr("T_load")], &[1.5e-6, 1500.0, 1100.0]), OK);
            assert_eq!(f.set_bool(&[vr("friction.random")], &[0]), OK);
        },
        |f| {
            assert_eq!(f.set_i32(&[vr("seed"), vr("mesh.model")], &[42, 2]), OK);
            assert_eq!(f.set_f64(&[vr("te.sigma"), vr("T_in"), vr("T_load")], &[1.5e-6, 1500.0, 1100.0]), OK);
            assert_eq!(f.set_bool(&[vr("friction.random")], &[false]), OK);
        },
        3e-4,
        60,
    );
}

#[test]
fn full_life_cycle_with_the_fmi3_functions() {
    let fmu = Fmu3::new("life");
    assert_eq!(fmu.enter(0.0, Some(0.05)), OK);
    // Initialization Mode: outputs are computed on demand.
    let omega0 = 2000.0 * std::f64::consts::PI / 30.0;
    assert_eq!(fmu.real("pinion.omega"), omega0);
    assert_eq!(fmu.exit(), OK);
    // The independent variable: value reference 0, the FMU's time.
    assert_eq!(fmu.get_f64(&[0]), vec![0.0]);
    run(&fmu, 1e-3, 50, |i, _| assert_eq!(fmu.get_f64(&[0]), vec![(100 * i) as f64 * 1e-5]));
    let w = fmu.real("pinion.omega");
    assert!((w / omega0 - 1.0).abs() < 5e-3, "pinion speed {w} after 50 ms");
    assert!(fmu.get_i32(&[vr("mesh.n_pairs")])[0] >= 1);
    // Past the stop time: refused; Terminate, outputs still readable; Reset and again.
    fmu.assert_error(fmu.step(0.05, 1e-3), "goes past the stop time");
    assert_eq!(fmu.reset(), OK);
    fmu.init();
    run(&fmu, 1e-4, 10, |_, _| {});
    assert_eq!(fmu.terminate(), OK);
    assert!(fmu.real("pinion.omega") > 200.0);
    assert_eq!(unsafe { CStr::from_ptr((fmu.api().fmi3GetVersion)()) }, c"3.0");
}

#[test]
fn communication_step_does_not_change_results() {
    let fine = Fmu3::new("fine");
    let coarse = Fmu3::new("coarse");
    fine.init();
    coarse.init();
    let fine_bits = bits_every(&fine, 1e-4, 300, 10);
    run(&coarse, 1e-3, 30, |j, _| assert_eq!(coarse.snapshot_bits(), fine_bits[j - 1]));
    // Off-grid communication points land on the same grid states.
    let var = Fmu3::new("variable");
    var.init();
    let mut t = 0.0;
    for next in [3e-5, 1e-3, 1.7e-3, 2.34567e-3, 3e-3] {
        let s = var.do_step(t, next - t);
        assert_eq!((s.status, s.early_return), (OK, false));
        assert!((s.last_successful_time - next).abs() < 1e-15, "{s:?} at {next}");
        t = next;
    }
    assert_eq!(var.snapshot_bits(), fine_bits[2]);
}

/// The value of every output through the registry, and its registry derivative.
fn derivative_pairs() -> Vec<(&'static str, &'static str)> {
    vec![
        ("pinion.theta", "pinion.omega"),
        ("pinion.omega", "pinion.alpha"),
        ("pinion.x", "pinion.vx"),
        ("pinion.y", "pinion.vy"),
        ("pinion.vx", "pinion.ax"),
        ("pinion.vy", "pinion.ay"),
        ("gear.theta", "gear.omega"),
        ("gear.omega", "gear.alpha"),
        ("gear.x", "gear.vx"),
        ("gear.y", "gear.vy"),
        ("gear.vx", "gear.ax"),
        ("gear.vy", "gear.ay"),
    ]
}

#[test]
fn the_registry_types_each_derivative_once() {
    let with: Vec<&str> = VARIABLES.iter().filter(|v| v.derivative.is_some()).map(|v| v.name).collect();
    let mut expected: Vec<&str> = derivative_pairs().iter().map(|p| p.0).collect();
    expected.push("mesh.dte");
    assert_eq!(with, expected);
    for v in VARIABLES.iter().filter(|v| v.derivative.is_some()) {
        assert!(matches!(v.access, Access::Output(_)) && v.kind == Kind::Real, "{}", v.name);
    }
}

#[test]
fn output_derivatives_are_the_models_exact_ones_in_both_interfaces() {
    let f2 = Fmu::new("d2");
    let f3 = Fmu3::new("d3");
    f2.init();
    f3.init();
    for k in 0..40 {
        let (t, h) = (k as f64 * 2.5e-5, 2.5e-5); // on and between grid points
        assert_eq!(f2.step(t, h), OK);
        assert_eq!(f3.step(t, h), OK);
        for (x, dx) in derivative_pairs() {
            let d3 = f3.output_derivatives(&[vr(x)]);
            assert_eq!(d3, (OK, vec![f3.real(dx)]), "d/dt {x} at {}", t + h);
            let mut d2 = [f64::NAN];
            let st = unsafe { (f2.api().fmi2GetRealOutputDerivatives)(f2.c, [vr(x)].as_ptr(), 1, [1].as_ptr(), d2.as_mut_ptr()) };
            assert_eq!((st, d2[0].to_bits()), (OK, f2.real(dx).to_bits()), "fmi2: d/dt {x}");
        }
    }
    // The DTE's rate: n.(v_p - v_g) + r_bp omega_p - r_bg omega_g, against a
    // central difference of the DTE over +-1 grid step (O(h^2)).
    let dte = |f: &Fmu3| f.real("mesh.dte");
    let d0 = f3.output_derivatives(&[vr("mesh.dte")]).1[0];
    let a = Fmu3::new("before");
    let b = Fmu3::new("after");
    a.init();
    b.init();
    let t = 40.0 * 2.5e-5;
    assert_eq!(a.step(0.0, t - 1e-5), OK);
    assert_eq!(b.step(0.0, t + 1e-5), OK);
    let central = (dte(&b) - dte(&a)) / 2e-5;
    assert!((central - d0).abs() < 0.02 * d0.abs().max(1e-4), "dte rate {d0} vs central difference {central}");
    // One call, many variables, repeated ones included.
    let vrs = [vr("pinion.theta"), vr("mesh.dte"), vr("pinion.theta")];
    let (st, d) = f3.output_derivatives(&vrs);
    assert_eq!((st, d[0], d[2]), (OK, f3.real("pinion.omega"), f3.real("pinion.omega")));
}

#[test]
fn every_output_without_a_derivative_is_refused_by_name() {
    let f3 = Fmu3::new("none");
    f3.init();
    assert_eq!(f3.step(0.0, 1e-4), OK);
    for v in of(Causality::Output).filter(|v| v.derivative.is_none()) {
        let (st, _) = f3.output_derivatives(&[v.vr]);
        let needle = if v.kind == Kind::Real {
            format!("'{}' (vr {}) has no exact first derivative", v.name, v.vr)
        } else {
            format!("'{}', a Int32 variable, not a Float64 one", v.name)
        };
        f3.assert_error(st, &needle);
        assert_eq!(f3.reset(), OK);
        f3.init();
    }
}

#[test]
fn instantiation_checks_token_type_event_mode_and_intermediate_variables() {
    let refused = |o: Options3, why: &str| {
        let log = Fmu3::try_new(o).err().unwrap_or_else(|| panic!("accepted; expected {why}"));
        assert!(log.iter().any(|e| e.status == ERROR && e.message.contains(why)), "{why}: {log:?}");
    };
    refused(Options3 { token: Some(lib().guid.clone()), ..Options3::new("fmi2 guid") }, "does not match this binary's");
    refused(Options3 { token: None, ..Options3::new("no token") }, "instantiationToken is NULL");
    refused(Options3::new(""), "instanceName must be a non-empty string");
    refused(Options3 { event_mode_used: true, ..Options3::new("events") }, "GearPair has no Event Mode (hasEventMode = false)");
    refused(Options3::updating("param", &[vr("seed")]), "requiredIntermediateVariables[0] = 117: 'seed' is a parameter");
    refused(Options3::updating("unknown", &[11, 9999]), "requiredIntermediateVariables[1] = 9999: no variable has this value reference");
    // Model Exchange and Scheduled Execution: NULL, with the reason logged.
    let host = Box::new(Host3::default());
    let env = &*host as *const Host3 as *mut c_void;
    let api = &lib().api3;
    let me = unsafe { (api.fmi3InstantiateModelExchange)(c"me".as_ptr(), lib().token.as_ptr(), ptr::null(), 0, 0, env, Some(logger3)) };
    let se = unsafe {
        (api.fmi3InstantiateScheduledExecution)(
            c"se".as_ptr(),
            lib().token.as_ptr(),
            ptr::null(),
            0,
            0,
            env,
            Some(logger3),
            ptr::null(),
            ptr::null(),
            ptr::null(),
        )
    };
    assert!(me.is_null() && se.is_null());
    let log = host.log.take();
    for f in ["fmi3InstantiateModelExchange", "fmi3InstantiateScheduledExecution"] {
        assert!(
            log.iter().any(|e| e.status == ERROR && e.message.starts_with(f) && e.message.contains("Co-Simulation FMU only")),
            "{log:?}"
        );
    }
    // GearPair needs no resources: NULL, empty or relative paths are warnings.
    for (res, why) in [
        (None, "fmi3InstantiateCoSimulation: resourcePath is NULL (GearPair needs no resources"),
        (Some(""), "resourcePath '' is empty"),
        (Some("relative/dir/"), "resourcePath 'relative/dir/' is not an absolute path"),
    ] {
        let o = Options3 { resources: res.map(|r| CString::new(r).unwrap()), ..Options3::new("res") };
        let f = Fmu3::try_new(o).unwrap();
        let log = f.host.log.take();
        assert!(log.iter().any(|e| e.status == WARNING && e.category == "logStatusWarning" && e.message.contains(why)), "{why}: {log:?}");
        f.init();
    }
    // An absolute path that does not exist: a note in logEvents, no warning.
    let o = Options3 { resources: Some(c"/nonexistent/100% dir/".into()), logging_on: true, ..Options3::new("note") };
    let f = Fmu3::try_new(o).unwrap();
    let log = f.host.log.take();
    assert!(log.iter().all(|e| e.status == OK), "{log:?}");
    // FMI 3.0 messages are plain text: a '%' comes through single.
    assert!(log.iter().any(|e| e.message.contains("'/nonexistent/100% dir/' is not an existing directory")), "{log:?}");
}

#[test]
fn the_interfaces_do_not_mix() {
    let f2 = Fmu::new("two");
    let f3 = Fmu3::new("three");
    f3.assert_error(
        unsafe { (lib().api.fmi2Reset)(f3.c) },
        "the instance was made by fmi3InstantiateCoSimulation; fmi2 functions cannot be called on it",
    );
    let st = unsafe { (lib().api3.fmi3Reset)(f2.c) };
    f2.assert_error(st, "the instance was made by fmi2Instantiate; fmi3 functions cannot be called on it");
    // A free through the other interface frees nothing: both still work.
    unsafe { (lib().api.fmi2FreeInstance)(f3.c) };
    unsafe { (lib().api3.fmi3FreeInstance)(f2.c) };
    assert_eq!(f2.reset(), OK);
    assert_eq!(f3.reset(), OK);
    f2.init();
    f3.init();
    assert_eq!(f3.snapshot_bits(), f2.snapshot_bits());
}
