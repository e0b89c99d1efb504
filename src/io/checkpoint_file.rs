//! Framing of binary checkpoint files (shared by DSMC's `dsmc/checkpoint.rs` and MD's
//! `md/checkpoint.rs`): an 8-byte magic whose last byte is the format version, a little-endian body with
//! floats stored as their bit patterns (so a resumed run is bit-identical), an FNV-1a checksum
//! of everything before it, and an 8-byte end marker. Written atomically (temp file + rename).
//!
//! Reading tells apart a file of another kind, another format version, a truncated file and an
//! altered one, each with its own message naming the file.

use crate::{Error, Result};
use std::path::Path;

/// FNV-1a over `b`: any flipped bit or byte changes it.
pub fn checksum(b: &[u8]) -> u64 {
    b.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &x| {
        (h ^ x as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The kind of a checkpoint file: its magic `prefix` (7 bytes) + version byte and end marker.
#[derive(Debug, Clone, Copy)]
pub struct Kind {
    /// What the file holds, for messages (`"DSMC"`).
    pub name: &'static str,
    /// First 7 bytes of the magic.
    pub prefix: &'static [u8; 7],
    /// Format version (8th byte of the magic, an ASCII digit).
    pub version: u8,
    /// End marker.
    pub end: &'static [u8; 8],
}

/// Little-endian writer of a checkpoint body.
#[derive(Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    /// A body starting with the magic of `kind`.
    pub fn new(kind: &Kind) -> Self {
        let mut w = Writer(Vec::new());
        w.0.extend_from_slice(kind.prefix);
        w.0.push(kind.version);
        w
    }
    /// One byte.
    pub fn u8(&mut self, x: u8) {
        self.0.push(x);
    }
    /// A 32-bit word.
    pub fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    /// A 64-bit word.
    pub fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    /// A float, as its bit pattern.
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    /// Length-prefixed bytes.
    pub fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.extend_from_slice(b);
    }
    /// An optional string.
    pub fn opt_str(&mut self, s: &Option<String>) {
        match s {
            None => self.u8(0),
            Some(s) => {
                self.u8(1);
                self.bytes(s.as_bytes());
            }
        }
    }
    /// Append checksum and end marker and write the file atomically.
    pub fn commit(mut self, path: &Path, kind: &Kind) -> Result<()> {
        let sum = checksum(&self.0);
        self.u64(sum);
        self.0.extend_from_slice(kind.end);
        crate::io::write_atomic(path, &self.0)
    }
}

/// Reader of a checkpoint body; every read is bounds-checked.
pub struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
    /// The file, for messages.
    pub path: &'a Path,
}

/// An `InvalidInput` error (exit 2) saying the checkpoint at `path` is corrupt and why.
pub fn corrupt(path: &Path, what: &str) -> Error {
    Error::InvalidInput(format!(
        "--resume {}: checkpoint is corrupt ({what})",
        path.display()
    ))
}

/// Read `path` and check its framing: kind and version, completeness, checksum. Returns the
/// body after the magic, without checksum and end marker.
pub fn read(path: &Path, kind: &Kind) -> Result<Vec<u8>> {
    let b = std::fs::read(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => Error::InvalidInput(format!(
            "--resume {}: no such checkpoint file",
            path.display()
        )),
        _ => Error::io(path, e),
    })?;
    // every refusal names the flag that gave the file (README: exit status 2 names the flag)
    let bad = |what: String| Error::InvalidInput(format!("--resume {}: {what}", path.display()));
    if b.len() < 8 || &b[..7] != kind.prefix {
        return Err(bad(format!(
            "not a roughgas {} checkpoint (wrong magic: the file starts with {:?})",
            kind.name,
            String::from_utf8_lossy(&b[..b.len().min(8)])
        )));
    }
    if b[7] != kind.version {
        return Err(bad(format!(
            "{} checkpoint format version {}, this build reads version {}: resume it with the roughgas version that wrote it",
            kind.name,
            b[7] as char,
            kind.version as char
        )));
    }
    if b.len() < 24 || &b[b.len() - 8..] != kind.end {
        return Err(bad(format!(
            "{} checkpoint is truncated ({} bytes, no end marker): it was not written completely",
            kind.name,
            b.len()
        )));
    }
    let body = b.len() - 16;
    let stored = u64::from_le_bytes(b[body..body + 8].try_into().expect("8 bytes"));
    if checksum(&b[..body]) != stored {
        return Err(corrupt(
            path,
            "checksum mismatch: the file was altered or damaged",
        ));
    }
    Ok(b[8..body].to_vec())
}

impl<'a> Reader<'a> {
    /// A reader of `body` (from [`read`]).
    pub fn new(body: &'a [u8], path: &'a Path) -> Self {
        Reader {
            b: body,
            pos: 0,
            path,
        }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        if n > self.b.len() - self.pos {
            return Err(corrupt(self.path, "a record runs past the end"));
        }
        let s = &self.b[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    /// One byte.
    pub fn u8(&mut self) -> Result<u8> {
        Ok(self.take(1)?[0])
    }
    /// A 32-bit word.
    pub fn u32(&mut self) -> Result<u32> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    /// A 64-bit word.
    pub fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    /// A float from its bit pattern.
    pub fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_bits(self.u64()?))
    }
    /// A count, at most `max` (named `what` in the error).
    pub fn len(&mut self, max: usize, what: &str) -> Result<usize> {
        let n = self.u64()?;
        if n > max as u64 {
            return Err(corrupt(self.path, &format!("{what} {n} > {max}")));
        }
        Ok(n as usize)
    }
    /// Length-prefixed bytes.
    pub fn bytes(&mut self) -> Result<&'a [u8]> {
        let n = self.len(self.b.len() - self.pos, "length")?;
        self.take(n)
    }
    /// An optional string.
    pub fn opt_str(&mut self) -> Result<Option<String>> {
        Ok(match self.u8()? {
            0 => None,
            _ => Some(String::from_utf8_lossy(self.bytes()?).into_owned()),
        })
    }
    /// Every byte consumed (else the file has trailing data).
    pub fn finish(&self) -> Result<()> {
        if self.pos != self.b.len() {
            return Err(corrupt(self.path, "trailing data"));
        }
        Ok(())
    }
}

/// Why a checkpoint cannot be resumed, for the refusal message: the first value that differs
/// between what the checkpoint stored (`was`) and this run (`now`), as
/// `path.to.key (checkpoint: v, now: w)`, nested objects followed to the differing leaf, keys
/// in sorted order (serde_json's map; so a changed `--alpha12` reads `pair12.alpha
/// (checkpoint: 0.9, now: 0.5)`). `"a value"` when the two serialise alike.
pub fn first_difference(was: &impl serde::Serialize, now: &impl serde::Serialize) -> String {
    fn walk(prefix: &str, a: &serde_json::Value, b: &serde_json::Value) -> Option<String> {
        if a == b {
            return None;
        }
        if let (Some(oa), Some(ob)) = (a.as_object(), b.as_object()) {
            for (k, va) in oa {
                let vb = ob.get(k.as_str()).unwrap_or(&serde_json::Value::Null);
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                if let Some(d) = walk(&key, va, vb) {
                    return Some(d);
                }
            }
            if let Some((k, vb)) = ob.iter().find(|(k, _)| !oa.contains_key(k.as_str())) {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                return Some(format!("{key} (checkpoint: none, now: {vb})"));
            }
        }
        let key = if prefix.is_empty() { "value" } else { prefix };
        Some(format!("{key} (checkpoint: {a}, now: {b})"))
    }
    let va = serde_json::to_value(was).unwrap_or_default();
    let vb = serde_json::to_value(now).unwrap_or_default();
    walk("", &va, &vb).unwrap_or_else(|| "a value".into())
}

#[cfg(test)]
mod difference_tests {
    use super::first_difference;
    use serde_json::json;

    #[test]
    fn names_the_first_differing_leaf_with_both_values() {
        let was = json!({"host": {"kappa": 0.4}, "pair12": {"alpha": 0.9, "beta": -0.5}});
        let now = json!({"host": {"kappa": 0.4}, "pair12": {"alpha": 0.5, "beta": -0.5}});
        assert_eq!(
            first_difference(&was, &now),
            "pair12.alpha (checkpoint: 0.9, now: 0.5)"
        );
        let added = json!({"host": {"kappa": 0.4}, "pair12": {"alpha": 0.9, "beta": -0.5}, "x": 1});
        assert_eq!(
            first_difference(&was, &added),
            "x (checkpoint: none, now: 1)"
        );
        assert_eq!(first_difference(&was, &was), "a value");
        assert_eq!(
            first_difference(&json!(1), &json!(2)),
            "value (checkpoint: 1, now: 2)"
        );
    }
}
