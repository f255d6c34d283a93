//! Realisations as bytes, for running them in other processes (the Python
//! package's Dask runner): a task is (parameters, run spec, seed), a result
//! the realisation's [`RunStats`] or its error. Every f64 travels as its
//! bits, so a realisation run elsewhere is bitwise the one run here. The
//! sweep's tasks travel the same way ([`crate::sweep::wire`]), and
//! [`run_task_bytes`] runs either kind.
//!
//! The parameters travel as the registry's parameter values in registry
//! order and are checked again on arrival ([`Var::set_param`]); a task or a
//! result carries the crate version, and one from another version is
//! refused rather than read wrongly.
//!
//! Layout (little-endian): a 4-byte tag, the format number (u32), the
//! crate version (u32 length, UTF-8), then the fields below.

pub use crate::frame::WireError;
use crate::frame::{read_outcome, read_params, write_outcome, write_params, Reader, Writer};
use crate::run::{run_realisation, RunSpec, RunStats, Snippet};
use crate::signal::Psd;
use crate::StudyError;
use gearpair::core::{Model, ParamSet};
use std::sync::Arc;

const TASK_TAG: &[u8; 4] = b"GPtk";
const RESULT_TAG: &[u8; 4] = b"GPrs";

/// One realisation to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// The case's parameters and the realisation's seed.
    pub params: ParamSet,
    pub spec: RunSpec,
}

/// How a realisation ended where it ran: its statistics, or its error's
/// message and whether the user's input was wrong.
pub type Outcome = Result<RunStats, (String, bool)>;

impl Task {
    /// The task as bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new(TASK_TAG);
        write_params(&mut w, &self.params);
        let s = &self.spec;
        for x in [s.t_in, s.t_load, s.t_discard, s.t_record, s.dt_sample, s.t_snippet] {
            w.f64(x);
        }
        w.u64(s.nperseg as u64);
        w.into_bytes()
    }

    /// A task from [`Task::to_bytes`]; every parameter is checked against
    /// its kind and bounds.
    pub fn from_bytes(b: &[u8]) -> Result<Task, WireError> {
        let mut r = Reader::new(b, TASK_TAG, "task")?;
        let p = read_params(&mut r)?;
        let [t_in, t_load, t_discard, t_record, dt_sample, t_snippet] = [r.f64()?, r.f64()?, r.f64()?, r.f64()?, r.f64()?, r.f64()?];
        let nperseg = r.usize()?;
        r.end()?;
        Ok(Task { params: p, spec: RunSpec { t_in, t_load, t_discard, t_record, dt_sample, nperseg, t_snippet } })
    }

    /// Runs the realisation (its model built here).
    pub fn run(&self) -> Result<RunStats, StudyError> {
        let model = Arc::new(Model::new(&self.params.params)?);
        run_realisation(&model, self.params.seed, &self.spec)
    }
}

/// The outcome of a realisation as bytes.
pub fn outcome_to_bytes(o: &Result<RunStats, StudyError>) -> Vec<u8> {
    let o = o.as_ref().map_err(|e| (e.to_string(), e.is_user_error()));
    write_outcome(RESULT_TAG, o, stats)
}

/// An outcome from [`outcome_to_bytes`].
pub fn outcome_from_bytes(b: &[u8]) -> Result<Outcome, WireError> {
    read_outcome(b, RESULT_TAG, "result", read_stats)
}

/// Runs the task in `task`, a study's realisation or a sweep's task, and
/// returns its outcome as bytes: what a worker does. A task that cannot be
/// read is an outcome too (an error that is not the user's; a study's
/// result unless the bytes are tagged as a sweep's task), so the caller
/// always gets an answer it can read.
pub fn run_task_bytes(task: &[u8]) -> Vec<u8> {
    if crate::sweep::wire::is_sweep_task(task) {
        return crate::sweep::wire::run_task_bytes(task);
    }
    let outcome = Task::from_bytes(task).map_err(StudyError::from).and_then(|t| t.run());
    outcome_to_bytes(&outcome)
}

fn stats(w: &mut Writer, s: &RunStats) {
    w.u32(s.seed);
    for &x in &s.sigma {
        w.f64(x);
    }
    w.u64(s.psd.len() as u64);
    for p in &s.psd {
        w.f64(p.df);
        w.u64(p.segments as u64);
        w.f64s(&p.density);
    }
    for x in [s.f_mesh_mean, s.f_mesh_std, s.omega_drift, s.np_y, s.np_dte, s.contact_loss] {
        w.f64(x);
    }
    let sn = &s.snippet;
    w.f64s(&sn.t);
    for a in &sn.acc {
        w.f64s(a);
    }
    for v in [&sn.y_p, &sn.vy_p, &sn.dte, &sn.dte_rate] {
        w.f64s(v);
    }
}

fn read_stats(r: &mut Reader<'_>) -> Result<RunStats, WireError> {
    let seed = r.u32()?;
    let mut sigma = [0.0; 6];
    for x in &mut sigma {
        *x = r.f64()?;
    }
    let n_psd = r.usize()?;
    if n_psd > 6 {
        return Err(WireError::Value { what: "result", detail: "more spectra than channels" });
    }
    let mut psd = Vec::with_capacity(n_psd);
    for _ in 0..n_psd {
        let df = r.f64()?;
        let segments = r.usize()?;
        psd.push(Psd { df, density: r.f64s()?, segments });
    }
    let [f_mesh_mean, f_mesh_std, omega_drift, np_y, np_dte, contact_loss] = [r.f64()?, r.f64()?, r.f64()?, r.f64()?, r.f64()?, r.f64()?];
    let t = r.f64s()?;
    let acc = [r.f64s()?, r.f64s()?, r.f64s()?, r.f64s()?, r.f64s()?, r.f64s()?];
    let [y_p, vy_p, dte, dte_rate] = [r.f64s()?, r.f64s()?, r.f64s()?, r.f64s()?];
    Ok(RunStats {
        seed,
        sigma,
        psd,
        f_mesh_mean,
        f_mesh_std,
        omega_drift,
        np_y,
        np_dte,
        contact_loss,
        snippet: Snippet { t, acc, y_p, vy_p, dte, dte_rate },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::study_base_params;
    use crate::Case;

    fn task(seed: u32) -> Task {
        let spec = RunSpec {
            t_in: gearpair::core::T_IN_RATED,
            t_load: 1814.88,
            t_discard: 0.01,
            t_record: 0.02,
            dt_sample: 1e-5,
            nperseg: 256,
            t_snippet: 0.005,
        };
        Task { params: ParamSet { params: Case::C.apply(&study_base_params()), seed }, spec }
    }

    fn bits(s: &RunStats) -> Vec<u64> {
        let mut v: Vec<u64> = s.sigma.iter().map(|x| x.to_bits()).collect();
        for p in &s.psd {
            v.push(p.df.to_bits());
            v.push(p.segments as u64);
            v.extend(p.density.iter().map(|x| x.to_bits()));
        }
        for x in [s.f_mesh_mean, s.f_mesh_std, s.omega_drift, s.np_y, s.np_dte, s.contact_loss] {
            v.push(x.to_bits());
        }
        let sn = &s.snippet;
        for a in [&sn.t, &sn.y_p, &sn.vy_p, &sn.dte, &sn.dte_rate].into_iter().chain(sn.acc.iter()) {
            v.push(a.len() as u64);
            v.extend(a.iter().map(|x| x.to_bits()));
        }
        v.push(s.seed as u64);
        v
    }

    #[test]
    fn a_task_run_from_bytes_is_bitwise_the_realisation_run_here() {
        let t = task(5);
        let back = Task::from_bytes(&t.to_bytes()).unwrap();
        assert_eq!(back, t);
        let model = Arc::new(Model::new(&t.params.params).unwrap());
        let here = run_realisation(&model, 5, &t.spec).unwrap();
        let Ok(there) = outcome_from_bytes(&run_task_bytes(&t.to_bytes())).unwrap() else { panic!("the realisation runs") };
        assert_eq!(bits(&there), bits(&here));
        assert!(!here.snippet.t.is_empty() && here.psd.len() == 6);
    }

    #[test]
    fn errors_travel_with_their_message_and_kind() {
        let mut t = task(1);
        t.spec.nperseg = 1 << 20; // longer than the record
        let here = t.run().unwrap_err();
        let Err((message, user)) = outcome_from_bytes(&run_task_bytes(&t.to_bytes())).unwrap() else { panic!("an error") };
        assert_eq!((message, user), (here.to_string(), here.is_user_error()));
        assert!(here.to_string().contains("shorter than one Welch segment"), "{here}");
    }

    #[test]
    fn damaged_or_foreign_bytes_are_refused_with_a_reason() {
        let b = task(1).to_bytes();
        assert!(matches!(Task::from_bytes(&b[..b.len() - 1]), Err(WireError::Truncated { .. })));
        let mut longer = b.clone();
        longer.push(0);
        assert!(matches!(Task::from_bytes(&longer), Err(WireError::Trailing { extra: 1, .. })));
        assert!(matches!(Task::from_bytes(b"GPrs...."), Err(WireError::Tag { what: "task" })));
        let mut other = b.clone();
        other[4] = 9;
        assert!(matches!(Task::from_bytes(&other), Err(WireError::Format { found: 9, .. })));
        // The version string sits after the tag and the format; a different one is refused.
        let mut newer = b.clone();
        newer[12] ^= 1;
        assert!(matches!(Task::from_bytes(&newer), Err(WireError::Version { .. })), "{:?}", Task::from_bytes(&newer));
        // A parameter out of its bounds (pinion.z = 5) is refused as the registry refuses it.
        let mut p = task(1);
        p.params.params.pinion.z = 5;
        let e = Task::from_bytes(&p.to_bytes()).unwrap_err();
        assert!(e.to_string().contains("pinion.z: value 5 is outside [12, 400]"), "{e}");
        // An unreadable task comes back as an error outcome, not a panic.
        let Err((message, user)) = outcome_from_bytes(&run_task_bytes(b"junk")).unwrap() else { panic!("an error") };
        assert!(!user && message.contains("not a GearPair task"), "{message}");
    }
}
