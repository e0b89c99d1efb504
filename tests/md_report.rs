//! What the MD report says about its own run (the reporting part of `md/run.rs`, issue 15):
//! every estimate is the observer's estimate of the series it names (observables.md §2), the
//! counts add up, the clock is host collisions / (N2/2) (conventions.md), the homogeneity
//! summary is the extreme over the fluid samples (md.md §5), `stationary` is the conjunction of
//! its parts; and an impurity identical to the host has tau_tr = tau_rot = 1 by symmetry.

use roughgas::md::{self, ImpurityMode, MdSettings, RunOptions, Stopped};
use roughgas::observe::{analyze_replicas, Estimate, Observation};
use roughgas::ImpurityProblem;

/// Impurity identical to the host (alpha = 0.9, beta = 0, kappa = 0.4: rotation and translation exchange energy fast, so tau_rot decorrelates in a few collisions): one gas of 2N
/// particles with half of them labelled impurities.
fn identical() -> ImpurityProblem {
    ImpurityProblem::new(0.9, 0.0, 0.9, 0.0, 0.4, 0.4, 1.0, 1.0).unwrap()
}

fn settings(hosts: usize, impurities: usize, cpp: f64) -> MdSettings {
    MdSettings {
        hosts,
        impurities,
        packing: 0.02,
        collisions_per_particle: cpp,
        seed: 7,
        impurity_mode: ImpurityMode::Mixture,
        ..MdSettings::default()
    }
}

fn run(s: &MdSettings) -> md::MdReport {
    let opts = RunOptions {
        quiet: true,
        keep_series: true,
        ..Default::default()
    };
    md::simulate(&identical(), s, &opts).unwrap()
}

/// The observer's estimate of `f` on the reported series (sampled every `sample_every`).
fn of(r: &md::MdReport, s: &MdSettings, f: impl Fn(&Observation) -> f64) -> Estimate {
    let x: Vec<f64> = r.series.iter().map(|x| f(&x.observation)).collect();
    analyze_replicas(&[&x], s.sample_every)
}

/// 1500 hosts + 1500 identical impurities, 300 collisions per particle (about 1 s): the
/// reported tau_tr and tau_rot are 1 within 4 of their error bars, and those error bars are
/// small enough that a 2 % error in T1tr or T1rot (or T2tr, T2rot) shows: 4 sigma < 2 %
/// (measured: sigma 0.002 for tau_tr, 0.004 for tau_rot, whose correlation time is ~2
/// collisions per particle against ~0.6).
/// Each reported number is the one its definition gives from the reported series and counts.
#[test]
fn identical_impurity_report_is_consistent_and_has_unit_ratios() {
    let s = settings(1500, 1500, 300.0);
    let r = run(&s);
    assert!(r.failure.is_none() && r.homogeneous, "{:?}", r.failure);
    for (name, e) in [("tau_tr", &r.tau_tr), ("tau_rot", &r.tau_rot)] {
        assert!(e.stderr > 0.0 && 4.0 * e.stderr < 0.02, "{name}: {e:?}");
        assert!((e.mean - 1.0).abs() < 4.0 * e.stderr, "{name}: {e:?}");
    }
    // each estimate is that of its own series (not of a neighbour's)
    // the ratios as one run's coupled series (observables.md eq. 2.5b; a mixture: the host's
    // theta coupled to the impurity's ratios too)
    let series = |f: fn(&Observation) -> f64| {
        vec![r
            .series
            .iter()
            .map(|x| f(&x.observation))
            .collect::<Vec<f64>>()]
    };
    let (host, imp) = roughgas::observe::analyze_coupled(
        &[series(|o| o.host.t_rot / o.host.t_tr)],
        &[
            series(|o| o.impurity.t_tr / o.host.t_tr),
            series(|o| o.impurity.t_rot / o.host.t_rot),
        ],
        s.sample_every,
        true,
    );
    assert_eq!(r.theta, host[0]);
    assert_eq!(r.tau_tr, imp[0]);
    assert_eq!(r.tau_rot, imp[1]);
    let (h, i) = (&r.cumulants.host, &r.cumulants.impurity);
    assert_eq!(h.a20, of(&r, &s, |o| o.host.cumulants.a20));
    assert_eq!(h.a02, of(&r, &s, |o| o.host.cumulants.a02));
    assert_eq!(h.a11, of(&r, &s, |o| o.host.cumulants.a11));
    assert_eq!(h.b, of(&r, &s, |o| o.host.cumulants.b));
    assert_eq!(i.a20, of(&r, &s, |o| o.impurity.cumulants.a20));
    assert_eq!(i.a02, of(&r, &s, |o| o.impurity.cumulants.a02));
    assert_eq!(i.a11, of(&r, &s, |o| o.impurity.cumulants.a11));
    assert_eq!(i.b, of(&r, &s, |o| o.impurity.cumulants.b));
    // the verdict is the conjunction of its parts (not --until-stationary: no cap clause)
    let parts = r.theta.stationary && r.tau_tr.stationary && r.tau_rot.stationary;
    assert_eq!(r.stationary, parts && r.homogeneous);
    assert_eq!(r.stopped, Stopped::Cap);
    // counts and clock
    let c = &r.collisions_by_pair;
    assert_eq!(r.collisions, c.n22 + c.n12 + c.n11);
    assert!(c.n12 > 0 && c.n11 > 0);
    assert_eq!(r.collisions_per_particle, c.n22 as f64 / 750.0);
    assert_eq!(r.collisions_per_particle, 300.0);
    assert_eq!((r.hosts, r.impurities, r.packing), (1500, 1500, 0.02));
    // collisions per second of the event loop: the loop's collisions over its seconds
    let loop_s = r.timings.seconds("events");
    assert!(loop_s > 0.0);
    let cps = r.collisions as f64 / loop_s;
    assert!((r.collisions_per_second - cps).abs() <= 1e-9 * cps, "{r:?}");
    // per-stage times are the sampled stages' shares of the loop time (md/run.rs
    // add_stage_timings): they sum to the loop time (to rounding) and none is negligible (each
    // above 0.1 % of the loop)
    let stages: Vec<f64> = ["predict", "calendar", "collide", "cells"]
        .iter()
        .map(|k| r.timings.seconds(&format!("events:{k}")))
        .collect();
    for t in &stages {
        assert!(*t > 1e-3 * loop_s, "{stages:?} vs {loop_s}");
    }
    let sum: f64 = stages.iter().sum();
    assert!(
        (sum - loop_s).abs() <= 1e-9 * loop_s,
        "{stages:?} vs {loop_s}"
    );
    // homogeneity summary: extremes over the fluid samples (all but the initial one)
    let fluid = &r.series[1..];
    let max = |f: fn(&md::Sample) -> f64| fluid.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
    let inst = &r.instability;
    assert_eq!(
        inst.flow_fraction_max,
        Some(max(|x| x.homogeneity.flow_fraction))
    );
    assert_eq!(
        inst.density_ratio_max,
        Some(max(|x| x.homogeneity.density_ratio))
    );
    let last = r.series.last().unwrap().homogeneity;
    assert_eq!(
        inst.limits,
        last.limits(s.flow_threshold, s.density_threshold)
    );
    // 3000 particles: 3 coarse bins per side, no warning (md.md eq. 5.1)
    assert_eq!(inst.bins_per_side, 3);
    assert!(inst.warning.is_none());
    assert_eq!(r.series.len(), 601);
}

/// Without impurities the impurity estimates are missing ("no impurities"), the verdict is
/// theta's and the homogeneity's alone; 200 hosts have 2 bins per side and get the warning.
#[test]
fn no_impurities_report() {
    let s = settings(200, 0, 20.0);
    let r = run(&s);
    for e in [
        &r.tau_tr,
        &r.tau_rot,
        &r.cumulants.impurity.a20,
        &r.cumulants.impurity.b,
    ] {
        assert!(e.mean.is_nan() && !e.stationary, "{e:?}");
        assert_eq!(e.reason.as_deref(), Some("no impurities"));
    }
    assert_eq!(r.theta, of(&r, &s, |o| o.host.t_rot / o.host.t_tr));
    assert_eq!(r.stationary, r.theta.stationary && r.homogeneous);
    assert_eq!(r.collisions_by_pair.n12 + r.collisions_by_pair.n11, 0);
    assert_eq!(r.instability.bins_per_side, 2);
    assert!(r.instability.warning.is_some());
}

/// The event loop's time per collision split by event kind (md.md eq. 8.5) adds up: the kinds'
/// `events_per_collision x ns_per_event` sum to `ns_per_collision` = 1e9 / collisions per
/// second, the crossings and stale events are the counted ones, the collision events of a
/// mixture are all two-sided and those of tracer mode split into two-sided (host-host) and
/// one-sided (tracer) ones with every popped event in one kind; with replicas, over all of
/// them. A kind's cost off by 2 % breaks the sum by ~2 % of its share (>= 5 % of the total for
/// each kind checked below, so >= 1e-3 against the 1e-9 allowed).
#[test]
fn event_costs_split_the_loop_time_by_kind() {
    let tracer = MdSettings {
        impurity_mode: ImpurityMode::Tracer,
        ..settings(1000, 500, 30.0)
    };
    let pooled = MdSettings {
        replicas: 2,
        ..tracer.clone()
    };
    for (name, s) in [
        ("mixture", settings(1000, 500, 30.0)),
        ("tracer", tracer),
        ("replicas", pooled),
    ] {
        let opts = RunOptions {
            quiet: true,
            ..Default::default()
        };
        let r = md::simulate(&identical(), &s, &opts).unwrap();
        let c = &r.event_costs;
        let total = c.ns_per_collision.expect("collisions were made");
        assert!(
            (total - 1e9 / r.collisions_per_second).abs() <= 1e-9 * total,
            "{name}: {c:?}"
        );
        let kinds = [c.crossing, c.collision, c.tracer, c.stale];
        let sum: f64 = kinds
            .iter()
            .flatten()
            .map(|k| k.events_per_collision * k.ns_per_event)
            .sum();
        assert!(
            (sum - total).abs() <= 1e-9 * total,
            "{name}: {sum} vs {total}"
        );
        let n = r.collisions as f64;
        let cross = c.crossing.unwrap();
        assert!((cross.events_per_collision - r.crossings as f64 / n).abs() < 1e-12);
        let stale = c.stale.unwrap();
        assert!((stale.events_per_collision - r.stale_events as f64 / n).abs() < 1e-12);
        let popped: f64 = kinds.iter().flatten().map(|k| k.events_per_collision).sum();
        assert!(
            (popped - r.events as f64 / n).abs() < 1e-9,
            "{name}: {popped}"
        );
        for k in kinds.iter().flatten() {
            assert!(
                k.ns_per_event > 0.0 && k.ns_per_event.is_finite(),
                "{name}: {c:?}"
            );
            assert!(
                k.events_per_collision * k.ns_per_event > 0.05 * total
                    || k.events_per_collision < 0.5,
                "{name}: {c:?}"
            );
        }
        let collision = c.collision.unwrap();
        if name == "mixture" {
            assert!(c.tracer.is_none(), "{c:?}");
            // every collision is a two-sided collision event (plus the rare grazing pops)
            assert!((collision.events_per_collision - 1.0).abs() < 0.01, "{c:?}");
        } else {
            // tracer mode: host-host events are two-sided, impurity-host ones one-sided; the
            // split follows the timed events, so each within its binomial error of the counts
            let tr = c.tracer.expect("tracer events");
            let (n22, n12) = (
                r.collisions_by_pair.n22 as f64,
                r.collisions_by_pair.n12 as f64,
            );
            let timed = r.events as f64 / md::engine::TIMED_EVERY as f64;
            for (est, exact) in [
                (collision.events_per_collision, n22 / n),
                (tr.events_per_collision, n12 / n),
            ] {
                let p = exact * n / r.events as f64;
                let sd = (p * (1.0 - p) / timed).sqrt() * r.events as f64 / n;
                assert!(
                    (est - exact).abs() < 5.0 * sd + 0.01 * exact,
                    "{name}: {est} vs {exact} (sd {sd})"
                );
            }
        }
    }
}
