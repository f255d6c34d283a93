//! The limits and checks the front ends share (the command line's flags,
//! the Python package's keyword arguments): each setting is named by its
//! row of the settings tables ([`crate::registry`]: a flag `--te-sigma-scan`
//! and a keyword `te_sigma_scan`), and a bad one as the front end that
//! called the check names it ([`Naming`]).

use crate::error::SettingsError;
use crate::registry::Name;
pub use crate::registry::Naming;
pub use gearpair::core::integrator::MAX_STEPS_PER_ADVANCE;

/// The most grid steps of solver.h one run may take (a `simulate`, a study's
/// record, a sweep's record of one speed): 2^30, about 10,700 s of simulated
/// time at the default 10 us and some 4 minutes of one core. Together with
/// [`MAX_SAMPLES`], [`MAX_POINTS`] and the core's [`MAX_STEPS_PER_ADVANCE`]
/// (one advance: a transient, a settling time, one output interval) it
/// refuses a mistyped setting (1e300 s, a billion speeds) at once, with a
/// message, instead of running for hours or exhausting memory.
pub const MAX_RUN_STEPS: u64 = 1 << 30;

/// The most samples one run may keep (the rows of a `simulate`, the samples
/// of a study's record): 2^23 = 8,388,608, 84 s at the study's 10 us; the
/// study keeps about ten channels of that per realisation in memory.
pub const MAX_SAMPLES: usize = 1 << 23;

/// The most speeds of one sweep.
pub const MAX_POINTS: usize = 10_000;

/// How a length of simulated time is integrated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Span {
    /// In one advance of the core (at most [`MAX_STEPS_PER_ADVANCE`] steps).
    Advance,
    /// In a run of many advances (at most [`MAX_RUN_STEPS`] steps).
    Run,
}

impl Span {
    pub const fn max_steps(self) -> u64 {
        match self {
            Span::Advance => MAX_STEPS_PER_ADVANCE,
            Span::Run => MAX_RUN_STEPS,
        }
    }

    pub const fn name(self) -> &'static str {
        match self {
            Span::Advance => "in one advance",
            Span::Run => "in one run",
        }
    }
}

/// `seconds` of the setting `name` integrated at solver.h = `h` \[s\] as
/// `span` says, refused when that takes more steps than the span allows.
pub fn grid_steps(name: &'static str, seconds: f64, h: f64, span: Span) -> Result<(), SettingsError> {
    if seconds / h <= span.max_steps() as f64 {
        Ok(())
    } else {
        Err(SettingsError::Steps { name, seconds, h, max: span.max_steps(), span: span.name() })
    }
}

/// A run of `duration` \[s\] sampled every `interval` \[s\] (each with its
/// name) at solver.h = `h` \[s\], the settings named as `naming` says: both positive and finite, the
/// run and each interval within the steps allowed, and the samples within
/// [`MAX_SAMPLES`].
pub fn run_length(duration: (Name, f64), interval: (Name, f64), h: f64, naming: Naming) -> Result<(), SettingsError> {
    let (d_name, i_name) = (duration.0.get(naming), interval.0.get(naming));
    let (duration, interval) = (seconds(d_name, duration.1)?, seconds(i_name, interval.1)?);
    grid_steps(d_name, duration, h, Span::Run)?;
    grid_steps(i_name, interval, h, Span::Advance)?;
    if duration / interval <= MAX_SAMPLES as f64 {
        Ok(())
    } else {
        Err(SettingsError::Samples { name: d_name, duration, interval_name: i_name, interval, max: MAX_SAMPLES })
    }
}

/// `value` if it is a positive, finite number of seconds.
pub fn seconds(name: &'static str, value: f64) -> Result<f64, SettingsError> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(SettingsError::Seconds { name, value })
    }
}

/// `value` if it is finite.
pub fn finite(name: &'static str, value: f64) -> Result<f64, SettingsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SettingsError::NotFinite { name, value })
    }
}
