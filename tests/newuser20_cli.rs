//! Defects found by the newuser20 pass (a demanding user of hard disks, MD's zero-density and
//! replicas, interruption, tails, the Galerkin flags and every --help), one test each: every
//! test failed on the binary before its fix.

mod common;

use common::cli::run;

/// A batch plan key refused by the plan put the file inside the backticks ("invalid use of
/// `gl.toml: galerkin_laguerre`"): the backticks hold the key only, the file is named before
/// ("gl.toml: invalid use of `galerkin_laguerre`"), as a scene file's refusals are.
#[test]
fn batch_plan_key_errors_name_the_file_outside_the_backticks() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("gl.toml");
    let p = plan.to_str().unwrap();
    for (text, key) in [
        (
            "galerkin_laguerre = 4\n[grid]\nalpha = [0.9]\n",
            "galerkin_laguerre",
        ),
        (
            "theory = \"galerkin\"\ngalerkin_laguerre = 400\n[grid]\nalpha = [0.9]\n",
            "galerkin_laguerre",
        ),
        (
            "sonine_level = \"linear\"\n[grid]\nalpha = [0.9]\n",
            "sonine_level",
        ),
        ("methods = []\n", "methods"),
        (
            "theory = \"galerkin\"\n[base.physics]\ndimension = 2\n",
            "base.physics.dimension",
        ),
        (
            "theory = \"galerkin\"\n[[point]]\nphysics.dimension = 2\n",
            "point[0].physics.dimension",
        ),
    ] {
        std::fs::write(&plan, text).unwrap();
        let err = run(&["batch", p]).refused(&[&format!("`{key}`")]);
        assert!(err.contains(&format!("{p}: ")), "{text}: {err}");
        assert!(
            !err.contains("`gl.toml") && !err.contains(&format!("`{p}")),
            "{text}: {err}"
        );
    }
}

/// `hcs --theory galerkin` said "converged: largest relative change from the coarser rung
/// 2.98e-4 < 5e-3" without naming the quantity that changed most: it names it (human line, and
/// the JSON certificate's new key `largest_change_in`, the keys before unchanged), and that is
/// the quantity whose relative change between the two rungs is `last_change`.
#[test]
fn galerkin_certificate_names_the_quantity_that_changed_most() {
    let label = |k: &str| match k {
        "theta" => "theta = T2rot/T2tr",
        "zeta" => "zeta",
        "tau_tr" => "T1tr/T2tr",
        "tau_rot" => "T1rot/T2rot",
        _ => unreachable!(),
    };
    let mut seen = Vec::new();
    for extra in [
        &[][..],
        &["--size-ratio", "1.5", "--mass-ratio", "3.375"][..],
    ] {
        let mut args = vec!["hcs", "--theory", "galerkin", "--galerkin-orientation", "0"];
        args.extend_from_slice(extra);
        let human = run(&args).ok();
        args.push("--json");
        let v = run(&args).json();
        let cert = &v["convergence"]["certificate"];
        for key in ["last_change", "status", "tolerance"] {
            assert!(cert.get(key).is_some(), "{key} dropped: {cert}");
        }
        let rungs = v["convergence"]["rungs"].as_array().unwrap();
        let (a, b) = (&rungs[0], &rungs[1]);
        let (mut best, mut max) = ("", -1.0);
        for k in ["theta", "zeta", "tau_tr", "tau_rot"] {
            let (x, y) = (a[k].as_f64().unwrap(), b[k].as_f64().unwrap());
            let c = ((y - x) / y).abs();
            if c > max {
                (best, max) = (k, c);
            }
        }
        // (serde_json's default parse of the rungs is within an ulp or so, not exact)
        let last = cert["last_change"].as_f64().unwrap();
        assert!((last / max - 1.0).abs() < 1e-9, "{cert}: {max}");
        assert_eq!(cert["largest_change_in"].as_str(), Some(best), "{cert}");
        let line = human
            .lines()
            .find(|l| l.contains("converged"))
            .unwrap_or_else(|| panic!("{human}"));
        assert!(line.contains(&format!("(of {})", label(best))), "{line}");
        seen.push(best);
    }
    // the two scenes' largest changes are of different quantities (the name is not fixed text)
    assert_ne!(seen[0], seen[1], "{seen:?}");
}

/// `md --dimension 2 --distributions` ran and reported the disks' c^2 and w^2 histograms beside
/// the spheres' Maxwellian references (Gamma(3/2): survival 0.57 at c^2 = 1 where the disks'
/// Gamma(1) is e^-1 = 0.37 and the MD measured 0.376), tail exponents compared with the wrong
/// law; `dsmc --dimension 2 --distributions` refuses it (exit 2): md refuses it the same way.
#[test]
fn md_distributions_of_disks_are_refused_as_dsmcs_are() {
    for cmd in ["dsmc", "md"] {
        let err = run(&[
            cmd,
            "--dimension",
            "2",
            "--hosts",
            "400",
            "--impurities",
            "0",
            "--collisions-per-particle",
            "2",
            "--distributions",
            "--json",
            "--quiet",
        ])
        .refused(&["--distributions", "--dimension 2"]);
        assert!(err.contains("invalid use of"), "{cmd}: {err}");
    }
    // spheres keep it
    let v = run(&[
        "md",
        "--hosts",
        "400",
        "--impurities",
        "0",
        "--collisions-per-particle",
        "2",
        "--distributions",
        "--json",
        "--quiet",
    ])
    .json();
    assert!(v["distributions"]["host"].is_object(), "{v}");
}

/// A disks scene with kappa = 0.9 (in the disks' (0, 1]) run with `--dimension 3` was refused
/// naming `--kappa2`, a flag the user never gave: the refusal names `--dimension`, the kappa
/// the scene gave and the spheres' range, and says which flag would set it.
#[test]
fn a_dimension_flag_that_puts_the_scenes_kappa_out_of_range_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    std::fs::write(&scene, "[physics]\ndimension = 2\nkappa = 0.9\n").unwrap();
    let s = scene.to_str().unwrap();
    for cmd in ["hcs", "scene"] {
        let err = run(&[cmd, "--scene", s, "--dimension", "3"]).refused(&[
            "`--dimension`",
            "kappa1 = 0.9",
            "(0, 2/3]",
            "--kappa1",
        ]);
        assert!(!err.contains("`--kappa"), "{cmd}: {err}");
    }
    // a kappa flag in range makes it valid, a scene kappa in both ranges too
    assert_eq!(
        run(&["hcs", "--scene", s, "--dimension", "3", "--kappa", "0.5"]).code,
        0
    );
    std::fs::write(&scene, "[physics]\ndimension = 2\nkappa2 = 0.6\n").unwrap();
    assert_eq!(run(&["hcs", "--scene", s, "--dimension", "3"]).code, 0);
    // a kappa flag out of range is still named as itself
    run(&["hcs", "--dimension", "3", "--kappa1", "0.9"]).refused(&["`--kappa1`"]);
}

/// `md --replicas 3` printed a table without a word of its replicas: the header gave N2 = 400
/// and the collisions line 13293 collisions at 20 per host particle (the three replicas' sum,
/// three times one run's). The table says how many replicas were pooled and that the counts
/// are their sum; one replica says nothing of it.
#[test]
fn md_table_says_its_replicas_are_pooled() {
    let out = common::cli::small_md("10", &["--replicas", "3"]).ok();
    assert!(out.contains("3 independent replicas pooled"), "{out}");
    let line = out.lines().find(|l| l.starts_with("collisions ")).unwrap();
    assert!(line.contains(" in 3 replicas ("), "{line}");
    let one = common::cli::small_md("10", &[]).ok();
    assert!(!one.contains("replica"), "{one}");
}

/// `--galerkin-spin-nodes`, `--galerkin-laguerre` and `--galerkin-decades` gave their defaults
/// but not their ranges in --help ([6, 64], [2, 6], [1, 8], which the refusals quote): hcs,
/// sweep and batch now say them, and the ranges are those the refusals give.
#[test]
fn galerkin_resolution_flags_give_their_ranges_in_help() {
    for (flag, bad, range) in [
        ("--galerkin-spin-nodes", "5", "[6, 64]"),
        ("--galerkin-laguerre", "7", "[2, 6]"),
        ("--galerkin-decades", "9", "[1, 8]"),
    ] {
        let err = run(&["hcs", "--theory", "galerkin", flag, bad]).refused(&[flag]);
        assert!(err.contains(range), "{err}");
        for cmd in ["hcs", "sweep", "batch"] {
            let help = run(&[cmd, "--help"]).ok();
            // the flag's paragraph: from its line to the next blank line
            let start = help
                .find(&format!("      {flag} <"))
                .unwrap_or_else(|| panic!("{cmd}: {flag} not in help"));
            let para = help[start..].split("\n\n").next().unwrap();
            assert!(para.contains(range), "{cmd} {flag}: {para}");
        }
    }
}

/// `md --help` said its checkpoint is written "every --every seconds and at the end", but an
/// interrupted run writes it too (Ctrl-C: exit 3, the partial result, and a checkpoint that
/// `--resume` continues from where the signal came, as dsmc's help says of dsmc): the help
/// says so, and the checkpoint of an interrupted run holds the interrupted state.
#[test]
fn md_help_says_an_interrupt_writes_the_checkpoint() {
    let help = run(&["md", "--help"]).ok();
    let start = help.find("      --checkpoint <FILE>").unwrap();
    let para = help[start..].split("\n\n").next().unwrap();
    assert!(
        para.contains("Ctrl-C") && para.contains("exits 3"),
        "{para}"
    );
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("run.ck");
    let ck = ck.to_str().unwrap();
    let base = [
        "md",
        "--hosts",
        "2000",
        "--impurities",
        "100",
        "--seed",
        "3",
        "--json",
        "--quiet",
    ];
    let mut args = base.to_vec();
    args.extend(["--collisions-per-particle", "100000", "--checkpoint", ck]);
    let v = common::interrupt::cli_interrupted_twice(&args, 700);
    let at = v["collisions_per_particle"].as_f64().unwrap();
    assert!(at > 0.0 && at < 100000.0, "{at}");
    // resumed with a shorter target, it stops at once: the checkpoint is the interrupted state
    let mut again = base.to_vec();
    again.extend(["--collisions-per-particle", "1", "--resume", ck]);
    let r = run(&again).json();
    assert_eq!(r["collisions_per_particle"].as_f64(), Some(at), "{r}");
}

/// An interrupted `dsmc --json` (Ctrl-C, exit 3) said nothing on stderr, where an interrupted
/// `md --json` says "roughgas: interrupted: results so far"; a user redirecting stdout saw
/// only the exit status. Both say it now, and stdout stays one JSON document.
#[test]
fn interrupted_dsmc_and_md_say_so_on_stderr() {
    for args in [
        &["dsmc", "--hosts", "5000", "--impurities", "500"][..],
        &["md", "--hosts", "2000", "--impurities", "100"][..],
    ] {
        let mut full = args.to_vec();
        full.extend(["--collisions-per-particle", "100000", "--json", "--quiet"]);
        let (_, err) = common::interrupt::cli_interrupted(&full, 700, 1);
        assert!(
            err.contains("interrupted: results so far"),
            "{args:?}: {err:?}"
        );
    }
}

/// `md --zero-density 0.005 --distributions --json` ran and printed no distributions (neither
/// run samples them): refused now naming both flags, as --series is.
#[test]
fn md_zero_density_refuses_distributions_it_would_drop() {
    let err = common::cli::small_md(
        "2",
        &["--zero-density", "0.005", "--distributions", "--json"],
    )
    .refused(&["--zero-density", "--distributions"]);
    assert!(!err.is_empty());
    let help = run(&["md", "--help"]).ok();
    let start = help.find("      --zero-density <PHI>").unwrap();
    let para = help[start..].split("\n\n").next().unwrap();
    assert!(para.contains("--distributions"), "{para}");
}

/// `md --zero-density` printed "stationary: NO" without a reason (the single run's table
/// gives one per ratio; the JSON had them) and no word of --replicas: the table now says how
/// many replicas were pooled at each packing and why each ratio is not stationary, naming the
/// packing, as the JSON's `zero_density` reasons do.
#[test]
fn md_zero_density_table_says_why_and_its_replicas() {
    let pair = ["--zero-density", "0.005"];
    let two = [&pair[..], &["--replicas", "2"]].concat();
    let out = common::cli::small_md("10", &two).ok();
    assert!(out.contains("stationary: NO"), "{out}");
    assert!(
        out.contains("2 independent replicas pooled at each packing"),
        "{out}"
    );
    let v = common::cli::small_md("10", &[&two[..], &["--json"]].concat()).json();
    for k in ["theta", "tau_tr", "tau_rot"] {
        if let Some(why) = v["zero_density"][k]["reason"].as_str() {
            assert!(why.contains("at packing 0.0"), "{why}");
            assert!(out.contains(&format!("  {k}: {why}")), "{k}: {out}");
        }
    }
    assert!(!common::cli::small_md("10", &pair).ok().contains("replicas"));
}

/// The single run's table prints the detector's small-box warning ("only 2 coarse bins per
/// side ..."); `md --zero-density`'s table dropped it (only its JSON runs had it): printed
/// now, naming the packing.
#[test]
fn md_zero_density_table_prints_the_detector_warning() {
    let out = common::cli::small_md_zero_density(&["--dimension", "2"]).ok();
    for p in ["0.02", "0.005"] {
        assert!(
            out.contains(&format!(
                "warning (packing {p}): only 2 coarse bins per side"
            )),
            "{out}"
        );
    }
}

/// `roughgas --help` described "a granular gas of inelastic rough hard spheres" only, though
/// every physical command takes `--dimension 2` (hard disks): it names the disks and the flag.
#[test]
fn top_level_help_names_the_disks() {
    let help = run(&["--help"]).ok();
    let intro = help.split("Usage:").next().unwrap();
    assert!(
        intro.contains("disks") && intro.contains("--dimension 2"),
        "{intro}"
    );
}
