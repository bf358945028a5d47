//! Running library work with the GIL released while Ctrl-C still works: the work runs on its
//! own thread; this thread waits in short slices, and between them lets Python run its signal
//! handlers. A KeyboardInterrupt (or an exception a Python law raised on a worker) sets the
//! shared flag that the batch checks before each run and about every 0.5 s of simulated time,
//! so the work ends with `Error::Interrupted` soon after, and that exception is raised.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use pyo3::prelude::*;

/// How long the waiting thread sleeps between looks at Python's signals.
const POLL: Duration = Duration::from_millis(20);

/// Why the work should stop, shared by the waiting thread, the batch and Python laws.
#[derive(Default)]
pub struct StopFlag {
    stop: AtomicBool,
    /// The first exception that asked for the stop (raised once the work has ended).
    error: Mutex<Option<PyErr>>,
}

impl StopFlag {
    /// Whether a stop was asked for.
    pub fn is_set(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Ask for the stop because of `error` (the first error asked is the one kept).
    pub fn set(&self, error: PyErr) {
        let mut slot = self.error.lock().expect("no panic while holding the slot");
        if slot.is_none() {
            *slot = Some(error);
        }
        self.stop.store(true, Ordering::Relaxed);
    }

    /// The exception that asked for the stop, if any.
    pub fn take(&self) -> Option<PyErr> {
        self.error.lock().expect("no panic while holding the slot").take()
    }
}

/// Run `work` on its own thread with the GIL released, stopping it through `flag` on Ctrl-C.
/// Returns its result, or the exception that stopped it.
pub fn run_interruptible<T: Send>(
    py: Python<'_>,
    flag: &StopFlag,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let result = std::thread::scope(|s| {
        let handle = s.spawn(work);
        while !handle.is_finished() {
            py.detach(|| std::thread::sleep(POLL));
            if let Err(e) = py.check_signals() {
                flag.set(e);
            }
        }
        match handle.join() {
            Ok(r) => r,
            Err(panic) => std::panic::resume_unwind(panic),
        }
    });
    match flag.take() {
        Some(e) => Err(e),
        None => Ok(result),
    }
}
