//! Output helpers: atomic file writes (temporary file in the same folder, then rename), an early
//! check of output paths ([`check_output_path`]), and
//! progress bars that stay quiet when piped or with `--quiet`, and number formatting for human
//! output ([`mod@format`]); grid values as exact decimals ([`decimal`]).

mod atomic;
pub mod checkpoint_file;
pub mod decimal;
pub mod format;
mod paths;
mod progress;

pub use atomic::{write_atomic, AtomicFile};
pub use paths::check_output_path;
pub use progress::{progress_bar, progress_bar_up_to, MultiProgress, ProgressBar};
