//! Progress bars on stderr with rate and time left; hidden with `--quiet` or when stderr is not
//! a terminal, so scripts and pipes stay clean. Without the `progress` feature (a library
//! build with `--no-default-features`) every bar is silent and indicatif is not linked.

#[cfg(feature = "progress")]
pub use indicatif::{MultiProgress, ProgressBar};

/// A progress bar of `len` steps labelled `what` (hidden when `quiet` or stderr is not a tty).
/// The rate is printed with three significant digits and an SI prefix (`7.79k/s`, not
/// `7,794.1583/s`).
pub fn progress_bar(len: u64, what: &str, quiet: bool) -> ProgressBar {
    bar(len, what, quiet, "{eta} left")
}

/// As [`progress_bar`] for a run that may stop before `len` (`--until-stationary`: `len` is the
/// cap): the time left is shown as an upper bound, `at most {eta} left`.
pub fn progress_bar_up_to(len: u64, what: &str, quiet: bool) -> ProgressBar {
    bar(len, what, quiet, "at most {eta} left")
}

#[cfg(feature = "progress")]
fn bar(len: u64, what: &str, quiet: bool, eta: &str) -> ProgressBar {
    use indicatif::{ProgressDrawTarget, ProgressState, ProgressStyle};
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
    }
    let pb = ProgressBar::new(len);
    let template = format!(
        "{{prefix}} [{{elapsed_precise}}] {{wide_bar}} {{human_pos}}/{{human_len}} ({{rate}}, {eta})"
    );
    pb.set_style(
        ProgressStyle::with_template(&template)
            .map(|s| {
                s.with_key("rate", |st: &ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{}", crate::io::format::rate(st.per_sec()));
                })
            })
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
    /// Always hidden.
    pub fn is_hidden(&self) -> bool {
        true
    }
}

/// A silent group of progress bars (the `progress` feature is off).
#[cfg(not(feature = "progress"))]
#[derive(Debug, Clone, Default)]
pub struct MultiProgress;

#[cfg(not(feature = "progress"))]
impl MultiProgress {
    /// A new, silent group.
    pub fn new() -> Self {
        MultiProgress
    }
    /// Add a bar to the group (it stays silent).
    pub fn add(&self, pb: ProgressBar) -> ProgressBar {
        pb
    }
}

#[cfg(not(feature = "progress"))]
fn bar(_len: u64, _what: &str, _quiet: bool, _eta: &str) -> ProgressBar {
    ProgressBar
}
