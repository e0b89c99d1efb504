//! The one collision rule (derivations/production-rates.md §2): conservation laws, the
//! restitution conditions, the closed-form energy change and the exact elastic limits.

use proptest::prelude::*;
use roughgas::collision::{PairRule, Vec3};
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
    #![proptest_config(ProptestConfig::with_cases(2000))]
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
