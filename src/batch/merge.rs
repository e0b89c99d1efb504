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
}

/// Merge `inputs` into `out`.
pub fn merge(out: &Path, inputs: &[&Path]) -> Result<MergeSummary> {
    super::run::check_output_path(out, "OUT")?;
    let mut by_key: BTreeMap<String, Value> = BTreeMap::new();
    let mut s = MergeSummary::default();
    for input in inputs {
        if !input.is_file() {
            return Err(Error::InvalidInput(format!(
                "{}: no such shard output file",
                input.display()
            )));
        }
        let (values, scan) = log::read(input)?;
        s.read += values.len();
        s.torn += usize::from(scan.torn);
        s.bad += scan.bad;
        for v in values {
            let key = v["key"].as_str().unwrap_or_default().to_string();
            let ok = |x: &Value| x.get("status").and_then(Value::as_str) == Some("ok");
            match by_key.get(&key) {
                Some(old) if ok(old) || !ok(&v) => {}
                _ => {
                    by_key.insert(key, v);
                }
            }
        }
    }
    let mut lines: Vec<(u64, String, Value)> = by_key
        .into_iter()
        .map(|(k, v)| {
            (
                v.get("index").and_then(Value::as_u64).unwrap_or(u64::MAX),
                k,
                v,
            )
        })
        .collect();
    lines.sort_by(|a, b| (a.0, &a.1).cmp(&(b.0, &b.1)));
    let mut text = Vec::new();
    for (_, _, v) in &lines {
        serde_json::to_writer(&mut text, v)?;
        text.push(b'\n');
    }
    write_atomic(out, &text)?;
    s.written = lines.len();
    Ok(s)
}
