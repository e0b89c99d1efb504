//! `roughgas merge OUT SHARD...`: join shard outputs into one file, one line per point key
//! (a finished `ok` line wins over an `error` line of the same key, else the first seen), sorted
//! by plan index then key, written atomically (temporary file, then rename).

use super::log;
use crate::io::write_atomic;
use crate::{Error, Result};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// What a merge did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MergeSummary {
    /// Lines read (complete, valid) over all inputs.
    pub read: usize,
    /// Lines written (distinct keys).
    pub written: usize,
    /// Inputs that ended in an incomplete line (ignored).
    pub torn: usize,
    /// Invalid complete lines (ignored).
    pub bad: usize,
    /// The distinct `"plan"` hashes of the lines read (more than one: the inputs mix plans).
    pub plans: std::collections::BTreeSet<String>,
}

/// Merge `inputs` into `out`.
pub fn merge(out: &Path, inputs: &[&Path]) -> Result<MergeSummary> {
    crate::io::check_output_path(out, "OUT")?;
    // OUT is replaced: refuse to replace a file that is not a batch output (`merge p.toml
    // p.shard-0-of-2.jsonl` overwrote the plan)
    let ok = |x: &Value| x.get("status").and_then(Value::as_str) == Some("ok");
    let key_of = |x: &Value| x["key"].as_str().unwrap_or_default().to_string();
    // the points of an existing OUT (key, finished), checked against the merge below
    let mut existing: Vec<(String, bool)> = Vec::new();
    if out.is_file() && std::fs::metadata(out).is_ok_and(|m| m.len() > 0) {
        let (lines, _) = log::read(out)?;
        if lines.is_empty() {
            return Err(Error::InvalidInput(format!(
                "OUT {}: exists and is not a batch output (no result lines); merge replaces OUT, \
                 so it refuses to overwrite it: name a new file (`roughgas merge OUT.jsonl SHARD.jsonl...`)",
                out.display()
            )));
        }
        existing = lines
            .iter()
            .map(|l| (key_of(&l.value), ok(&l.value)))
            .collect();
    }
    let mut by_key: BTreeMap<String, log::Line> = BTreeMap::new();
    let mut s = MergeSummary::default();
    for input in inputs {
        if !input.is_file() {
            return Err(Error::InvalidInput(format!(
                "{}: no such shard output file",
                input.display()
            )));
        }
        let (lines, scan) = log::read(input)?;
        if lines.is_empty() && (scan.bad > 0 || scan.torn) {
            return Err(Error::InvalidInput(format!(
                "{}: not a batch output (no result lines; the inputs of merge are the \
                 JSON-lines files written by `roughgas batch --shard K/N`, not the plan)",
                input.display()
            )));
        }
        for l in &lines {
            if let Some(h) = l.value.get("plan").and_then(Value::as_str) {
                s.plans.insert(h.to_string());
            }
        }
        s.read += lines.len();
        s.torn += usize::from(scan.torn);
        s.bad += scan.bad;
        for l in lines {
            let key = key_of(&l.value);
            match by_key.get(&key) {
                Some(old) if ok(&old.value) || !ok(&l.value) => {}
                _ => {
                    by_key.insert(key, l);
                }
            }
        }
    }
    let index = |l: &log::Line| {
        l.value
            .get("index")
            .and_then(Value::as_u64)
            .unwrap_or(u64::MAX)
    };
    if by_key.is_empty() {
        return Err(Error::InvalidInput(format!(
            "nothing to merge: no result lines in {}",
            inputs
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    // An existing OUT is replaced only by a merge that keeps every point of it (README's
    // `roughgas merge fig2.jsonl fig2.shard-*-of-8.jsonl` run again): `merge a.jsonl b.jsonl`
    // with OUT forgotten replaced the batch output a.jsonl by b's points.
    let lost: Vec<&str> = existing
        .iter()
        .filter(|(k, was_ok)| by_key.get(k).is_none_or(|l| *was_ok && !ok(&l.value)))
        .map(|(k, _)| k.as_str())
        .collect();
    if let Some(first) = lost.first() {
        return Err(Error::InvalidInput(format!(
            "OUT {}: is a batch output holding {} that the inputs do not have, or have only \
             as an error (first: {first}); merge replaces OUT, so it refuses to lose them: name OUT first \
             (`roughgas merge OUT.jsonl SHARD.jsonl...`), add {} to the inputs, or remove it first",
            out.display(),
            crate::io::format::count(lost.len(), "point"),
            out.display()
        )));
    }
    let mut lines: Vec<(u64, String, log::Line)> =
        by_key.into_iter().map(|(k, l)| (index(&l), k, l)).collect();
    lines.sort_by(|a, b| (a.0, &a.1).cmp(&(b.0, &b.1)));
    // Copy each line byte for byte (re-serialising could change a float's last digit).
    let mut text = Vec::new();
    for (_, _, l) in &lines {
        text.extend_from_slice(&l.raw);
        text.push(b'\n');
    }
    write_atomic(out, &text)?;
    s.written = lines.len();
    Ok(s)
}
