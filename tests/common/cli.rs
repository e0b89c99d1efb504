//! Running the `roughgas` binary from an integration test: one place for the spawn, for the
//! success check that shows the command's stderr, and for the CLI's usage-error contract (exit
//! status 2 and a message naming the parameter, README "Exit status").

use std::io::Write;
use std::process::{Command, Output, Stdio};

/// The binary under test.
pub fn roughgas() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roughgas"))
}

/// One finished run: exit code (-1 when killed by a signal), stdout, stderr.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

impl Run {
    fn of(out: Output) -> Run {
        Run {
            code: out.status.code().unwrap_or(-1),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        }
    }

    /// stdout, after checking exit status 0 (else panics showing stderr).
    #[track_caller]
    pub fn ok(self) -> String {
        assert_eq!(self.code, 0, "exit {}: {}", self.code, self.stderr);
        self.stdout
    }

    /// stdout parsed as one JSON document, after checking exit status 0.
    #[track_caller]
    pub fn json(self) -> serde_json::Value {
        let out = self.ok();
        serde_json::from_str(&out).unwrap_or_else(|e| panic!("stdout is not JSON ({e}): {out}"))
    }

    /// stderr, after checking the usage-error contract: exit status 2, nothing on stdout, and
    /// a message naming each of `names`.
    #[track_caller]
    pub fn refused(self, names: &[&str]) -> String {
        assert_eq!(
            self.code, 2,
            "expected exit 2, got {}: {}",
            self.code, self.stderr
        );
        assert!(self.stdout.is_empty(), "stdout on refusal: {}", self.stdout);
        for n in names {
            assert!(
                self.stderr.contains(n),
                "{n:?} not named in: {}",
                self.stderr
            );
        }
        self.stderr
    }
}

/// Run `roughgas args...` to completion.
pub fn run(args: &[&str]) -> Run {
    output(roughgas().args(args))
}

/// Run `roughgas args...`: (exit code, stdout, stderr), for tests that look at all three.
pub fn run_parts(args: &[&str]) -> (i32, String, String) {
    let r = run(args);
    (r.code, r.stdout, r.stderr)
}

/// Run a command built on [`roughgas`] (extra arguments, environment, working folder).
pub fn output(command: &mut Command) -> Run {
    Run::of(command.output().expect("run roughgas"))
}

/// Run `roughgas args...` with `stdin` as its standard input.
pub fn run_with_stdin(args: &[&str], stdin: &str) -> Run {
    let mut child = roughgas()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn roughgas");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    Run::of(child.wait_with_output().expect("wait for roughgas"))
}

/// Run a printed reproduce line with `sh -c` in `dir`, the binary under test first on `PATH`
/// (how a user pastes it into a shell).
pub fn shell(line: &str, dir: &std::path::Path) -> Run {
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_roughgas"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    output(
        Command::new("sh")
            .args(["-c", line])
            .current_dir(dir)
            .env("PATH", path),
    )
}

/// The provenance record of a CSV written by the CLI: its first line, `# provenance: {json}`.
pub fn csv_provenance(csv: &str) -> serde_json::Value {
    let first = csv.lines().next().unwrap_or("");
    let json = first
        .strip_prefix("# provenance: ")
        .unwrap_or_else(|| panic!("no provenance line first: {first}"));
    serde_json::from_str(json).unwrap_or_else(|e| panic!("provenance not JSON ({e}): {json}"))
}

/// The most significant digits of any number in `line` (`20309.354693` has 11, `2.03094e4` 6).
pub fn most_significant_digits(line: &str) -> usize {
    line.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
        .filter(|t| {
            t.chars()
                .next()
                .is_some_and(|c| c.is_ascii_digit() || c == '-')
        })
        .map(|t| {
            let mantissa = t.trim_start_matches('-').split('e').next().unwrap_or("");
            let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
            digits.trim_start_matches('0').len()
        })
        .max()
        .unwrap_or(0)
}

/// A small tracer MD run (400 hosts, 20 tracers, `cpp` collisions per particle), human table,
/// with `extra` flags appended.
pub fn small_md(cpp: &str, extra: &[&str]) -> Run {
    let args = [
        "md",
        "--hosts",
        "400",
        "--impurities",
        "20",
        "--collisions-per-particle",
        cpp,
        "--quiet",
    ];
    run(&[&args[..], extra].concat())
}

/// [`small_md`] at 5 collisions per particle as a pair of packings, 0.02 and 0.005
/// (`md --zero-density 0.005`), with `extra` flags appended.
pub fn small_md_zero_density(extra: &[&str]) -> Run {
    small_md("5", &[&["--zero-density", "0.005"][..], extra].concat())
}

/// `roughgas figure fig2a --quick --quiet` into a fresh folder: the text of its CSV.
pub fn quick_fig2a_csv() -> String {
    quick_figure_csv("fig2a", &[])
}

/// `roughgas figure NAME --quick --quiet EXTRA...` into a fresh folder: the text of its CSV
/// (`data/NAME.csv`).
pub fn quick_figure_csv(name: &str, extra: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "figure",
        name,
        "--quick",
        "--quiet",
        "--out-dir",
        dir.path().to_str().unwrap(),
    ];
    run(&[&args[..], extra].concat()).ok();
    std::fs::read_to_string(dir.path().join(format!("data/{name}.csv"))).unwrap()
}
