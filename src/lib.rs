//! GearPair: stochastic spur-gear-pair dynamics (6-DOF bending-torsional
//! model with potential-energy mesh stiffness, random transmission error and
//! random friction) as a library and as the FMI 2.0 and FMI 3.0
//! Co-Simulation FMUs GearPair.fmu and GearPair-fmi3.fmu, whose one shared
//! library this crate builds.
//!
//! Layers: [`core`] is the physics and knows nothing of FMI; [`fmi`] maps
//! value references and the FMI state machine onto it. The study, the
//! command line and the packaging are crates of their own
//! (`gearpair-study`, `gearpair-build`).

#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

pub mod codec;
pub mod core;
pub mod fmi;
