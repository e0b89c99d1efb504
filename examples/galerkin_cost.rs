//! Cost of the Galerkin theory (derivations/galerkin.md §6.2, table 6.8): per impurity point
//! with the host solved once, per resolution step (K, P), host included; the element route of
//! eqs. 6.2-6.6 against the general block form (eqs. 3.6-3.9) on the same tensor; the
//! floating-point floor of the answer (the projected system's conditioning); and an A/B of
//! `hcs --theory galerkin --json` against a reference binary, runs alternated.
//!
//! `cargo run --release --example galerkin_cost [-- ROUNDS [E]]` (default 5 rounds,
//! `-- points ROUNDS [E]` only the certified points of the default ladder, host once;
//! `-- line N [E [B,..]]` a fig2-like line of N sizes solved alone and in blocks of B, one
//! block after the other (galerkin.md §16); `-- throughput N [E]` the line as `sweep` and
//! `figure` solve it, blocks in parallel (§21);
//! `-- passes [E]` one pass per resolution step alone; `-- operator K P E ROUNDS` the
//! impurity's operator alone at alpha 0.9, S 1.5 (for profiling); `-- lcheck ALPHA S` the
//! operator's two contractions compared (galerkin.md §19);
//! `-- floor K P [E [ALPHA S]]` the answer's floating-point floor at one resolution; `-- warm ALPHA
//! S1,S2,..` each rung started at the previous rung's ratios (eq. 13.8) against on its own;
//! orientation level E = 0; E = 1 times the correlated marginals of §12; environment
//! `GALERKIN_REF_BIN` (default /work/wt/roughgas-ref; skipped if absent), `GALERKIN_NEW_BIN`
//! (default target/release/roughgas)). Times are medians of ROUNDS on whatever machine load
//! there is: compare rows, and the A/B ratio, not absolutes.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::PairRule;
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::convergence::{line_points, GalerkinLine, LINE_BLOCK};
use roughgas::theory::galerkin::impurity::{
    drift_of, galerkin_impurity_from, lorentz_operator, null_vector_of, null_vector_with,
};
use roughgas::theory::galerkin::tensor::PairTensor;
use roughgas::theory::galerkin::{
    galerkin_host, galerkin_impurity, resolutions, GalerkinHost, HostLadder, Resolution,
};
use std::time::Instant;

fn scene(alpha: f64, s: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s.powi(3), s).unwrap()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn timed<T>(rounds: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut out = None;
    let t: Vec<f64> = (0..rounds)
        .map(|_| {
            let t0 = Instant::now();
            out = Some(f());
            t0.elapsed().as_secs_f64()
        })
        .collect();
    (median(t), out.unwrap())
}

fn tau(host: &GalerkinHost, b: &roughgas::theory::galerkin::Basis, a: &[f64]) -> [f64; 2] {
    let m = roughgas::theory::galerkin::host::moments(b, a);
    [2.0 / 3.0 * m[0], 2.0 / 3.0 * m[1] / host.theta]
}

/// The certified point of the default ladder at E (eq. 6.1, §12.10) with the host ladder
/// solved once, as `sweep` and `figure` use it: milliseconds per point (median of `rounds`).
fn certified_points(rounds: usize, orientation: usize) {
    let ladder = resolutions(None, None, None, Some(orientation)).unwrap();
    println!(
        "certified point, ladder {:?} -> {:?}, host once (ms, medians of {rounds}):",
        (ladder[0].spin_nodes, ladder[0].laguerre, orientation),
        (ladder[1].spin_nodes, ladder[1].laguerre, orientation)
    );
    for (alpha, s) in [(0.9, 1.4), (0.9, 1.5), (0.7, 1.25)] {
        let p = scene(alpha, s);
        let hosts = HostLadder::solve(&p, &ladder).unwrap();
        let (t, rungs) = timed(rounds, || hosts.impurity_rungs(&p).unwrap());
        let last = rungs.last().unwrap();
        println!(
            "  alpha {alpha}, S {s}: {:.2} ms a point (tau_tr {:?}, tau_rot {:?})",
            t * 1e3,
            last.tau_tr,
            last.tau_rot
        );
    }
}

/// The answer's floating-point floor at (K, P, E) for the three scenes (eqs. 6.8, 13.7): tau
/// with the drift matrix formed directly and from the unit basis, and the change of tau when
/// every element of the operator L, or of the drift D, is moved by one rounding (relative
/// 2^-53 Gaussian noise, three seeds).
fn floor(k: usize, pp: usize, orientation: usize, scenes: &[(f64, f64)]) {
    let r = Resolution {
        spin_nodes: k,
        laguerre: pp,
        decades: 3.0,
        orientation,
    };
    let rel = |x: [f64; 2], y: [f64; 2]| {
        ((x[0] - y[0]) / y[0])
            .abs()
            .max(((x[1] - y[1]) / y[1]).abs())
    };
    let noisy = rounded_differently;
    println!("floor at (K, P, E) = ({k}, {pp}, {orientation}): relative change of tau");
    for &(alpha, s) in scenes {
        let p = scene(alpha, s);
        let host = galerkin_host(&p, r).unwrap().unwrap();
        let imp = galerkin_impurity(&p, &host, r).unwrap().unwrap();
        let basis = &imp.basis;
        let l = lorentz_operator(&p, &host, basis);
        let direct = basis.drift_matrix();
        let with = |l: &[f64], d: &[f64]| {
            tau(&host, basis, &null_vector_with(l, d, &host, basis).unwrap())
        };
        let base = with(&l, &direct);
        let unit = rel(with(&l, &drift_of(basis)), base);
        let fl: Vec<String> = (0..3)
            .map(|seed| format!("{:.1e}", rel(with(&noisy(&l, seed), &direct), base)))
            .collect();
        let fd: Vec<String> = (0..3)
            .map(|seed| format!("{:.1e}", rel(with(&l, &noisy(&direct, seed)), base)))
            .collect();
        println!(
            "  alpha {alpha}, S {s}: tau {base:?}; unit-basis drift {unit:.1e}; L rounded {}; D rounded {}",
            fl.join(" "),
            fd.join(" ")
        );
    }
}

/// eq. 13.8 against eq. 5.4 alone at the default ladder of E: per size ratio at alpha, each
/// rung's (tau_tr, tau_rot, passes) started at the Maxwellian theory's ratios and at the
/// previous rung's, and the largest relative difference.
fn warm(alpha: f64, orientation: usize, sizes: &[f64]) {
    let ladder = resolutions(None, None, None, Some(orientation)).unwrap();
    let hosts = HostLadder::solve(&scene(alpha, 1.0), &ladder).unwrap();
    println!("alpha {alpha}, E {orientation}: rung | alone (tau_tr, tau_rot, passes) | warm | rel");
    for &s in sizes {
        let p = scene(alpha, s);
        let mut start = None;
        for &r in &ladder {
            let host = galerkin_host(&p, r).unwrap().unwrap();
            let alone = galerkin_impurity(&p, &host, r).unwrap();
            let warm = galerkin_impurity_from(&p, &host, r, start).unwrap();
            let show = |x: &Result<roughgas::theory::galerkin::GalerkinImpurity, _>| match x {
                Ok(i) => format!("({:.7}, {:.7}, {})", i.tau_tr, i.tau_rot, i.passes),
                Err(e) => format!("{e:?}"),
            };
            let rel = match (&alone, &warm) {
                (Ok(a), Ok(b)) => ((a.tau_tr - b.tau_tr) / a.tau_tr)
                    .abs()
                    .max(((a.tau_rot - b.tau_rot) / a.tau_rot).abs()),
                _ => f64::NAN,
            };
            println!(
                "  S {s:.4} ({}, {}) | {} | {} | {rel:.1e}",
                r.spin_nodes,
                r.laguerre,
                show(&alone),
                show(&warm)
            );
            start = warm.as_ref().ok().map(|i| (i.tau_tr, i.tau_rot));
        }
    }
    drop(hosts);
}

/// One solved line: per point its size, rungs' (tau_tr, tau_rot), status and change, and
/// passes per rung.
type LinePoint = (
    f64,
    Vec<Option<(f64, f64)>>,
    &'static str,
    Option<f64>,
    Vec<usize>,
);

/// Size `k` of a fig2-like line of `n` sizes, log-spaced over S 0.3..2.5.
fn line_size(k: usize, n: usize) -> f64 {
    0.3 * (2.5f64 / 0.3).powf(k as f64 / (n - 1).max(1) as f64)
}

/// The mean passes of eq. 5.4 per rung over the points that reached the rung (0: no answer),
/// two decimals each.
fn mean_passes<'a>(passes: impl Iterator<Item = &'a [usize]> + Clone, rungs: usize) -> Vec<String> {
    (0..rungs)
        .map(|r| {
            let v: Vec<usize> = passes.clone().map(|p| p[r]).filter(|&k| k > 0).collect();
            format!(
                "{:.2}",
                v.iter().sum::<usize>() as f64 / v.len().max(1) as f64
            )
        })
        .collect()
}

/// A fig2-like line of `n` sizes, log-spaced over S 0.3..2.5 at `alpha`, E = `orientation`,
/// on the host ladder solved once, cut into blocks of `block` points (galerkin.md eq. 16.1;
/// `block` 1: every point alone, the standalone `hcs` answer): the points and the wall seconds
/// (blocks one after the other, each pass parallel inside, as `points`).
fn solve_line(
    alpha: f64,
    orientation: usize,
    n: usize,
    block: usize,
    hosts: &HostLadder,
) -> (Vec<LinePoint>, f64) {
    let ladder = resolutions(None, None, None, Some(orientation)).unwrap();
    let sizes: Vec<f64> = (0..n).map(|k| line_size(k, n)).collect();
    let t0 = Instant::now();
    let mut out = Vec::with_capacity(n);
    for chunk in sizes.chunks(block) {
        let mut line = GalerkinLine::new(&ladder, Some(hosts));
        for &s in chunk {
            let g = line.point(&scene(alpha, s)).unwrap();
            let taus = g.rungs.iter().map(|r| r.tau_tr.zip(r.tau_rot)).collect();
            out.push((
                s,
                taus,
                g.status().as_str(),
                g.change(),
                line.last_passes().to_vec(),
            ));
        }
    }
    (out, t0.elapsed().as_secs_f64())
}

/// The process's CPU seconds (user + system, every thread) from /proc/self/stat (clock ticks
/// of 10 ms: use over seconds of work), 0 where it cannot be read.
fn process_cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // the fields after the command name (which is in parentheses): utime, stime are 14, 15
    let rest = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<f64> = rest
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|x| x.parse().ok())
        .collect();
    f.iter().sum::<f64>() / 100.0
}

/// The impurity's operator at the default fine rung by the rank-one sums (eqs. 13.1-13.6,
/// 19.1-19.4) against element by element (eq. 12.7): the largest difference relative to the
/// element and to its row's largest, and tau from each on the same basis.
fn lcheck(alpha: f64, s: f64) {
    let p = scene(alpha, s);
    let ladder = resolutions(None, None, None, Some(1)).unwrap();
    // the ladder as `hcs` climbs it: the fine rung started at the coarse rung's ratios (eq. 13.8)
    let coarse_host = galerkin_host(&p, ladder[0]).unwrap().unwrap();
    let coarse = galerkin_impurity(&p, &coarse_host, ladder[0])
        .unwrap()
        .unwrap();
    lcheck_at(&p, &coarse_host, &coarse);
    let r = ladder[1];
    let host = galerkin_host(&p, r).unwrap().unwrap();
    let imp = galerkin_impurity_from(&p, &host, r, Some((coarse.tau_tr, coarse.tau_rot)))
        .unwrap()
        .unwrap();
    lcheck_at(&p, &host, &imp);
}

fn lcheck_at(
    p: &ImpurityProblem,
    host: &GalerkinHost,
    imp: &roughgas::theory::galerkin::impurity::GalerkinImpurity,
) {
    let (alpha, s) = (p.pair12.alpha, p.impurity.sigma / p.host.sigma);
    let b = &imp.basis;
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let sig = 0.5 * (p.impurity.sigma + p.host.sigma);
    let el = roughgas::theory::galerkin::correlated::CorrelatedElements::new(b, &rule, sig, 1.0)
        .unwrap();
    let fast = lorentz_operator(p, host, b);
    let slow = el.contract_by_elements(b, &host.basis, &host.a);
    let n = b.n();
    let (mut worst_el, mut worst_row) = (0.0f64, 0.0f64);
    for (rf, rs) in fast.chunks(n).zip(slow.chunks(n)) {
        let m = rs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in rf.iter().zip(rs) {
            worst_row = worst_row.max((x - y).abs() / m);
            worst_el = worst_el.max((x - y).abs() / y.abs().max(1e-300));
        }
    }
    let t = |l: &[f64]| tau(host, b, &null_vector_of(l, host, b).unwrap());
    println!(
        "alpha {alpha} S {s}, N {n}, refs {:?}, passes {}: L rank-one vs by elements: max rel to element {worst_el:.2e}, to row max {worst_row:.2e}; tau {:?} vs {:?}",
        (b.temps[b.centre.0], b.rots[b.centre.1]),
        imp.passes,
        t(&fast),
        t(&slow)
    );
}

/// Milliseconds of one pass of eq. 5.4 (the operator of eq. 5.1, the drift, the null vector of
/// eq. 5.2 and its moments) at each resolution step (K, P, E) at alpha 0.9, S 1.5 (median of
/// 5), the host at that step solved once: a point's cost is its passes times these.
fn pass_costs(orientation: usize) {
    let p = scene(0.9, 1.5);
    println!("one pass at alpha 0.9, S 1.5 (ms, median of 5):");
    for (k, pp) in [(12, 3), (16, 4), (20, 5)] {
        let r = Resolution {
            spin_nodes: k,
            laguerre: pp,
            decades: 3.0,
            orientation,
        };
        let host = galerkin_host(&p, r).unwrap().unwrap();
        let imp = galerkin_impurity(&p, &host, r).unwrap().unwrap();
        let basis = &imp.basis;
        let (t_l, l) = timed(5, || lorentz_operator(&p, &host, basis));
        let (t_s, _) = timed(5, || {
            let a = null_vector_of(&l, &host, basis).unwrap();
            roughgas::theory::galerkin::host::moments(basis, &a)
        });
        println!(
            "  (K, P, E) = ({k}, {pp}, {orientation}), N {}: {:.2} ms a pass ({:.2} operator, {:.2} drift + null vector + moments)",
            r.n(),
            (t_l + t_s) * 1e3,
            t_l * 1e3,
            t_s * 1e3
        );
    }
}

/// `line N [E [B,B,..]]`: the line of [`solve_line`] at alpha 0.9 and 0.7 standalone (block 1)
/// and in blocks of each B (default the library's `LINE_BLOCK`): ms a point, mean passes per
/// rung, certified points, and each rung's largest relative distance from the standalone
/// answer (statuses compared point by point).
fn line_mode(n: usize, orientation: usize, blocks: &[usize]) {
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "line of {n} sizes S 0.3..2.5 (log), E {orientation}, host once; threads {}, load {}",
        rayon::current_num_threads(),
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    for alpha in [0.9, 0.7] {
        let hosts = HostLadder::solve(
            &scene(alpha, 1.0),
            &resolutions(None, None, None, Some(orientation)).unwrap(),
        )
        .unwrap();
        let (alone, t_alone) = solve_line(alpha, orientation, n, 1, &hosts);
        let report = |name: &str, pts: &[LinePoint], t: f64| {
            let rungs = pts[0].4.len();
            let mean = mean_passes(pts.iter().map(|x| x.4.as_slice()), rungs);
            let ones: Vec<String> = (0..rungs)
                .map(|r| format!("{}", pts.iter().filter(|x| x.4[r] == 1).count()))
                .collect();
            let certified = pts.iter().filter(|x| x.2 == "converged").count();
            println!(
                "  alpha {alpha} {name}: {:.2} ms a point ({:.2} s), passes per rung {} (1-pass points {}), certified {certified}/{}",
                t * 1e3 / pts.len() as f64,
                t,
                mean.join(", "),
                ones.join(", "),
                pts.len()
            );
        };
        report("standalone (B 1)", &alone, t_alone);
        for &b in blocks {
            let (pts, t) = solve_line(alpha, orientation, n, b, &hosts);
            report(&format!("line B {b}"), &pts, t);
            // distance from the standalone answer, per rung, and statuses
            let rel = |x: Option<(f64, f64)>, y: Option<(f64, f64)>| match (x, y) {
                (Some(x), Some(y)) => ((x.0 - y.0) / y.0).abs().max(((x.1 - y.1) / y.1).abs()),
                (None, None) => 0.0,
                _ => f64::INFINITY,
            };
            let mut worst = vec![(0.0f64, 0.0f64); pts[0].1.len()];
            let (mut same, mut status_differs) = (0, Vec::new());
            for (a, l) in alone.iter().zip(&pts) {
                let mut identical = true;
                for (r, (x, y)) in l.1.iter().zip(&a.1).enumerate() {
                    let d = rel(*x, *y);
                    identical &= x == y;
                    if d > worst[r].0 {
                        worst[r] = (d, a.0);
                    }
                }
                if identical {
                    same += 1;
                }
                if a.2 != l.2 {
                    status_differs.push(format!("S {:.4} {} -> {}", a.0, a.2, l.2));
                }
            }
            let w: Vec<String> = worst
                .iter()
                .map(|(d, s)| format!("{d:.1e} (S {s:.4})"))
                .collect();
            println!(
                "    vs standalone: {same}/{} points bit-identical on every rung; largest relative distance per rung {}; status differs at {} points {:?}",
                pts.len(),
                w.join(", "),
                status_differs.len(),
                status_differs
            );
        }
    }
}

/// `throughput N [E]`: what `sweep --theory galerkin` and `figure` do with a line (galerkin.md
/// §16, §21): the host ladder solved once, then `n` sizes log-spaced over S 0.3..2.5 as a line
/// in blocks of `LINE_BLOCK`, the blocks in parallel (`convergence::line_points`, fig2's
/// route), at alpha 0.9 and 0.7: wall and process CPU (every thread, /proc/self/stat, 10 ms
/// ticks) for the host ladder and per point, passes per rung, certified points.
fn throughput(n: usize, orientation: usize) {
    let ladder = resolutions(None, None, None, Some(orientation)).unwrap();
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "throughput: {n} sizes S 0.3..2.5 (log), E {orientation}, blocks of {LINE_BLOCK} in parallel; threads {}, load {}",
        rayon::current_num_threads(),
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    for alpha in [0.9, 0.7] {
        let (t0, c0) = (Instant::now(), process_cpu_seconds());
        let hosts = HostLadder::solve(&scene(alpha, 1.0), &ladder).unwrap();
        let (t1, c1) = (Instant::now(), process_cpu_seconds());
        let problems: Vec<ImpurityProblem> =
            (0..n).map(|k| scene(alpha, line_size(k, n))).collect();
        let points = line_points(&ladder, &hosts, &problems).unwrap();
        let (wall, cpu) = (t1.elapsed().as_secs_f64(), process_cpu_seconds() - c1);
        let rungs = ladder.len();
        let mean = mean_passes(points.iter().map(|x| x.1.as_slice()), rungs);
        let certified = points
            .iter()
            .filter(|(g, _)| g.status().as_str() == "converged")
            .count();
        println!(
            "  alpha {alpha}: host ladder {:.0} ms wall ({:.2} CPU-s); line {:.2} ms wall, {:.2} ms CPU a point ({wall:.2} s, {cpu:.2} CPU-s); passes per rung {}; certified {certified}/{n}",
            (t1 - t0).as_secs_f64() * 1e3,
            c1 - c0,
            wall * 1e3 / n as f64,
            cpu * 1e3 / n as f64,
            mean.join(", ")
        );
    }
}

fn main() {
    // `throughput N [E]`: a line as sweep and figure solve it, blocks in parallel (§21)
    if std::env::args().nth(1).as_deref() == Some("throughput") {
        let arg = |i: usize, d: usize| std::env::args().nth(i).map_or(d, |v| v.parse().unwrap());
        throughput(arg(2, 400), arg(3, 1));
        return;
    }
    // `line N [E [B,B,..]]`: a fig2-like line solved in blocks (galerkin.md §16)
    if std::env::args().nth(1).as_deref() == Some("line") {
        let arg = |i: usize, d: usize| std::env::args().nth(i).map_or(d, |v| v.parse().unwrap());
        let blocks: Vec<usize> = std::env::args().nth(4).map_or(vec![LINE_BLOCK], |v| {
            v.split(',').map(|x| x.parse().unwrap()).collect()
        });
        line_mode(arg(2, 400), arg(3, 1), &blocks);
        pass_costs(arg(3, 1));
        return;
    }
    // `passes [E]`: the cost of one pass per resolution step alone (galerkin.md §19)
    if std::env::args().nth(1).as_deref() == Some("passes") {
        let e = std::env::args().nth(2).map_or(1, |v| v.parse().unwrap());
        pass_costs(e);
        return;
    }
    // `operator K P E ROUNDS`: the impurity's operator alone at alpha 0.9, S 1.5 (profiling)
    if std::env::args().nth(1).as_deref() == Some("operator") {
        let arg = |i: usize, d: usize| std::env::args().nth(i).map_or(d, |v| v.parse().unwrap());
        let r = Resolution {
            spin_nodes: arg(2, 20),
            laguerre: arg(3, 5),
            decades: 3.0,
            orientation: arg(4, 1),
        };
        let p = scene(0.9, 1.5);
        let host = galerkin_host(&p, r).unwrap().unwrap();
        let imp = galerkin_impurity(&p, &host, r).unwrap().unwrap();
        let rounds = arg(5, 50);
        let cpu0 = process_cpu_seconds();
        let (t, _) = timed(rounds, || lorentz_operator(&p, &host, &imp.basis));
        let cpu = (process_cpu_seconds() - cpu0) / rounds as f64;
        println!(
            "operator at N {}: {:.3} ms (median wall), {:.3} ms CPU a call (all threads)",
            r.n(),
            t * 1e3,
            cpu * 1e3
        );
        return;
    }
    // `lcheck ALPHA S`: the operator by the rank-one sums (eqs. 13.1-13.6, 19.1-19.4) against
    // element by element (eq. 12.7) at the default fine rung, and tau from each on one basis
    if std::env::args().nth(1).as_deref() == Some("lcheck") {
        let f = |i: usize| -> f64 { std::env::args().nth(i).unwrap().parse().unwrap() };
        lcheck(f(2), f(3));
        return;
    }
    // `warm ALPHA S1,S2,...`: eq. 13.8 against eq. 5.4 alone
    if std::env::args().nth(1).as_deref() == Some("warm") {
        let alpha: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
        let sizes: Vec<f64> = std::env::args()
            .nth(3)
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        warm(alpha, 1, &sizes);
        return;
    }
    let arg = |i: usize, d: usize| std::env::args().nth(i).map_or(d, |v| v.parse().unwrap());
    // `points ROUNDS [E]`: only the certified points (for profiling)
    if std::env::args().nth(1).as_deref() == Some("points") {
        certified_points(arg(2, 5), arg(3, 1));
        return;
    }
    // `floor K P [E]`: the floating-point floor of the answer at one resolution
    if std::env::args().nth(1).as_deref() == Some("floor") {
        let scene: Option<(f64, f64)> = std::env::args()
            .nth(5)
            .zip(std::env::args().nth(6))
            .map(|(a, s)| (a.parse().unwrap(), s.parse().unwrap()));
        let scenes = scene.map_or(vec![(0.9, 1.4), (0.9, 1.5), (0.7, 1.25)], |x| vec![x]);
        floor(arg(2, 16), arg(3, 4), arg(4, 1), &scenes);
        return;
    }
    let rounds: usize = std::env::args()
        .nth(1)
        .map_or(5, |v| v.parse().expect("ROUNDS"));
    let orientation: usize = std::env::args().nth(2).map_or(0, |v| v.parse().expect("E"));
    let res = |k, p| Resolution {
        spin_nodes: k,
        laguerre: p,
        decades: 3.0,
        orientation,
    };
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "threads {}, rounds {rounds}, E {orientation}, load average {}",
        rayon::current_num_threads(),
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!("per point and per resolution step (ms, medians):");
    println!(
        "{:>6} {:>5} {:>3} {:>3} {:>4} | {:>9} {:>11} {:>6} {:>14}",
        "alpha", "S", "K", "P", "N", "host ms", "impurity ms", "passes", "ms per pass"
    );
    let steps: &[(usize, usize)] = if orientation == 0 {
        &[(8, 2), (12, 2), (12, 3), (16, 3), (12, 4)]
    } else {
        &[(8, 2), (12, 2), (12, 3), (16, 3), (12, 4), (16, 4)]
    };
    for (alpha, s) in [(0.9, 1.4), (0.9, 1.5), (0.7, 1.25)] {
        let p = scene(alpha, s);
        for &(k, pp) in steps {
            let r = res(k, pp);
            let (th, host) = timed(rounds, || galerkin_host(&p, r).unwrap().unwrap());
            let (ti, imp) = timed(rounds, || galerkin_impurity(&p, &host, r).unwrap().unwrap());
            println!(
                "{alpha:>6} {s:>5} {k:>3} {pp:>3} {:>4} | {:>9.2} {:>11.2} {:>6} {:>14.2}",
                r.n(),
                th * 1e3,
                ti * 1e3,
                imp.passes,
                ti * 1e3 / imp.passes as f64
            );
        }
    }

    println!();
    certified_points(rounds, orientation);

    // the same operator by the two routes, and the conditioning floor (alpha 0.9, S 1.5, K 12, P 3)
    let p = scene(0.9, 1.5);
    let r = res(12, 3);
    let host = galerkin_host(&p, r).unwrap().unwrap();
    let imp = galerkin_impurity(&p, &host, r).unwrap().unwrap();
    let basis = &imp.basis;
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let sigma12 = 0.5 * (p.impurity.sigma + p.host.sigma);
    let (t_fast, fast) = timed(rounds, || lorentz_operator(&p, &host, basis));
    let (t_tensor, _) = timed(rounds, || {
        PairTensor::derive(basis, &host.basis, &rule, sigma12, 1.0)
    });
    // the general form at E = 1 costs seconds a pass: once
    let general_rounds = if orientation == 0 { rounds } else { 1 };
    let (t_general, general) = timed(general_rounds, || {
        PairTensor::derive_general(basis, &host.basis, &rule, sigma12, 1.0)
            .contract_partner(&host.a)
    });
    let solve = |l: &[f64]| tau(&host, basis, &null_vector_of(l, &host, basis).unwrap());
    let (a, b) = (solve(&fast), solve(&general));
    println!(
        "\nimpurity operator at alpha 0.9, S 1.5, K 12, P 3, E {orientation} (one pass): \
         marginal route (contracted) {:.2} ms, marginal route (full tensor) {:.2} ms, general \
         block form {:.2} ms: x{:.0}",
        t_fast * 1e3,
        t_tensor * 1e3,
        t_general * 1e3,
        t_general / t_fast
    );
    let rel = |x: [f64; 2], y: [f64; 2]| {
        ((x[0] - y[0]) / y[0])
            .abs()
            .max(((x[1] - y[1]) / y[1]).abs())
    };
    println!(
        "  tau by the two routes: {a:?} {b:?}, largest relative difference {:.1e}",
        rel(a, b)
    );
    // the floor: the general route's operator with every element moved by one rounding
    // (relative 2^-53 Gaussian noise, three seeds)
    for seed in 0..3 {
        println!(
            "  floor: operator rounded differently (seed {seed}): relative change of tau {:.1e}",
            rel(solve(&rounded_differently(&general, seed)), b)
        );
    }

    // the drift matrix (eq. 3.2) directly and from the unit basis (eq. 13.7), and its floor:
    // the direct one with every element moved by one rounding
    let (direct, unit) = (basis.drift_matrix(), drift_of(basis));
    let with = |d: &[f64]| {
        tau(
            &host,
            basis,
            &null_vector_with(&fast, d, &host, basis).unwrap(),
        )
    };
    let dref = with(&direct);
    println!(
        "  drift direct vs from the unit basis: relative change of tau {:.1e}",
        rel(with(&unit), dref)
    );
    for seed in 0..3 {
        println!(
            "  floor: drift rounded differently (seed {seed}): relative change of tau {:.1e}",
            rel(with(&rounded_differently(&direct, seed)), dref)
        );
    }

    // A/B of the whole command against the reference binary, alternated
    let reference =
        std::env::var("GALERKIN_REF_BIN").unwrap_or_else(|_| "/work/wt/roughgas-ref".into());
    let new =
        std::env::var("GALERKIN_NEW_BIN").unwrap_or_else(|_| "target/release/roughgas".into());
    if !std::path::Path::new(&reference).exists() {
        println!("\nno reference binary at {reference}: A/B skipped");
        return;
    }
    println!("\nA/B `hcs --theory galerkin --json` (both rungs, host included; wall s, medians):");
    for (alpha, s) in [(0.9, 1.4), (0.9, 1.5), (0.7, 1.25)] {
        let args = [
            "hcs".to_string(),
            "--theory".into(),
            "galerkin".into(),
            "--json".into(),
            "--alpha".into(),
            alpha.to_string(),
            "--beta".into(),
            "-0.5".into(),
            "--kappa".into(),
            "0.4".into(),
            "--mass-ratio".into(),
            (s * s * s).to_string(),
            "--size-ratio".into(),
            s.to_string(),
            "--galerkin-orientation".into(),
            orientation.to_string(),
        ];
        let (mut ta, mut tb) = (Vec::new(), Vec::new());
        for _ in 0..rounds {
            for (bin, t) in [(&reference, &mut ta), (&new, &mut tb)] {
                let t0 = Instant::now();
                let out = std::process::Command::new(bin)
                    .args(&args)
                    .output()
                    .unwrap();
                assert!(
                    out.status.success(),
                    "{bin}: {}",
                    String::from_utf8_lossy(&out.stderr)
                );
                t.push(t0.elapsed().as_secs_f64());
            }
        }
        let (ta, tb) = (median(ta), median(tb));
        println!(
            "  alpha {alpha}, S {s}: reference {ta:.3} s, this build {tb:.3} s, x{:.1}",
            ta / tb
        );
    }
}

/// `v` with every element moved by about one rounding (relative 2^-53 Gaussian noise, seeded):
/// the floating-point floor of a solve (galerkin.md §6.2).
fn rounded_differently(v: &[f64], seed: u64) -> Vec<f64> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    v.iter()
        .map(|x| {
            let g: f64 = StandardNormal.sample(&mut rng);
            x * (1.0 + g * f64::EPSILON / 2.0)
        })
        .collect()
}
