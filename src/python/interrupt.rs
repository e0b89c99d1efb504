//! Long runs from Python: the work runs without the GIL on a thread of its own (and on rayon's
//! pool, as from the CLI) while the calling thread watches for Ctrl-C. A `KeyboardInterrupt`
//! (Python's SIGINT handler, checked with `Python::check_signals`) raises the library's
//! interrupt flag ([`crate::interrupt::request`]), exactly what the CLI's signal handler does:
//! the run stops at its next safe point and returns the result so far, marked
//! `"interrupted": true`; the caller then raises the `KeyboardInterrupt` with that result.
//!
//! The flag is the process's one, shared by every call: from several Python threads, only
//! the main thread sees Ctrl-C, and its request stops the runs of the other threads too
//! (they raise `KeyboardInterrupt` with their partial results, [`stopped_by_another`]); the
//! flag is cleared only when no watched run is left ([`ACTIVE`]), so a run ending in one
//! thread cannot cancel the Ctrl-C of a run still going in another.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

/// Watched runs in progress (all Python threads): the first to start and the last to end
/// clear the library's interrupt flag, none in between (clearing it at the end of one run
/// cancelled a Ctrl-C another thread's run had not yet seen: that run went on to its end).
static ACTIVE: AtomicUsize = AtomicUsize::new(0);

/// Leaves [`ACTIVE`] (also on a panic), clearing the flag if it was the last run.
struct Active;

impl Active {
    fn enter() -> Active {
        if ACTIVE.fetch_add(1, Ordering::SeqCst) == 0 {
            crate::interrupt::reset();
        }
        Active
    }
}

impl Drop for Active {
    fn drop(&mut self) {
        if ACTIVE.fetch_sub(1, Ordering::SeqCst) == 1 {
            crate::interrupt::reset();
        }
    }
}

/// How often the watcher looks for a signal.
const POLL: Duration = Duration::from_millis(50);
/// How often the watcher looks whether the work is done.
const STEP: Duration = Duration::from_millis(2);

/// Run `work` without the GIL, watching for Ctrl-C: its result, and the `KeyboardInterrupt`
/// (or other exception a signal handler raised) if one came while it ran. The library's
/// interrupt flag is cleared before the first and after the last of the runs in progress.
pub fn watched<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> (T, Option<PyErr>) {
    let active = Active::enter();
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
    drop(active);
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

/// The `KeyboardInterrupt` of a run that stopped on the interrupt flag without a signal of
/// its own call: another thread's Ctrl-C (only the main thread receives it) stops every
/// watched run, and a result so far must not come back as if it were the whole run.
pub fn stopped_by_another(py: Python<'_>, partial: Bound<'_, PyAny>) -> PyErr {
    with_partial(
        py,
        pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "interrupted: a Ctrl-C received by another thread's call stopped this run too (.partial: the result so far)",
        ),
        partial,
    )
}
