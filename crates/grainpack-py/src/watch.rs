//! What a packing running without the GIL tells Python: progress, and Ctrl-C.
//!
//! Python's own SIGINT handler only sets a flag; the `KeyboardInterrupt` is raised the
//! next time Python code runs, which would be after the whole packing. The packer asks
//! its [`Progress`] every few thousand insertions whether to stop, so [`RunWatch`]
//! briefly re-attaches to the interpreter (at most every [`CHECK_EVERY`]) and runs the
//! pending signal handlers; it calls the user's progress callback the same way (at most
//! every [`REPORT_EVERY`], and at each change of phase). When a signal handler or the
//! callback raises, the packer stops at a consistent state and the exception is kept
//! for the caller.

use grainpack_core::progress::Progress;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The longest time between two signal checks.
const CHECK_EVERY: Duration = Duration::from_millis(50);
/// The shortest time between two calls of the progress callback within one phase.
const REPORT_EVERY: Duration = Duration::from_millis(100);

/// When the callback was last called, and for which phase.
struct Reported {
    at: Option<Instant>,
    phase: String,
}

/// A [`Progress`] that reports to a Python callable and stops the packer when a Python
/// signal handler (or the callable) raises.
pub struct RunWatch {
    callback: Option<Py<PyAny>>,
    last_check: Mutex<Instant>,
    reported: Mutex<Reported>,
    stop: AtomicBool,
    raised: Mutex<Option<PyErr>>,
}

impl RunWatch {
    /// A watch calling `callback(done, total, phase)`, if given.
    pub fn new(callback: Option<Py<PyAny>>) -> Self {
        RunWatch {
            callback,
            last_check: Mutex::new(Instant::now()),
            reported: Mutex::new(Reported { at: None, phase: String::new() }),
            stop: AtomicBool::new(false),
            raised: Mutex::new(None),
        }
    }

    /// The exception a signal handler or the callback raised during the run, if any.
    pub fn take_raised(&self) -> Option<PyErr> {
        self.raised.lock().ok().and_then(|mut r| r.take())
    }

    /// Keeps the first exception raised and asks the packer to stop.
    fn record(&self, err: PyErr) {
        if let Ok(mut r) = self.raised.lock() {
            r.get_or_insert(err);
        }
        self.stop.store(true, Ordering::SeqCst);
    }
}

impl Progress for RunWatch {
    fn update(&self, phase: &str, done: u64, expected: u64) {
        let Some(callback) = &self.callback else { return };
        if self.stop.load(Ordering::Relaxed) {
            return;
        }
        // Another thread of the same run is reporting: skip this one.
        let Ok(mut last) = self.reported.try_lock() else { return };
        let due = last.phase != phase || last.at.is_none_or(|t| t.elapsed() >= REPORT_EVERY);
        if !due {
            return;
        }
        last.at = Some(Instant::now());
        if last.phase != phase {
            last.phase = phase.to_string();
        }
        let total = expected.max(done);
        if let Err(e) = Python::attach(|py| callback.bind(py).call1((done, total, phase)).map(drop)) {
            self.record(e);
        }
    }

    fn cancelled(&self) -> bool {
        if self.stop.load(Ordering::Relaxed) {
            return true;
        }
        // Another thread of the same run is checking: no need to wait for it.
        let Ok(mut last) = self.last_check.try_lock() else { return false };
        if last.elapsed() < CHECK_EVERY {
            return false;
        }
        *last = Instant::now();
        // Signal handlers run on the main thread only; elsewhere this returns Ok.
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            self.record(e);
            return true;
        }
        false
    }
}
