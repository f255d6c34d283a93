//! The 34 exported `fmi2*` functions of FMI 2.0 Co-Simulation. Each one on
//! an instance is a [`fmi_function!`] `-> fmi2Status`: its name and allowed states are
//! written once, its body turns the pointer arguments into slices with
//! [`arg`] and delegates to [`Instance`]. fmi2Instantiate and
//! fmi2FreeInstance, which create and destroy the instance, run inside the
//! same panic boundary ([`guard`]).

#![allow(non_snake_case, non_upper_case_globals)] // the names are the standard's

use super::boundary::{arg, fmi_function, guard};
use super::callback::Cs3;
use super::error::FmiError;
use super::instance::Instance;
use super::log::{Callback, Cat, Logger};
use super::machine::{mask, Interface};
use super::shared::{free_instance, get_values, serialize_fmu_state, set_debug_logging, set_values};
use super::table::{FmiType, Table};
use super::types::*;
use super::uri;
use std::borrow::Cow;
use std::ffi::{c_char, c_int, CStr};
use std::ptr;

// ---- inquire, instantiate, free ----------------------------------------

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// fmi2Instantiate's checks; the instance, or the error for the log.
fn instantiate(
    name: &CStr,
    fmu_type: c_int,
    guid: Option<Cow<str>>,
    resource_location: Option<Cow<str>>,
    log: Logger,
) -> Result<Box<Instance>, (Logger, FmiError)> {
    const F: &str = "fmi2Instantiate";
    if name.to_bytes().is_empty() {
        return Err((log, FmiError::InstanceName));
    }
    if fmu_type != fmi2CoSimulation {
        return Err((log, FmiError::FmuType(fmu_type)));
    }
    let table = Table::build();
    let ours = &table.guid;
    match guid {
        None => return Err((log, FmiError::GuidNull { ours: ours.clone() })),
        Some(g) if g != ours.as_str() => return Err((log, FmiError::GuidMismatch { given: g.into_owned(), ours: ours.clone() })),
        Some(_) => {}
    }
    let mut note = None;
    let resource_dir = match resource_location.as_deref() {
        None | Some("") => {
            let what = if resource_location.is_none() { "NULL" } else { "empty" };
            log.log(Cat::Warning, Status::Warning, &format!("{F}: fmuResourceLocation is {what} (GearPair needs no resources)"));
            None
        }
        Some(s) => match uri::file_uri_to_path(s) {
            Err(e) => {
                // GearPair needs no resources: a location it cannot read is a warning.
                log.log(Cat::Warning, Status::Warning, &format!("{F}: {} (GearPair needs no resources)", FmiError::from(e)));
                None
            }
            Ok(p) => {
                if !p.is_dir() {
                    // Normal: the FMU ships no resources/ folder.
                    note = Some(format!(
                        "fmuResourceLocation '{s}' ({}) is not an existing directory (GearPair needs no resources)",
                        p.display()
                    ));
                }
                Some(p)
            }
        },
    };
    let inst = Box::new(Instance::new(Interface::Fmi2, log, resource_dir, Cs3::none(), table));
    inst.event(|| format!("{F}: instance created (Co-Simulation, GUID {})", inst.guid()));
    if let Some(n) = note {
        inst.event(|| format!("{F}: {n}"));
    }
    Ok(inst)
}

/// # Safety
/// Every string is NULL or NUL-terminated; `functions` is NULL or points to
/// callbacks that stay valid until fmi2FreeInstance (FMI 2.0, 2.1.5).
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: c_int,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guard(ptr::null_mut(), || {
        // SAFETY: by the contract a non-NULL `functions` points to valid callbacks.
        let Some(cb) = (unsafe { functions.as_ref() }) else { return ptr::null_mut() };
        // SAFETY: the strings are NULL or NUL-terminated (the contract).
        let (name, guid, resources) = unsafe { (arg::cstr(instanceName), arg::text(fmuGUID), arg::text(fmuResourceLocation)) };
        let name = name.unwrap_or_default();
        let log = Logger::new(Callback::Fmi2(cb.logger), cb.componentEnvironment, name, loggingOn != fmi2False);
        match instantiate(name, fmuType, guid, resources, log) {
            Ok(inst) => Box::into_raw(inst) as fmi2Component,
            Err((log, e)) => {
                log.log(Cat::Error, Status::Error, &format!("fmi2Instantiate: {e}"));
                ptr::null_mut()
            }
        }
    })
}

/// # Safety
/// `c` is NULL or an instance from fmi2Instantiate not freed before, that no
/// other thread calls at the same time.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let check = |inst: &Instance| match inst.iface {
        Interface::Fmi2 => Ok(()),
        made_by => Err(FmiError::WrongInterface { made_by, called: Interface::Fmi2 }),
    };
    // SAFETY: the contract is `free_instance`'s.
    unsafe { free_instance("fmi2FreeInstance", c, check) }
}

fmi_function! {
    fn fmi2SetDebugLogging(c, loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) -> fmi2Status [mask::SET_DEBUG_LOGGING] |inst| {
        // SAFETY: `categories` holds nCategories strings (FMI 2.0, 2.1.5).
        unsafe { set_debug_logging(inst, loggingOn != fmi2False, categories, nCategories) }
    }
}

// ---- life cycle ----------------------------------------------------------

fmi_function! {
    fn fmi2SetupExperiment(c, toleranceDefined: fmi2Boolean, tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status [mask::SETUP_EXPERIMENT] |inst| {
        inst.setup_experiment((toleranceDefined != fmi2False).then_some(tolerance), startTime, (stopTimeDefined != fmi2False).then_some(stopTime))
    }
}

fmi_function! {
    fn fmi2EnterInitializationMode(c) -> fmi2Status [mask::ENTER_INITIALIZATION_MODE] |inst| { inst.enter_initialization_mode() }
}

fmi_function! {
    fn fmi2ExitInitializationMode(c) -> fmi2Status [mask::EXIT_INITIALIZATION_MODE] |inst| { inst.exit_initialization_mode() }
}

fmi_function! {
    fn fmi2Terminate(c) -> fmi2Status [mask::TERMINATE] |inst| { inst.terminate() }
}

fmi_function! {
    fn fmi2Reset(c) -> fmi2Status [mask::RESET] |inst| { inst.reset() }
}

// ---- getters and setters ---------------------------------------------------

/// The names of a getter's or setter's arrays in its errors.
const VALUE_ARGS: [&str; 2] = ["vr[]", "value[]"];

fn to_bool(x: f64) -> fmi2Boolean {
    if x != 0.0 {
        fmi2True
    } else {
        fmi2False
    }
}

/// A getter and a setter of one FMI 2.0 type.
macro_rules! get_set {
    ($get:ident, $set:ident, $t:ty, $ty:expr, $to:expr, $from:expr) => {
        fmi_function! {
            fn $get(c, vr: *const fmi2ValueReference, nvr: usize, value: *mut $t) -> fmi2Status [mask::GET] |inst| {
                // SAFETY: the function's contract covers vr and value.
                unsafe { get_values(inst, $ty, (vr, value, nvr), VALUE_ARGS, $to) }
            }
        }
        fmi_function! {
            fn $set(c, vr: *const fmi2ValueReference, nvr: usize, value: *const $t) -> fmi2Status [mask::SET] |inst| {
                // SAFETY: the function's contract covers vr and value.
                unsafe { set_values(inst, $ty, (vr, value, nvr), VALUE_ARGS, $from) }
            }
        }
    };
}

get_set!(fmi2GetReal, fmi2SetReal, fmi2Real, FmiType::Real, |x| x, |x| x);
get_set!(fmi2GetInteger, fmi2SetInteger, fmi2Integer, FmiType::Integer, |x| x as fmi2Integer, |x| x as f64);
get_set!(fmi2GetBoolean, fmi2SetBoolean, fmi2Boolean, FmiType::Boolean, to_bool, |x| if x != fmi2False { 1.0 } else { 0.0 });
// There are no String variables: any value reference is refused.
get_set!(fmi2GetString, fmi2SetString, fmi2String, FmiType::String, |_| ptr::null(), |_| 0.0);

// ---- FMU state -------------------------------------------------------------

fmi_function! {
    fn fmi2GetFMUstate(c, FMUstate: *mut fmi2FMUstate) -> fmi2Status [mask::FMU_STATE] |inst| {
        // SAFETY: FMUstate points to the host's fmi2FMUstate variable.
        let slot = unsafe { arg::out(FMUstate, "FMUstate")? };
        inst.get_fmu_state(slot)
    }
}

fmi_function! {
    /// The FMU state is one of this instance's (compared by address, never
    /// read through an unknown pointer).
    fn fmi2SetFMUstate(c, FMUstate: fmi2FMUstate) -> fmi2Status [mask::FMU_STATE] |inst| {
        inst.set_fmu_state(FMUstate)
    }
}

fmi_function! {
    fn fmi2FreeFMUstate(c, FMUstate: *mut fmi2FMUstate) -> fmi2Status [mask::FMU_STATE] |inst| {
        // SAFETY: FMUstate points to the host's fmi2FMUstate variable.
        let slot = unsafe { arg::out(FMUstate, "FMUstate")? };
        inst.free_fmu_state_slot(slot)
    }
}

fmi_function! {
    fn fmi2SerializedFMUstateSize(c, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status [mask::FMU_STATE] |inst| {
        // SAFETY: size points to the host's variable.
        let size = unsafe { arg::out(size, "size")? };
        *size = inst.serialized(FMUstate)?.len();
        Ok(Status::OK)
    }
}

fmi_function! {
    fn fmi2SerializeFMUstate(c, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) -> fmi2Status [mask::FMU_STATE] |inst| {
        // SAFETY: serializedState holds `size` bytes (the host's buffer).
        unsafe { serialize_fmu_state(inst, FMUstate, serializedState as *mut u8, size, "fmi2SerializedFMUstateSize") }
    }
}

fmi_function! {
    /// The bytes are checked as fmi2SetFMUstate would check the state: a
    /// state that is not one of this model's is refused here.
    fn fmi2DeSerializeFMUstate(c, serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) -> fmi2Status [mask::FMU_STATE] |inst| {
        // SAFETY: serializedState holds `size` bytes.
        let bytes = unsafe { arg::slice(serializedState as *const u8, size, "serializedState")? };
        // SAFETY: FMUstate points to the host's fmi2FMUstate variable.
        let slot = unsafe { arg::out(FMUstate, "FMUstate")? };
        inst.deserialize_into(bytes, slot)
    }
}

// ---- derivatives -------------------------------------------------------------

fmi_function! {
    fn fmi2GetDirectionalDerivative(
        c,
        _vUnknown_ref: *const fmi2ValueReference,
        _nUnknown: usize,
        _vKnown_ref: *const fmi2ValueReference,
        _nKnown: usize,
        _dvKnown: *const fmi2Real,
        _dvUnknown: *mut fmi2Real,
    ) -> fmi2Status [mask::GET_DIRECTIONAL_DERIVATIVE] |_inst| {
        Err(FmiError::Unsupported("modelDescription.xml declares providesDirectionalDerivative = false"))
    }
}

fmi_function! {
    fn fmi2SetRealInputDerivatives(c, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status [mask::SET_REAL_INPUT_DERIVATIVES] |inst| {
        // SAFETY: vr, order and value are arrays of nvr elements.
        let (vrs, orders, vals) = unsafe { (arg::slice(vr, nvr, "vr[]")?, arg::slice(order, nvr, "order[]")?, arg::slice(value, nvr, "value[]")?) };
        inst.set_input_derivatives(vrs, orders, vals)
    }
}

fmi_function! {
    /// maxOutputDerivativeOrder = 1: the exact first derivatives the model
    /// has (Instance::output_derivatives); any other output or order is an
    /// error naming the variable.
    fn fmi2GetRealOutputDerivatives(c, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status [mask::GET_REAL_OUTPUT_DERIVATIVES] |inst| {
        // SAFETY: vr, order and value are arrays of nvr elements.
        let (vrs, orders, out) = unsafe { (arg::slice(vr, nvr, "vr[]")?, arg::slice(order, nvr, "order[]")?, arg::slice_mut(value, nvr, "value[]")?) };
        inst.output_derivatives(FmiType::Real, vrs, orders, |i, x| out[i] = x)
    }
}

// ---- stepping ------------------------------------------------------------------

fmi_function! {
    fn fmi2DoStep(c, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real, _noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status [mask::DO_STEP] |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    }
}

fmi_function! {
    /// Never reached in a valid sequence: no step is ever in progress (see the mask's note).
    fn fmi2CancelStep(c) -> fmi2Status [mask::CANCEL_STEP] |_inst| {
        Ok(Status::OK)
    }
}

const NO_ASYNC: &str = "fmi2DoStep is synchronous and never returns fmi2Pending, so there is no step status";

/// The status getters: `answer` gives the value of a status kind the slave
/// has; for any other kind the error says why, and the call answers
/// fmi2Discard ([`FmiError::NoStatus`]), as the standard asks for a status
/// the slave cannot give.
///
/// # Safety
/// `value` is NULL or valid for a write of one T.
unsafe fn get_status<T>(inst: &Instance, value: *mut T, answer: impl FnOnce(&Instance) -> Result<T, FmiError>) -> Result<Status, FmiError> {
    // SAFETY: the contract.
    let value = unsafe { arg::out(value, "value")? };
    *value = answer(inst)?;
    Ok(Status::OK)
}

fn no_status(kind: c_int, why: impl Into<String>) -> FmiError {
    FmiError::NoStatus { kind, why: why.into() }
}

fmi_function! {
    fn fmi2GetStatus(c, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status [mask::GET_STATUS] |inst| {
        // SAFETY: value points to the host's variable.
        unsafe { get_status(inst, value, |_| Err(no_status(s, NO_ASYNC))) }
    }
}

fmi_function! {
    fn fmi2GetRealStatus(c, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status [mask::GET_STATUS] |inst| {
        // SAFETY: value points to the host's variable.
        unsafe {
            get_status(inst, value, |inst| match s {
                fmi2LastSuccessfulTime => Ok(inst.last_successful_time()),
                _ => Err(no_status(s, format!("no Real value (only fmi2LastSuccessfulTime = {fmi2LastSuccessfulTime})"))),
            })
        }
    }
}

fmi_function! {
    fn fmi2GetIntegerStatus(c, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status [mask::GET_STATUS] |inst| {
        // SAFETY: value points to the host's variable.
        unsafe { get_status(inst, value, |_| Err(no_status(s, "FMI 2.0 defines no Integer status"))) }
    }
}

fmi_function! {
    fn fmi2GetBooleanStatus(c, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status [mask::GET_STATUS] |inst| {
        // SAFETY: value points to the host's variable.
        unsafe {
            get_status(inst, value, |_| match s {
                // The slave never asks to end the simulation.
                fmi2Terminated => Ok(fmi2False),
                _ => Err(no_status(s, format!("no Boolean value (only fmi2Terminated = {fmi2Terminated})"))),
            })
        }
    }
}

fmi_function! {
    fn fmi2GetStringStatus(c, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status [mask::GET_STATUS] |inst| {
        // SAFETY: value points to the host's variable.
        unsafe { get_status(inst, value, |_| Err(no_status(s, NO_ASYNC))) }
    }
}
