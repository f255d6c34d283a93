//! The FMI 2.0 and FMI 3.0 Co-Simulation interfaces: a thin layer over
//! [`crate::core`], modelled on the modelica Reference FMUs, which build both
//! from one model source. The model lives in `core`; this module holds the
//! FMI glue only, shared by both interfaces but for their exports and
//! model descriptions:
//!
//! - [`types`]: the C types of fmi2TypesPlatform.h / fmi2FunctionTypes.h
//!   and fmi3PlatformTypes.h / fmi3FunctionTypes.h;
//! - [`table`]: the core's registry seen through FMI (value references,
//!   start values, GUID): the lookup by value reference built at compile
//!   time, the rest by each instance;
//! - [`machine`]: the two state machines' states and every function's allowed states;
//! - [`boundary`]: THE C-boundary construct (pointer checks, state mask,
//!   panic boundary, the one error path);
//! - [`instance`]: one instance's state and operations;
//! - [`error`]: the layer's typed errors;
//! - [`model_description`], [`model_description3`]: the FMI 2.0 and FMI 3.0
//!   modelDescription.xml from the table;
//! - [`state_bytes`]: serialized FMU states;
//! - [`log`], [`uri`]: the host's logger, resource URIs;
//! - [`fmi2`]: the 34 exported `fmi2*` functions;
//! - [`fmi3`]: the 75 exported `fmi3*` functions, and [`intermediate`]:
//!   fmi3DoStep's intermediate update and early return;
//! - [`shared`]: the bodies the `fmi2*` and `fmi3*` functions share.
//!
//! There is no global mutable state and no heap memory outside the
//! instances: everything lives in the instance, its variable table
//! included; the lookup by value reference is a compile-time constant.

pub mod boundary;
pub mod callback;
pub mod error;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod intermediate;
pub mod log;
pub mod machine;
pub mod model_description;
pub mod model_description3;
pub mod shared;
pub mod snapshot;
pub mod state_bytes;
pub mod table;
pub mod types;
pub mod uri;
