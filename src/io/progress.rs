//! Progress bars on stderr with rate and time left; hidden with `--quiet` or when stderr is not
//! a terminal, so scripts and pipes stay clean.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;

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

fn bar(len: u64, what: &str, quiet: bool, eta: &str) -> ProgressBar {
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
