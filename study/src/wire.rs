//! Realisations as bytes, for running them in other processes (the Python
//! package's Dask runner): a task is a batch of realisations of one model
//! (parameters, run spec, seeds), run in vector lanes where it runs
//! ([`run_realisations_until`]); its result the outcome of each, its
//! [`RunStats`] or its error, in the order of the seeds. Every f64 travels
//! as its bits, so a realisation run elsewhere is bitwise the one run here.
//! The sweep's tasks travel the same way ([`crate::sweep::wire`]), and
//! [`run_task_bytes`] runs either kind.
//!
//! The parameters travel as the registry's parameter values in registry
//! order (the seed left out: the seeds travel apart) and are checked again
//! on arrival ([`Var::set_param`], the seeds against the seed's bounds); a
//! task or a result carries the crate version, and one from another
//! version is refused rather than read wrongly.
//!
//! Layout (little-endian): a 4-byte tag, the format number (u32), the
//! crate version (u32 length, UTF-8), then the fields: for a task the
//! parameters (u32 count, f64 each), the seeds (u32 count, at least one,
//! u32 each) and the run spec; for a result the outcomes (u32 count, then
//! each: 0 and the statistics, or 1, whether the error is the user's and
//! its message).
//!
//! [`Var::set_param`]: gearpair::core::registry::Var::set_param

pub use crate::frame::WireError;
use crate::frame::{read_model_params, read_outcome_fields, read_seed, write_model_params, write_outcome_fields, Reader, Writer};
use crate::run::{run_realisations_until, RunSpec, RunStats, Snippet};
use crate::signal::Psd;
use crate::StudyError;
use gearpair::core::batch::BatchPath;
use gearpair::core::{Model, Params};
use std::sync::Arc;

const TASK_TAG: &[u8; 4] = b"GPtk";
const RESULT_TAG: &[u8; 4] = b"GPrs";

/// Realisations of one model to run: realisation `seed` for each of `seeds`.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// The case's parameters.
    pub params: Params,
    /// The realisations' seeds, in the order of the outcomes (at least one).
    pub seeds: Vec<u32>,
    pub spec: RunSpec,
}

/// How a realisation ended where it ran: its statistics, or its error's
/// message and whether the user's input was wrong.
pub type Outcome = Result<RunStats, (String, bool)>;

impl Task {
    /// The task as bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new(TASK_TAG);
        write_model_params(&mut w, &self.params);
        w.u32(self.seeds.len() as u32);
        for &seed in &self.seeds {
            w.u32(seed);
        }
        let s = &self.spec;
        for x in [s.t_in, s.t_load, s.t_discard, s.t_record, s.dt_sample, s.t_snippet] {
            w.f64(x);
        }
        w.u64(s.nperseg as u64);
        w.into_bytes()
    }

    /// A task from [`Task::to_bytes`]; every parameter is checked against
    /// its kind and bounds, every seed against the seed's, and a task
    /// without seeds is refused.
    pub fn from_bytes(b: &[u8]) -> Result<Task, WireError> {
        let mut r = Reader::new(b, TASK_TAG, "task")?;
        let params = read_model_params(&mut r)?;
        let n = r.u32()?;
        if n == 0 {
            return Err(WireError::Value { what: "task", detail: "no seeds (a task runs at least one realisation)" });
        }
        // One by one: a count larger than the bytes is Truncated before much is allocated.
        let seeds = (0..n).map(|_| read_seed(&mut r)).collect::<Result<Vec<u32>, WireError>>()?;
        let [t_in, t_load, t_discard, t_record, dt_sample, t_snippet] = [r.f64()?, r.f64()?, r.f64()?, r.f64()?, r.f64()?, r.f64()?];
        let nperseg = r.usize()?;
        r.end()?;
        Ok(Task { params, seeds, spec: RunSpec { t_in, t_load, t_discard, t_record, dt_sample, nperseg, t_snippet } })
    }

    /// Runs the realisations (their model built here) in batches of lanes
    /// on `path`: the outcome of each, in the order of the seeds.
    pub fn run(&self, path: BatchPath) -> Vec<Result<RunStats, StudyError>> {
        match Model::new(&self.params) {
            Ok(model) => run_realisations_until(&Arc::new(model), &self.seeds, &self.spec, path, &crate::cancel::Never),
            Err(e) => self.seeds.iter().map(|_| Err(e.clone().into())).collect(),
        }
    }
}

/// The outcomes of a task's realisations as bytes.
pub fn outcomes_to_bytes(outcomes: &[Result<RunStats, StudyError>]) -> Vec<u8> {
    let mut w = Writer::new(RESULT_TAG);
    w.u32(outcomes.len() as u32);
    for o in outcomes {
        write_outcome_fields(&mut w, o.as_ref().map_err(|e| (e.to_string(), e.is_user_error())), stats);
    }
    w.into_bytes()
}

/// The outcomes from [`outcomes_to_bytes`], in their order.
pub fn outcomes_from_bytes(b: &[u8]) -> Result<Vec<Outcome>, WireError> {
    let mut r = Reader::new(b, RESULT_TAG, "result")?;
    let n = r.u32()?;
    let out = (0..n).map(|_| read_outcome_fields(&mut r, read_stats)).collect::<Result<Vec<Outcome>, WireError>>()?;
    r.end()?;
    Ok(out)
}

/// Runs the task in `task`, a study's realisations or a sweep's task, and
/// returns its outcome as bytes: what a worker does. A study's task runs
/// in vector lanes ([`BatchPath::Vector`]: bitwise the realisations one by
/// one). A task that cannot be read is an outcome too (one error that is
/// not the user's; a study's result unless the bytes are tagged as a
/// sweep's task), so the caller always gets an answer it can read.
pub fn run_task_bytes(task: &[u8]) -> Vec<u8> {
    if crate::sweep::wire::is_sweep_task(task) {
        return crate::sweep::wire::run_task_bytes(task);
    }
    // The worker's own GEARPAIR_SIMD: it changes the speed, never a result.
    match (Task::from_bytes(task), crate::lanes::path()) {
        (Ok(t), Ok(path)) => outcomes_to_bytes(&t.run(path)),
        (Ok(t), Err(e)) => outcomes_to_bytes(&t.seeds.iter().map(|_| Err(e.clone().into())).collect::<Vec<_>>()),
        (Err(e), _) => outcomes_to_bytes(&[Err(e.into())]),
    }
}

/// The work the task bytes `task` carry: a study task's realisations, a
/// sweep's tasks ([`crate::sweep::wire::tasks_in`]); 1 for bytes that are
/// neither (their one error outcome).
pub fn tasks_in(task: &[u8]) -> usize {
    if crate::sweep::wire::is_sweep_task(task) {
        return crate::sweep::wire::tasks_in(task);
    }
    Task::from_bytes(task).map_or(1, |t| t.seeds.len().max(1))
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
    use crate::run::run_realisation;
    use crate::Case;

    fn task(seeds: &[u32]) -> Task {
        let spec = RunSpec {
            t_in: gearpair::core::T_IN_RATED,
            t_load: 1814.88,
            t_discard: 0.01,
            t_record: 0.02,
            dt_sample: 1e-5,
            nperseg: 256,
            t_snippet: 0.005,
        };
        Task { params: Case::C.apply(&study_base_params()), seeds: seeds.to_vec(), spec }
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

    /// The statistics of every outcome of `bytes`, each realisation run.
    fn stats_of(bytes: &[u8]) -> Vec<RunStats> {
        outcomes_from_bytes(bytes).unwrap().into_iter().map(|o| o.expect("the realisation runs")).collect()
    }

    #[test]
    fn a_task_run_from_bytes_is_bitwise_the_realisation_run_here() {
        // 1 (the scalar path), 3 and 4 (one batch of lanes), 5 (a batch and one more).
        for seeds in [&[5][..], &[5, 6, 7], &[5, 6, 7, 8], &[9, 5, 6, 7, 8]] {
            let t = task(seeds);
            let back = Task::from_bytes(&t.to_bytes()).unwrap();
            assert_eq!(back, t);
            let model = Arc::new(Model::new(&t.params).unwrap());
            let there = stats_of(&run_task_bytes(&t.to_bytes()));
            assert_eq!(there.len(), seeds.len());
            for (got, &seed) in there.iter().zip(seeds) {
                let here = run_realisation(&model, seed, &t.spec).unwrap();
                assert_eq!(bits(got), bits(&here), "seed {seed} of {seeds:?}");
                assert!(!here.snippet.t.is_empty() && here.psd.len() == 6);
            }
        }
    }

    #[test]
    fn errors_travel_with_their_message_and_kind() {
        let mut t = task(&[1, 2]);
        t.spec.nperseg = 1 << 20; // longer than the record
        let model = Arc::new(Model::new(&t.params).unwrap());
        let here = run_realisation(&model, 1, &t.spec).unwrap_err();
        let there: Vec<_> = outcomes_from_bytes(&run_task_bytes(&t.to_bytes())).unwrap().into_iter().map(|o| o.unwrap_err()).collect();
        assert_eq!(there, vec![(here.to_string(), here.is_user_error()); 2]);
        assert!(here.to_string().contains("shorter than one Welch segment"), "{here}");
    }

    #[test]
    fn damaged_or_foreign_bytes_are_refused_with_a_reason() {
        let b = task(&[1, 2, 3]).to_bytes();
        // Cut anywhere: refused, never a panic.
        for n in 0..b.len() {
            assert!(Task::from_bytes(&b[..n]).is_err(), "{n} of {} bytes", b.len());
        }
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
        let mut p = task(&[1]);
        p.params.pinion.z = 5;
        let e = Task::from_bytes(&p.to_bytes()).unwrap_err();
        assert!(e.to_string().contains("pinion.z: value 5 is outside [12, 400]"), "{e}");
        // No seeds, a seed beyond the seed's bounds, more seeds than bytes.
        let none = task(&[]).to_bytes();
        let e = Task::from_bytes(&none).unwrap_err();
        assert!(matches!(e, WireError::Value { what: "task", .. }) && e.to_string().contains("no seeds"), "{e}");
        let e = Task::from_bytes(&task(&[1, 1 << 31]).to_bytes()).unwrap_err();
        assert!(matches!(e, WireError::Param(_)) && e.to_string().contains("seed: value 2.147483648e9 is outside"), "{e}");
        let at = none.iter().zip(&task(&[1]).to_bytes()).position(|(x, y)| x != y).expect("the seed count differs");
        let mut many = b.clone();
        many[at..at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(Task::from_bytes(&many).is_err());
        assert!(matches!(Task::from_bytes(&many[..at + 12]), Err(WireError::Truncated { .. })), "{:?}", Task::from_bytes(&many));
        // A result cut anywhere, or with one outcome too many claimed, is refused.
        let r = run_task_bytes(&task(&[1, 2]).to_bytes());
        assert_eq!(stats_of(&r).len(), 2);
        // (Every byte of the header and the first outcome's start, then a stride.)
        for n in (0..64).chain((64..r.len()).step_by(r.len() / 400 + 1)).chain(r.len() - 9..r.len()) {
            assert!(outcomes_from_bytes(&r[..n]).is_err(), "{n} of {} bytes", r.len());
        }
        let mut three = r.clone();
        three[at_count(&r)..at_count(&r) + 4].copy_from_slice(&3u32.to_le_bytes());
        assert!(matches!(outcomes_from_bytes(&three), Err(WireError::Truncated { .. })));
        // An unreadable task comes back as an error outcome, not a panic.
        let [Err((message, user))] = &outcomes_from_bytes(&run_task_bytes(b"junk")).unwrap()[..] else { panic!("one error") };
        assert!(!user && message.contains("not a GearPair task"), "{message}");
    }

    /// Where a result's count of outcomes sits: after the header.
    fn at_count(r: &[u8]) -> usize {
        let version = u32::from_le_bytes(r[8..12].try_into().unwrap()) as usize;
        12 + version
    }
}
