//! Invariants of the engine's cells, occupancy bits and predictions, checked against
//! brute force (derivations/md.md §3-§4).

use super::engine::{Engine, NONE};
use super::{init, MdSettings};
use crate::model::ImpurityProblem;

fn engine(alpha: f64, hosts: usize, impurities: usize, packing: f64, seed: u64) -> Engine {
    let p =
        ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, 1.25f64.powi(3), 1.25).unwrap();
    let s = MdSettings {
        hosts,
        impurities,
        packing,
        seed,
        impurity_mode: super::ImpurityMode::Mixture,
        ..MdSettings::default()
    };
    init::start(&p, &s).unwrap()
}

/// Every particle sits exactly once in the list of the cell that contains its position, and
/// a cell's occupancy bit is set exactly when its list is not empty.
fn check_cells(e: &Engine) {
    let n = e.len();
    let mut seen = vec![0u32; n];
    let w = e.l / e.m as f64;
    for c in 0..e.head.len() {
        let bit = (e.occ[c >> 6] >> (c & 63)) & 1;
        assert_eq!(bit == 1, e.head[c] != NONE, "occupancy bit of cell {c}");
        let mut k = e.head[c];
        while k != NONE {
            let ku = k as usize;
            seen[ku] += 1;
            assert_eq!(
                e.cell_index(e.slot[ku].cc),
                c,
                "particle {ku} listed in cell {c}"
            );
            let r = e.position(ku);
            for d in 0..3 {
                let lo = e.slot[ku].cc[d] as f64 * w;
                // inside its cell up to round-off
                assert!(
                    r[d] >= lo - 1e-9 && r[d] <= lo + w + 1e-9,
                    "particle {ku} axis {d}: {} not in [{lo}, {}]",
                    r[d],
                    lo + w
                );
            }
            k = e.p[ku].next;
        }
    }
    assert!(seen.iter().all(|&s| s == 1), "each particle listed once");
}

/// Nothing is missed: no pair reaches contact (brute force over all pairs, minimum image,
/// eq. 2.2) before the engine's next event, and when that event is a valid collision it is
/// the brute-force earliest pair at the same time (round-off aside). This checks the
/// occupancy-masked cell scans, the slab scans after crossings and lazy invalidation at once.
fn check_next_event(e: &Engine) {
    let n = e.len();
    let mut brute = (f64::INFINITY, 0, 0);
    for i in 0..n {
        for j in i + 1..n {
            let (si, sj) = (e.p[i].species() as usize, e.p[j].species() as usize);
            if !e.active[si][sj] {
                continue;
            }
            let dr = e.separation(i, j);
            let dv = e.p[j].v - e.p[i].v;
            let b = dr.dot(&dv);
            let c = dr.norm_squared() - e.sig2[si][sj];
            let disc = b * b - dv.norm_squared() * c;
            if b < 0.0 && disc >= 0.0 {
                let dt = if c <= 0.0 { 0.0 } else { c / (disc.sqrt() - b) };
                if e.t + dt < brute.0 {
                    brute = (e.t + dt, i, j);
                }
            }
        }
    }
    let te = e.next_time();
    let eps = 1e-9 * (1.0 + te.abs());
    assert!(
        brute.0 >= te - eps,
        "pair {brute:?} collides before the next event at {te}"
    );
    let i = e.cal.min();
    let s = &e.slot[i];
    let collision = s.coll_t < s.cross_t && e.p[s.coll_j as usize].tag == s.coll_tag;
    if collision {
        let j = s.coll_j as usize;
        assert!((brute.0 - te).abs() <= eps, "{brute:?} vs {te}");
        assert_eq!((brute.1, brute.2), (i.min(j), i.max(j)));
    }
}

#[test]
fn cells_occupancy_and_next_events_agree_with_brute_force() {
    // hosts only (one cell size) and hosts + larger impurities (contact 1.25), dense enough
    // for many collisions per crossing, dilute enough for many crossings; both wrap the box
    for (hosts, imp, phi) in [(400usize, 0usize, 0.05), (300, 30, 0.1), (500, 10, 0.02)] {
        let mut e = engine(0.9, hosts, imp, phi, 3);
        check_cells(&e);
        let mut checked_collisions = 0;
        for step in 0..3000 {
            if step % 15 == 0 {
                check_next_event(&e);
                let s = &e.slot[e.cal.min()];
                checked_collisions += (s.coll_t < s.cross_t) as u32;
            }
            assert!(e.step());
            if step % 500 == 499 {
                check_cells(&e);
                e.sort_by_cells();
                check_cells(&e);
            }
        }
        assert!(checked_collisions > 10, "{checked_collisions}");
        assert!(
            e.counts.crossings > 1000 && e.collisions() > 200,
            "{:?}",
            e.counts
        );
    }
}

/// Two hosts closing head-on on a small tracer between them: hosts do not feel tracers, so the
/// gap closes and the tracer is squeezed in an inelastic collapse (md.md eq. 9.6). The tracer
/// must pass through (counted as `squeezed`), the run must not stop, and the hosts must move
/// exactly as without the tracer.
#[test]
fn a_squeezed_tracer_passes_through_and_the_hosts_do_not_notice() {
    use crate::collision::Vec3;
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.027, 0.3).unwrap();
    let (l, c) = (10.0, 5.0);
    let run = |with_tracer: bool| {
        let mut species = vec![0, 0];
        let mut r = vec![Vec3::new(c - 1.2, c, c), Vec3::new(c + 1.2, c, c)];
        let mut v = vec![Vec3::new(1.0, 0.0, 0.0), Vec3::new(-1.0, 0.0, 0.0)];
        let mut w = vec![Vec3::new(0.0, 0.3, 0.0), Vec3::new(0.0, 0.0, -0.2)];
        if with_tracer {
            species.push(1);
            r.push(Vec3::new(c + 0.05, c, c));
            v.push(Vec3::new(0.5, 0.0, 0.0));
            w.push(Vec3::zeros());
        }
        let mut e = Engine::new(&p, l, 3, species, r, v, w, None, true);
        e.set_collapse_guard(1e-6, 1.0, 100);
        e.predict_all();
        let mut events = 0;
        while e.next_time() < 2.0 {
            e.step();
            events += 1;
            assert!(e.collapse.is_none(), "{:?}", e.collapse);
            assert!(events < 10_000, "no end to the squeeze: {:?}", e.counts);
        }
        for i in 0..e.len() {
            e.drift(i);
        }
        e
    };
    let (bare, traced) = (run(false), run(true));
    assert_eq!(traced.counts.collisions[0], 1, "the hosts meet once");
    assert!(traced.counts.squeezed > 0, "{:?}", traced.counts);
    assert!(traced.counts.collisions[1] >= super::engine::SQUEEZE_STREAK as u64 - 1);
    for i in 0..2 {
        assert_eq!(bare.particles()[i].v, traced.particles()[i].v);
        assert_eq!(bare.particles()[i].r, traced.particles()[i].r);
        assert_eq!(bare.omega[i], traced.omega[i]);
    }
}
