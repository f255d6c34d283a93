//! Runners of the study's realisations and the sweep's tasks from Python:
//! [`Submit`] and [`SubmitSweep`] hand each batch, as task bytes, to a
//! Python callable (the Dask submitter of `gearpair/_dask.py`) and read
//! back the outcomes (a study's task carries a batch of lanes of
//! realisations); [`LocalReporting`] runs realisations on rayon's pool here
//! in batches of lanes, as [`gearpair_study::Local`] does, and tells a
//! Python callable after each batch. Either way the study crate
//! aggregates in its fixed order (seeds, the sweep plan's tasks), so the
//! figures are those of the local run.
//!
//! The study runs with the GIL released; a runner takes it only to call
//! Python. A Python exception raised there is kept and raised again when
//! the study returns, as it was.

use crate::interrupt::Cancelled;
use gearpair_study::progress::Ordered;
use gearpair_study::run::{run_realisations_until, RunStats};
use gearpair_study::study::{lanes_for, lanes_per_batch};
use gearpair_study::sweep::{wire as sweep_wire, SweepError, SweepRunner, SweepTask, TaskResult};
use gearpair_study::wire::{outcomes_from_bytes, Task};
use gearpair_study::{Batch, Runner, StudyError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList};
use rayon::prelude::*;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

/// The first Python exception a runner met.
#[derive(Default)]
pub struct Raised(Mutex<Option<PyErr>>);

impl Raised {
    /// Keeps `e` (the first one) and returns the message of the error that
    /// stops the run.
    pub fn keep(&self, e: PyErr) -> String {
        let message = format!("stopped by a Python exception: {e}");
        if let Ok(mut slot) = self.0.lock() {
            slot.get_or_insert(e);
        }
        message
    }

    /// The study's error for `e`, kept.
    fn stop_study(&self, e: PyErr) -> StudyError {
        StudyError::Worker { message: self.keep(e), user: false }
    }

    /// The exception kept, if any.
    pub fn take(&self) -> Option<PyErr> {
        self.0.lock().ok().and_then(|mut s| s.take())
    }
}

fn label(b: &Batch<'_>) -> String {
    format!("case {}", b.case)
}

/// Sends every batch to `submit(label, [task bytes], cancelled) ->
/// [outcome bytes]`, the batch's seeds in tasks of up to LANES (as
/// [`gearpair_study::Local`] chunks them; `tasks_in` tells the submitter
/// how many realisations a task carries).
pub struct Submit {
    pub submit: Py<PyAny>,
    pub raised: Raised,
    /// The call's cancellation hook, polled by the submitter as `cancelled()`.
    pub cancel: Arc<AtomicBool>,
    /// The threads the submitter runs tasks on ([`threads_of`]).
    pub threads: usize,
}

/// The threads `submit` runs its tasks on, `submit.threads()` (the Dask
/// submitter's: its cluster's worker threads), so that a batch is cut into
/// enough tasks to keep them all busy; rayon's threads here for a
/// submitter without the method.
pub fn threads_of(py: Python<'_>, submit: &Py<PyAny>) -> PyResult<usize> {
    let s = submit.bind(py);
    if !s.hasattr("threads")? {
        return Ok(rayon::current_num_threads());
    }
    Ok(s.call_method0("threads")?.extract::<usize>()?.max(1))
}

/// `submit(label, [task bytes], cancelled)`: the outcome bytes of each
/// task, in order; the submitter cancels its tasks when `cancelled()`.
fn call_submit(submit: &Py<PyAny>, label: &str, tasks: &[Vec<u8>], cancel: &Arc<AtomicBool>) -> PyResult<Vec<Vec<u8>>> {
    Python::attach(|py| {
        let list = PyList::new(py, tasks.iter().map(|t| PyBytes::new(py, t)))?;
        let cancelled = Py::new(py, Cancelled(Arc::clone(cancel)))?;
        let got = submit.call1(py, (label, list, cancelled))?;
        let mut out = Vec::with_capacity(tasks.len());
        for item in got.bind(py).try_iter()? {
            let item = item?;
            let bytes = item
                .cast::<PyBytes>()
                .map_err(|_| pyo3::exceptions::PyTypeError::new_err("the submitter must return the outcome bytes of each task"))?;
            out.push(bytes.as_bytes().to_vec());
        }
        Ok(out)
    })
}

impl Runner for Submit {
    fn run(&self, b: &Batch<'_>) -> Result<Vec<RunStats>, StudyError> {
        let chunks: Vec<&[u32]> = b.seeds.chunks(lanes_for(b.seeds.len(), self.threads)).collect();
        let tasks: Vec<Vec<u8>> = chunks
            .iter()
            .map(|seeds| Task { params: b.model.params.clone(), seeds: seeds.to_vec(), spec: b.spec.clone() }.to_bytes())
            .collect();
        let results = call_submit(&self.submit, &label(b), &tasks, &self.cancel).map_err(|e| self.raised.stop_study(e))?;
        let mut out = Vec::with_capacity(b.seeds.len());
        for (bytes, seeds) in results.iter().zip(&chunks) {
            let outcomes = outcomes_from_bytes(bytes)?;
            let n = outcomes.len();
            for o in outcomes {
                out.push(o.map_err(|(message, user)| StudyError::Worker { message, user })?);
            }
            if n != seeds.len() {
                let message = format!("a worker returned {n} outcomes for a task of {} realisations", seeds.len());
                return Err(StudyError::Worker { message, user: false });
            }
        }
        Ok(out)
    }
}

/// Sends every task of a sweep, at once, to `submit("sweep", [task bytes]) -> [outcome bytes]`:
/// a task's bytes carry a batch of the realisations of one chain, run
/// side by side in vector lanes where it runs (study::sweep::wire).
pub struct SubmitSweep<'a> {
    pub submit: Py<PyAny>,
    pub raised: &'a Raised,
    pub cancel: Arc<AtomicBool>,
    /// The threads the submitter runs tasks on ([`threads_of`]).
    pub threads: usize,
}

impl SweepRunner for SubmitSweep<'_> {
    fn run(&self, tasks: &[SweepTask]) -> Result<Vec<TaskResult>, SweepError> {
        let (batches, bytes) = sweep_wire::batch_tasks(tasks, lanes_for(tasks.len(), self.threads));
        let outcomes = call_submit(&self.submit, "sweep", &bytes, &self.cancel)
            .map_err(|e| SweepError::Worker { message: self.raised.keep(e), user: false })?;
        sweep_wire::batch_results(tasks.len(), &batches, &outcomes)
    }
}

/// Runs every batch on rayon's pool in batches of lanes, as
/// [`gearpair_study::Local`] does, and calls `progress(label, done, total)`
/// after each batch of lanes: counts that increase, ending at the total.
pub struct LocalReporting {
    pub progress: Py<PyAny>,
    pub raised: Raised,
}

impl Runner for LocalReporting {
    fn run(&self, b: &Batch<'_>) -> Result<Vec<RunStats>, StudyError> {
        let done = Ordered::default();
        let (label, total) = (label(b), b.seeds.len());
        let path = gearpair_study::lanes::path()?;
        // Err: a Python exception, which stops the other batches; a
        // realisation's error stays in its place, so that the first in seed
        // order is the one returned, as Local returns it.
        let outcomes: Vec<Vec<Result<RunStats, StudyError>>> = b
            .seeds
            .par_chunks(lanes_per_batch(total))
            .map(|seeds| {
                let out = run_realisations_until(b.model, seeds, b.spec, path, b.cancel);
                if out.iter().all(Result::is_ok) {
                    // Counted and reported (the GIL taken) in one critical
                    // section, so that the calls see the counts in order.
                    done.add(seeds.len(), |n| Python::attach(|py| self.progress.call1(py, (&label, n, total)).map(drop)))
                        .map_err(|e| self.raised.stop_study(e))?;
                }
                Ok(out)
            })
            .collect::<Result<_, StudyError>>()?;
        outcomes.into_iter().flatten().collect()
    }
}
