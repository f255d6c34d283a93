//! Long calls from Python that Ctrl-C stops: the work runs on a thread of
//! its own while the calling thread, the GIL released, waits for it and
//! runs Python's signal handlers every [`CHECK_EVERY`] (`check_signals`).
//! When a handler raises (KeyboardInterrupt for Ctrl-C) the calling thread
//! sets the work's cancellation hook (gearpair_study::cancel), which the
//! work polls between chunks of integration work, waits for it to stop and
//! raises the handler's exception: nothing of the run is kept or written.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

/// How often the waiting thread runs Python's signal handlers.
pub const CHECK_EVERY: Duration = Duration::from_millis(20);

/// The hook a running call polls; a Python callable `cancelled() -> bool`
/// for the Dask submitter (gearpair/_dask.py).
#[pyclass(frozen, module = "gearpair._native")]
pub struct Cancelled(pub Arc<AtomicBool>);

#[pymethods]
impl Cancelled {
    fn __call__(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Runs `work(hook)` on its own thread with the GIL released, checking for
/// signals every [`CHECK_EVERY`]; a signal's exception sets `hook`, waits
/// for `work` to return and is raised instead of its result. A panic of
/// `work` is a RuntimeError.
pub fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce(&Arc<AtomicBool>) -> T + Send) -> PyResult<T> {
    let hook = Arc::new(AtomicBool::new(false));
    std::thread::scope(|s| {
        let (done_tx, done_rx) = mpsc::channel::<()>();
        let worker = {
            let hook = Arc::clone(&hook);
            s.spawn(move || {
                let r = work(&hook);
                let _ = done_tx.send(());
                r
            })
        };
        let mut raised = None;
        let mut rx = done_rx;
        loop {
            let (back, waited) = py.detach(move || {
                let w = rx.recv_timeout(CHECK_EVERY);
                (rx, w)
            });
            rx = back;
            if !matches!(waited, Err(mpsc::RecvTimeoutError::Timeout)) {
                break;
            }
            if let Err(e) = py.check_signals() {
                hook.store(true, Ordering::Relaxed);
                raised = Some(e);
                break;
            }
        }
        // The work stops at its next poll of the hook when it was set.
        let joined = py.detach(move || worker.join());
        match (raised, joined) {
            (Some(e), _) => Err(e),
            (None, Ok(r)) => Ok(r),
            (None, Err(_)) => Err(PyRuntimeError::new_err("gearpair: the run stopped on an internal error (a panic); please report it")),
        }
    })
}
