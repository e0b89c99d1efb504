//! The `roughgas` command line: one file per subcommand.

use clap::{Parser, Subcommand};

pub mod batch;
pub mod dsmc;
pub mod figure;
pub mod galerkin;
pub mod hcs;
pub mod md;
mod md_args;
mod md_show;
pub mod md_zero;
pub mod merge;
pub mod mimic;
pub mod physics;
pub mod scene;
pub mod sweep;
pub mod theory;

pub use physics::PhysicsArgs;

/// For a command whose output is whole (every file written, every point, a run that was not
/// stopped): a signal that came after its last look stopped nothing, so the exit status is 0
/// and not 3, and stderr says so (`interrupt::complete_despite_request`; README "Exit
/// status"). `what` completes "a signal came after ...". The window is too narrow for a real
/// signal in a test: `ROUGHGAS_TEST_SIGNAL_AFTER_WRITE` raises the flag here.
pub(crate) fn whole_despite_late_signal(what: &str) {
    if std::env::var_os("ROUGHGAS_TEST_SIGNAL_AFTER_WRITE").is_some() {
        crate::interrupt::request();
    }
    if crate::interrupt::complete_despite_request() {
        eprintln!("roughgas: a signal came after {what}, nothing was stopped (exit status 0)");
    }
}

use crate::interrupt::EXIT_STATUS_HELP;

/// roughgas: kinetic theory and simulation of an impurity in a granular gas of inelastic rough
/// hard spheres (or disks: --dimension 2) in the homogeneous cooling state (HCS).
///
/// Species 1 is the impurity (tracer), species 2 the host.
#[derive(Debug, Parser)]
#[command(
    name = "roughgas",
    after_help = EXIT_STATUS_HELP,
    version,
    about,
    long_about,
    propagate_version = true,
    max_term_width = 100
)]
pub struct Cli {
    /// The job to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Theory: host HCS and impurity HCS with every root of the quartic, classified.
    #[command(after_help = EXIT_STATUS_HELP)]
    Hcs(hcs::HcsArgs),
    /// Theory over a range of one parameter, as CSV (streamed, parallel).
    #[command(after_help = EXIT_STATUS_HELP)]
    Sweep(sweep::SweepArgs),
    /// DSMC of the Boltzmann / Boltzmann-Lorentz equations in the scaled HCS.
    #[command(after_help = EXIT_STATUS_HELP)]
    Dsmc(dsmc::DsmcArgs),
    /// Event-driven molecular dynamics of rough inelastic spheres (disks: --dimension 2) in a periodic box.
    #[command(after_help = EXIT_STATUS_HELP)]
    Md(md::MdArgs),
    /// Figures: SVG plus the CSV behind it (fig2a, fig2b, accuracy-vs-cost, stability-map,
    /// branches, transient, cumulants, mixture, mimicry, tails, all).
    #[command(after_help = EXIT_STATUS_HELP)]
    Figure(figure::FigureArgs),
    /// Print the default (or resolved) scene as TOML, or check a scene file.
    #[command(after_help = EXIT_STATUS_HELP)]
    Scene(scene::SceneArgs),
    /// Run a plan (grid or list of scenes, theory/dsmc/md) in parallel; resumable, shardable.
    #[command(after_help = EXIT_STATUS_HELP)]
    Batch(batch::BatchArgs),
    /// Mimicry: the mass ratio m1/m2 at which species 1 has the host's temperatures (tracer or
    /// mixture), at one size ratio or along a curve (CSV).
    #[command(after_help = EXIT_STATUS_HELP)]
    Mimic(mimic::MimicArgs),
    /// Join the outputs of `batch --shard K/N` runs (dedupe by point key, sorted, atomic).
    #[command(after_help = EXIT_STATUS_HELP)]
    Merge(merge::MergeArgs),
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> crate::Result<()> {
    match cli.command {
        Command::Hcs(a) => hcs::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Dsmc(a) => dsmc::run(&a),
        Command::Md(a) => md::run(&a),
        Command::Figure(a) => figure::run(&a),
        Command::Scene(a) => scene::run(&a),
        Command::Batch(a) => batch::run(&a),
        Command::Merge(a) => merge::run(&a),
        Command::Mimic(a) => mimic::run(&a),
    }
    .map_err(as_flags)
}

/// Name a bare parameter of a range error as the flag it came from: `hosts` -> `--hosts`,
/// `sample_interval` -> `--sample-interval`. The settings types validate themselves with bare
/// names (a scene names them `dsmc.hosts`, see [`crate::scene::in_section`]); on the command
/// line the user wrote a flag. Names that already say where they come from (`--x`,
/// `physics.x`, `plan.toml: methods`, `--from (--vary ...)`) are kept, and so are positional
/// arguments, named by their upper-case value names (`merge`'s `OUT`, never a flag `--OUT`).
pub fn as_flags(e: crate::Error) -> crate::Error {
    match e {
        crate::Error::InvalidParameter {
            name,
            value,
            allowed,
        } if !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            && !name.starts_with('-')
            && !name.chars().any(|c| c.is_ascii_uppercase()) =>
        {
            crate::Error::InvalidParameter {
                name: format!("--{}", name.replace('_', "-")),
                value,
                allowed,
            }
        }
        other => other,
    }
}

/// Clap value parser for counts (`--points`, `--hosts`, ...): a whole number, also written as
/// an integral float (`1e4`, `2000.0`); `1.5` or `-3` are refused saying so. Use as
/// `#[arg(long, value_parser = crate::cli::whole_number::<usize>)]`.
pub fn whole_number<T>(s: &str) -> std::result::Result<T, String>
where
    T: std::str::FromStr + TryFrom<u64>,
{
    if let Ok(v) = s.trim().parse::<T>() {
        return Ok(v);
    }
    let not_whole = || format!("`{s}` is not a whole number >= 0 (e.g. 1000 or 1e3)");
    let x: f64 = s.trim().parse().map_err(|_| not_whole())?;
    if !(x.is_finite() && x >= 0.0 && x.fract() == 0.0) {
        return Err(not_whole());
    }
    let too_large = || format!("`{s}` is too large");
    // 2^64 is exactly representable: every integral float below it converts exactly
    if x >= 18_446_744_073_709_551_616.0 {
        return Err(too_large());
    }
    T::try_from(x as u64).map_err(|_| too_large())
}

/// clap's refusal of a flag's value in the project's own form (README "Exit status"): the
/// flag as `--alpha` (not clap's `'--alpha <ALPHA>'`) and what is allowed: the choices of a
/// word flag, or clap's reason and the first sentence of the flag's help (which states its
/// range: ``invalid value 'x' for `--alpha`: invalid float literal (`--alpha`: Normal
/// restitution of both pairs (22 and 12), in [0, 1])``). `command` is the subcommand whose
/// arguments were parsed. `None` for other clap errors (rendered by clap).
pub fn clap_value_error(e: &clap::Error, command: &clap::Command) -> Option<String> {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if !matches!(
        e.kind(),
        ErrorKind::ValueValidation | ErrorKind::InvalidValue
    ) {
        return None;
    }
    let (Some(ContextValue::String(arg)), Some(ContextValue::String(value))) = (
        e.get(ContextKind::InvalidArg),
        e.get(ContextKind::InvalidValue),
    ) else {
        return None;
    };
    // clap names a flag `--alpha <ALPHA>` and a positional argument `<NAME>`
    let head = arg.split(' ').next().unwrap_or(arg);
    let (name, found) = match head.strip_prefix("--") {
        Some(long) => (
            head.to_string(),
            command.get_arguments().find(|a| a.get_long() == Some(long)),
        ),
        None => {
            let id = head.trim_start_matches('<').trim_end_matches('>');
            (
                id.to_string(),
                command.get_arguments().find(|a| {
                    a.is_positional()
                        && a.get_value_names()
                            .is_some_and(|v| v.iter().any(|n| n.as_str() == id))
                }),
            )
        }
    };
    let choices: Vec<String> = found.map_or_else(Vec::new, |a| {
        a.get_possible_values()
            .iter()
            .filter(|v| !v.is_hide_set())
            .map(|v| v.get_name().to_string())
            .collect()
    });
    let reason = std::error::Error::source(e).map(|s| s.to_string());
    let help = found
        .and_then(|a| a.get_help())
        .map(|h| first_sentence(&h.to_string()).to_string());
    let allowed = match (reason, help) {
        _ if !choices.is_empty() => format!("allowed {}", choices.join(", ")),
        (Some(r), Some(h)) => format!("{r} (`{name}`: {h})"),
        (Some(r), None) => r,
        (None, Some(h)) => format!("`{name}`: {h}"),
        (None, None) => return None,
    };
    Some(format!("invalid value '{value}' for `{name}`: {allowed}"))
}

/// The first sentence of a flag's help, where its range is stated ("Normal restitution of
/// both pairs (22 and 12), in [0, 1]" of "... in [0, 1]. Default 0.9."): up to the first
/// ". " before a capital letter (so "e.g. `1,1,1`" does not end it), without the full stop.
fn first_sentence(help: &str) -> &str {
    let mut from = 0;
    while let Some(i) = help[from..].find(". ") {
        let end = from + i;
        if help[end + 2..].starts_with(|c: char| c.is_ascii_uppercase()) {
            return &help[..end];
        }
        from = end + 2;
    }
    help.trim_end_matches('.')
}

#[cfg(test)]
mod tests {
    use super::{first_sentence, whole_number};

    #[test]
    fn first_sentence_keeps_the_range_and_drops_the_rest() {
        assert_eq!(
            first_sentence("Normal restitution of both pairs (22 and 12), in [0, 1]. Default 0.9."),
            "Normal restitution of both pairs (22 and 12), in [0, 1]"
        );
        assert_eq!(
            first_sentence("Ratios, e.g. `1,1,1` (equal). That shortens the run"),
            "Ratios, e.g. `1,1,1` (equal)"
        );
        assert_eq!(
            first_sentence("Curve: number of points, >= 2."),
            "Curve: number of points, >= 2"
        );
    }

    #[test]
    fn whole_numbers_accept_integral_floats_and_refuse_fractions() {
        assert_eq!(whole_number::<u64>("1e4"), Ok(10_000));
        assert_eq!(whole_number::<usize>("2000.0"), Ok(2000));
        assert_eq!(whole_number::<u64>("18446744073709551615"), Ok(u64::MAX));
        assert_eq!(
            whole_number::<u32>("5e9").unwrap_err(),
            "`5e9` is too large"
        );
        assert_eq!(
            whole_number::<u64>("1e20").unwrap_err(),
            "`1e20` is too large"
        );
        for bad in ["1.5", "-3", "1e-3", "nan", "inf", "x"] {
            let e = whole_number::<u64>(bad).unwrap_err();
            assert!(e.contains("not a whole number"), "{bad}: {e}");
        }
    }
}
