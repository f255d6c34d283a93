//! The model's external inputs: the torques and the input speed, and their
//! first-order polynomials in time (FMI input derivatives).

/// External inputs.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Inputs {
    /// Drive torque on the pinion (torque-driven mode) [N m].
    pub t_in: f64,
    /// Load torque on the gear, opposing its rotation when positive [N m].
    pub t_load: f64,
    /// Speed of the input shaft's far end (speed-driven mode) [rad/s].
    pub omega_in: f64,
}

impl Inputs {
    pub fn is_finite(&self) -> bool {
        self.t_in.is_finite() && self.t_load.is_finite() && self.omega_in.is_finite()
    }
}

/// Inputs as first-order polynomials in time about t_ref (FMI
/// fmi2SetRealInputDerivatives): u(t) = u + du (t - t_ref).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct InputRamp {
    pub t_ref: f64,
    pub u: Inputs,
    pub du: Inputs,
}
