//! Long calls without the GIL that Ctrl-C still stops: the work runs on a worker thread and
//! polls a cancel flag; the calling thread, detached from the interpreter, waits for it and
//! briefly re-attaches every [`POLL`] to run Python's signal handlers. A `KeyboardInterrupt`
//! (or any exception a handler raises) sets the flag, waits for the worker to stop at its next
//! check, and is raised.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::time::Duration;

/// How often the waiting thread looks at Python's signals: short against a person waiting for
/// Ctrl-C to act, long against the cost of attaching (microseconds).
const POLL: Duration = Duration::from_millis(50);

/// A flag the work polls between its units (a solver step, a trial).
#[derive(Debug, Default)]
pub(crate) struct Cancel(AtomicBool);

impl Cancel {
    /// Whether the caller asked the work to stop.
    pub(crate) fn is_set(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    fn set(&self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// Runs `work` without the GIL on a worker thread, raising what a signal handler raises (the
/// work told to stop through its [`Cancel`] first).
pub(crate) fn run<T: Send>(py: Python<'_>, work: impl FnOnce(&Cancel) -> T + Send) -> PyResult<T> {
    let cancel = Cancel::default();
    py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = channel();
            let flag = &cancel;
            scope.spawn(move || {
                // The receiver waits for this unless the worker panicked (re-raised by the scope).
                let _ = tx.send(work(flag));
            });
            let mut raised: Option<PyErr> = None;
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(value) => return raised.map_or(Ok(value), Err),
                    Err(RecvTimeoutError::Timeout) if raised.is_none() => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            cancel.set();
                            raised = Some(e);
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                    Err(RecvTimeoutError::Disconnected) => {
                        return Err(raised.unwrap_or_else(|| {
                            pyo3::exceptions::PyRuntimeError::new_err("the worker thread panicked")
                        }));
                    }
                }
            }
        })
    })
}

/// The error a cancelled unit of work returns (never seen by Python: [`run`] raises the
/// signal's exception instead).
pub(crate) fn cancelled() -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::Interrupted, "interrupted")
}
