//! DSMC checkpoints (derivations/dsmc.md §5.2): a run checkpointed anywhere — at a sample, in
//! the middle of a sampling interval, paused many times, interrupted by SIGINT — and resumed
//! gives byte-identical numbers to an uninterrupted run with the same seed (every JSON key but
//! timings, wall seconds and provenance), also with `--until-stationary` and replicas in
//! parallel; a checkpoint of another run, format, or a damaged one is refused with exit 2.

use roughgas::dsmc::{simulate, simulate_checkpointed, Checkpointing, DsmcSettings, RunOptions};
use roughgas::ImpurityProblem;
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output, Stdio};

/// The interrupt flag is process-global: library tests that raise it run one at a time.
static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn roughgas(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(args)
        .output()
        .unwrap()
}

/// The JSON of a run without what may differ between identical runs.
fn numbers(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        for k in ["timings", "wall_seconds", "provenance"] {
            o.remove(k);
        }
    }
    v
}

fn json_of(out: &Output) -> Value {
    assert!(
        out.status.code() == Some(0) || out.status.code() == Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    numbers(serde_json::from_slice(&out.stdout).unwrap())
}

const RUN: [&str; 9] = [
    "dsmc",
    "--hosts",
    "1000",
    "--impurities",
    "200",
    "--replicas",
    "3",
    "--json",
    "--quiet",
];

fn run_with(extra: &[&str]) -> Output {
    let args: Vec<&str> = RUN.iter().copied().chain(extra.iter().copied()).collect();
    roughgas(&args)
}

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn checkpoint_at_a_sample_then_resume_longer_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("run.ck");
    let whole = json_of(&run_with(&["--collisions-per-particle", "60"]));
    let first = run_with(&[
        "--collisions-per-particle",
        "25",
        "--checkpoint",
        path_str(&ck),
    ]);
    assert_eq!(first.status.code(), Some(0));
    let resumed = json_of(&run_with(&[
        "--collisions-per-particle",
        "60",
        "--resume",
        path_str(&ck),
    ]));
    assert_eq!(whole, resumed);
    // the comparison can fail: another seed gives other numbers
    let other = json_of(&run_with(&[
        "--collisions-per-particle",
        "60",
        "--seed",
        "2",
    ]));
    assert_ne!(whole, other);
}

#[test]
fn paused_for_checkpoints_every_few_milliseconds_until_stationary_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("run.ck");
    let args = [
        "--collisions-per-particle",
        "3000",
        "--until-stationary",
        "--target-stderr",
        "0.05",
        "--sample-interval",
        "3",
    ];
    let whole = json_of(&run_with(&args));
    assert_eq!(whole["stopped"], "stationary", "{whole}");
    let mut paused_args = args.to_vec();
    paused_args.extend(["--checkpoint", path_str(&ck), "--every", "0.005"]);
    let paused = json_of(&run_with(&paused_args));
    assert_eq!(whole, paused);
    // the final checkpoint resumes to the same verdict
    let mut resume_args = args.to_vec();
    resume_args.extend(["--resume", path_str(&ck)]);
    assert_eq!(whole, json_of(&run_with(&resume_args)));
}

fn settings(until_stationary: bool) -> DsmcSettings {
    DsmcSettings {
        hosts: 500,
        impurities: 100,
        collisions_per_particle: if until_stationary { 3000.0 } else { 120.0 },
        replicas: 2,
        // long intervals: the interruption lands in the middle of one
        sample_interval: if until_stationary { 10.0 } else { 30.0 },
        until_stationary,
        target_stderr: 0.05,
        ..Default::default()
    }
}

/// Interrupted right at the start (the first safe point, 64 steps into the first sampling
/// interval), the checkpoint holds a part-way interval; resumed, the run ends with the numbers
/// of an uninterrupted one.
fn interrupted_mid_interval_resumes_to_the_same_numbers(until_stationary: bool) {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let p = ImpurityProblem::paper_scene();
    let s = settings(until_stationary);
    let quiet = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("run.ck");
    let whole = simulate(&p, &s, &quiet).unwrap();
    roughgas::interrupt::request();
    let cut = simulate_checkpointed(
        &p,
        &s,
        &quiet,
        &Checkpointing {
            checkpoint: Some((ck.clone(), 600.0)),
            resume: None,
        },
    );
    roughgas::interrupt::reset();
    let cut = cut.unwrap();
    assert!(cut.interrupted && cut.collisions_per_particle < s.sample_interval);
    assert!(cut.host_collisions > 0, "stopped inside the first interval");
    let resumed = simulate_checkpointed(
        &p,
        &s,
        &quiet,
        &Checkpointing {
            checkpoint: None,
            resume: Some(ck),
        },
    )
    .unwrap();
    let j = |r: &roughgas::dsmc::DsmcReport| numbers(serde_json::to_value(r).unwrap());
    assert!(!resumed.interrupted);
    assert_eq!(j(&whole), j(&resumed));
}

#[test]
fn interrupted_mid_interval_fixed_length_resumes_bit_identically() {
    interrupted_mid_interval_resumes_to_the_same_numbers(false);
}

#[test]
fn interrupted_mid_interval_until_stationary_resumes_bit_identically() {
    interrupted_mid_interval_resumes_to_the_same_numbers(true);
}

/// Paused for a checkpoint every millisecond (mid-interval too: long sampling intervals), the
/// replicas in parallel end with the numbers of an unpaused run.
#[test]
fn many_pauses_in_the_library_leave_the_numbers_unchanged() {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let p = ImpurityProblem::paper_scene();
    let s = DsmcSettings {
        hosts: 2000,
        impurities: 200,
        // 3e6 collisions: a few hundred milliseconds even on a fast machine, so that pauses
        // every millisecond give far more than the 5 checkpoints asserted below
        collisions_per_particle: 1000.0,
        replicas: 3,
        sample_interval: 20.0,
        ..Default::default()
    };
    let quiet = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let whole = simulate(&p, &s, &quiet).unwrap();
    let paused = simulate_checkpointed(
        &p,
        &s,
        &quiet,
        &Checkpointing {
            checkpoint: Some((dir.path().join("run.ck"), 0.001)),
            resume: None,
        },
    )
    .unwrap();
    let saves = paused
        .timings
        .stages()
        .find(|x| x.0 == "checkpoint")
        .map_or(0, |x| x.2);
    assert!(saves >= 5, "only {saves} checkpoints written");
    let j = |r: &roughgas::dsmc::DsmcReport| numbers(serde_json::to_value(r).unwrap());
    assert_eq!(j(&whole), j(&paused));
}

/// Ctrl-C with `--checkpoint`: the partial result is printed, the exit status is 3, and the
/// checkpoint written on the way out resumes to the uninterrupted numbers.
#[test]
fn sigint_writes_a_checkpoint_that_resumes_to_the_same_result() {
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("run.ck");
    // long enough (about 4e7 collisions, seconds even on an idle machine) that the signal at
    // 300 ms always lands mid-run: at 1e7 collisions the run could end first and exit 0
    let long = [
        "dsmc",
        "--hosts",
        "2000",
        "--impurities",
        "200",
        "--replicas",
        "2",
        "--collisions-per-particle",
        "20000",
        "--sample-interval",
        "25",
        "--json",
        "--quiet",
    ];
    let mut args = long.to_vec();
    args.extend(["--checkpoint", path_str(&ck)]);
    let child = Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(300));
    // SAFETY: kill(2) on the pid of our own child.
    unsafe {
        libc::kill(child.id() as i32, libc::SIGINT);
    }
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cut = json_of(&out);
    assert_eq!(cut["interrupted"], true);
    assert!(cut["collisions_per_particle"].as_f64().unwrap() < 20000.0);
    let whole = json_of(&roughgas(&long));
    let mut resume = long.to_vec();
    resume.extend(["--resume", path_str(&ck)]);
    let resumed = roughgas(&resume);
    assert_eq!(resumed.status.code(), Some(0));
    assert_eq!(whole, json_of(&resumed));
}

/// A checkpoint to damage and resume from.
fn written(dir: &Path) -> std::path::PathBuf {
    let ck = dir.join("run.ck");
    let out = run_with(&[
        "--collisions-per-particle",
        "10",
        "--checkpoint",
        path_str(&ck),
    ]);
    assert_eq!(out.status.code(), Some(0));
    ck
}

fn refused(extra: &[&str], needle: &str) {
    let mut a = vec!["--collisions-per-particle", "20"];
    a.extend(extra);
    let out = run_with(&a);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "expected `{needle}` in: {err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn damaged_or_foreign_checkpoints_are_refused_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let ck = written(dir.path());
    let bytes = std::fs::read(&ck).unwrap();
    let variant = |name: &str, f: &dyn Fn(&mut Vec<u8>)| {
        let mut b = bytes.clone();
        f(&mut b);
        let p = dir.path().join(name);
        std::fs::write(&p, b).unwrap();
        p
    };
    let truncated = variant("truncated.ck", &|b| b.truncate(b.len() / 2));
    refused(&["--resume", path_str(&truncated)], "truncated");
    // one bit flipped in the particle data, and one in the header
    for at in [bytes.len() / 2, 40] {
        let flipped = variant("flipped.ck", &|b| b[at] ^= 0x10);
        refused(&["--resume", path_str(&flipped)], "checksum mismatch");
    }
    let md = variant("md.ck", &|b| b[..7].copy_from_slice(b"RGMDCKP"));
    refused(
        &["--resume", path_str(&md)],
        "not a roughgas DSMC checkpoint",
    );
    let v9 = variant("v9.ck", &|b| b[7] = b'9');
    refused(&["--resume", path_str(&v9)], "format version 9");
    refused(
        &["--resume", path_str(&dir.path().join("none.ck"))],
        "no such checkpoint",
    );
}

#[test]
fn a_checkpoint_of_another_run_is_refused_naming_what_differs() {
    let dir = tempfile::tempdir().unwrap();
    let ck = written(dir.path());
    let c = path_str(&ck);
    refused(&["--resume", c, "--alpha", "0.8"], "pair12");
    refused(&["--resume", c, "--seed", "5"], "seed");
    refused(
        &["--resume", c, "--sample-interval", "2"],
        "sample_interval",
    );
    refused(&["--resume", c, "--initial", "2,1,1"], "initial");
    refused(&["--resume", c, "--until-stationary"], "until_stationary");
    refused(&["--resume", c, "--selection", "classes"], "--selection");
}

#[test]
fn checkpoint_flags_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let c = dir.path().join("x.ck");
    refused(&["--every", "5"], "--every needs --checkpoint");
    refused(&["--checkpoint", path_str(&c), "--every", "0"], "--every");
    refused(
        &["--checkpoint", path_str(&c), "--selection", "classes"],
        "--selection",
    );
    // the mixture has checkpoints now (tests/dsmc_mixture_cli.rs: resumed bit for bit, another
    // concentration refused); a tracer run's flags do not resume as a mixture
    let ck = written(dir.path());
    refused(
        &["--resume", path_str(&ck), "--concentration", "0.5"],
        "--concentration",
    );
}
