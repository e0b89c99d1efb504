//! Progress bars on stderr with rate and time left; hidden with `--quiet` or when stderr is not
//! a terminal, so scripts and pipes stay clean. Without the `progress` feature (a library
//! build with `--no-default-features`) every bar is silent and indicatif is not linked.

#[cfg(feature = "progress")]
pub use indicatif::ProgressBar;

/// A progress bar of `len` steps labelled `what` (hidden when `quiet` or stderr is not a tty).
#[cfg(feature = "progress")]
pub fn progress_bar(len: u64, what: &str, quiet: bool) -> ProgressBar {
    use indicatif::{ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
    }
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template("{prefix} [{elapsed_precise}] {wide_bar} {human_pos}/{human_len} ({per_sec}, {eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    pb.set_prefix(what.to_string());
    pb
}

/// A silent progress bar (the `progress` feature is off): the calls of indicatif's bar that
/// the library makes, doing nothing.
#[cfg(not(feature = "progress"))]
#[derive(Debug, Clone, Default)]
pub struct ProgressBar;

#[cfg(not(feature = "progress"))]
impl ProgressBar {
    /// Advance by `n` steps (nothing to draw).
    pub fn inc(&self, _n: u64) {}
    /// Set the position (nothing to draw).
    pub fn set_position(&self, _pos: u64) {}
    /// Finish (nothing to clear).
    pub fn finish_and_clear(&self) {}
}

/// A silent progress bar (the `progress` feature is off).
#[cfg(not(feature = "progress"))]
pub fn progress_bar(_len: u64, _what: &str, _quiet: bool) -> ProgressBar {
    ProgressBar
}
