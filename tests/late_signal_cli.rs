//! A signal that arrives after a command's output is whole stops nothing (README "Exit
//! status"): `figure` said so since newuser23; `dsmc`, `md` (one run and `--zero-density`'s
//! pair) and `sweep` exited 3, the "interrupted" exit, with a whole report marked
//! `"interrupted": false` (or a CSV without its `# interrupted` line) and not a word of why.
//! The window between a run's last look at the flag and the process exit is too narrow for a
//! real signal: `ROUGHGAS_TEST_SIGNAL_AFTER_WRITE` raises the flag there
//! (`cli::whole_despite_late_signal`).

mod common;

use common::cli::{output, roughgas};

const LINE: &str = "nothing was stopped (exit status 0)";

#[test]
fn a_signal_after_a_whole_output_stops_nothing_and_says_so() {
    let cases: [(&[&str], &str); 4] = [
        (
            &[
                "dsmc",
                "--hosts",
                "200",
                "--impurities",
                "20",
                "--collisions-per-particle",
                "5",
                "--replicas",
                "1",
                "--json",
            ],
            "the run had finished: its report is complete",
        ),
        (
            &[
                "md",
                "--hosts",
                "200",
                "--impurities",
                "4",
                "--collisions-per-particle",
                "5",
                "--json",
            ],
            "the run had finished: its report is complete",
        ),
        (
            &[
                "md",
                "--hosts",
                "300",
                "--impurities",
                "10",
                "--collisions-per-particle",
                "5",
                "--zero-density",
                "0.005",
                "--json",
            ],
            "both runs had finished: the report is complete",
        ),
        (
            &[
                "sweep", "--vary", "alpha", "--from", "0.5", "--to", "1", "--points", "11",
            ],
            "every point was written: the CSV is complete",
        ),
    ];
    for (args, what) in cases {
        let late = output(
            roughgas()
                .args(args)
                .arg("--quiet")
                .env("ROUGHGAS_TEST_SIGNAL_AFTER_WRITE", "1"),
        );
        assert_eq!(late.code, 0, "{args:?}: {}", late.stderr);
        assert!(
            late.stderr
                .contains(&format!("a signal came after {what}, {LINE}")),
            "{args:?}: {}",
            late.stderr
        );
        // the output is the same whole output as without the late signal
        let plain = output(roughgas().args(args).arg("--quiet"));
        assert_eq!(plain.code, 0, "{args:?}: {}", plain.stderr);
        assert!(!plain.stderr.contains("a signal came"), "{}", plain.stderr);
        if args[0] == "sweep" {
            assert_eq!(late.stdout, plain.stdout, "{args:?}");
            assert!(!late.stdout.contains("# interrupted"), "{}", late.stdout);
            assert_eq!(
                late.stdout.lines().filter(|l| !l.starts_with('#')).count(),
                12
            );
        } else {
            let v: serde_json::Value = serde_json::from_str(&late.stdout).unwrap();
            let runs = match v.get("runs") {
                Some(r) => r.as_array().unwrap().clone(),
                None => vec![v.clone()],
            };
            assert_eq!(
                runs.len(),
                if args.contains(&"--zero-density") {
                    2
                } else {
                    1
                }
            );
            for r in runs {
                assert_eq!(r["interrupted"], false, "{args:?}");
            }
        }
    }
}
