//! The physics core's errors: bad parameters ([`ParamError`]) and runs that
//! cannot go on ([`SimError`]). Each message says what was wrong and what is
//! allowed.

use super::inputs::Inputs;
use std::fmt;

/// A number of grid steps for a message; [`u64::MAX`] stands for a count
/// beyond 2^52 ([`super::math::WHOLE`]), where
/// [`super::integrator::grid_target`] stops counting.
pub fn steps_text(steps: u64) -> String {
    if steps == u64::MAX {
        "more than 2^52".to_string()
    } else {
        steps.to_string()
    }
}

/// A number for a message: to 12 significant digits, as written in a
/// program for ordinary sizes, in exponent notation below 1e-4 and from 1e9
/// (1e300 is "1e300", not 301 digits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() {
            return write!(f, "{x}");
        }
        let r: f64 = format!("{x:.11e}").parse().unwrap_or(x);
        if (1e-4..1e9).contains(&r.abs()) {
            write!(f, "{r}")
        } else {
            write!(f, "{r:e}")
        }
    }
}

/// A bad parameter value or a parameter set that does not describe a
/// working gear pair.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    #[error("unknown parameter '{0}'")]
    Unknown(String),
    #[error("{name}: value {} is not finite", Num(*.value))]
    NotFinite { name: &'static str, value: f64 },
    #[error("{name}: value {} is not a whole number", Num(*.value))]
    NotWhole { name: &'static str, value: f64 },
    #[error("{name}: value {} is outside [{}, {}]{}", Num(*.value), Num(*.min), Num(*.max), unit_suffix(unit))]
    OutOfBounds { name: &'static str, value: f64, min: f64, max: f64, unit: &'static str },
    #[error("'{name}' is not a parameter but an {role}")]
    NotAParameter { name: &'static str, role: &'static str },
    #[error(
        "tip interference: the path of contact [{:.3}, {:.3}] mm leaves the tangency points [0, {:.3}] mm",
        .start * 1e3,
        .end * 1e3,
        .t1t2 * 1e3
    )]
    TipInterference {
        /// Start and end of contact from T1 \[m\].
        start: f64,
        end: f64,
        /// Distance T1T2 \[m\].
        t1t2: f64,
    },
    #[error("transverse contact ratio {eps:.4} is outside [1, {max}): the model needs continuous contact")]
    ContactRatio { eps: f64, max: usize },
    #[error("{wheel} teeth are pointed: tip thickness {:.3} mm", .tip * 1e3)]
    PointedTeeth {
        wheel: &'static str,
        /// Tip thickness \[m\] (not positive).
        tip: f64,
    },
    #[error("{wheel} root radius is not positive")]
    RootRadius { wheel: &'static str },
    #[error(transparent)]
    Profile(#[from] ProfileError),
    #[error(transparent)]
    Fault(#[from] FaultError),
    #[error(
        "no load torque balances T_in = {} N m at {} rpm: the quasi-static equilibrium was not found at {failed} of {positions} pinion positions (at most a quarter may be missed) (Newton's largest residual {residual:.3e} m/s^2 or rad/s^2). At a light load the mesh damping's response to the TE's rate opens the mesh (for the paper's pair below some 30 N m), and a drive torque that is not positive drives the back flank. Raise T_in, or give the load torque where the command takes one (--t-load, t_load)",
        Num(*.t_in),
        Num(*.omega_p * 30.0 / std::f64::consts::PI)
    )]
    NoBalance { t_in: f64, omega_p: f64, failed: usize, positions: usize, residual: f64 },
}

/// A profile modification that does not fit the pair (core::profile).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProfileError {
    #[error(
        "{wheel}.L_Ca: {:.6} mm reaches beyond the path of contact; allowed 0 to g_alpha = {:.6} mm (the relief starts inside the path)",
        .l_a * 1e3,
        .g_alpha * 1e3
    )]
    LengthBeyondPath { wheel: &'static str, l_a: f64, g_alpha: f64 },
    #[error(
        "{wheel}.L_Ca is 0 with {wheel}.C_a = {:.6} um: a relief needs a length along the path of contact, in (0, {:.6}] mm",
        .c_a * 1e6,
        .g_alpha * 1e3
    )]
    ZeroLength { wheel: &'static str, c_a: f64, g_alpha: f64 },
}

/// A tooth fault that does not fit its wheel (core::fault). Roll lengths
/// L = sqrt(r^2 - r_b^2) on the faulty wheel's flank.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FaultError {
    #[error("{name}: tooth {tooth} does not exist; allowed -1 (no fault) or a tooth index 0 to {} (the wheel has {z} teeth)", .z - 1)]
    ToothOutOfRange { name: &'static str, tooth: i32, z: u32 },
    #[error(
        "{name}: the spall from roll length {:.6} to {:.6} mm leaves the active profile; allowed {:.6} to {:.6} mm (from the lowest point of contact to the tip)",
        .start * 1e3,
        .end * 1e3,
        .lo * 1e3,
        .hi * 1e3
    )]
    SpallOutsideProfile { name: &'static str, start: f64, end: f64, lo: f64, hi: f64 },
    #[error("{name} is 0: a spall needs an extent along the profile, in (0, {:.6}] mm of roll length", (.hi - .lo) * 1e3)]
    SpallZeroLength { name: &'static str, lo: f64, hi: f64 },
    #[error("{name}: {:.6} mm is higher than the addendum; allowed 0 to {:.6} mm", .h * 1e3, .addendum * 1e3)]
    ChipAboveAddendum { name: &'static str, h: f64, addendum: f64 },
    #[error(
        "{wheel} tooth {tooth}: the spall reaches roll length {:.6} mm, beyond the chipped tip at {:.6} mm; a spall and a chip on one tooth are allowed only with the spall below the chipped tip",
        .end * 1e3,
        .tip * 1e3
    )]
    SpallOnChip { wheel: &'static str, tooth: u32, end: f64, tip: f64 },
    #[error("{name}: {source}")]
    Crack { name: &'static str, source: CrackError },
    #[error("{name}: a root crack needs mesh.model = 1 (the potential energy method); mesh.model = 2 (ISO 6336-1) has no tooth compliance to crack")]
    CrackNeedsPotentialEnergy { name: &'static str },
}

/// A root crack (core::crack) that the crack model does not support.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CrackError {
    #[error("crack depth q: value {} m is not finite; allowed 0 to {} m", Num(*.q), Num(*.limit))]
    DepthNotFinite { q: f64, limit: f64 },
    #[error(
        "crack depth q: {} mm is outside [0, {}] mm: at crack angle nu = {} deg the crack tip reaches the tooth centreline at that depth, and the model does not go beyond it",
        Num(*.q * 1e3),
        Num(*.limit * 1e3),
        Num(.nu.to_degrees())
    )]
    DepthOutOfRange {
        /// Crack depth \[m\].
        q: f64,
        /// Largest depth the model supports \[m\].
        limit: f64,
        /// Crack angle \[rad\].
        nu: f64,
    },
    #[error("crack angle nu: value {} rad is outside (0, pi/2] rad (0 to 90 deg from the tooth centreline, 0 excluded)", Num(*.nu))]
    AngleOutOfRange {
        /// Crack angle \[rad\].
        nu: f64,
    },
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// Why a run stopped or refused to go on. The run keeps the state it had.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The state left the range of a gear pair (see `plausible` in the integrator).
    #[error(
        "the state diverged (non-finite, a wheel centre beyond 0.1 m or faster than 1e4 m/s, a speed beyond 1e5 rad/s, the input shaft twisted by 1e6 rad or teeth overlapping by 1 mm) by t = {} s: step solver.h too large, or an unstable parameter set; the state before the call is kept",
        Num(*.t)
    )]
    Diverged {
        /// Time by which it diverged \[s\].
        t: f64,
    },
    #[error("non-finite outputs at t = {} s (step solver.h too large, or an unstable parameter set); the state before the step is kept", Num(*.t))]
    NonFiniteOutputs { t: f64 },
    #[error("non-finite input: {u:?}, derivatives {du:?}")]
    NonFiniteInput { u: Inputs, du: Inputs },
    #[error("cannot advance from t = {} s to t = {} s", Num(*.from), Num(*.to))]
    TimeBackwards { from: f64, to: f64 },
    #[error(
        "the advance needs {} grid steps of solver.h = {} s; at most {max} are taken in one call ({} s at this step): advance in shorter pieces",
        steps_text(*.steps),
        Num(*.h),
        Num(*.max as f64 * .h)
    )]
    TooManySteps { steps: u64, max: u64, h: f64 },
    #[error(
        "no static equilibrium at the start: Newton's method stopped after {iterations} iterations with the residual {} (the largest acceleration that must vanish, m/s^2 or rad/s^2); the inputs have no equilibrium within its reach (a drive torque that opens the mesh into its backlash?)",
        Num(*.residual)
    )]
    NoEquilibrium { iterations: usize, residual: f64 },
}
