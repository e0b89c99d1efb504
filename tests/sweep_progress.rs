//! `roughgas sweep` draws a progress bar on a terminal only: piped (as here) its stderr stays
//! empty, with or without `--quiet`, and the CSV does not depend on `--quiet` (the flag is not
//! in the provenance's reproduce line: it changes no number).

use std::process::Command;

fn sweep(extra: &[&str]) -> (String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args([
            "sweep",
            "--vary",
            "size-ratio",
            "--from",
            "0.5",
            "--to",
            "2",
        ])
        .args(["--points", "40000", "--mass-law", "equal-density"])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn piped_sweep_is_silent_and_quiet_changes_no_output() {
    // 40000 points: two chunks of the Maxwellian sweep, so the bar would move twice
    let (plain, err) = sweep(&[]);
    assert_eq!(err, "", "a piped sweep writes nothing to stderr");
    let (quiet, err_q) = sweep(&["--quiet"]);
    assert_eq!(err_q, "");
    assert_eq!(plain, quiet, "--quiet changes the CSV");
    assert!(!plain.lines().next().unwrap().contains("--quiet"));
}
