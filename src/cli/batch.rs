//! `roughgas batch PLAN.toml`: run a plan of points, resumable, shardable.

use crate::batch::{run_plan, BatchOptions, Plan, Shard};
use clap::Args;
use std::path::PathBuf;
use std::time::Duration;

/// Arguments of `roughgas batch`.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// The plan (TOML): base scene, `[grid]` and/or `[[point]]` list, `methods`.
    #[arg(value_name = "PLAN.toml")]
    pub plan: PathBuf,
    /// Output, JSON lines (one per finished point; rerunning skips finished points).
    /// Default: the plan's `output`, else PLAN.jsonl (PLAN.shard-K-of-N.jsonl with --shard).
    #[arg(long, value_name = "FILE.jsonl")]
    pub out: Option<PathBuf>,
    /// Run only points with index = K mod N (K = 0..N-1), e.g. `--shard $SLURM_ARRAY_TASK_ID/8`.
    #[arg(long, value_name = "K/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
    pub threads: usize,
    /// Also rerun points whose line records an error.
    #[arg(long)]
    pub retry_errors: bool,
    /// No progress bar or summary on stderr.
    #[arg(long, short)]
    pub quiet: bool,
    /// Theory of the plan's `theory` points (overrides the plan's `theory` key): maxwellian
    /// (default), galerkin (the result is that of `hcs --theory galerkin --json`, with
    /// --galerkin-*) or sonine (the result is that of `hcs --theory sonine --json`: the Sonine
    /// `host`/`impurity` on top, the Maxwellian under `maxwellian`; derivations/sonine.md §10).
    #[arg(long, value_enum)]
    pub theory: Option<crate::cli::theory::TheoryKind>,
    /// Level of the Sonine expansion (overrides the plan's `sonine_level`; needs the Sonine theory).
    #[arg(long, value_enum)]
    pub sonine_level: Option<crate::cli::theory::LevelArg>,
    /// Galerkin theory: number of rotational temperatures K, in [6, 64] (default 20, 12 at
    /// E = 0; overrides the plan's `galerkin_spin_nodes`). Only with the Galerkin theory.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::cli::whole_number::<usize>)]
    pub galerkin_spin_nodes: Option<usize>,
    /// Galerkin theory: P, translational temperatures minus one, in [2, 6] (default 5, 3 at
    /// E = 0; overrides `galerkin_laguerre`). Only with the Galerkin theory.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::cli::whole_number::<usize>)]
    pub galerkin_laguerre: Option<usize>,
    /// Galerkin theory: decades of rotational temperatures, in [1, 8] (default 3; overrides
    /// `galerkin_decades`). Only with the Galerkin theory.
    #[arg(long, allow_hyphen_values = true)]
    pub galerkin_decades: Option<f64>,
    /// Galerkin theory: orientation levels E, 0 or 1 (default 1, galerkin.md §17, §21: within
    /// 1-2 % of DSMC, 0.40-0.44 CPU-s a point, an hcs call with its host; 0 is 4-10 ms an
    /// impurity point but 3-21 % high (not_converged) next to the
    /// rotational runaway; overrides `galerkin_orientation`; derivations/galerkin.md §8). Only
    /// with the Galerkin theory. An output written by a plan without E before the default
    /// became 1 holds E = 0 points: resume it with `galerkin_orientation = 0`.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::cli::whole_number::<usize>)]
    pub galerkin_orientation: Option<usize>,
    /// 2 (hard disks) or 3 (spheres) for every point, over the plan's base scene (a plan's own
    /// `physics.dimension` wins where it sets one).
    #[arg(long, value_name = "2|3", allow_hyphen_values = true)]
    pub dimension: Option<u32>,
    /// Test hook: sleep this many milliseconds before each point.
    #[arg(long, hide = true, default_value_t = 0)]
    pub test_delay_ms: u64,
}

/// Run `roughgas batch`.
pub fn run(args: &BatchArgs) -> crate::Result<()> {
    let shard: Shard = match &args.shard {
        Some(s) => s.parse()?,
        None => Shard::ALL,
    };
    if args.threads > 4096 {
        return Err(crate::Error::invalid(
            "--threads",
            args.threads,
            "0 (one per core) to 4096",
        ));
    }
    let theory = crate::batch::plan::TheoryOverride {
        theory: match args.theory {
            None => None,
            Some(crate::cli::theory::TheoryKind::Maxwellian) => {
                Some(crate::batch::plan::TheoryName::Maxwellian)
            }
            Some(crate::cli::theory::TheoryKind::Sonine) => {
                Some(crate::batch::plan::TheoryName::Sonine)
            }
            Some(crate::cli::theory::TheoryKind::Galerkin) => {
                Some(crate::batch::plan::TheoryName::Galerkin)
            }
        },
        level: args.sonine_level.map(Into::into),
        dimension: args.dimension,
        galerkin: (
            args.galerkin_spin_nodes,
            args.galerkin_laguerre,
            args.galerkin_decades,
            args.galerkin_orientation,
        ),
    };
    // the builder names the whole range of K and P in one message, flag or plan key
    let plan = Plan::load_with(&args.plan, theory)?;
    let out = match (&args.out, &plan.output) {
        (Some(o), _) => o.clone(),
        (None, Some(o)) if shard == Shard::ALL => o.clone(),
        (None, o) => {
            let base = o.clone().unwrap_or_else(|| args.plan.with_extension(""));
            let stem = base.with_extension("").display().to_string();
            if shard == Shard::ALL {
                PathBuf::from(format!("{stem}.jsonl"))
            } else {
                PathBuf::from(format!("{stem}.shard-{}-of-{}.jsonl", shard.k, shard.n))
            }
        }
    };
    // the output is appended to: never the plan itself (`batch p.toml --out p.toml` appended
    // JSON lines to the plan)
    let same = |a: &std::path::Path, b: &std::path::Path| matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y);
    if same(&out, &args.plan) {
        return Err(crate::Error::InvalidInput(format!(
            "{}: the output is the plan file itself ({}); name another file",
            out.display(),
            match (&args.out, &plan.output) {
                (Some(_), _) => "--out",
                (None, Some(_)) => "the plan's `output`",
                (None, None) => "the default output PLAN.jsonl",
            }
        )));
    }
    let opts = BatchOptions {
        out: out.clone(),
        shard,
        threads: args.threads,
        retry_errors: args.retry_errors,
        quiet: args.quiet,
        delay: Duration::from_millis(args.test_delay_ms),
    };
    let s = run_plan(&plan, &opts)?;
    if s.interrupted {
        // exit status 3 (main): every finished point is in the output, the rest resumes
        eprintln!(
            "roughgas: interrupted: {} of {} of this shard are in {}; rerun the same command to resume",
            s.already_done + s.ran,
            crate::io::format::count(s.in_shard, "point"),
            out.display()
        );
        return Ok(());
    }
    if !args.quiet {
        eprintln!(
            "batch: done: {} ran ({}), {} total in {}",
            crate::io::format::count(s.ran, "point"),
            crate::io::format::count(s.errors, "error"),
            s.already_done + s.ran,
            out.display()
        );
    }
    Ok(())
}
