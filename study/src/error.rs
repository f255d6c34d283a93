//! The study's errors: bad settings and parameters (exit code 2 on the
//! command line) and runs that fail (exit code 1). [`SettingsError`] is a
//! bad setting of a front end (a flag, a Python keyword), named as that
//! front end names it ([`crate::settings::Naming`]).

use crate::paramfile::InputError;
use crate::report::ReportError;
use crate::Case;
use gearpair::core::{ParamError, SimError};

#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("case {case}: {source}")]
    Case { case: Case, source: Box<StudyError> },
    #[error("no case to run")]
    NoCase,
    #[error("output interval {0} s must be positive")]
    Interval(f64),
    #[error("durations must be positive")]
    Durations,
    #[error("record of {0} samples is too short for a spectrum")]
    TooShort(usize),
    #[error("record of {samples} samples is shorter than one Welch segment of {nperseg}")]
    ShortRecord { samples: usize, nperseg: usize },
    #[error("realisations: need 2 <= min ({min}) <= max ({max}) and batch > 0")]
    Realisations { min: usize, max: usize },
    #[error("seed {0} + realisations exceeds the seed range")]
    SeedRange(u32),
    #[error("step study: window, interval and reference factor must be positive")]
    StepSettings,
    #[error(transparent)]
    Report(#[from] ReportError),
    #[error("a runner returned {got} results for a batch of {asked} realisations")]
    RunnerCount { asked: usize, got: usize },
    #[error("a runner returned realisation {got} where realisation {asked} was asked for")]
    RunnerSeed { asked: u32, got: u32 },
    /// A realisation failed where it ran (another process): its message, and
    /// whether it was the user's input.
    #[error("{message}")]
    Worker { message: String, user: bool },
    #[error(transparent)]
    Wire(#[from] crate::wire::WireError),
    #[error(transparent)]
    Settings(#[from] SettingsError),
    #[error(transparent)]
    Diagnosis(#[from] crate::diagnosis::DiagnosisError),
    /// Stopped by the caller's cancellation hook (crate::cancel).
    #[error("the study was cancelled")]
    Cancelled,
}

impl From<crate::cancel::Halt> for StudyError {
    fn from(h: crate::cancel::Halt) -> StudyError {
        match h {
            crate::cancel::Halt::Sim(e) => StudyError::Sim(e),
            crate::cancel::Halt::Cancelled => StudyError::Cancelled,
        }
    }
}

/// A setting of `gearpair study` or `gearpair sweep` (or of their Python
/// counterparts) that cannot be used: what was given and what is allowed.
/// `name` is the setting as the front end calls it (`--tol` or `tol`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SettingsError {
    #[error("{name} must be a positive number of seconds, not {value}")]
    Seconds { name: &'static str, value: f64 },
    #[error("{name} must be finite, not {value}")]
    NotFinite { name: &'static str, value: f64 },
    #[error("{name} must be positive")]
    Tol { name: &'static str },
    #[error("{name} must be >= 0")]
    Discard { name: &'static str },
    #[error("{name} {value} must be a power of two >= 8")]
    Nperseg { name: &'static str, value: usize },
    #[error("{name}: multiples must be >= 0")]
    Scan { name: &'static str },
    #[error("{name} must be a positive, finite speed in rpm, not {value}")]
    Speed { name: &'static str, value: f64 },
    #[error("{from} {from_rpm} rpm must be below {to} {to_rpm} rpm: the range runs from {from} up to {to}, and {direction} down sweeps it downwards")]
    Range { from: &'static str, to: &'static str, direction: &'static str, from_rpm: f64, to_rpm: f64 },
    #[error("{name} {value}: a sweep needs at least 2 speeds")]
    Points { name: &'static str, value: usize },
    #[error("{name} {value}: at least 1 mesh cycle per speed")]
    Cycles { name: &'static str, value: usize },
    #[error("{name} {value}: at least 1")]
    Realisations { name: &'static str, value: usize },
    #[error("{name} {value} s must be >= 0 and finite")]
    Settle { name: &'static str, value: f64 },
    #[error("{name} {value} N m must be positive and finite (the static mesh force T_in / r_bp is the dynamic factor's reference)")]
    Torque { name: &'static str, value: f64 },
    #[error("{name} {value} + realisations exceeds the seed range")]
    SeedRange { name: &'static str, value: u32 },
    #[error("{name} {} s is {} grid steps of solver.h = {h:e} s; at most {max} ({} s at this step) are taken {span}", Short(*seconds), Short(seconds / h), Short(*max as f64 * h))]
    Steps { name: &'static str, seconds: f64, h: f64, max: u64, span: &'static str },
    #[error("{name} {} s every {interval_name} {} s is {} samples; at most {max} ({} s at this interval) are kept in one run", Short(*duration), Short(*interval), Short(duration / interval), Short(*max as f64 * interval))]
    Samples { name: &'static str, duration: f64, interval_name: &'static str, interval: f64, max: usize },
    #[error("{name}: the multiple {} of te.sigma: {source}", Short(*multiple))]
    ScanBounds { name: &'static str, multiple: f64, source: ParamError },
    #[error("{name} {value}: at most {max} speeds in one sweep")]
    TooManyPoints { name: &'static str, value: usize, max: usize },
    #[error("the environment variable {name}={value:?} names no batch path: set it to one of {} or leave it unset for vector (every path gives the same bytes)", gearpair::core::batch::BatchPath::names())]
    BatchPath { name: &'static str, value: String },
}

impl StudyError {
    /// True when the user's input is wrong (parameters or settings), false
    /// when a run or the output failed.
    pub fn is_user_error(&self) -> bool {
        match self {
            StudyError::Sim(_)
            | StudyError::Report(_)
            | StudyError::RunnerCount { .. }
            | StudyError::RunnerSeed { .. }
            | StudyError::Wire(_)
            | StudyError::Cancelled => false,
            StudyError::Worker { user, .. } => *user,
            StudyError::Case { source, .. } => source.is_user_error(),
            _ => true,
        }
    }

    /// True when the caller's cancellation hook stopped the study.
    pub fn is_cancelled(&self) -> bool {
        matches!(self, StudyError::Cancelled)
    }

    /// This error, as it happened in `case`.
    pub fn in_case(self, case: Case) -> StudyError {
        if self.is_cancelled() {
            return self;
        }
        StudyError::Case { case, source: Box::new(self) }
    }
}

/// A number in a message: plainly with at most 6 decimals from 1e-4 to 1e7
/// (100.00000000000001 -> 100), outside in exponent form with at most 4
/// digits (1e300, 3.636e12).
pub struct Short(pub f64);

impl std::fmt::Display for Short {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        let trim = |s: &str| s.trim_end_matches('0').trim_end_matches('.').to_string();
        if !x.is_finite() || x == 0.0 {
            write!(f, "{x}")
        } else if (1e-4..1e7).contains(&x.abs()) {
            f.write_str(&trim(&format!("{x:.6}")))
        } else {
            let s = format!("{x:.3e}");
            let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
            write!(f, "{}e{exponent}", trim(mantissa))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Short;

    #[test]
    fn short_numbers_read_as_typed() {
        let cases = [(100.00000000000001, "100"), (0.008388608, "0.008389"), (10737.41824, "10737.41824"), (1e300, "1e300")];
        for (x, want) in cases.into_iter().chain([(3.636363636e12, "3.636e12"), (1e-9, "1e-9"), (-2.5, "-2.5"), (f64::INFINITY, "inf")]) {
            assert_eq!(Short(x).to_string(), want);
        }
    }
}
