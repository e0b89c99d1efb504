//! The `roughgas` binary: parse, run, report errors (exit 2 for bad input, 1 otherwise, 3 for a
//! run stopped by Ctrl-C/SIGTERM whose output is the result so far; see [`roughgas::interrupt`]).

use clap::Parser as _;
use std::process::ExitCode;

fn main() -> ExitCode {
    // A closed pipe (`roughgas sweep ... | head`) ends the process quietly, as for any Unix
    // filter, instead of a panic in `println!`.
    #[cfg(target_os = "linux")]
    // SAFETY: resetting SIGPIPE to its default action before any thread is started.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // clap's own errors get the prefix of ours, so every error reads `roughgas: error: ...`
    let cli = match roughgas::cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) if !e.use_stderr() || e.exit_code() == 0 => e.exit(),
        Err(e) => {
            match value_error(&e) {
                Some(msg) => eprintln!("roughgas: error: {msg}"),
                None => eprint!("roughgas: {}", e.render()),
            }
            return ExitCode::from(2);
        }
    };
    match roughgas::cli::run(cli) {
        Ok(()) => ExitCode::from(roughgas::interrupt::exit_status()),
        Err(e) => {
            if let roughgas::Error::Interrupted(what) = &e {
                eprintln!("roughgas: interrupted: {what}");
                return ExitCode::from(roughgas::interrupt::EXIT_INTERRUPTED);
            }
            eprintln!("roughgas: error: {e}");
            if e.is_usage() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}

/// A refused flag value in the project's own form ([`roughgas::cli::clap_value_error`]), the
/// flag looked up in the subcommand the command line names.
fn value_error(e: &clap::Error) -> Option<String> {
    use clap::CommandFactory as _;
    let mut top = roughgas::cli::Cli::command();
    top.build();
    let sub = std::env::args().nth(1)?;
    roughgas::cli::clap_value_error(e, top.find_subcommand(&sub)?)
}
