//! What a user types is what an error names, and DSMC and MD agree on a shared flag's range
//! (the lead's round-12 fixes).
//!
//! * `md --sample-interval 0` (the flag `md --help` shows) was refused naming `--sample-every`,
//!   a hidden alias the user never typed; a scene's `md.sample_interval = 0` likewise named
//!   `md.sample_every`.
//! * `--target-stderr 1` was accepted by `md` ((0, 1]) and refused by `dsmc` ((0, 1)).

use std::process::Command;

fn run(args: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(args)
        .output()
        .expect("run roughgas");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn md_sample_interval_errors_name_the_flag_and_key_shown_in_help() {
    for flag in ["--sample-interval", "--sample-every"] {
        let (code, err) = run(&["md", flag, "0", "--quiet"]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("`--sample-interval`"), "{flag}: {err}");
        assert!(!err.contains("sample-every"), "{flag}: {err}");
    }
    let dir = std::env::temp_dir().join(format!("roughgas-lead-md-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("s.toml");
    std::fs::write(&scene, "[md]\nsample_interval = 0\n").unwrap();
    let (code, err) = run(&["md", "--scene", scene.to_str().unwrap(), "--quiet"]);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`md.sample_interval`"), "{err}");
}

#[test]
fn dsmc_and_md_refuse_the_same_target_stderr() {
    for value in ["1", "0", "-0.1", "1.5"] {
        let mut messages = Vec::new();
        for cmd in ["dsmc", "md"] {
            let (code, err) = run(&[
                cmd,
                "--until-stationary",
                "--target-stderr",
                value,
                "--quiet",
            ]);
            assert_eq!(code, 2, "{cmd} --target-stderr {value}: {err}");
            assert!(
                err.contains("`--target-stderr`") && err.contains("(0, 1)"),
                "{cmd}: {err}"
            );
            messages.push(err);
        }
        assert_eq!(messages[0], messages[1], "--target-stderr {value}");
    }
}
