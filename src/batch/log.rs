//! The batch output: JSON lines, append-only.
//!
//! Why append-only is safe with resume (and why it does not go through `AtomicFile`): a result
//! line is written with one `write` of the whole line plus its `\n`, then `fsync`ed before the
//! next point is reported done. A crash or kill can therefore leave at most one incomplete line,
//! always the last one and always without its final `\n`. On resume, [`scan`] counts a point as
//! finished only if its line is complete (ends in `\n`) and parses as JSON with a `key`; a torn
//! tail is cut off before anything is appended, so new lines never merge with a fragment.
//! Finished lines are never rewritten, so nothing already computed can be lost; an atomic
//! rewrite of the whole file per point would cost O(points^2) I/O for the same guarantee.
//! One writer per file: shards of a plan write separate files (joined by `roughgas merge`,
//! which does write atomically).

use crate::{Error, Result};
use serde_json::Value;
use std::collections::HashSet;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What an existing output file holds.
#[derive(Debug, Default, Clone)]
pub struct Scan {
    /// Keys of finished points.
    pub done: HashSet<String>,
    /// Complete, parseable lines (including ones counted as not done, e.g. errors with retry).
    pub lines: usize,
    /// Byte length of the complete part (where a torn tail, if any, starts).
    pub complete_len: u64,
    /// True if the file ends in an incomplete line.
    pub torn: bool,
    /// Complete lines that are not valid result lines (ignored, reported).
    pub bad: usize,
}

/// A complete result line: parsed, and its exact bytes (without `\n`). Copy the bytes, never
/// re-serialise the value: serde_json's default float parsing may be off by one ulp.
#[derive(Debug, Clone)]
pub struct Line {
    /// Parsed (has a string `key`).
    pub value: Value,
    /// The line as written.
    pub raw: Vec<u8>,
}

/// Parse the complete lines of a JSON-lines file (missing file: empty).
pub fn read(path: &Path) -> Result<(Vec<Line>, Scan)> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Ok((Vec::new(), Scan::default()))
        }
        Err(e) => return Err(Error::io(path, e)),
    };
    let complete_len = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let mut scan = Scan {
        complete_len: complete_len as u64,
        torn: complete_len < bytes.len(),
        ..Default::default()
    };
    let mut values = Vec::new();
    for line in bytes[..complete_len].split(|&b| b == b'\n') {
        if line.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        match serde_json::from_slice::<Value>(line) {
            Ok(v) if v.get("key").and_then(Value::as_str).is_some() => {
                scan.lines += 1;
                values.push(Line {
                    value: v,
                    raw: line.to_vec(),
                });
            }
            _ => scan.bad += 1,
        }
    }
    Ok((values, scan))
}

/// Which points of an existing output are finished (`retry_errors`: error lines are not).
pub fn scan(path: &Path, retry_errors: bool) -> Result<Scan> {
    let (values, mut scan) = read(path)?;
    for Line { value: v, .. } in values {
        if retry_errors && v.get("status").and_then(Value::as_str) == Some("error") {
            continue;
        }
        if let Some(k) = v.get("key").and_then(Value::as_str) {
            scan.done.insert(k.to_string());
        }
    }
    Ok(scan)
}

/// An output file open for appending result lines.
pub struct Log {
    path: PathBuf,
    file: File,
}

impl Log {
    /// Open (creating if needed) for appending, first cutting off a torn tail found by `scan`.
    pub fn open(path: &Path, scan: &Scan) -> Result<Log> {
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        if scan.torn {
            file.set_len(scan.complete_len)
                .map_err(|e| Error::io(path, e))?;
            file.sync_all().map_err(|e| Error::io(path, e))?;
        }
        Ok(Log {
            path: path.to_path_buf(),
            file,
        })
    }

    /// Append one line (one write, then fsync).
    pub fn append(&mut self, v: &Value) -> Result<()> {
        let mut line = serde_json::to_vec(v)?;
        line.push(b'\n');
        self.file
            .write_all(&line)
            .map_err(|e| Error::io(&self.path, e))?;
        self.file.sync_data().map_err(|e| Error::io(&self.path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn torn_tail_is_ignored_then_cut_before_appending() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.jsonl");
        std::fs::write(&p, "{\"key\":\"a\",\"status\":\"ok\"}\n{\"key\":\"b\",\"status\":\"error\"}\n{\"key\":\"c\",\"sta").unwrap();
        let s = scan(&p, false).unwrap();
        assert!(s.torn);
        assert_eq!(s.done, ["a", "b"].iter().map(|s| s.to_string()).collect());
        assert_eq!(scan(&p, true).unwrap().done.len(), 1);
        let mut log = Log::open(&p, &s).unwrap();
        log.append(&json!({"key": "c", "status": "ok"})).unwrap();
        drop(log);
        let s2 = scan(&p, false).unwrap();
        assert!(!s2.torn);
        assert_eq!((s2.lines, s2.bad, s2.done.len()), (3, 0, 3));
    }

    #[test]
    fn missing_file_is_empty_and_not_created_by_scanning() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("none.jsonl");
        assert_eq!(scan(&p, false).unwrap().lines, 0);
        assert!(!p.exists());
    }
}
