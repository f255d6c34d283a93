//! The 75 exported `fmi3*` functions of fmi3Functions.h (FMI 3.0), over the
//! same instance, state machine, C boundary and registry as the `fmi2*`
//! ones. GearPair is a Co-Simulation FMU: fmi3InstantiateModelExchange and
//! fmi3InstantiateScheduledExecution return NULL with the reason logged, and
//! every Model Exchange, Scheduled Execution, Event Mode and clock function
//! is present (importers resolve every symbol) and answers fmi3Error with an
//! illegal-call message naming why ([`super::machine::mask3`]).
//!
//! Each function on an instance is a [`fmi_function!`] with `-> fmi3Status`;
//! fmi3DoStep, which calls the host back, goes through
//! [`super::boundary::call_reentrant`] ([`super::intermediate`]).

#![allow(non_snake_case, non_upper_case_globals)] // the names are the standard's

use super::boundary::{arg, call_reentrant, fmi_function, guard, Reentrant};
use super::callback::Cs3;
use super::error::FmiError;
use super::instance::Instance;
use super::intermediate;
use super::log::{Callback, Cat, Logger};
use super::machine::{mask3, Interface, ModelState};
use super::shared::{free_instance, get_values, serialize_fmu_state, set_debug_logging, set_values};
use super::table::{FmiType, Table};
use super::types::*;
use std::borrow::Cow;
use std::ffi::{c_char, CStr};
use std::path::PathBuf;
use std::ptr;

// ---- inquire, instantiate, free ----------------------------------------

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    VERSION3.as_ptr()
}

/// What fmi3InstantiateCoSimulation is given, besides the logger.
struct Request<'a> {
    name: &'a CStr,
    token: Option<Cow<'a, str>>,
    resources: Option<Cow<'a, str>>,
    event_mode_used: bool,
    cs3: Result<Cs3, FmiError>,
}

/// resourcePath (an absolute native path with a trailing separator, in FMI
/// 3.0's description of fmi3InstantiateCoSimulation): GearPair needs no
/// resources, so a missing or bad one is a warning and the instance is made.
fn resource_dir(log: &Logger, resources: Option<&str>) -> Option<PathBuf> {
    const F: &str = "fmi3InstantiateCoSimulation";
    let warn = |e: FmiError| log.log(Cat::Warning, Status::Warning, &format!("{F}: {e}"));
    match resources {
        None => warn(FmiError::ResourcePath { path: None, why: "is NULL" }),
        Some("") => warn(FmiError::ResourcePath { path: Some(String::new()), why: "is empty" }),
        Some(s) if !std::path::Path::new(s).is_absolute() => {
            warn(FmiError::ResourcePath { path: Some(s.to_string()), why: "is not an absolute path" })
        }
        Some(s) => return Some(PathBuf::from(s)),
    }
    None
}

/// fmi3InstantiateCoSimulation's checks; the instance, or the error for the log.
fn instantiate(req: Request, log: Logger) -> Result<Box<Instance>, (Logger, FmiError)> {
    const F: &str = "fmi3InstantiateCoSimulation";
    if req.name.to_bytes().is_empty() {
        return Err((log, FmiError::InstanceName));
    }
    if req.event_mode_used {
        return Err((log, FmiError::EventModeUsed));
    }
    let table = Table::build();
    let ours = &table.token;
    match req.token {
        None => return Err((log, FmiError::TokenNull { ours: ours.clone() })),
        Some(g) if g != ours.as_str() => return Err((log, FmiError::TokenMismatch { given: g.into_owned(), ours: ours.clone() })),
        Some(_) => {}
    }
    let cs3 = match req.cs3 {
        Ok(c) => c,
        Err(e) => return Err((log, e)),
    };
    let dir = resource_dir(&log, req.resources.as_deref());
    let inst = Box::new(Instance::new(Interface::Fmi3, log, dir.clone(), cs3, table));
    inst.event(|| format!("{F}: instance created (Co-Simulation, instantiation token {})", inst.guid()));
    if let Some(d) = dir.filter(|d| !d.is_dir()) {
        inst.event(|| format!("{F}: resourcePath '{}' is not an existing directory (GearPair needs no resources)", d.display()));
    }
    Ok(inst)
}

/// # Safety
/// Every string is NULL or NUL-terminated; `requiredIntermediateVariables`
/// is NULL or holds `nRequiredIntermediateVariables` value references; the
/// callbacks and the environment stay valid until fmi3FreeInstance (FMI 3.0, fmi3InstantiateCoSimulation).
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    guard(ptr::null_mut(), || {
        // SAFETY: the strings are NULL or NUL-terminated (the contract).
        let (name, token, resources) = unsafe { (arg::cstr(instanceName), arg::text(instantiationToken), arg::text(resourcePath)) };
        let name = name.unwrap_or_default();
        let log = Logger::new(Callback::Fmi3(logMessage), instanceEnvironment, name, loggingOn != fmi3False);
        // SAFETY: the array holds n value references (the contract).
        let required =
            unsafe { arg::slice(requiredIntermediateVariables, nRequiredIntermediateVariables, "requiredIntermediateVariables[]") };
        let cs3 = required.and_then(|r| Cs3::new(intermediateUpdate, instanceEnvironment, earlyReturnAllowed != fmi3False, r));
        let req = Request { name, token, resources, event_mode_used: eventModeUsed != fmi3False, cs3 };
        match instantiate(req, log) {
            Ok(inst) => Box::into_raw(inst) as fmi3Instance,
            Err((log, e)) => {
                log.log(Cat::Error, Status::Error, &format!("fmi3InstantiateCoSimulation: {e}"));
                ptr::null_mut()
            }
        }
    })
}

/// Logs why an interface type GearPair does not have is refused; NULL.
fn refuse(func: &str, env: fmi3InstanceEnvironment, logMessage: fmi3LogMessageCallback) -> fmi3Instance {
    guard(ptr::null_mut(), || {
        let log = Logger::new(Callback::Fmi3(logMessage), env, c"", true);
        log.log(Cat::Error, Status::Error, &format!("{func}: {}", FmiError::NotCoSimulation));
        ptr::null_mut()
    })
}

/// Returns NULL: GearPair is a Co-Simulation FMU only (the reason is logged).
#[no_mangle]
pub extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    refuse("fmi3InstantiateModelExchange", instanceEnvironment, logMessage)
}

/// Returns NULL: GearPair is a Co-Simulation FMU only (the reason is logged).
#[no_mangle]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    refuse("fmi3InstantiateScheduledExecution", instanceEnvironment, logMessage)
}

/// Frees the instance and the FMU states the host did not free; refused
/// (logged, nothing freed) from inside the intermediate-update callback.
///
/// # Safety
/// `instance` is NULL or an instance from fmi3InstantiateCoSimulation not
/// freed before, that no other thread calls at the same time.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    let check = |inst: &Instance| inst.check_call(Interface::Fmi3, mask3::FREE_INSTANCE);
    // SAFETY: the contract is `free_instance`'s.
    unsafe { free_instance("fmi3FreeInstance", instance, check) }
}

fmi_function! {
    fn fmi3SetDebugLogging(c, loggingOn: fmi3Boolean, nCategories: usize, categories: *const fmi3String) -> fmi3Status [mask3::SET_DEBUG_LOGGING] |inst| {
        // SAFETY: `categories` holds nCategories strings.
        unsafe { set_debug_logging(inst, loggingOn != fmi3False, categories, nCategories) }
    }
}

// ---- life cycle ----------------------------------------------------------

fmi_function! {
    /// fmi2SetupExperiment and fmi2EnterInitializationMode in one.
    fn fmi3EnterInitializationMode(c, toleranceDefined: fmi3Boolean, tolerance: fmi3Float64, startTime: fmi3Float64, stopTimeDefined: fmi3Boolean, stopTime: fmi3Float64) -> fmi3Status [mask3::ENTER_INITIALIZATION_MODE] |inst| {
        inst.setup_experiment((toleranceDefined != fmi3False).then_some(tolerance), startTime, (stopTimeDefined != fmi3False).then_some(stopTime))?;
        inst.enter_initialization_mode()
    }
}

fmi_function! {
    /// To Step Mode (eventModeUsed is false).
    fn fmi3ExitInitializationMode(c) -> fmi3Status [mask3::EXIT_INITIALIZATION_MODE] |inst| { inst.exit_initialization_mode() }
}

fmi_function! {
    /// Never allowed: GearPair has no Event Mode (see the mask's note).
    fn fmi3EnterEventMode(c) -> fmi3Status [mask3::ENTER_EVENT_MODE] |_inst| { Ok(Status::OK) }
}

fmi_function! {
    fn fmi3Terminate(c) -> fmi3Status [mask3::TERMINATE] |inst| { inst.terminate() }
}

fmi_function! {
    fn fmi3Reset(c) -> fmi3Status [mask3::RESET] |inst| { inst.reset() }
}

// ---- getters and setters ---------------------------------------------------

/// The names of a getter's or setter's arrays in its errors.
const VALUE_ARGS: [&str; 2] = ["valueReferences[]", "values[]"];

/// nValues, which FMI 3.0 passes besides nValueReferences: the same number
/// (GearPair has scalar variables only).
fn n_values(n_values: usize, n_vrs: usize) -> Result<(), FmiError> {
    if n_values != n_vrs {
        return Err(FmiError::NValues { n_values, n_vrs });
    }
    Ok(())
}

/// A getter and a setter of one FMI 3.0 type.
macro_rules! get_set {
    ($get:ident, $set:ident, $t:ty, $ty:expr, $set_mask:expr, $to:expr, $from:expr) => {
        fmi_function! {
            fn $get(c, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut $t, nValues: usize) -> fmi3Status [mask3::GET] |inst| {
                n_values(nValues, nValueReferences)?;
                // SAFETY: the function's contract covers the arrays.
                unsafe { get_values(inst, $ty, (valueReferences, values, nValueReferences), VALUE_ARGS, $to) }
            }
        }
        fmi_function! {
            fn $set(c, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const $t, nValues: usize) -> fmi3Status [$set_mask] |inst| {
                n_values(nValues, nValueReferences)?;
                // SAFETY: the function's contract covers the arrays.
                unsafe { set_values(inst, $ty, (valueReferences, values, nValueReferences), VALUE_ARGS, $from) }
            }
        }
    };
}

get_set!(fmi3GetFloat64, fmi3SetFloat64, fmi3Float64, FmiType::Float64, mask3::SET_FLOAT64, |x| x, |x| x);
get_set!(fmi3GetInt32, fmi3SetInt32, fmi3Int32, FmiType::Int32, mask3::SET, |x| x as fmi3Int32, |x| x as f64);
get_set!(fmi3GetBoolean, fmi3SetBoolean, fmi3Boolean, FmiType::Boolean, mask3::SET, |x| (x != 0.0) as fmi3Boolean, |x| if x != fmi3False {
    1.0
} else {
    0.0
});
// The types GearPair has no variables of: every value reference is refused,
// naming the variable's own type.
get_set!(fmi3GetFloat32, fmi3SetFloat32, fmi3Float32, FmiType::Float32, mask3::SET_FLOAT64, |x| x as f32, |x| x as f64);
get_set!(fmi3GetInt8, fmi3SetInt8, fmi3Int8, FmiType::Int8, mask3::SET, |x| x as i8, |x| x as f64);
get_set!(fmi3GetUInt8, fmi3SetUInt8, fmi3UInt8, FmiType::UInt8, mask3::SET, |x| x as u8, |x| x as f64);
get_set!(fmi3GetInt16, fmi3SetInt16, fmi3Int16, FmiType::Int16, mask3::SET, |x| x as i16, |x| x as f64);
get_set!(fmi3GetUInt16, fmi3SetUInt16, fmi3UInt16, FmiType::UInt16, mask3::SET, |x| x as u16, |x| x as f64);
get_set!(fmi3GetUInt32, fmi3SetUInt32, fmi3UInt32, FmiType::UInt32, mask3::SET, |x| x as u32, |x| x as f64);
get_set!(fmi3GetInt64, fmi3SetInt64, fmi3Int64, FmiType::Int64, mask3::SET, |x| x as i64, |x| x as f64);
get_set!(fmi3GetUInt64, fmi3SetUInt64, fmi3UInt64, FmiType::UInt64, mask3::SET, |x| x as u64, |x| x as f64);
get_set!(fmi3GetString, fmi3SetString, fmi3String, FmiType::String, mask3::SET, |_| ptr::null(), |_| 0.0);

fmi_function! {
    /// There are no Binary variables: any value reference is refused.
    fn fmi3GetBinary(c, valueReferences: *const fmi3ValueReference, nValueReferences: usize, valueSizes: *mut usize, values: *mut fmi3Binary, nValues: usize) -> fmi3Status [mask3::GET] |inst| {
        // SAFETY: valueSizes holds nValues sizes.
        unsafe { arg::slice_mut(valueSizes, nValues, "valueSizes[]")? };
        n_values(nValues, nValueReferences)?;
        // SAFETY: the function's contract covers the arrays.
        unsafe { get_values(inst, FmiType::Binary, (valueReferences, values, nValueReferences), VALUE_ARGS, |_| ptr::null()) }
    }
}

fmi_function! {
    /// There are no Binary variables: any value reference is refused.
    fn fmi3SetBinary(c, valueReferences: *const fmi3ValueReference, nValueReferences: usize, valueSizes: *const usize, values: *const fmi3Binary, nValues: usize) -> fmi3Status [mask3::SET] |inst| {
        // SAFETY: valueSizes holds nValues sizes.
        unsafe { arg::slice(valueSizes, nValues, "valueSizes[]")? };
        n_values(nValues, nValueReferences)?;
        // SAFETY: the function's contract covers the arrays.
        unsafe { set_values(inst, FmiType::Binary, (valueReferences, values, nValueReferences), VALUE_ARGS, |_| 0.0) }
    }
}

/// A clock function: never allowed (no clocks, no Event Mode; the mask's note says so).
macro_rules! no_clocks {
    ($(fn $name:ident($($arg:ident: $ty:ty),*);)*) => {
        $(fmi_function! {
            fn $name(c $(, $arg: $ty)*) -> fmi3Status [mask3::CLOCKS] |_inst| {
                Err(FmiError::Unsupported("GearPair has no clocks"))
            }
        })*
    };
}

no_clocks! {
    fn fmi3GetClock(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _values: *mut fmi3Clock);
    fn fmi3SetClock(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _values: *const fmi3Clock);
    fn fmi3GetIntervalDecimal(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _intervals: *mut fmi3Float64, _qualifiers: *mut fmi3IntervalQualifier);
    fn fmi3GetIntervalFraction(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64, _qualifiers: *mut fmi3IntervalQualifier);
    fn fmi3GetShiftDecimal(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _shifts: *mut fmi3Float64);
    fn fmi3GetShiftFraction(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64);
    fn fmi3SetIntervalDecimal(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _intervals: *const fmi3Float64);
    fn fmi3SetIntervalFraction(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64);
    fn fmi3SetShiftDecimal(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _shifts: *const fmi3Float64);
    fn fmi3SetShiftFraction(_valueReferences: *const fmi3ValueReference, _nValueReferences: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64);
}

// ---- variable dependencies, derivatives ------------------------------------

const NO_DEPENDENCIES: &str =
    "modelDescription.xml declares no dependencies: every output depends on every input and parameter (providesPerElementDependencies = false)";

fmi_function! {
    fn fmi3GetNumberOfVariableDependencies(c, _valueReference: fmi3ValueReference, _nDependencies: *mut usize) -> fmi3Status [mask3::DEPENDENCIES] |_inst| {
        Err(FmiError::Unsupported(NO_DEPENDENCIES))
    }
}

fmi_function! {
    fn fmi3GetVariableDependencies(
        c,
        _dependent: fmi3ValueReference,
        _elementIndicesOfDependent: *mut usize,
        _independents: *mut fmi3ValueReference,
        _elementIndicesOfIndependents: *mut usize,
        _dependencyKinds: *mut fmi3DependencyKind,
        _nDependencies: usize,
    ) -> fmi3Status [mask3::DEPENDENCIES] |_inst| {
        Err(FmiError::Unsupported(NO_DEPENDENCIES))
    }
}

/// The arguments of fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative.
macro_rules! no_partial_derivatives {
    ($($name:ident),*) => {
        $(fmi_function! {
            fn $name(
                c,
                _unknowns: *const fmi3ValueReference,
                _nUnknowns: usize,
                _knowns: *const fmi3ValueReference,
                _nKnowns: usize,
                _seed: *const fmi3Float64,
                _nSeed: usize,
                _sensitivity: *mut fmi3Float64,
                _nSensitivity: usize,
            ) -> fmi3Status [mask3::DIRECTIONAL_DERIVATIVE] |_inst| {
                Err(FmiError::Unsupported("modelDescription.xml declares providesDirectionalDerivatives = false and providesAdjointDerivatives = false"))
            }
        })*
    };
}

no_partial_derivatives!(fmi3GetDirectionalDerivative, fmi3GetAdjointDerivative);

fmi_function! {
    /// maxOutputDerivativeOrder = 1: the exact first derivatives the model
    /// has (Instance::output_derivatives); any other output or order is an
    /// error naming the variable.
    fn fmi3GetOutputDerivatives(c, valueReferences: *const fmi3ValueReference, nValueReferences: usize, orders: *const fmi3Int32, values: *mut fmi3Float64, nValues: usize) -> fmi3Status [mask3::GET_OUTPUT_DERIVATIVES] |inst| {
        n_values(nValues, nValueReferences)?;
        // SAFETY: valueReferences and orders hold nValueReferences elements, values nValues.
        let (vrs, ords, out) = unsafe {
            (arg::slice(valueReferences, nValueReferences, "valueReferences[]")?, arg::slice(orders, nValueReferences, "orders[]")?, arg::slice_mut(values, nValues, "values[]")?)
        };
        inst.output_derivatives(FmiType::Float64, vrs, ords, |i, x| out[i] = x)
    }
}

// ---- configuration mode -------------------------------------------------------

fmi_function! {
    /// GearPair has no structural parameters: Configuration Mode is empty,
    /// and only fmi3ExitConfigurationMode leads out of it.
    fn fmi3EnterConfigurationMode(c) -> fmi3Status [mask3::ENTER_CONFIGURATION_MODE] |inst| {
        inst.set_state(ModelState::ConfigurationMode);
        Ok(Status::OK)
    }
}

fmi_function! {
    fn fmi3ExitConfigurationMode(c) -> fmi3Status [mask3::EXIT_CONFIGURATION_MODE] |inst| {
        inst.set_state(ModelState::Instantiated);
        Ok(Status::OK)
    }
}

// ---- FMU state -------------------------------------------------------------

fmi_function! {
    fn fmi3GetFMUState(c, FMUState: *mut fmi3FMUState) -> fmi3Status [mask3::FMU_STATE] |inst| {
        // SAFETY: FMUState points to the host's fmi3FMUState variable.
        let slot = unsafe { arg::out(FMUState, "FMUState")? };
        inst.get_fmu_state(slot)
    }
}

fmi_function! {
    /// The FMU state is one of this instance's (compared by address, never
    /// read through an unknown pointer).
    fn fmi3SetFMUState(c, FMUState: fmi3FMUState) -> fmi3Status [mask3::FMU_STATE] |inst| {
        inst.set_fmu_state(FMUState)
    }
}

fmi_function! {
    fn fmi3FreeFMUState(c, FMUState: *mut fmi3FMUState) -> fmi3Status [mask3::FMU_STATE] |inst| {
        // SAFETY: FMUState points to the host's fmi3FMUState variable.
        let slot = unsafe { arg::out(FMUState, "FMUState")? };
        inst.free_fmu_state_slot(slot)
    }
}

fmi_function! {
    fn fmi3SerializedFMUStateSize(c, FMUState: fmi3FMUState, size: *mut usize) -> fmi3Status [mask3::FMU_STATE] |inst| {
        // SAFETY: size points to the host's variable.
        let size = unsafe { arg::out(size, "size")? };
        *size = inst.serialized(FMUState)?.len();
        Ok(Status::OK)
    }
}

fmi_function! {
    fn fmi3SerializeFMUState(c, FMUState: fmi3FMUState, serializedState: *mut fmi3Byte, size: usize) -> fmi3Status [mask3::FMU_STATE] |inst| {
        // SAFETY: serializedState holds `size` bytes (the host's buffer).
        unsafe { serialize_fmu_state(inst, FMUState, serializedState, size, "fmi3SerializedFMUStateSize") }
    }
}

fmi_function! {
    /// The bytes are checked as fmi3SetFMUState would check the state: a
    /// state that is not one of this model's, or an FMI 2.0 one, is refused here.
    fn fmi3DeserializeFMUState(c, serializedState: *const fmi3Byte, size: usize, FMUState: *mut fmi3FMUState) -> fmi3Status [mask3::FMU_STATE] |inst| {
        // SAFETY: serializedState holds `size` bytes.
        let bytes = unsafe { arg::slice(serializedState, size, "serializedState")? };
        // SAFETY: FMUState points to the host's fmi3FMUState variable.
        let slot = unsafe { arg::out(FMUState, "FMUState")? };
        inst.deserialize_into(bytes, slot)
    }
}

// ---- Event Mode, Model Exchange, Scheduled Execution: never allowed -----------

fmi_function! {
    fn fmi3EvaluateDiscreteStates(c) -> fmi3Status [mask3::DISCRETE_STATES] |_inst| { Ok(Status::OK) }
}

fmi_function! {
    fn fmi3UpdateDiscreteStates(
        c,
        _discreteStatesNeedUpdate: *mut fmi3Boolean,
        _terminateSimulation: *mut fmi3Boolean,
        _nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
        _valuesOfContinuousStatesChanged: *mut fmi3Boolean,
        _nextEventTimeDefined: *mut fmi3Boolean,
        _nextEventTime: *mut fmi3Float64,
    ) -> fmi3Status [mask3::DISCRETE_STATES] |_inst| { Ok(Status::OK) }
}

fmi_function! {
    fn fmi3EnterStepMode(c) -> fmi3Status [mask3::ENTER_STEP_MODE] |_inst| { Ok(Status::OK) }
}

/// Model Exchange functions: never allowed on a Co-Simulation instance.
macro_rules! model_exchange_only {
    ($(fn $name:ident($($arg:ident: $ty:ty),*);)*) => {
        $(fmi_function! {
            fn $name(c $(, $arg: $ty)*) -> fmi3Status [mask3::MODEL_EXCHANGE] |_inst| { Ok(Status::OK) }
        })*
    };
}

model_exchange_only! {
    fn fmi3EnterContinuousTimeMode();
    fn fmi3CompletedIntegratorStep(_noSetFMUStatePriorToCurrentPoint: fmi3Boolean, _enterEventMode: *mut fmi3Boolean, _terminateSimulation: *mut fmi3Boolean);
    fn fmi3SetTime(_time: fmi3Float64);
    fn fmi3SetContinuousStates(_continuousStates: *const fmi3Float64, _nContinuousStates: usize);
    fn fmi3GetContinuousStateDerivatives(_derivatives: *mut fmi3Float64, _nContinuousStates: usize);
    fn fmi3GetEventIndicators(_eventIndicators: *mut fmi3Float64, _nEventIndicators: usize);
    fn fmi3GetContinuousStates(_continuousStates: *mut fmi3Float64, _nContinuousStates: usize);
    fn fmi3GetNominalsOfContinuousStates(_nominals: *mut fmi3Float64, _nContinuousStates: usize);
    fn fmi3GetNumberOfEventIndicators(_nEventIndicators: *mut usize);
    fn fmi3GetNumberOfContinuousStates(_nContinuousStates: *mut usize);
}

fmi_function! {
    fn fmi3ActivateModelPartition(c, _clockReference: fmi3ValueReference, _activationTime: fmi3Float64) -> fmi3Status [mask3::SCHEDULED_EXECUTION] |_inst| { Ok(Status::OK) }
}

// ---- stepping ------------------------------------------------------------------

/// The step from the FMU's time, with intermediate update and early return
/// when the host gave a callback ([`intermediate`]). GearPair has no events
/// and never asks to end the simulation: eventHandlingNeeded and
/// terminateSimulation are false; earlyReturn says whether the step stopped
/// early at the host's request; lastSuccessfulTime is the FMU's time after
/// the call (before it, when the call failed).
///
/// # Safety
/// As the [`fmi_function!`] functions: `instance` is NULL or a live instance,
/// the four out pointers NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    let body = |r: &mut Reentrant| -> Result<Status, FmiError> {
        let flags =
            [(eventHandlingNeeded, "eventHandlingNeeded"), (terminateSimulation, "terminateSimulation"), (earlyReturn, "earlyReturn")];
        if let Some((_, name)) = flags.iter().find(|f| f.0.is_null()) {
            return Err(FmiError::Null(name));
        }
        if lastSuccessfulTime.is_null() {
            return Err(FmiError::Null("lastSuccessfulTime"));
        }
        let stepped = intermediate::do_step(r, currentCommunicationPoint, communicationStepSize);
        let t = r.with(|i| i.time());
        let early = *stepped.as_ref().unwrap_or(&false);
        // SAFETY: the four pointers are not NULL (checked above) and, by the
        // contract, valid for a write; the host's callbacks have returned.
        unsafe {
            *eventHandlingNeeded = fmi3False;
            *terminateSimulation = fmi3False;
            *earlyReturn = early as fmi3Boolean;
            *lastSuccessfulTime = t;
        }
        stepped.map(|_| Status::OK)
    };
    // SAFETY: this function's contract is `call_reentrant`'s.
    unsafe { call_reentrant("fmi3DoStep", Interface::Fmi3, mask3::DO_STEP, instance, body) }.into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn version_is_3_0() {
        // SAFETY: a static NUL-terminated string.
        assert_eq!(unsafe { CStr::from_ptr(fmi3GetVersion()) }, c"3.0");
    }
}
