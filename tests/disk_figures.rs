//! `roughgas figure NAME --dimension 2` (issue 20 item 5): disk figures under their own file
//! names, drawn from the 2D theory (kappa 1/2, m1/m2 = (sigma1/sigma2)^2), and the figures
//! not drawn for disks refused naming `--dimension`.

use std::process::Command;

fn figure(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .arg("figure")
        .args(args)
        .output()
        .unwrap()
}

/// `roughgas figure NAME --dimension 2 --quick --theory-only` into `out`, asserted to succeed.
fn quick_disk_theory_figure(name: &str, out: &std::path::Path) {
    let o = figure(&[
        name,
        "--dimension",
        "2",
        "--quick",
        "--theory-only",
        "--out-dir",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn fig2a_for_disks_is_the_2d_theory_under_its_own_name() {
    let dir = tempfile::tempdir().unwrap();
    quick_disk_theory_figure("fig2a", dir.path());
    assert!(dir.path().join("fig2a-2d.svg").exists());
    assert!(
        !dir.path().join("fig2a.svg").exists(),
        "a disk figure under the sphere name"
    );
    let csv = std::fs::read_to_string(dir.path().join("data/fig2a-2d.csv")).unwrap();
    let prov = csv.lines().next().unwrap();
    assert!(
        prov.contains("--dimension 2") && prov.contains("\"dimension\":2"),
        "{prov}"
    );
    // every theory row is the 2D Maxwellian theory of its size: m1/m2 = s^2, kappa 1/2
    let mut checked = 0;
    for line in csv.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[1] != "theory" || f[2] != "tau_tr" || f[3].is_empty() {
            continue;
        }
        let s: f64 = f[0].parse().unwrap();
        let p = roughgas::model::ImpurityParams {
            mass_ratio: s * s,
            size_ratio: s,
            ..roughgas::model::ImpurityParams::paper_scene_in(roughgas::model::Dimension::Two)
        }
        .build()
        .unwrap();
        let t = roughgas::theory::impurity_hcs(&p).tau_tr().unwrap();
        let v: f64 = f[3].parse().unwrap();
        assert!((v / t - 1.0).abs() < 1e-12, "s = {s}: {v} vs {t}");
        checked += 1;
    }
    assert!(checked > 10, "only {checked} theory rows");
}

#[test]
fn figures_not_drawn_for_disks_are_refused_naming_the_dimension() {
    let dir = tempfile::tempdir().unwrap();
    let o = figure(&[
        "branches",
        "--dimension",
        "2",
        "--quick",
        "--out-dir",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--dimension") && e.contains("fig2a"), "{e}");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
}

/// A disk figure's labels give the disks' mass law, m1/m2 = (σ1/σ2)² (the law its numbers use,
/// `Dimension::equal_density_exponent`), never the spheres' (σ1/σ2)³: the stability map's size
/// axis and the mimicry figure's equal-density line, which both said ³ for disks before.
#[test]
fn disk_figures_label_the_disks_mass_law() {
    for name in ["stability-map", "mimicry"] {
        let dir = tempfile::tempdir().unwrap();
        quick_disk_theory_figure(name, dir.path());
        let svg = std::fs::read_to_string(dir.path().join(format!("{name}-2d.svg"))).unwrap();
        assert!(
            svg.contains("m1/m2 = (σ1/σ2)²"),
            "{name}: no disks' mass law"
        );
        assert!(
            !svg.contains("(σ1/σ2)³"),
            "{name}: the spheres' mass law on a disk figure"
        );
    }
}
