//! The records of a labelled dataset (`gearpair.dataset` in Python,
//! python/gearpair/_dataset.py; docs/dataset.md): realisations of the
//! diagnosis's case C (random transmission error, friction coefficient and
//! contact position on) at a fault size, a pinion speed and a drive torque,
//! each with the signals chosen, the indicators of [`super::indicators`] on
//! the time-synchronous average of the pinion's acceleration along the line
//! of action exactly as [`super::diagnose`] computes them, and the mean
//! variances that normalise NA4 and NB4.
//!
//! A record stands alone: its NA4 and NB4 are normalised by its own
//! residual and envelope variances (M = 1, [`Reference::of`] the record),
//! which the record also holds, so a reader can normalise them by any set
//! of healthy records (NA4 against reference v: NA4 m_2(r)^2 / v^2).
//!
//! A cell is one fault size, speed and load; its records differ only in
//! the seed. The same seed gives bitwise the same record wherever it runs.

use super::diagnose::{record_length, samples_each, signals_of, Samples};
use super::error::DiagnosisError;
use super::indicators::{Indicator, Reference};
use super::orders::Mesh;
use super::tsa::check_per_revolution;
use crate::cancel::Cancel;
use crate::config::auto_discard;
use crate::diagnosis::diagnose::{fault_parameter, DiagnoseKey};
use crate::error::{SettingsError, StudyError};
use crate::run::study_inputs;
use crate::settings::{finite, grid_steps, run_length, Naming, Span};
use crate::sweep::rad_per_s;
use crate::Case;
use gearpair::core::registry::{self, Causality, Key, Kind, Var};
use gearpair::core::{Model, ParamSet};
use std::sync::Arc;

/// The name of the signal a_n, the pinion's acceleration along the line of
/// action (mean over each output interval), the signal the indicators are
/// computed from; every other signal is an output of the model by name.
pub const ACCELERATION: &str = "acceleration";

/// Its unit.
pub const ACCELERATION_UNIT: &str = "m/s2";

/// The unit of the residual's and the envelope's variances (of an acceleration).
pub const VARIANCE_UNIT: &str = "m2/s4";

/// A signal of a record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Channel {
    /// a_n, [`ACCELERATION`].
    Acceleration,
    /// A Real output of the model, sampled at the end of each interval.
    Output(Key),
}

impl Channel {
    /// The channel called `name`: [`ACCELERATION`] or a Real output.
    pub fn of(name: &str) -> Result<Channel, DiagnosisError> {
        if name == ACCELERATION {
            return Ok(Channel::Acceleration);
        }
        registry::by_name(name)
            .filter(|v| v.causality == Causality::Output && v.kind == Kind::Real)
            .map(|v| Channel::Output(v.key))
            .ok_or_else(|| DiagnosisError::UnknownSignal { name: name.to_string() })
    }

    pub fn name(&self) -> &'static str {
        match self {
            Channel::Acceleration => ACCELERATION,
            Channel::Output(k) => k.var().name,
        }
    }

    /// Its SI unit.
    pub fn unit(&self) -> &'static str {
        match self {
            Channel::Acceleration => ACCELERATION_UNIT,
            Channel::Output(k) => k.var().unit,
        }
    }

    /// The names of every channel: [`ACCELERATION`], then the Real outputs.
    pub fn names() -> impl Iterator<Item = &'static str> {
        std::iter::once(ACCELERATION).chain(registry::of(Causality::Output).filter(|v| v.kind == Kind::Real).map(|v| v.name))
    }
}

/// What the records of a dataset share (the settings beyond its grid).
#[derive(Clone, Debug)]
pub struct RecordSettings {
    /// Pinion revolutions recorded after the transient, at the initial speed.
    pub revolutions: usize,
    /// Samples per pinion revolution of the time-synchronous average.
    pub per_revolution: usize,
    /// Output interval \[s\].
    pub interval: f64,
    /// Start-up transient left out \[s\]; None: [`auto_discard`].
    pub discard: Option<f64>,
    /// The signals kept.
    pub channels: Vec<Channel>,
    /// Samples averaged into one sample of a kept signal (block means).
    pub decimate: usize,
}

/// One cell of the grid, checked: the gear with its fault, the speed and the load.
#[derive(Clone, Debug)]
pub struct Cell {
    /// Case C of the base parameters, at the speed, with the fault.
    pub params: ParamSet,
    pub fault: Key,
    pub size: f64,
    /// Pinion speed \[rpm\].
    pub speed: f64,
    /// Drive torque [N m].
    pub t_in: f64,
}

/// The checked seeds `seed..seed + realisations`.
pub fn seeds(seed: u32, realisations: usize) -> Result<std::ops::Range<u32>, StudyError> {
    if realisations == 0 {
        return Err(SettingsError::Realisations { name: "realisations", value: 0 }.into());
    }
    if seed as u64 + realisations as u64 > i32::MAX as u64 {
        return Err(SettingsError::SeedRange { name: "seed", value: seed }.into());
    }
    Ok(seed..seed + realisations as u32)
}

impl RecordSettings {
    /// The settings, each checked, as the diagnosis checks its own
    /// (the same messages, naming the keywords).
    pub fn checked(self, base: &ParamSet) -> Result<RecordSettings, StudyError> {
        let name = |k: DiagnoseKey| k.name(Naming::Keyword);
        if self.revolutions == 0 {
            return Err(DiagnosisError::Revolutions { name: name(DiagnoseKey::Revolutions), value: 0 }.into());
        }
        check_per_revolution(self.per_revolution)?;
        let h = base.params.h;
        if let Some(d) = self.discard {
            if !(d >= 0.0 && d.is_finite()) {
                return Err(SettingsError::Discard { name: name(DiagnoseKey::Discard) }.into());
            }
            grid_steps(name(DiagnoseKey::Discard), d, h, Span::Advance)?;
        }
        if self.channels.is_empty() {
            return Err(DiagnosisError::NoSignals.into());
        }
        if self.decimate == 0 {
            return Err(DiagnosisError::Decimate { value: 0, samples: 0 }.into());
        }
        Ok(self)
    }

    /// The samples of one record at the speed of `p` (before decimation).
    fn samples(&self, p: &ParamSet) -> usize {
        (record_length(&p.params, self.revolutions) / self.interval).round() as usize
    }
}

/// The speed \[rpm\] of `omega` [rad/s] with the fewest decimals (up to 12)
/// that [`rad_per_s`] turns back into `omega` exactly (2000, not
/// 1999.9999999999998, for the default init.omega), so the label given
/// back as a speed runs the same records; else the plain quotient.
fn rpm_of(omega: f64) -> f64 {
    let rpm = omega * 60.0 / (2.0 * std::f64::consts::PI);
    (0..=12).map(|k| format!("{rpm:.k$}").parse::<f64>().unwrap_or(rpm)).find(|&r| rad_per_s(r) == omega).unwrap_or(rpm)
}

/// The healthy gear of a dataset on `base`: its case C, as the diagnosis's.
pub fn healthy(base: &ParamSet) -> ParamSet {
    let mut p = base.clone();
    p.params = Case::C.apply(&p.params);
    p
}

impl Cell {
    /// The cell of fault `fault` (a parameter's name) at `size`, pinion
    /// speed `speed` \[rpm\] (None: the parameters' init.omega) and drive
    /// torque `t_in` [N m], on case C of `base`, checked with the settings
    /// `s` (record length, the mesh against the samples per revolution).
    pub fn new(base: &ParamSet, fault: &str, size: f64, speed: Option<f64>, t_in: f64, s: &RecordSettings) -> Result<Cell, StudyError> {
        let fault = fault_parameter(fault)?;
        fault.var().check(size).map_err(|source| DiagnosisError::FaultSize { name: "faults", size, source })?;
        finite("loads", t_in)?;
        let mut params = healthy(base);
        let speed = match speed {
            None => rpm_of(params.params.omega0),
            Some(rpm) => {
                if !(rpm > 0.0 && rpm.is_finite()) {
                    return Err(DiagnosisError::Speed { rpm }.into());
                }
                params.set(Key::InitOmega, rad_per_s(rpm)).map_err(|source| DiagnosisError::SpeedParam { rpm, source })?;
                rpm
            }
        };
        if !(params.params.omega0 > 0.0 && params.params.omega0.is_finite()) {
            return Err(DiagnosisError::Speed { rpm: speed }.into());
        }
        params.set(fault, size)?;
        let duration = record_length(&params.params, s.revolutions);
        run_length(
            (DiagnoseKey::Revolutions.names(), duration),
            (DiagnoseKey::Interval.names(), s.interval),
            params.params.h,
            Naming::Keyword,
        )?;
        let n = s.samples(&params);
        if s.decimate > n {
            return Err(DiagnosisError::Decimate { value: s.decimate, samples: n }.into());
        }
        Mesh::new(params.params.pinion.z as usize).check(s.per_revolution)?;
        Ok(Cell { params, fault, size, speed, t_in })
    }
}

/// One record.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub seed: u32,
    /// Pinion revolutions averaged.
    pub revolutions: usize,
    /// The transient left out \[s\].
    pub discard: f64,
    /// In the order of [`Indicator::ALL`], NA4 and NB4 against this record alone.
    pub indicators: [f64; 10],
    /// The record's residual and envelope variances.
    pub reference: Reference,
    /// The kept signals, in the order of [`RecordSettings::channels`],
    /// block means of `decimate` samples (a last partial block dropped).
    pub signals: Vec<Vec<f64>>,
}

/// Block means of `d` samples of `x` (a last partial block dropped); `x` itself for d = 1.
fn decimated(x: &[f64], d: usize) -> Vec<f64> {
    if d == 1 {
        return x.to_vec();
    }
    x.chunks_exact(d).map(|c| c.iter().sum::<f64>() / d as f64).collect()
}

/// The records of `cell` for `seeds`, in the order of the seeds: on
/// rayon's pool when `parallel`, else one after the other on this thread
/// (a Dask worker's task); bitwise the same either way.
pub fn run_cell(cell: &Cell, s: &RecordSettings, seeds: &[u32], parallel: bool, cancel: &dyn Cancel) -> Result<Vec<Record>, StudyError> {
    let model = Arc::new(Model::new(&cell.params.params)?);
    let u = study_inputs(&cell.params.params, cell.t_in)?;
    let discard = s.discard.unwrap_or_else(|| auto_discard(&model));
    let grid = (discard, s.samples(&cell.params), s.interval);
    let outputs: Vec<&'static Var> = s
        .channels
        .iter()
        .filter_map(|c| match c {
            Channel::Output(k) => Some(k.var()),
            Channel::Acceleration => None,
        })
        .collect();
    let mesh = Mesh::new(cell.params.params.pinion.z as usize);
    let one = |seed: u32, smp: Samples| -> Result<Record, StudyError> {
        let (revolutions, sig) = signals_of(&model, &smp, s.per_revolution)?;
        let reference = Reference::of(std::slice::from_ref(&sig));
        let indicators = sig.indicators(&mesh, None)?;
        let mut k = 0;
        let signals = s
            .channels
            .iter()
            .map(|c| match c {
                Channel::Acceleration => decimated(&smp.acceleration, s.decimate),
                Channel::Output(_) => {
                    k += 1;
                    decimated(&smp.outputs[k - 1], s.decimate)
                }
            })
            .collect();
        Ok(Record { seed, revolutions, discard, indicators, reference, signals })
    };
    // The seeds in batches of vector lanes (gearpair::core::batch), bitwise one by one.
    samples_each(&model, seeds, u, grid, &outputs, parallel, cancel, &one)
}

/// The names and SI units of the indicators, in the order of [`Record::indicators`].
pub fn indicators() -> impl Iterator<Item = (&'static str, &'static str)> {
    Indicator::ALL.into_iter().map(|i| (i.name(), i.unit()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cancel::Never;

    #[test]
    fn decimation_keeps_block_means_and_drops_a_partial_block() {
        assert_eq!(decimated(&[1.0, 2.0, 3.0, 4.0, 5.0], 2), vec![1.5, 3.5]);
        assert_eq!(decimated(&[1.0, 2.0, 4.0], 3), vec![7.0 / 3.0]);
        let x = [0.1, -0.2, 0.3];
        assert_eq!(decimated(&x, 1), x.to_vec());
    }

    #[test]
    fn a_channel_is_the_acceleration_or_a_real_output() {
        assert_eq!(Channel::of(ACCELERATION).map(|c| c.unit()), Ok(ACCELERATION_UNIT));
        assert_eq!(Channel::of("mesh.te").map(|c| (c.name(), c.unit())), Ok(("mesh.te", "m")));
        for bad in ["te", "mesh.n_pairs", "init.omega", "T_in"] {
            assert_eq!(Channel::of(bad), Err(DiagnosisError::UnknownSignal { name: bad.to_string() }), "{bad}");
        }
        assert!(Channel::names().any(|n| n == "pinion.theta") && !Channel::names().any(|n| n == "mesh.n_pairs"));
    }

    fn settings() -> RecordSettings {
        RecordSettings {
            revolutions: 1,
            per_revolution: 256,
            interval: 1e-5,
            discard: Some(0.05),
            channels: vec![Channel::Acceleration, Channel::of("mesh.te").unwrap()],
            decimate: 1,
        }
    }

    #[test]
    fn a_record_is_the_diagnosis_s_realisation_on_rayon_or_not() {
        let base = ParamSet::new(crate::config::study_base_params());
        let s = settings().checked(&base).unwrap();
        let cell = Cell::new(&base, "te.pitch_sigma", 5e-6, None, gearpair::core::T_IN_RATED, &s).unwrap();
        assert_eq!(cell.speed, gearpair::core::N_RATED_RPM);
        let rayon = run_cell(&cell, &s, &[3, 4], true, &Never).unwrap();
        assert_eq!(rayon, run_cell(&cell, &s, &[3, 4], false, &Never).unwrap());
        let model = Arc::new(Model::new(&cell.params.params).unwrap());
        let u = study_inputs(&cell.params.params, cell.t_in).unwrap();
        let n = s.samples(&cell.params);
        let (revolutions, sig) = super::super::diagnose::realisation(&model, 4, u, (0.05, n, 1e-5), 256, &Never).unwrap();
        let r = &rayon[1];
        assert_eq!((r.seed, r.revolutions, r.discard), (4, revolutions, 0.05));
        assert_eq!(r.indicators, sig.indicators(&Mesh::new(cell.params.params.pinion.z as usize), None).unwrap());
        assert_eq!(r.signals[0].len(), n);
        assert_ne!(rayon[0].signals[1], r.signals[1], "two seeds, two transmission errors");
    }

    #[test]
    fn bad_cells_are_refused_naming_the_argument() {
        let base = ParamSet::new(crate::config::study_base_params());
        let s = settings().checked(&base).unwrap();
        let err =
            |fault: &str, size: f64, speed: Option<f64>, t_in: f64| Cell::new(&base, fault, size, speed, t_in, &s).unwrap_err().to_string();
        assert!(err("pinion.crack.q", 0.5, None, 1.0).starts_with("faults: size 0.5: "), "{}", err("pinion.crack.q", 0.5, None, 1.0));
        assert!(err("pinion.crak.q", 0.0, None, 1.0).contains("unknown fault 'pinion.crak.q'"));
        assert!(err("te.pitch_sigma", 0.0, Some(-10.0), 1.0).starts_with("speeds: -10 rpm"));
        assert!(err("te.pitch_sigma", 0.0, Some(1e9), 1.0).starts_with("speeds: 1000000000 rpm: "));
        assert!(err("te.pitch_sigma", 0.0, None, f64::NAN).starts_with("loads"));
        let none = RecordSettings { channels: vec![], ..settings() };
        assert_eq!(none.checked(&base).unwrap_err().to_string(), "signals: give at least one signal");
        let zero = RecordSettings { decimate: 0, ..settings() };
        assert!(zero.checked(&base).unwrap_err().to_string().starts_with("decimate 0"));
        let huge = RecordSettings { decimate: 1 << 20, ..settings() };
        let e = Cell::new(&base, "te.pitch_sigma", 0.0, None, 1.0, &huge).unwrap_err().to_string();
        assert!(e.starts_with("decimate 1048576: ") && e.contains("samples of a record"), "{e}");
    }
}
