//! Long runs from Python: the work runs without the GIL on a thread of its own (and on rayon's
//! pool, as from the CLI) while the calling thread watches for Ctrl-C. A `KeyboardInterrupt`
//! (Python's SIGINT handler, checked with `Python::check_signals`) raises the library's
//! interrupt flag ([`crate::interrupt::request`]), exactly what the CLI's signal handler does:
//! the run stops at its next safe point and returns the result so far, marked
//! `"interrupted": true`; the caller then raises the `KeyboardInterrupt` with that result.

use pyo3::prelude::*;
use std::time::Duration;

/// How often the watcher looks for a signal.
const POLL: Duration = Duration::from_millis(50);
/// How often the watcher looks whether the work is done.
const STEP: Duration = Duration::from_millis(2);

/// Run `work` without the GIL, watching for Ctrl-C: its result, and the `KeyboardInterrupt`
/// (or other exception a signal handler raised) if one came while it ran. The library's
/// interrupt flag is cleared before and after.
pub fn watched<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> (T, Option<PyErr>) {
    crate::interrupt::reset();
    let mut pending: Option<PyErr> = None;
    let result = std::thread::scope(|s| {
        let handle = s.spawn(work);
        loop {
            let done = py.detach(|| {
                let t0 = std::time::Instant::now();
                while !handle.is_finished() && t0.elapsed() < POLL {
                    std::thread::sleep(STEP);
                }
                handle.is_finished()
            });
            if done {
                break;
            }
            if pending.is_none() {
                if let Err(e) = py.check_signals() {
                    crate::interrupt::request();
                    pending = Some(e);
                }
            }
        }
        py.detach(|| handle.join())
    });
    crate::interrupt::reset();
    match result {
        Ok(r) => (r, pending),
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// Raise `e` (a `KeyboardInterrupt`) with the partial result attached as `e.partial`.
pub fn with_partial(py: Python<'_>, e: PyErr, partial: Bound<'_, PyAny>) -> PyErr {
    let _ = e.value(py).setattr("partial", partial);
    e
}
