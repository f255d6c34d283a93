//! What an FMI 3.0 instance was given for intermediate update (FMI 3.0,
//! 4.2.2): the host's callback, earlyReturnAllowed and the required
//! intermediate variables ([`Cs3`]), and what one call of the callback
//! offers the host ([`Ium`]). fmi3DoStep's use of them is
//! [`super::intermediate`].

use super::error::FmiError;
use super::types::*;
use crate::core::registry::{of, Causality};
use crate::core::Inputs;

/// The host's intermediate-update callback, with its environment.
#[derive(Clone, Copy)]
pub struct Callback {
    pub(crate) f: fmi3IntermediateUpdateFn,
    pub(crate) env: fmi3InstanceEnvironment,
}

/// What fmi3InstantiateCoSimulation was given for intermediate update.
pub struct Cs3 {
    pub(crate) callback: Option<Callback>,
    /// earlyReturnAllowed: the host may request early returns.
    pub early_return_allowed: bool,
    /// requiredIntermediateVariables, sorted.
    required: Vec<u32>,
}

/// What one call of the callback offers the host (Intermediate Update Mode).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ium {
    /// intermediateUpdateTime \[s\].
    pub time: f64,
    pub set_requested: bool,
    pub get_allowed: bool,
    /// The inputs at `time`: the continuation of the current ones, then what
    /// the host set.
    pub target: Inputs,
}

impl Cs3 {
    /// No callback (FMI 2.0 instances, and FMI 3.0 hosts that give none).
    pub fn none() -> Cs3 {
        Cs3 { callback: None, early_return_allowed: false, required: Vec::new() }
    }

    /// fmi3InstantiateCoSimulation's arguments, checked: every required
    /// intermediate variable is an input or an output (intermediateUpdate = true).
    pub fn new(
        callback: fmi3IntermediateUpdateCallback,
        env: fmi3InstanceEnvironment,
        early_return_allowed: bool,
        required: &[u32],
    ) -> Result<Cs3, FmiError> {
        for (index, &vr) in required.iter().enumerate() {
            let ok = of(Causality::Input).chain(of(Causality::Output)).any(|v| v.vr == vr);
            if !ok {
                let why = match crate::fmi::table::var(vr) {
                    Some(v) => format!("'{}' is a parameter; only inputs and outputs have intermediateUpdate = true", v.name),
                    None => "no variable has this value reference (inputs and outputs have intermediateUpdate = true)".to_string(),
                };
                return Err(FmiError::RequiredIntermediate { index, vr, why });
            }
        }
        let mut required = required.to_vec();
        required.sort_unstable();
        required.dedup();
        Ok(Cs3 { callback: callback.map(|f| Callback { f, env }), early_return_allowed, required })
    }

    /// Whether the host listed `vr` in requiredIntermediateVariables.
    pub fn requires(&self, vr: u32) -> bool {
        self.required.binary_search(&vr).is_ok()
    }

    /// Whether the host asked for intermediate inputs (listed an input).
    pub(crate) fn samples_inputs(&self) -> bool {
        of(Causality::Input).any(|v| self.requires(v.vr))
    }
}
