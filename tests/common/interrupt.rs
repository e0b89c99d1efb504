//! Interrupting runs: a request from another thread after a delay (in-process runs), and the
//! CLI interrupted by SIGINT delivered twice (as `timeout -s INT` delivers it: to the process
//! and to its group).

use std::ffi::OsStr;
use std::process::{Child, Command, Output, Stdio};
use std::thread::JoinHandle;
use std::time::Duration;

/// The interrupt flag is process-global: tests of one binary that use it take this lock.
pub static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The lock, also after another test panicked while holding it.
pub fn lock() -> std::sync::MutexGuard<'static, ()> {
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

/// Clears the flag now and requests an interruption after `ms` milliseconds, from another
/// thread (the caller joins it and calls `roughgas::interrupt::reset()` afterwards).
pub fn request_after(ms: u64) -> JoinHandle<()> {
    roughgas::interrupt::reset();
    std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(ms));
        roughgas::interrupt::request();
    })
}

/// Runs `roughgas ARGS` (which must print JSON), sends SIGINT twice within a millisecond
/// after `ms` milliseconds, and checks what every interrupted command must do: exit status 3
/// and stdout one complete JSON document marked `"interrupted": true`. Returns that document.
pub fn cli_interrupted_twice(args: &[&str], ms: u64) -> serde_json::Value {
    cli_interrupted(args, ms, 2).0
}

/// [`cli_interrupted_twice`] with `signals` SIGINTs: the checks, then the JSON document and
/// the command's stderr.
pub fn cli_interrupted(args: &[&str], ms: u64, signals: usize) -> (serde_json::Value, String) {
    let o = interrupted_output(args, ms, signals);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(3), "{args:?}: {err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("stdout is not one JSON document ({e}): {err}"));
    assert_eq!(v["interrupted"], true, "{args:?}: {err}");
    (v, err)
}

/// Sends SIGINT to `child` `times` times (twice within a millisecond is what `timeout -s INT`
/// delivers: to the process and to its group).
pub fn sigint(child: &Child, times: usize) {
    for _ in 0..times {
        let kill = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
    }
}

/// Runs `roughgas ARGS` with piped output, sends `signals` SIGINTs after `ms` milliseconds and
/// returns what it printed and its status (no checks).
pub fn interrupted_output<S: AsRef<OsStr>>(args: &[S], ms: u64, signals: usize) -> Output {
    let child = Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(ms));
    sigint(&child, signals);
    child.wait_with_output().unwrap()
}

/// `generate_in` for spheres at quick quality into `dir`, drawing `theory`, with the DSMC and
/// MD runners (`simulate`) or theory only, and an interruption requested before it starts (the
/// flag cleared afterwards, under [`lock`]): the simulators stop at once.
pub fn interrupted_figure(
    name: roughgas::figures::FigureName,
    simulate: bool,
    dir: &std::path::Path,
    theory: roughgas::figures::FigureTheory,
) -> roughgas::Result<Vec<roughgas::figures::Written>> {
    use roughgas::figures::{generate_in, runners::default_runners, Quality, Simulators};
    let _g = lock();
    let (dsmc, md) = default_runners();
    let sims = match simulate {
        true => Simulators {
            dsmc: Some(&dsmc),
            md: Some(&md),
        },
        false => Simulators::default(),
    };
    roughgas::interrupt::reset();
    roughgas::interrupt::request();
    let r = generate_in(
        roughgas::model::Dimension::Three,
        name,
        Quality::Quick,
        &sims,
        dir,
        true,
        theory,
    );
    roughgas::interrupt::reset();
    r
}
