//! The seed-against-seed study of observables.md eq. 2.13 at the rotational runaway, on the
//! coupled rule (eq. 2.5b): DSMC of sigma1/sigma2 = 1.5, m1/m2 = 3.375, alpha 0.9, beta -0.5,
//! 1000 hosts + 1000 impurities, one replica of 8675 collisions per particle, 40 seeds. Long
//! (~1 CPU-minute): `cargo test --release --test ebar_coupled_dsmc -- --ignored`.

use roughgas::dsmc::{simulate, DsmcSettings, RunOptions};
use roughgas::observe::Estimate;
use roughgas::ImpurityProblem;

/// sd of the seeds' means over the rms of their bars (eq. 2.13); 1 when the bars are honest.
fn sd_over_rms(es: &[Estimate]) -> f64 {
    let n = es.len() as f64;
    let m = es.iter().map(|e| e.mean).sum::<f64>() / n;
    let sd = (es.iter().map(|e| (e.mean - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let rms = (es.iter().map(|e| e.stderr * e.stderr).sum::<f64>() / n).sqrt();
    sd / rms
}

/// tau_tr's bars over all 40 seeds: sd/rms within 1 +- 0.35 (3 x its sampling sd
/// 1/sqrt(2 x 39) = 0.113). main's rule (Sokal's own window) gave 1.53 on these seeds (eq.
/// 2.13, 2.13b), 4.7 sd above 1; the coupled rule 1.0-1.1. tau_rot keeps its own rule (it is
/// the slowest series): 1.06 on both.
#[test]
#[ignore = "40 DSMC runs at the runaway, ~1 CPU-minute"]
fn runaway_tau_tr_bars_are_honest_seed_against_seed() {
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 3.375, 1.5).unwrap();
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let (mut tr, mut rot) = (Vec::new(), Vec::new());
    for seed in 1..=40 {
        let s = DsmcSettings {
            hosts: 1000,
            impurities: 1000,
            collisions_per_particle: 8675.0,
            replicas: 1,
            seed,
            ..Default::default()
        };
        let r = simulate(&p, &s, &opts).unwrap();
        tr.push(r.tau_tr);
        rot.push(r.tau_rot);
    }
    let (a, b) = (sd_over_rms(&tr), sd_over_rms(&rot));
    eprintln!("sd/rms: tau_tr {a:.3}, tau_rot {b:.3}");
    assert!((a - 1.0).abs() < 0.35, "tau_tr sd/rms {a}");
    assert!((b - 1.0).abs() < 0.35, "tau_rot sd/rms {b}");
}
