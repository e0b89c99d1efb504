//! The one collision rule (derivations/production-rates.md §2): conservation laws, the
//! restitution conditions, the closed-form energy change and the exact elastic limits.

mod common;

use proptest::prelude::*;
use roughgas::collision::{F64x2, Lane, PairRule, Vec3, V3};
use roughgas::{PairCoefficients, Species};

fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    a.cross(b)
}

struct Pair {
    si: Species,
    sj: Species,
    pc: PairCoefficients,
    s: Vec3,
    vi: Vec3,
    vj: Vec3,
    wi: Vec3,
    wj: Vec3,
}

fn energy(p: &Pair, vi: &Vec3, wi: &Vec3, vj: &Vec3, wj: &Vec3) -> f64 {
    0.5 * (p.si.mass * vi.norm_squared()
        + p.si.inertia() * wi.norm_squared()
        + p.sj.mass * vj.norm_squared()
        + p.sj.inertia() * wj.norm_squared())
}

/// Contact velocity written out from the conventions, independently of the rule's own helper.
fn contact(p: &Pair, vi: &Vec3, wi: &Vec3, vj: &Vec3, wj: &Vec3) -> Vec3 {
    let ci = vi - cross(&p.s, wi) * (p.si.sigma / 2.0);
    let cj = vj + cross(&p.s, wj) * (p.sj.sigma / 2.0);
    ci - cj
}

fn check_pair(p: &Pair) -> Result<(), TestCaseError> {
    let rule = PairRule::new(&p.si, &p.sj, &p.pc);
    let (mut vi, mut vj, mut wi, mut wj) = (p.vi, p.vj, p.wi, p.wj);
    let w0 = contact(p, &vi, &wi, &vj, &wj);
    let e0 = energy(p, &vi, &wi, &vj, &wj);
    let out = rule.collide(&p.s, &mut vi, &mut wi, &mut vj, &mut wj);
    let w1 = contact(p, &vi, &wi, &vj, &wj);
    let scale =
        1.0 + p.vi.norm() + p.vj.norm() + p.wi.norm() * p.si.sigma + p.wj.norm() * p.sj.sigma;
    let tol = 1e-12 * scale;
    // linear momentum
    let dp = (vi * p.si.mass + vj * p.sj.mass) - (p.vi * p.si.mass + p.vj * p.sj.mass);
    prop_assert!(
        dp.norm() < tol * (p.si.mass + p.sj.mass),
        "momentum change {dp:?}"
    );
    // angular momentum of each particle about the contact point: I w + m (r_i - r_c) x v
    let ri = -p.s * (p.si.sigma / 2.0);
    let rj = p.s * (p.sj.sigma / 2.0);
    let li = |v: &Vec3, w: &Vec3| w * p.si.inertia() + cross(&ri, v) * p.si.mass;
    let lj = |v: &Vec3, w: &Vec3| w * p.sj.inertia() + cross(&rj, v) * p.sj.mass;
    prop_assert!((li(&vi, &wi) - li(&p.vi, &p.wi)).norm() < tol * p.si.mass * (1.0 + p.si.sigma));
    prop_assert!((lj(&vj, &wj) - lj(&p.vj, &p.wj)).norm() < tol * p.sj.mass * (1.0 + p.sj.sigma));
    // restitution conditions (conventions.md)
    let (n0, n1) = (p.s.dot(&w0), p.s.dot(&w1));
    prop_assert!(
        (n1 + p.pc.alpha * n0).abs() < tol,
        "normal: {n1} vs {}",
        -p.pc.alpha * n0
    );
    let (t0, t1) = (cross(&p.s, &w0), cross(&p.s, &w1));
    prop_assert!((t1 + t0 * p.pc.beta).norm() < tol, "tangential");
    // energy change equals the closed form (eq. 2.7) and is never positive
    let e1 = energy(p, &vi, &wi, &vj, &wj);
    prop_assert!(((e1 - e0) - out.delta_energy).abs() < 1e-10 * e0.max(1e-300) + 1e-14);
    prop_assert!(out.delta_energy <= 0.0);
    Ok(())
}

fn arb_vec(r: f64) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vec3::new(a, b, c))
}

fn arb_unit() -> impl Strategy<Value = Vec3> {
    arb_vec(1.0)
        .prop_filter("non-zero", |v| v.norm() > 1e-3)
        .prop_map(|v| v / v.norm())
}

fn arb_species() -> impl Strategy<Value = Species> {
    (-3.0f64..3.0, -1.0f64..1.0, 1e-3f64..(2.0 / 3.0)).prop_map(|(lm, ls, k)| Species {
        mass: 10f64.powf(lm),
        sigma: 10f64.powf(ls),
        kappa: k,
    })
}

proptest! {
    #![proptest_config(common::proptest_config(2000))]
    #[test]
    fn rule_conserves_momenta_and_obeys_restitution(
        si in arb_species(), sj in arb_species(), alpha in 0.0f64..=1.0, beta in -1.0f64..=1.0,
        s in arb_unit(), vi in arb_vec(3.0), vj in arb_vec(3.0), wi in arb_vec(5.0), wj in arb_vec(5.0),
    ) {
        let pc = PairCoefficients { alpha, beta };
        // approaching pair: flip the unit vector if needed
        let s = if s.dot(&(vi - vj)) > 0.0 { s } else { -s };
        check_pair(&Pair { si, sj, pc, s, vi, vj, wi, wj })?;
    }

    #[test]
    fn elastic_smooth_and_elastic_perfectly_rough_conserve_energy(
        si in arb_species(), sj in arb_species(), rough in any::<bool>(),
        s in arb_unit(), vi in arb_vec(3.0), vj in arb_vec(3.0), wi in arb_vec(5.0), wj in arb_vec(5.0),
    ) {
        let pc = PairCoefficients { alpha: 1.0, beta: if rough { 1.0 } else { -1.0 } };
        let s = if s.dot(&(vi - vj)) > 0.0 { s } else { -s };
        let p = Pair { si, sj, pc, s, vi, vj, wi, wj };
        let rule = PairRule::new(&si, &sj, &pc);
        let (mut a, mut b, mut c, mut d) = (vi, wi, vj, wj);
        let e0 = energy(&p, &vi, &wi, &vj, &wj);
        rule.collide(&s, &mut a, &mut b, &mut c, &mut d);
        let e1 = energy(&p, &a, &b, &c, &d);
        prop_assert!((e1 - e0).abs() <= 1e-12 * e0, "energy {e0} -> {e1}");
        if !rough {
            // smooth: spins untouched, exactly
            prop_assert_eq!(b, wi);
            prop_assert_eq!(d, wj);
        }
    }
}

proptest! {
    #![proptest_config(common::proptest_config(1000))]
    /// production-rates.md eq. 2.9: the rule written with an unnormalised `m` and `r = 1/|m|`
    /// is the rule along `sigma_hat = r m`, for any length of `m`.
    #[test]
    fn rule_in_terms_of_m_and_its_inverse_length_is_the_rule(
        si in arb_species(), sj in arb_species(), alpha in 0.0f64..=1.0, beta in -1.0f64..=1.0,
        s in arb_unit(), lg in -6.0f64..6.0, vi in arb_vec(3.0), vj in arb_vec(3.0),
        wi in arb_vec(5.0), wj in arb_vec(5.0),
    ) {
        let pc = PairCoefficients { alpha, beta };
        let s = if s.dot(&(vi - vj)) > 0.0 { s } else { -s };
        let rule = PairRule::new(&si, &sj, &pc);
        let m = s * 10f64.powf(lg);
        let r = 1.0 / m.norm();
        let (mut a, mut b, mut c, mut d) = (vi, wi, vj, wj);
        let o1 = rule.collide(&s, &mut a, &mut b, &mut c, &mut d);
        let (mut e, mut f, mut g, mut h) = (vi, wi, vj, wj);
        let o2 = rule.collide_scaled(&m, r, &mut e, &mut f, &mut g, &mut h);
        let scale = 1.0 + vi.norm() + vj.norm() + wi.norm() * si.sigma + wj.norm() * sj.sigma;
        let tol = 1e-12 * scale;
        prop_assert!((a - e).norm() < tol && (c - g).norm() < tol, "velocities");
        prop_assert!((b - f).norm() * si.sigma < tol && (d - h).norm() * sj.sigma < tol, "spins");
        prop_assert!((o1.w_n - o2.w_n).abs() < tol && (o1.w_t2 - o2.w_t2).abs() < tol * scale);
        if beta == -1.0 {
            // smooth: spins untouched, exactly, in the scaled form too
            prop_assert_eq!(f, wi);
            prop_assert_eq!(h, wj);
        }
    }

    /// lanes.rs: the two-lane form (DSMC's paired kernel, dsmc.md eq. 2.16) performs two
    /// independent collisions with results identical, bit for bit, to two scalar ones.
    #[test]
    fn two_lanes_are_two_collisions_bit_for_bit(
        si in arb_species(), sj in arb_species(), alpha in 0.0f64..=1.0, beta in -1.0f64..=1.0,
        sa in arb_unit(), sb in arb_unit(), la in -2.0f64..2.0, lb in -2.0f64..2.0,
        va in arb_vec(3.0), vb in arb_vec(3.0), vc in arb_vec(3.0), vd in arb_vec(3.0),
        wa in arb_vec(5.0), wb in arb_vec(5.0), wc in arb_vec(5.0), wd in arb_vec(5.0),
    ) {
        let rule = PairRule::new(&si, &sj, &PairCoefficients { alpha, beta });
        let (ma, mb) = (sa * 10f64.powf(la), sb * 10f64.powf(lb));
        let (ra, rb) = (1.0 / ma.norm(), 1.0 / mb.norm());
        let mut vi = V3::pack(&va, &vb);
        let mut vj = V3::pack(&vc, &vd);
        let mut wi = V3::pack(&wa, &wb);
        let mut wj = V3::pack(&wc, &wd);
        let r2 = F64x2::new(ra, rb);
        rule.collide_lanes(&V3::pack(&ma, &mb), r2, &mut vi, &mut wi, &mut vj, &mut wj);
        let (mut a1, mut a2, mut a3, mut a4) = (va, wa, vc, wc);
        rule.collide_scaled(&ma, ra, &mut a1, &mut a2, &mut a3, &mut a4);
        let (mut b1, mut b2, mut b3, mut b4) = (vb, wb, vd, wd);
        rule.collide_scaled(&mb, rb, &mut b1, &mut b2, &mut b3, &mut b4);
        prop_assert_eq!(vi.unpack(), (a1, b1));
        prop_assert_eq!(wi.unpack(), (a2, b2));
        prop_assert_eq!(vj.unpack(), (a3, b3));
        prop_assert_eq!(wj.unpack(), (a4, b4));
        prop_assert_eq!(F64x2::splat(2.0).sqrt().to_array(), [2f64.sqrt(); 2]);
    }
}

#[test]
fn head_on_collision_of_equal_spheres_reverses_normal_velocity_by_alpha() {
    let sp = Species {
        mass: 1.0,
        sigma: 1.0,
        kappa: 0.4,
    };
    let rule = PairRule::new(
        &sp,
        &sp,
        &PairCoefficients {
            alpha: 0.8,
            beta: -1.0,
        },
    );
    let s = Vec3::new(1.0, 0.0, 0.0);
    let (mut vi, mut vj) = (Vec3::new(1.0, 0.0, 0.0), Vec3::new(-1.0, 0.0, 0.0));
    let (mut wi, mut wj) = (Vec3::zeros(), Vec3::zeros());
    rule.collide(&s, &mut vi, &mut wi, &mut vj, &mut wj);
    // relative velocity 2 -> -1.6, centre of mass at rest
    assert!((vi.x + 0.8).abs() < 1e-15 && (vj.x - 0.8).abs() < 1e-15);
}

#[test]
fn grazing_rough_collision_spins_up_both_spheres_in_the_same_sense() {
    // Sphere i slides along +y past j: friction spins both about -z... check sign via
    // the contact velocity condition: tangential contact velocity reversed (beta = 1).
    let sp = Species {
        mass: 1.0,
        sigma: 1.0,
        kappa: 0.4,
    };
    let rule = PairRule::new(
        &sp,
        &sp,
        &PairCoefficients {
            alpha: 1.0,
            beta: 1.0,
        },
    );
    let s = Vec3::new(1.0, 0.0, 0.0);
    let (mut vi, mut vj) = (Vec3::new(0.1, 1.0, 0.0), Vec3::zeros());
    let (mut wi, mut wj) = (Vec3::zeros(), Vec3::zeros());
    rule.collide(&s, &mut vi, &mut wi, &mut vj, &mut wj);
    // both spins along the same axis and the same sign (gears in contact counter-rotate at
    // the contact point, so their angular velocities are parallel)
    assert!(wi.z.abs() > 0.1 && wi.z * wj.z > 0.0, "wi {wi:?} wj {wj:?}");
    assert!(wi.x.abs() < 1e-15 && wi.y.abs() < 1e-15);
}

proptest! {
    #![proptest_config(common::proptest_config(500))]
    /// The rule's contact velocity (eq. 2.1) is the one written out from the conventions.
    #[test]
    fn contact_velocity_is_eq_2_1(
        si in arb_species(), sj in arb_species(), s in arb_unit(),
        vi in arb_vec(3.0), vj in arb_vec(3.0), wi in arb_vec(5.0), wj in arb_vec(5.0),
    ) {
        let pc = PairCoefficients { alpha: 0.9, beta: 0.1 };
        let rule = PairRule::new(&si, &sj, &pc);
        let p = Pair { si, sj, pc, s, vi, vj, wi, wj };
        let w = rule.contact_velocity(&s, &vi, &wi, &vj, &wj);
        let expect = contact(&p, &vi, &wi, &vj, &wj);
        let scale = 1.0 + vi.norm() + vj.norm() + wi.norm() * si.sigma + wj.norm() * sj.sigma;
        prop_assert!((w - expect).norm() < 1e-13 * scale, "{w:?} vs {expect:?}");
    }
}

/// Lane operations of `F64x2` are the IEEE operations of `f64`, lane by lane (lanes.rs), and
/// `max` returns its second operand unless the first is greater (so the second when either is
/// NaN): DSMC's speed bound relies on that to propagate, not drop, a NaN it is given second.
#[test]
fn lane_operations_are_the_f64_operations_lane_by_lane() {
    let (a, b) = (F64x2::new(2.0, -3.0), F64x2::new(0.5, 7.0));
    assert_eq!(a.to_array(), [2.0, -3.0]);
    assert_eq!((a + b).to_array(), [2.5, 4.0]);
    assert_eq!((a - b).to_array(), [1.5, -10.0]);
    assert_eq!((a * b).to_array(), [1.0, -21.0]);
    assert_eq!(b.recip().to_array(), [2.0, 1.0 / 7.0]);
    assert_eq!(F64x2::new(9.0, 2.0).sqrt().to_array(), [3.0, 2f64.sqrt()]);
    assert_eq!(a.max(b).to_array(), [2.0, 7.0]);
    assert_eq!(b.max(a).to_array(), [2.0, 7.0]);
    assert_eq!(F64x2::splat(-1.5).to_array(), [-1.5, -1.5]);
    let nan = F64x2::new(f64::NAN, 1.0);
    let m = F64x2::splat(0.0).max(nan).to_array();
    assert!(m[0].is_nan() && m[1] == 1.0, "{m:?}");
    let m = nan.max(F64x2::splat(0.0)).to_array();
    assert!(m[0] == 0.0 && m[1] == 1.0, "{m:?}");
    assert_eq!(<f64 as Lane>::splat(4.25), 4.25);
    let (p, q) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(-4.0, 5.0, 0.5));
    let v = V3::pack(&p, &q);
    assert_eq!(v.unpack(), (p, q));
    let (d, c) = (v.dot(&v).to_array(), v.cross(&V3::pack(&q, &p)).unpack());
    assert_eq!(d, [p.dot(&p), q.dot(&q)]);
    assert_eq!(c, (p.cross(&q), q.cross(&p)));
    assert_eq!(
        V3::from(p).norm_squared(),
        p.norm_squared(),
        "V3<f64> and Vec3 agree bit for bit"
    );
}
