//! Scene files end to end: `scene --print` round trip, shipped scenes, flags over the file,
//! `--scene -`, and the provenance `reproduce` line executed by a shell.

use roughgas::provenance::provenance;
use roughgas::scene::{self, Scene};
use roughgas::theory::{host_hcs, HostState};
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

use common::cli::{output, roughgas as bin, run_with_stdin};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenes")
}

fn stdout_of(c: &mut Command) -> String {
    output(c).ok()
}

fn load(name: &str) -> Scene {
    scene::load(Some(&scenes_dir().join(name))).unwrap()
}

#[test]
fn printed_default_scene_parses_back_and_reprints_identically() {
    let printed = stdout_of(bin().args(["scene", "--print"]));
    assert_eq!(Scene::parse(&printed, "printed").unwrap(), Scene::default());
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("s.toml");
    std::fs::write(&f, &printed).unwrap();
    let again = stdout_of(bin().args(["scene", "--print", "--scene"]).arg(&f));
    assert_eq!(printed, again);
    // The shipped default.toml is exactly that output.
    assert_eq!(
        std::fs::read_to_string(scenes_dir().join("default.toml")).unwrap(),
        printed
    );
}

#[test]
fn shipped_seed_paper_scenes_hold_the_papers_parameters() {
    let a = load("fig2a.toml").problem;
    let b = load("fig2b.toml").problem;
    for (p, alpha) in [(a, 0.9), (b, 0.7)] {
        assert_eq!((p.pair22.alpha, p.pair12.alpha), (alpha, alpha));
        assert_eq!((p.pair22.beta, p.pair12.beta), (-0.5, -0.5));
        assert_eq!((p.host.kappa, p.impurity.kappa), (0.4, 0.4));
        assert_eq!(p.size_ratio(), 1.25);
        assert_eq!(p.mass_ratio(), 1.25f64.powi(3), "equal material density");
    }
    // More inelastic host cools faster (both in units of the host's own collision time).
    assert!(host_hcs(&b).zeta() > host_hcs(&a).zeta());
}

#[test]
fn rough_elastic_scene_is_at_equipartition_and_smooth_scene_decouples_rotation() {
    let p = load("rough-elastic.toml").problem;
    assert_ne!(
        p.host.kappa, p.impurity.kappa,
        "check is meant to be non-trivial"
    );
    let h = host_hcs(&p);
    assert!(
        (h.theta().unwrap() - 1.0).abs() < 1e-12,
        "theta = {:?}",
        h.theta()
    );
    assert!(
        h.zeta().abs() < 1e-12,
        "elastic rough spheres do not cool: zeta = {}",
        h.zeta()
    );
    let s = load("smooth.toml").problem;
    assert_eq!((s.pair22.beta, s.pair12.beta), (-1.0, -1.0));
    assert!(matches!(host_hcs(&s), HostState::RotationDecoupled { zeta } if zeta > 0.0));
}

#[test]
fn every_shipped_scene_and_plan_is_valid() {
    let mut n = 0;
    for e in std::fs::read_dir(scenes_dir()).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if name.ends_with(".plan.toml") {
            roughgas::batch::Plan::load(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
        } else if name.ends_with(".toml") {
            scene::load(Some(&p)).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        n += 1;
    }
    assert!(n >= 6);
}

#[test]
fn flags_override_the_file_and_shorthands_yield_to_specific_flags() {
    let f = scenes_dir().join("fig2a.toml");
    let out = stdout_of(
        bin()
            .args([
                "scene",
                "--print",
                "--alpha",
                "0.6",
                "--alpha12",
                "0.5",
                "--scene",
            ])
            .arg(&f),
    );
    let s = Scene::parse(&out, "out").unwrap();
    assert_eq!((s.problem.pair22.alpha, s.problem.pair12.alpha), (0.6, 0.5));
    assert_eq!(
        s.problem.size_ratio(),
        1.25,
        "untouched keys keep the file's value"
    );
    assert_eq!(s.problem.pair12.beta, -0.5);
}

#[test]
fn scene_from_stdin() {
    let out = run_with_stdin(
        &["scene", "--print", "--scene", "-"],
        "[physics]\nsize_ratio = 3\n[md]\npacking = 0.05\n",
    )
    .ok();
    let s = Scene::parse(&out, "out").unwrap();
    assert_eq!((s.problem.size_ratio(), s.md.packing), (3.0, 0.05));
}

#[test]
fn reproduce_line_feeds_the_exact_scene_to_the_command() {
    // Awkward but valid numbers: many digits, exponents, negative zero tangential restitution.
    let p = roughgas::ImpurityProblem::new(
        0.123456789012345,
        -0.0,
        1.0,
        0.987654321,
        0.1,
        2.0 / 3.0,
        1e-3,
        1e3,
    )
    .unwrap();
    let settings = roughgas::dsmc::DsmcSettings {
        seed: 4242,
        hosts: 123,
        ..Default::default()
    };
    let v = provenance("dsmc", &p, &settings, Some(4242));
    let line = v["reproduce"].as_str().unwrap();
    let (feed, cmd) = line.split_once(" | ").unwrap();
    assert_eq!(cmd, "roughgas dsmc --scene - --json");
    // Run the same feed into `roughgas scene` instead of `roughgas dsmc`.
    let script = format!(
        "{feed} | '{}' scene --print --scene -",
        env!("CARGO_BIN_EXE_roughgas")
    );
    let out = stdout_of(Command::new("sh").arg("-c").arg(script));
    let s = Scene::parse(&out, "reproduced").unwrap();
    assert_eq!(s.problem, p);
    assert_eq!(s.dsmc, settings);
    assert_eq!(
        v["scene"].as_str().unwrap(),
        roughgas::provenance::scene_toml("dsmc", &p, &settings)
    );
}

/// `md.sample_interval` and its alias `md.sample_every` both given: the error names both (it
/// said "unknown field `sample_interval`, expected one of ... `sample_every` ...", a key the
/// README documents).
#[test]
fn both_names_of_the_md_sample_interval_are_refused_naming_both() {
    let err = roughgas::scene::Scene::parse(
        "[md]\nsample_every = 0.5\nsample_interval = 0.3\n",
        "s.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("`md.sample_interval`"), "{err}");
    assert!(err.contains("`md.sample_every`"), "{err}");
    assert!(err.contains("line 3"), "{err}");
    assert!(!err.contains("unknown field"), "{err}");
    // either name alone is the same scene
    let a = roughgas::scene::Scene::parse("[md]\nsample_interval = 0.3\n", "a").unwrap();
    let b = roughgas::scene::Scene::parse("[md]\nsample_every = 0.3\n", "b").unwrap();
    assert_eq!(a.to_toml(), b.to_toml());
}
