//! The FMI layer's errors. Every one reaches the host through the one error
//! path of the C boundary ([`super::boundary`]): logged as
//! `function: message` in category logStatusError, status fmi2Error or
//! fmi3Error, the instance moved to the Error state.

use super::log::UnknownCategory;
use super::machine::{Interface, Mask, ModelState};
use super::state_bytes::StateError;
use super::table::FmiType;
use super::types::Status;
use super::uri::UriError;
use crate::core::error::{steps_text, Num};
use crate::core::integrator::{OutOfRange, StateInvalid};
use crate::core::{Inputs, ParamError, SimError};
use std::ffi::c_int;

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FmiError {
    #[error("illegal call sequence: not allowed in state {state:?} (allowed in {}){}", .allowed.states(), note(.allowed.note))]
    IllegalCall { state: ModelState, allowed: Mask },
    #[error("argument {0} is NULL")]
    Null(&'static str),
    #[error("argument {arg}: {n} elements exceed the address space")]
    TooLong { arg: &'static str, n: usize },
    #[error("the instance was made by {}; {} functions cannot be called on it", .made_by.instantiate(), .called.prefix())]
    WrongInterface { made_by: Interface, called: Interface },

    // fmi2Instantiate
    #[error("instanceName must be a non-empty string")]
    InstanceName,
    #[error("fmuType {0} is not supported: GearPair is a Co-Simulation FMU only (fmi2CoSimulation = 1)")]
    FmuType(c_int),
    #[error("fmuGUID is NULL; this FMU's GUID is {ours}")]
    GuidNull { ours: String },
    #[error("fmuGUID {given} does not match this binary's GUID {ours}: modelDescription.xml and binaries/ are from different builds")]
    GuidMismatch { given: String, ours: String },
    #[error("instantiationToken is NULL; this FMU's instantiation token is {ours}")]
    TokenNull { ours: String },
    #[error(
        "instantiationToken {given} does not match this binary's {ours}: modelDescription.xml and binaries/ are from different builds"
    )]
    TokenMismatch { given: String, ours: String },
    #[error("GearPair is a Co-Simulation FMU only (modelDescription.xml declares CoSimulation alone): instantiate it with fmi3InstantiateCoSimulation")]
    NotCoSimulation,
    #[error("eventModeUsed = true, but GearPair has no Event Mode (hasEventMode = false): instantiate with eventModeUsed = false")]
    EventModeUsed,
    #[error("requiredIntermediateVariables[{index}] = {vr}: {why}")]
    RequiredIntermediate { index: usize, vr: u32, why: String },
    #[error("resourcePath{} {why} (GearPair needs no resources; a host may pass NULL)", quoted(.path))]
    ResourcePath { path: Option<String>, why: &'static str },
    #[error("fmuResourceLocation: {0}")]
    ResourceLocation(#[from] UriError),
    #[error(transparent)]
    Logging(#[from] UnknownCategory),

    // Experiment and initialization
    #[error("startTime = {} is not finite", Num(*.0))]
    StartTime(f64),
    #[error("stopTime = {} must be finite and not before startTime = {}", Num(*.stop), Num(*.start))]
    StopTime { start: f64, stop: f64 },
    #[error("invalid parameters: {0}")]
    InvalidParameters(ParamError),
    #[error("the initial state is not finite for these parameters and inputs: {0}")]
    InitialNotFinite(String),
    #[error("the initial state (the static equilibrium of these parameters and inputs) cannot be a state of the gear pair: {0}; change the inputs or parameters")]
    InitialOutOfRange(OutOfRange),

    // Values
    #[error("unknown value reference {0}")]
    UnknownVr(u32),
    #[error("value reference {vr} is '{name}', a {is:?} variable, not a {asked:?} one")]
    WrongType { vr: u32, name: &'static str, is: FmiType, asked: FmiType },
    #[error("'{name}' (vr {vr}) is a fixed parameter; it can only be set before {fmi}ExitInitializationMode")]
    FixedParameter { vr: u32, name: &'static str, fmi: &'static str },
    #[error("'{name}' (vr {vr}) is an output and cannot be set")]
    NotSettable { vr: u32, name: &'static str },
    #[error("'{name}' (vr {vr}) is the independent variable and cannot be set")]
    Independent { vr: u32, name: &'static str },
    #[error("nValues = {n_values}, but the {n_vrs} value references are scalar variables: nValues must be {n_vrs}")]
    NValues { n_values: usize, n_vrs: usize },
    #[error("'{name}' (vr {vr}) {why}")]
    Intermediate { vr: u32, name: &'static str, why: IntermediateWhy },
    #[error("input '{name}' (vr {vr}) = {} is not finite", Num(*.value))]
    InputNotFinite { vr: u32, name: &'static str, value: f64 },
    #[error("'{name}' (vr {vr}): outputs are not available: the instance was not initialized")]
    NotInitialized { vr: u32, name: &'static str },
    #[error("the instance has no run: it was not initialized")]
    NoRun,
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error("'{name}' (vr {vr}) is not an input")]
    NotAnInput { vr: u32, name: &'static str },
    #[error("'{name}': derivative order {order} is not supported (only order 1: inputs are interpolated linearly)")]
    DerivativeOrder { name: &'static str, order: i32 },
    #[error("'{name}': derivative {} is not finite", Num(*.value))]
    DerivativeNotFinite { name: &'static str, value: f64 },
    #[error("'{name}' (vr {vr}) is not an output: output derivatives exist for outputs only")]
    NotAnOutput { vr: u32, name: &'static str },
    #[error("'{name}' (vr {vr}): derivative order {order} is not available (maxOutputDerivativeOrder = 1: order 1 only)")]
    OutputDerivativeOrder { vr: u32, name: &'static str, order: i32 },
    #[error("'{name}' (vr {vr}) has no exact first derivative in the model (outputs with one: every angle, speed, displacement and velocity, and mesh.dte)")]
    NoDerivative { vr: u32, name: &'static str },

    // Stepping
    #[error("currentCommunicationPoint = {} s does not match the FMU's time {} s (tolerance {} s, solver.h / 100)", Num(*.given), Num(*.time), Num(*.tol))]
    CommunicationPoint { given: f64, time: f64, tol: f64 },
    #[error("{what} {} s is not finite", Num(*.t))]
    TimeNotFinite { what: &'static str, t: f64 },
    #[error("{what} {} s is too large: doubles there are {} s apart, more than half the time tolerance {} s (solver.h / 100), so the FMU's steps cannot be told apart", Num(*.t), Num(*.ulp), Num(*.tol))]
    TimeUnresolvable { what: &'static str, t: f64, ulp: f64, tol: f64 },
    #[error("inconsistent FMU state: its run started at {} s, its experiment at {} s", Num(*.t0), Num(*.start))]
    StateTimes { t0: f64, start: f64 },
    #[error("the FMU state is not a state of this model: {0}")]
    StateInvalid(#[from] StateInvalid),
    #[error("communicationStepSize = {} s must be finite and positive", Num(*.0))]
    StepSize(f64),
    #[error(
        "communicationStepSize = {} s needs {} steps of solver.h = {} s; at most {max} are taken in one {fmi}DoStep ({} s at this step): step in shorter pieces",
        Num(*.size),
        steps_text(*.steps),
        Num(*.h),
        Num(*.max as f64 * .h)
    )]
    StepTooLong { size: f64, steps: u64, max: u64, h: f64, fmi: &'static str },
    #[error("the intermediate-update callback at t = {} s made a call that failed (logged above): the step is abandoned and the state before it kept", Num(*.at))]
    CallbackFailed { at: f64 },
    #[error("the step from {} s to {} s goes past the stop time {} s", Num(*.from), Num(*.to), Num(*.stop))]
    PastStopTime { from: f64, to: f64, stop: f64 },
    #[error("non-finite inputs during the step: at {} s they would be {u:?}", Num(*.at))]
    InputsNotFinite { at: f64, u: Inputs },
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("not supported: {0}")]
    Unsupported(&'static str),
    /// A status kind the slave has no value for: fmi2Discard, not an error.
    #[error("status kind {kind}: {why}")]
    NoStatus { kind: c_int, why: String },

    // FMU states
    #[error("FMUstate is NULL or not an FMU state of this FMU")]
    NotAnFmuState,
    #[error("*FMUstate is neither NULL nor an FMU state of this FMU")]
    ForeignFmuState,
    #[error("*FMUstate is not an FMU state of this FMU (freed twice?)")]
    FreedFmuState,
    #[error("the FMU state has invalid parameters: {0}")]
    StateParameters(ParamError),
    #[error("size is {given} bytes, the state needs {needed} ({func})")]
    SerializedSize { given: usize, needed: usize, func: &'static str },
    #[error("serialized state rejected: {0}")]
    Deserialize(#[from] StateError),
}

impl FmiError {
    /// The status the call answers with: fmi2Warning for what the FMU can
    /// ignore and go on (unknown log categories, a resource location it
    /// cannot read: it needs no resources), fmi2Discard for a status the
    /// slave cannot give, fmi2Error for everything else.
    pub fn status(&self) -> Status {
        match self {
            FmiError::NoStatus { .. } => Status::Discard,
            FmiError::Logging(_) | FmiError::ResourceLocation(_) | FmiError::ResourcePath { .. } => Status::Warning,
            _ => Status::Error,
        }
    }
}

fn note(n: Option<&'static str>) -> String {
    n.map_or(String::new(), |n| format!(": {n}"))
}

/// Why a variable cannot be accessed inside the intermediate-update
/// callback of fmi3DoStep (Intermediate Update Mode, FMI 3.0, 4.2.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum IntermediateWhy {
    #[error(
        "is not in requiredIntermediateVariables of fmi3InstantiateCoSimulation: only those can be accessed in Intermediate Update Mode"
    )]
    NotRequired,
    #[error("cannot be read in this call: intermediateVariableGetAllowed is false (it is true in the calls with intermediateStepFinished = true)")]
    GetNotAllowed,
    #[error("cannot be set in this call: intermediateVariableSetRequested is false (inputs are requested before each internal step, with intermediateStepFinished = false)")]
    SetNotRequested,
    #[error("cannot be set in Intermediate Update Mode: only inputs can")]
    NotAnInput,
}

/// ` 'text'` for a string given, nothing for a NULL one (its message says "is NULL").
fn quoted(s: &Option<String>) -> String {
    s.as_ref().map(|s| format!(" '{s}'")).unwrap_or_default()
}
