//! Runners of the study's realisations and the sweep's tasks from Python:
//! [`Submit`] and [`SubmitSweep`] hand each batch, as task bytes, to a
//! Python callable (the Dask submitter of `gearpair/_dask.py`) and read
//! back the outcomes; [`LocalReporting`] runs realisations on rayon's pool
//! here and tells a Python callable after each. Either way the study crate
//! aggregates in its fixed order (seeds, the sweep plan's tasks), so the
//! figures are those of the local run.
//!
//! The study runs with the GIL released; a runner takes it only to call
//! Python. A Python exception raised there is kept and raised again when
//! the study returns, as it was.

use crate::interrupt::Cancelled;
use gearpair::core::ParamSet;
use gearpair_study::run::{run_realisation_until, RunStats};
use gearpair_study::sweep::{wire as sweep_wire, SweepError, SweepRunner, SweepTask, TaskResult};
use gearpair_study::wire::{outcome_from_bytes, Task};
use gearpair_study::{Batch, Runner, StudyError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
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

/// Sends every batch to `submit(label, [task bytes], cancelled) -> [outcome bytes]`.
pub struct Submit {
    pub submit: Py<PyAny>,
    pub raised: Raised,
    /// The call's cancellation hook, polled by the submitter as `cancelled()`.
    pub cancel: Arc<AtomicBool>,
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
        let tasks: Vec<Vec<u8>> = b
            .seeds
            .iter()
            .map(|&seed| Task { params: ParamSet { params: b.model.params.clone(), seed }, spec: b.spec.clone() }.to_bytes())
            .collect();
        let outcomes = call_submit(&self.submit, &label(b), &tasks, &self.cancel).map_err(|e| self.raised.stop_study(e))?;
        outcomes.iter().map(|o| outcome_from_bytes(o)?.map_err(|(message, user)| StudyError::Worker { message, user })).collect()
    }
}

/// Sends every task of a sweep, at once, to `submit("sweep", [task bytes]) -> [outcome bytes]`:
/// a task's bytes carry a batch of the realisations of one chain, run
/// side by side in vector lanes where it runs (study::sweep::wire).
pub struct SubmitSweep<'a> {
    pub submit: Py<PyAny>,
    pub raised: &'a Raised,
    pub cancel: Arc<AtomicBool>,
}

impl SweepRunner for SubmitSweep<'_> {
    fn run(&self, tasks: &[SweepTask]) -> Result<Vec<TaskResult>, SweepError> {
        let (batches, bytes) = sweep_wire::batch_tasks(tasks);
        let outcomes = call_submit(&self.submit, "sweep", &bytes, &self.cancel)
            .map_err(|e| SweepError::Worker { message: self.raised.keep(e), user: false })?;
        sweep_wire::batch_results(tasks.len(), &batches, &outcomes)
    }
}

/// Runs every batch on rayon's pool and calls `progress(label, done, total)`
/// after each realisation.
pub struct LocalReporting {
    pub progress: Py<PyAny>,
    pub raised: Raised,
}

impl Runner for LocalReporting {
    fn run(&self, b: &Batch<'_>) -> Result<Vec<RunStats>, StudyError> {
        let done = AtomicUsize::new(0);
        let (label, total) = (label(b), b.seeds.len());
        b.seeds
            .par_iter()
            .map(|&seed| {
                let r = run_realisation_until(b.model, seed, b.spec, b.cancel)?;
                // Counted with the GIL held, so that the calls see 1, 2, ...
                // in order (a count taken before attaching could overtake
                // another thread's, and a bar would see it go back).
                Python::attach(|py| {
                    let n = done.fetch_add(1, Ordering::SeqCst) + 1;
                    self.progress.call1(py, (&label, n, total)).map(drop)
                })
                .map_err(|e| self.raised.stop_study(e))?;
                Ok(r)
            })
            .collect()
    }
}
