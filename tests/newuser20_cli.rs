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
