//! Ctrl-C / SIGTERM: long runs poll [`requested`] at safe points, stop, and write the result so
//! far marked `"interrupted": true`.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;

static REQUESTED: AtomicBool = AtomicBool::new(false);
static INSTALL: Once = Once::new();

/// Install the SIGINT/SIGTERM handler (idempotent). A second signal exits at once (status 130).
pub fn install() {
    INSTALL.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if REQUESTED.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        });
    });
}

/// True once an interruption was requested.
#[inline]
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Request an interruption programmatically (tests, time limits).
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Clear the flag (tests).
pub fn reset() {
    REQUESTED.store(false, Ordering::SeqCst);
}
