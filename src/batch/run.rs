//! Run a plan: skip finished points, run the rest in parallel, append one line per point.
//!
//! Ctrl-C / SIGTERM ([`crate::interrupt`]): no new point starts; points already running finish
//! (DSMC/MD stop at their next safe point; a result marked `"interrupted": true` is not written,
//! so that point runs again on resume). Every line already written stays intact.

use super::log::{self, Log};
use super::method;
use super::plan::Plan;
use super::point::Point;
use super::shard::Shard;
use crate::{Error, Result};
use rayon::prelude::*;
use serde_json::{json, Value};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// How to run a plan.
#[derive(Debug, Clone)]
pub struct BatchOptions {
    /// The JSON-lines output (appended to; finished points in it are skipped).
    pub out: PathBuf,
    /// Which points to run.
    pub shard: Shard,
    /// Worker threads (0: rayon's default, one per core).
    pub threads: usize,
    /// Rerun points whose line says `"status": "error"`.
    pub retry_errors: bool,
    /// No progress bar, no summary on stderr.
    pub quiet: bool,
    /// Test hook: sleep this long before each point (makes interruption tests deterministic).
    pub delay: Duration,
}

/// What a run did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BatchSummary {
    /// Points of the plan in this shard.
    pub in_shard: usize,
    /// Of those, already finished in the output before this run.
    pub already_done: usize,
    /// Finished in this run (lines written).
    pub ran: usize,
    /// Of `ran`, lines with `"status": "error"`.
    pub errors: usize,
    /// True if a signal stopped the run before every point was done.
    pub interrupted: bool,
}

/// Refuse an output that holds results of another plan: lines whose key is not a point of
/// `plan` (a changed plan rerun into the same `--out` would otherwise keep the old plan's lines
/// silently). Lines of points that are still in the plan are reused, whatever plan wrote them;
/// the count of those written by a different plan (`"plan"` hash) is returned for a warning.
pub fn check_output_belongs(plan: &Plan, out: &std::path::Path) -> Result<usize> {
    let (lines, _) = log::read(out)?;
    let keys: std::collections::HashSet<&str> =
        plan.points.iter().map(|p| p.key.as_str()).collect();
    let hash = plan.hash();
    let mut foreign = 0;
    let mut foreign_galerkin = 0;
    let mut other_plan = 0;
    for l in &lines {
        if !keys.contains(l.value["key"].as_str().unwrap_or_default()) {
            foreign += 1;
            foreign_galerkin += usize::from(l.value["theory"].as_str() == Some("galerkin"));
        } else if l
            .value
            .get("plan")
            .and_then(Value::as_str)
            .is_some_and(|h| h != hash)
        {
            other_plan += 1;
        }
    }
    if foreign > 0 {
        // Galerkin lines of a plan whose ladder is E >= 1: most likely written with the default
        // before it became E = 1 (galerkin.md eq. 17.1), i.e. E = 0 results
        let e1 = plan
            .points
            .iter()
            .any(|p| p.galerkin.is_some_and(|l| l[1].orientation > 0));
        let hint = if foreign_galerkin > 0 && e1 {
            format!(
                "; {foreign_galerkin} of them are Galerkin results: if the plan names no \
                 galerkin_orientation and they were written before its default became 1, they are \
                 E = 0 results, and the plan with `galerkin_orientation = 0` resumes them"
            )
        } else {
            String::new()
        };
        return Err(Error::invalid(
            "--out",
            out.display(),
            format!(
                "an output of this plan: {foreign} of its {} lines are results of points that are \
                 not in this plan (another plan, or an earlier version of this one, wrote them); \
                 write to a new --out, or move the old file away{hint}",
                lines.len()
            ),
        ));
    }
    Ok(other_plan)
}

/// One output line for a finished point.
fn line(point: &Point, plan_hash: &str, outcome: &Result<Value>, seconds: f64) -> Value {
    let (status, result, error) = match outcome {
        Ok(v) => ("ok", v.clone(), Value::Null),
        Err(e) => ("error", Value::Null, Value::from(e.to_string())),
    };
    json!({
        "key": point.key,
        "index": point.index,
        "method": point.method.name(),
        "theory": (point.method == super::point::Method::Theory).then(|| point.theory_name()),
        "point": point.label,
        "status": status,
        "result": result,
        "error": error,
        "wall_seconds": seconds,
        "plan": plan_hash,
        "provenance": method::provenance(point),
    })
}

/// Run `plan` (or its shard) into `opts.out`.
pub fn run_plan(plan: &Plan, opts: &BatchOptions) -> Result<BatchSummary> {
    crate::io::check_output_path(&opts.out, "--out")?;
    let other_plan = check_output_belongs(plan, &opts.out)?;
    if other_plan > 0 && !opts.quiet {
        eprintln!(
            "batch: warning: {other_plan} results in {} were written by another version of this plan; their points are unchanged, so they are kept",
            opts.out.display()
        );
    }
    let scan = log::scan(&opts.out, opts.retry_errors)?;
    let mine: Vec<&Point> = plan
        .points
        .iter()
        .filter(|p| opts.shard.contains(p.index))
        .collect();
    let pending: Vec<&Point> = mine
        .iter()
        .copied()
        .filter(|p| !scan.done.contains(&p.key))
        .collect();
    let mut summary = BatchSummary {
        in_shard: mine.len(),
        already_done: mine.len() - pending.len(),
        ..Default::default()
    };
    if !opts.quiet {
        announce(opts, &summary, &scan, pending.len());
    }
    if pending.is_empty() && !scan.torn {
        return Ok(summary);
    }
    let log = Log::open(&opts.out, &scan)?;
    (summary.ran, summary.errors) = run_pending(&pending, log, &plan.hash(), opts)?;
    summary.interrupted = summary.already_done + summary.ran < summary.in_shard;
    Ok(summary)
}

/// The opening summary line on stderr: points in the shard, already done, to run, and what
/// the scan of the output repaired or ignored.
fn announce(opts: &BatchOptions, summary: &BatchSummary, scan: &log::Scan, pending: usize) {
    // the whole plan (no --shard) is not called "shard 0/1"
    let shard = if opts.shard.n > 1 {
        format!(" in shard {}/{}", opts.shard.k, opts.shard.n)
    } else {
        String::new()
    };
    eprintln!(
        "batch: {}{shard}, {} already in {}, {} to run{}",
        crate::io::format::count(summary.in_shard, "point"),
        summary.already_done,
        opts.out.display(),
        pending,
        if scan.torn {
            " (cut an incomplete last line)"
        } else {
            ""
        }
    );
    if scan.bad > 0 {
        eprintln!(
            "batch: warning: {} in {} ignored",
            crate::io::format::count(scan.bad, "unreadable line"),
            opts.out.display()
        );
    }
}

/// Run the `pending` points in parallel (one point per worker at a time, `opts.threads`
/// workers), appending each finished point's line to `log`; stops starting points on a signal,
/// on an interrupted result (not written, so it reruns on resume) or on a write error (returned).
/// Returns the lines written and how many of them record an error.
fn run_pending(
    pending: &[&Point],
    log: Log,
    plan_hash: &str,
    opts: &BatchOptions,
) -> Result<(usize, usize)> {
    let log = Mutex::new(log);
    crate::interrupt::install();
    let pb = crate::io::progress_bar(pending.len() as u64, "batch", opts.quiet);
    let ran = AtomicUsize::new(0);
    let errors = AtomicUsize::new(0);
    let stopped = AtomicBool::new(false);
    let write_error: Mutex<Option<Error>> = Mutex::new(None);
    let work = |p: &&Point| {
        if crate::interrupt::requested() || stopped.load(Ordering::Relaxed) {
            stopped.store(true, Ordering::Relaxed);
            return;
        }
        if !opts.delay.is_zero() {
            std::thread::sleep(opts.delay);
        }
        let t0 = Instant::now();
        let outcome = method::compute(p);
        if let Ok(v) = &outcome {
            if v.get("interrupted").and_then(Value::as_bool) == Some(true) {
                stopped.store(true, Ordering::Relaxed);
                return;
            }
        }
        let l = line(p, plan_hash, &outcome, t0.elapsed().as_secs_f64());
        let mut guard = log.lock().unwrap_or_else(|e| e.into_inner());
        match guard.append(&l) {
            Ok(()) => {
                ran.fetch_add(1, Ordering::Relaxed);
                if outcome.is_err() {
                    errors.fetch_add(1, Ordering::Relaxed);
                }
                pb.inc(1);
            }
            Err(e) => {
                stopped.store(true, Ordering::Relaxed);
                write_error
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .get_or_insert(e);
            }
        }
    };
    let go = || pending.par_iter().with_max_len(1).for_each(work);
    if opts.threads > 0 {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(opts.threads)
            .build()
            .map_err(|e| Error::InvalidInput(format!("--threads {}: {e}", opts.threads)))?;
        pool.install(go);
    } else {
        go();
    }
    pb.finish_and_clear();
    if let Some(e) = write_error.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e);
    }
    Ok((ran.into_inner(), errors.into_inner()))
}
