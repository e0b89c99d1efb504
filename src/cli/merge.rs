//! `roughgas merge OUT SHARD...`: join batch shard outputs.

use clap::Args;
use std::path::PathBuf;

/// Arguments of `roughgas merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Merged output (JSON lines, sorted by plan index; written atomically). An existing OUT is
    /// replaced only when the inputs hold every point of it (finished points finished).
    #[arg(value_name = "OUT.jsonl")]
    pub out: PathBuf,
    /// Shard outputs of `roughgas batch --shard K/N`.
    #[arg(value_name = "SHARD.jsonl", required = true)]
    pub shards: Vec<PathBuf>,
    /// No summary on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Run `roughgas merge`.
pub fn run(args: &MergeArgs) -> crate::Result<()> {
    let inputs: Vec<&std::path::Path> = args.shards.iter().map(PathBuf::as_path).collect();
    let s = crate::batch::merge::merge(&args.out, &inputs)?;
    if s.plans.len() > 1 {
        eprintln!(
            "merge: warning: the inputs come from {} different plans ({}): the merged file mixes their points",
            s.plans.len(),
            s.plans.iter().cloned().collect::<Vec<_>>().join(", ")
        );
    }
    if !args.quiet {
        eprintln!(
            "merge: {} read, {} written to {}{}{}",
            crate::io::format::count(s.read, "line"),
            crate::io::format::count(s.written, "distinct point"),
            args.out.display(),
            if s.torn > 0 {
                format!(
                    ", {} skipped",
                    crate::io::format::count(s.torn, "incomplete last line")
                )
            } else {
                String::new()
            },
            if s.bad > 0 {
                format!(
                    ", {} skipped",
                    crate::io::format::count(s.bad, "unreadable line")
                )
            } else {
                String::new()
            }
        );
    }
    Ok(())
}
