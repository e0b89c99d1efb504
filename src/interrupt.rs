//! Ctrl-C / SIGTERM: long runs poll [`requested`] at safe points, stop, and write the result so
//! far marked `"interrupted": true`; the binary then exits with [`EXIT_INTERRUPTED`] (3).
//!
//! A second signal within [`GRACE`] of the first is ignored: a signal sent to a process group
//! (e.g. by `timeout -s INT`, or Ctrl-C in a shell pipeline) reaches the process twice, and the
//! second copy must not discard the result being written. A second signal after the grace
//! period exits at once with status 130 (the user insists).

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Once;
use std::time::{Duration, Instant};

/// Exit status of a command stopped by SIGINT/SIGTERM whose output holds the result so far.
pub const EXIT_INTERRUPTED: u8 = 3;

/// Text for every command's `--help` (after the exit statuses 0/1/2).
pub const EXIT_STATUS_HELP: &str = "Exit status: 0 success, 1 runtime failure, 2 invalid input \
(the message names the flag and its allowed range), 3 interrupted by Ctrl-C/SIGTERM (the output \
holds the result so far, marked \"interrupted\": true). A second signal within 2 s of the first \
is ignored; a later one exits at once (130).";

/// Second signals this soon after the first are ignored.
pub const GRACE: Duration = Duration::from_secs(2);

/// The handler's state: the request flag and when the first signal came.
struct SignalState {
    requested: AtomicBool,
    /// Nanoseconds after [`epoch`] of the first signal (0: none yet).
    first_ns: AtomicU64,
}

impl SignalState {
    const fn new() -> Self {
        SignalState {
            requested: AtomicBool::new(false),
            first_ns: AtomicU64::new(0),
        }
    }

    /// What the handler does with a signal arriving at `now_ns`: `true` to exit at once,
    /// `false` to keep going (first signal, or a repeat within the grace period).
    fn on_signal(&self, now_ns: u64) -> bool {
        self.requested.store(true, Ordering::SeqCst);
        match self
            .first_ns
            .compare_exchange(0, now_ns, Ordering::SeqCst, Ordering::SeqCst)
        {
            Ok(_) => false,
            Err(first) => now_ns.saturating_sub(first) > GRACE.as_nanos() as u64,
        }
    }
}

static STATE: SignalState = SignalState::new();
static INSTALL: Once = Once::new();

fn epoch() -> Instant {
    static EPOCH: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    *EPOCH.get_or_init(Instant::now)
}

fn now_ns() -> u64 {
    // +1 so that a signal at the epoch itself is not mistaken for "none yet"
    u64::try_from(epoch().elapsed().as_nanos()).unwrap_or(u64::MAX - 1) + 1
}

/// Install the SIGINT/SIGTERM handler (idempotent).
pub fn install() {
    INSTALL.call_once(|| {
        let _ = epoch();
        let _ = ctrlc::set_handler(|| {
            if STATE.on_signal(now_ns()) {
                std::process::exit(130);
            }
        });
    });
}

/// True once an interruption was requested.
#[inline]
pub fn requested() -> bool {
    STATE.requested.load(Ordering::Relaxed)
}

/// Request an interruption programmatically (tests, time limits).
pub fn request() {
    STATE.requested.store(true, Ordering::SeqCst);
}

/// Clear the flag (tests).
pub fn reset() {
    STATE.requested.store(false, Ordering::SeqCst);
    COMPLETE.store(false, Ordering::SeqCst);
    STATE.first_ns.store(0, Ordering::SeqCst);
}

/// Set by [`complete_despite_request`]: the command's output is whole although a signal came.
static COMPLETE: AtomicBool = AtomicBool::new(false);

/// For a command whose output was finished when it looked (e.g. `figure`, once its files are
/// written): if an interruption was requested meanwhile, the signal stopped nothing, so the
/// exit status is 0 and not [`EXIT_INTERRUPTED`]. Returns whether a request had come (the
/// caller says so on stderr).
pub fn complete_despite_request() -> bool {
    let came = requested();
    if came {
        COMPLETE.store(true, Ordering::SeqCst);
    }
    came
}

/// The process exit status for a command that returned successfully: [`EXIT_INTERRUPTED`] if
/// an interruption was requested (its output is the result so far), else 0 (also when the
/// command said with [`complete_despite_request`] that its output was whole before the
/// request). Commands whose partial result was printed need not do anything else: `main`
/// calls this.
pub fn exit_status() -> u8 {
    if requested() && !COMPLETE.load(Ordering::SeqCst) {
        EXIT_INTERRUPTED
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A repeat within the grace period is ignored, one after it exits; the flag stays set.
    #[test]
    fn second_signal_within_grace_is_ignored_later_one_exits() {
        // a local state: the global one is shared with every other test of the library
        let s = SignalState::new();
        let t0 = 1_000;
        assert!(!s.on_signal(t0));
        assert!(s.requested.load(Ordering::SeqCst));
        assert!(!s.on_signal(t0 + 1_000_000)); // 1 ms later: the process-group copy
        assert!(!s.on_signal(t0 + GRACE.as_nanos() as u64));
        assert!(s.on_signal(t0 + GRACE.as_nanos() as u64 + 1));
        assert!(s.requested.load(Ordering::SeqCst));
    }
}
