//! The initial state and the FMU states handed out, in both
//! interfaces: fmi2ExitInitializationMode and fmi3ExitInitializationMode
//! refuse an initial state outside the physical range of the divergence
//! check, naming the value and the range; every FMU state the FMU hands out
//! restores (docs/fmi.md, FMU states).

mod common;
use common::*;

/// An absurd input torque: its static equilibrium puts the pinion's centre
/// some 14 m from its bearing.
const T_IN: f64 = 1e9;

fn absurd_torque_is_refused<F: Instance>(fmu: &F) {
    fmu.enter_initialization();
    assert_eq!(fmu.set_real(&[vr("T_in")], &[T_IN]), OK);
    let st = fmu.exit();
    fmu.assert_error(st, "the initial state (the static equilibrium of these parameters and inputs) cannot be a state of the gear pair");
    // What the instance hands out in Error restores.
    let s = fmu.get_state();
    assert_eq!(fmu.set_state(s), OK, "{:?}", fmu.take_log());
    let (st, copy) = fmu.deserialize(&fmu.serialize(s));
    assert_eq!(st, OK, "{:?}", fmu.take_log());
    assert_eq!(fmu.set_state(copy), OK, "{:?}", fmu.take_log());
    fmu.free_state(copy);
    fmu.free_state(s);
    assert_recovers(fmu);
}

#[test]
fn an_absurd_torque_is_refused_at_exit_initialization_mode() {
    absurd_torque_is_refused(&Fmu::new("absurd"));
    absurd_torque_is_refused(&Fmu3::new("absurd3"));
}

fn exit_names_value_and_range<F: Instance>(fmu: &F) {
    fmu.enter_initialization();
    assert_eq!(fmu.set_real(&[vr("T_in")], &[T_IN]), OK);
    let x = fmu.real("pinion.x");
    assert!(x.abs() > 0.1, "pinion.x = {x} m");
    assert_eq!(fmu.exit(), ERROR);
    let log = fmu.take_log();
    let msg = &log.iter().find(|e| e.status == ERROR).expect("an error logged").message;
    let value = format!("pinion.x = {} m is outside the physical range |pinion.x| < 0.1 m", gearpair::core::error::Num(x));
    assert!(msg.contains(&value), "{msg:?} does not contain {value:?}");
    assert!(msg.starts_with(&format!("{}ExitInitializationMode: ", F::FMI)), "{msg}");
}

#[test]
fn the_refusal_names_the_value_and_its_range() {
    exit_names_value_and_range(&Fmu::new("names"));
    exit_names_value_and_range(&Fmu3::new("names3"));
}

/// A state taken in Initialization Mode after the absurd torque's
/// equilibrium was computed (by reading an output) restores, serialized or not.
fn states_of_initialization_mode_restore<F: Instance>(fmu: &F) {
    fmu.enter_initialization();
    assert_eq!(fmu.set_real(&[vr("T_in")], &[T_IN]), OK);
    assert!(fmu.real("pinion.x").abs() > 0.1);
    let s = fmu.get_state();
    assert_eq!(fmu.set_state(s), OK, "{:?}", fmu.take_log());
    let (st, copy) = fmu.deserialize(&fmu.serialize(s));
    assert_eq!(st, OK, "{:?}", fmu.take_log());
    assert_eq!(fmu.set_state(copy), OK, "{:?}", fmu.take_log());
    assert_eq!(fmu.real("T_in"), T_IN);
    // A sensible torque set after the restore initializes.
    assert_eq!(fmu.set_real(&[vr("T_in")], &[2340.7]), OK);
    assert_eq!(fmu.exit(), OK, "{:?}", fmu.take_log());
    assert_eq!(fmu.step(0.0, 1e-4), OK);
}

#[test]
fn every_state_handed_out_in_initialization_mode_restores() {
    states_of_initialization_mode_restore(&Fmu::new("init-state"));
    states_of_initialization_mode_restore(&Fmu3::new("init-state3"));
}

/// A drive torque that opens the mesh into its backlash: Newton's method
/// finds no equilibrium (tests/core_dynamics.rs). Initialization logs a
/// warning with the core's message and residual, and the run goes on.
fn no_equilibrium_is_a_warning<F: Instance>(fmu: &F) {
    const T_IN_REVERSE: f64 = -100.0;
    fmu.enter_initialization();
    assert_eq!(fmu.set_real(&[vr("T_in")], &[T_IN_REVERSE]), OK);
    assert_eq!(fmu.exit(), OK);
    let log = fmu.take_log();
    let u = gearpair::core::Inputs { t_in: T_IN_REVERSE, ..gearpair::core::registry::start_inputs() };
    let p = gearpair::core::ParamSet::DEFAULT;
    let sim = gearpair::core::Simulation::from_params(&p.params, p.seed, 0.0, u).unwrap();
    let core = sim.equilibrium().expect_err("no equilibrium").to_string();
    assert!(core.contains("residual"), "{core}");
    assert!(
        log.iter().any(|e| e.status == WARNING && e.category == "logStatusWarning" && e.message.starts_with(&core)),
        "{core:?} not in {log:?}"
    );
    assert_eq!(fmu.step(0.0, 1e-4), OK, "{:?}", fmu.take_log());
}

#[test]
fn no_static_equilibrium_is_a_logged_warning() {
    no_equilibrium_is_a_warning(&Fmu::new("no-equilibrium"));
    no_equilibrium_is_a_warning(&Fmu3::new("no-equilibrium3"));
}
