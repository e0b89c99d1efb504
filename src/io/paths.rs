//! Check an output path before any work starts, so a typo in `--out` fails in a millisecond
//! with exit status 2 (naming the flag), not after an hour of simulation with an I/O error.

use crate::error::{Error, Result};
use std::path::Path;

/// `out` must be a file path (not empty, not a folder) in an existing folder; `flag` names it.
pub fn check_output_path(out: &Path, flag: &str) -> Result<()> {
    if out.as_os_str().is_empty() || out.is_dir() || out.file_name().is_none() {
        return Err(Error::invalid(
            flag,
            out.display(),
            "a file path (not a folder)",
        ));
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        if !dir.is_dir() {
            return Err(Error::invalid(
                flag,
                out.display(),
                "a path in an existing folder",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_and_missing_parents_are_rejected_naming_the_flag() {
        let dir = tempfile::tempdir().unwrap();
        assert!(check_output_path(&dir.path().join("x.csv"), "--out").is_ok());
        for bad in [
            dir.path().to_path_buf(),
            dir.path().join("no/x.csv"),
            "".into(),
            "..".into(),
        ] {
            let e = check_output_path(&bad, "--series").unwrap_err();
            assert!(e.is_usage() && e.to_string().contains("--series"), "{e}");
        }
    }
}
