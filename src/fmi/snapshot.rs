//! What an instance holds, listed once: [`Settings`] (what the host set)
//! and, once initialized, the run's [`SimState`]; an FMU state
//! ([`Snapshot`]) is the two. fmi2Reset goes back to
//! [`Settings::instantiated`], and the serialized state
//! ([`super::state_bytes`]) writes the two.

use super::machine::ModelState;
use super::table::Table;
use crate::core::{Inputs, ParamSet, SimState};

/// What the host has set: the state in the state machine, the parameters,
/// the inputs and their derivatives as set before initialization, and the
/// experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub state: ModelState,
    pub params: ParamSet,
    pub inputs: Inputs,
    pub du: Inputs,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl Settings {
    /// A just-instantiated instance's: the defaults of the variable table.
    pub fn instantiated(t: &Table) -> Settings {
        Settings {
            state: ModelState::Instantiated,
            params: ParamSet::DEFAULT,
            inputs: t.start_inputs,
            du: Inputs::default(),
            start_time: 0.0,
            stop_time: None,
        }
    }
}

/// An FMU state (fmi2FMUstate): the settings and, once initialized, the run.
/// The instance owns every FMU state it hands out (`Instance::states`).
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub settings: Settings,
    /// The run's state (its input ramp holds the current inputs).
    pub run: Option<SimState>,
}

impl Snapshot {
    pub fn new(settings: Settings, run: Option<SimState>) -> Snapshot {
        Snapshot { settings, run }
    }
}
