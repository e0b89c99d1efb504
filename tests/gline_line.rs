//! The Galerkin line (derivations/galerkin.md §16): a line's points solved in blocks of
//! `LINE_BLOCK` (eq. 16.1), each point's coarse rung started at the extrapolation of the two
//! points before it in its block (eq. 16.2). Only the iteration's path of eq. 5.4 changes, so a
//! point of a line is the point alone (eq. 16.3): the same fixed point, bit for bit; its coarse
//! rung takes one pass where the extrapolation rounds as the answer does; and a sweep's rows do
//! not depend on the number of threads (the blocks are counted from the first point).

use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::convergence::{GalerkinLine, LINE_BLOCK};
use roughgas::theory::galerkin::{resolutions, GalerkinPoint, HostLadder, Resolution};
use std::process::Command;

/// Issue 19's scenes: beta -0.5, kappa 2/5, equal density m1/m2 = S^3.
fn scene(alpha: f64, s: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s.powi(3), s).unwrap()
}

/// `n` sizes log-spaced over `lo..hi` (as fig2's theory sizes).
fn sizes(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect()
}

/// The largest relative distance of tau_tr, tau_rot between two rungs (`inf` if one lacks it).
fn roughgas_rel(a: &roughgas::theory::galerkin::Rung, b: &roughgas::theory::galerkin::Rung) -> f64 {
    match (a.tau_tr.zip(a.tau_rot), b.tau_tr.zip(b.tau_rot)) {
        (Some(x), Some(y)) => ((x.0 - y.0) / y.0).abs().max(((x.1 - y.1) / y.1).abs()),
        _ => f64::INFINITY,
    }
}

/// Every point of the line (blocks of `LINE_BLOCK`, host ladder once) against the point alone
/// (`GalerkinPoint::solve` on the same host ladder, as `hcs` and every rung from its own start):
/// the finest rung's (tau_tr, tau_rot) equal to the bit and the certificate's status equal; the
/// coarse rung too, else (another fixed point, eq. 16.3) the point is pushed to `moved`.
/// Returns the coarse rung's passes of the points that had two predecessors in their block.
fn line_equals_alone(
    alpha: f64,
    ladder: &[Resolution; 2],
    line: &[f64],
    moved: &mut Vec<String>,
) -> Vec<usize> {
    let hosts = HostLadder::solve(&scene(alpha, 1.0), ladder).unwrap();
    let mut extrapolated = Vec::new();
    for (b, block) in line.chunks(LINE_BLOCK).enumerate() {
        let mut l = GalerkinLine::new(ladder, Some(&hosts));
        for (k, &s) in block.iter().enumerate() {
            let p = scene(alpha, s);
            let got = l.point(&p).unwrap();
            let alone = GalerkinPoint::solve(&p, ladder, Some(&hosts)).unwrap();
            let bits = |g: &GalerkinPoint| -> Vec<Option<(u64, u64)>> {
                g.rungs
                    .iter()
                    .map(|r| {
                        r.tau_tr
                            .zip(r.tau_rot)
                            .map(|(a, b)| (a.to_bits(), b.to_bits()))
                    })
                    .collect()
            };
            let (g, a) = (bits(&got), bits(&alone));
            let what = format!("alpha {alpha} S {s} (block {b}, point {k})");
            // the reported (finest) rung to the bit everywhere, and the status
            assert_eq!(
                g.last(),
                a.last(),
                "{what}: {:?} alone {:?}",
                got.rungs,
                alone.rungs
            );
            assert_eq!(got.status(), alone.status(), "{what}");
            if g == a {
                assert_eq!(
                    got.change().map(f64::to_bits),
                    alone.change().map(f64::to_bits)
                );
            } else {
                // the coarse rung at another fixed point of eq. 5.4 (galerkin.md §16.3: only
                // where its answer moves with the grid's placement, alpha 0.7 S ~1.85 at
                // (16, 4, 1), 5.2e-3 measured): counted, and within the tolerance
                moved.push(what);
                let d = roughgas_rel(&got.rungs[0], &alone.rungs[0]);
                assert!(d < 5e-3 * 2.0, "{:?} alone {:?}", got.rungs, alone.rungs);
            }
            if k >= 2 {
                extrapolated.push(l.last_passes()[0]);
            }
        }
    }
    extrapolated
}

/// A short line at E = 1 across the runaway (alpha 0.9, S 1.3..1.8, where tau_rot grows from
/// 5 to 2500 and the coarse rung takes 2-4 passes from the Maxwellian start): two blocks (8 + 2
/// points), each point equal to itself alone to the bit. A start that ended elsewhere (another
/// fixed point of eq. 5.4, or the pass cap: eq. 16.4) would differ at the grid-placement level
/// (1e-4 to 4e-2, galerkin.md §16), far above 0 ulp.
#[test]
fn line_at_e1_equals_each_point_alone() {
    let ladder = resolutions(None, None, None, Some(1)).unwrap();
    let mut moved = Vec::new();
    line_equals_alone(0.9, &ladder, &sizes(1.3, 1.8, 10), &mut moved);
    assert!(moved.is_empty(), "{moved:?}");
}

/// The line's saving: at E = 0 on a dense line (S 0.6..0.7 in 24 log steps of 0.67 %, alpha 0.9:
/// tau_rot moves by ~2 % a step, the extrapolation's error ~ the square of that, 4e-4, against
/// the 3-digit rounding cell of 1e-3 to 1e-2 of eq. 5.4), the coarse rung of a point with two
/// predecessors in its block starts at its own fixed point and takes one pass, at least 3 of 4
/// such points (measured: 17 of 18); the answers stay each point's alone. A 2 % error in the
/// extrapolated start moves it out of the cell (2 % > 1 %): two passes or more at every point,
/// and this fails (checked by hand). The Maxwellian start of a point alone: two or more.
#[test]
fn extrapolated_start_takes_one_coarse_pass_on_a_dense_line() {
    let ladder = resolutions(None, None, None, Some(0)).unwrap();
    let mut moved = Vec::new();
    let passes = line_equals_alone(0.9, &ladder, &sizes(0.6, 0.7, 24), &mut moved);
    assert!(moved.is_empty(), "{moved:?}");
    assert_eq!(passes.len(), 18);
    let ones = passes.iter().filter(|&&k| k == 1).count();
    assert!(4 * ones >= 3 * passes.len(), "coarse passes {passes:?}");
    // alone (the Maxwellian theory's start) the coarse rung needs more
    let hosts = HostLadder::solve(&scene(0.9, 1.0), &ladder).unwrap();
    let mut alone = GalerkinLine::new(&ladder, Some(&hosts));
    alone.point(&scene(0.9, 0.65)).unwrap();
    assert!(alone.last_passes()[0] >= 2, "{:?}", alone.last_passes());
}

/// `roughgas sweep --theory galerkin` on 1 and 2 threads (chunks of 8 and 16 points, tasks of
/// one block): the same CSV, byte for byte, with 21 points (blocks of 8, 8, 5).
#[test]
fn sweep_rows_do_not_depend_on_the_threads() {
    let run = |threads: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_roughgas"))
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "sweep",
                "--theory",
                "galerkin",
                "--vary",
                "size-ratio",
                "--from",
                "0.5",
                "--to",
                "1.6",
                "--points",
                "21",
                "--mass-law",
                "equal-density",
                "--quiet",
            ])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let (one, two) = (run("1"), run("2"));
    assert_eq!(one.lines().filter(|l| !l.starts_with('#')).count(), 22);
    assert_eq!(one, two);
}

/// The long lines (ignored: minutes): fig2's 240 theory sizes at alpha 0.9 and 0.7, E = 1 (the
/// figures' level): every finest rung and status equal to the point alone's; the coarse rung
/// at another fixed point at no more than 6 of the 240 points (measured: 3 at alpha 0.9, S
/// 2.62-2.73, 1 at alpha 0.7, S 2.70, all beyond fig2's DSMC sizes; on 400 sizes S 0.3..2.5
/// none at alpha 0.9, 2 at alpha 0.7; galerkin.md §16.3). 56 s in release.
#[test]
#[ignore]
fn fig2_lines_at_e1_equal_each_point_alone() {
    let ladder = resolutions(None, None, None, Some(1)).unwrap();
    let mut all = Vec::new();
    for alpha in [0.9, 0.7] {
        let mut moved = Vec::new();
        line_equals_alone(alpha, &ladder, &sizes(0.25, 3.0, 240), &mut moved);
        eprintln!(
            "alpha {alpha}: coarse rung moved at {} points {moved:?}",
            moved.len()
        );
        all.push(moved);
    }
    for moved in all {
        assert!(moved.len() <= 6, "{moved:?}");
    }
}
