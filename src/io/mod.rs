//! Output helpers: atomic file writes (temporary file in the same folder, then rename) and
//! progress bars that stay quiet when piped or with `--quiet`.

mod atomic;
mod progress;

pub use atomic::{write_atomic, AtomicFile};
pub use progress::progress_bar;
