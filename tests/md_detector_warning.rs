//! The MD instability detector's coverage warning (derivations/md.md §5, issue 15): with only
//! 2 coarse bins per side the flow and density tests cannot tell a homogeneous gas from a
//! flow, so the report says so; with 3 or more it does not.

use roughgas::md::{self, detector::bins_per_side, MdSettings, RunOptions};
use roughgas::ImpurityProblem;

/// Bins per side: about 64 fluid particles per bin, `floor(cbrt(n/64))` clamped to [2, 8].
#[test]
fn coarse_bins_per_side_follow_the_particle_count() {
    for (n, g) in [
        (100, 2),
        (511, 2),
        (512, 2),
        (1727, 2),
        (1728, 3),
        (4095, 3),
        (4096, 4),
        (32767, 7),
        (32768, 8),
        (10_000_000, 8),
    ] {
        assert_eq!(bins_per_side(n), g, "n = {n}");
    }
}

fn run(hosts: usize) -> md::MdReport {
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    let s = MdSettings {
        hosts,
        impurities: 0,
        collisions_per_particle: 5.0,
        seed: 3,
        ..MdSettings::default()
    };
    md::simulate(
        &p,
        &s,
        &RunOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn two_bins_per_side_carry_a_warning_and_three_do_not() {
    let small = run(400);
    assert_eq!(small.instability.bins_per_side, 2);
    let w = small
        .instability
        .warning
        .expect("2 bins per side must warn");
    assert!(
        w.contains("2 coarse bins per side") && w.contains("--hosts"),
        "{w}"
    );
    let large = run(2000);
    assert_eq!(large.instability.bins_per_side, 3);
    assert_eq!(large.instability.warning, None);
}

/// Disks: the coarse grid is 2D, so 3 bins per side need 576 = 64 x 3^2 hosts; the warning
/// quoted the spheres' 1728 = 64 x 3^3 for disks too.
#[test]
fn disks_warning_quotes_the_disks_threshold() {
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.5, 0.5, 1.0, 1.0)
        .unwrap()
        .in_dimension(roughgas::model::Dimension::Two)
        .unwrap();
    let run2 = |hosts| {
        let s = MdSettings {
            hosts,
            impurities: 0,
            collisions_per_particle: 5.0,
            seed: 3,
            ..MdSettings::default()
        };
        md::simulate(
            &p,
            &s,
            &RunOptions {
                quiet: true,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let w = run2(400)
        .instability
        .warning
        .expect("2 bins per side must warn");
    assert!(w.contains("576 = 64 x 3^2"), "{w}");
    assert!(!w.contains("1728"), "{w}");
    assert_eq!(run2(600).instability.warning, None);
    let w3 = run(400).instability.warning.unwrap();
    assert!(w3.contains("1728 = 64 x 3^3"), "{w3}");
}
