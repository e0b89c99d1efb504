//! Hard disks under the one collision rule (derivations/production-rates.md §2.10, eq. 2.10):
//! the plane z = 0 with spins along z is mapped into itself exactly, and the conservation laws,
//! restitution conditions and energy change of the sphere rule (eqs. 2.2, 2.6, 2.7) hold for
//! disks with kappa up to 1 (a ring).

mod common;

use proptest::prelude::*;
use roughgas::collision::{PairRule, Vec3};
use roughgas::model::Dimension;
use roughgas::{PairCoefficients, Species};

fn arb_plane(r: f64) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r).prop_map(|(a, b)| Vec3::new(a, b, 0.0))
}

fn arb_spin(r: f64) -> impl Strategy<Value = Vec3> {
    (-r..r).prop_map(|c| Vec3::new(0.0, 0.0, c))
}

fn arb_disk() -> impl Strategy<Value = Species> {
    (-3.0f64..3.0, -1.0f64..1.0, 1e-3f64..=1.0).prop_map(|(lm, ls, k)| {
        Species::new_in(Dimension::Two, "1", 10f64.powf(lm), 10f64.powf(ls), k).unwrap()
    })
}

fn arb_normal() -> impl Strategy<Value = Vec3> {
    (0.0f64..std::f64::consts::TAU).prop_map(|t| Vec3::new(t.cos(), t.sin(), 0.0))
}

fn energy(si: &Species, sj: &Species, v: [&Vec3; 4]) -> f64 {
    0.5 * (si.mass * v[0].norm_squared()
        + si.inertia() * v[1].norm_squared()
        + sj.mass * v[2].norm_squared()
        + sj.inertia() * v[3].norm_squared())
}

proptest! {
    #![proptest_config(common::proptest_config(2000))]
    #[test]
    fn disk_pairs_stay_in_the_plane_and_obey_the_rule(
        si in arb_disk(), sj in arb_disk(), alpha in 0.0f64..=1.0, beta in -1.0f64..=1.0,
        s in arb_normal(), vi in arb_plane(3.0), vj in arb_plane(3.0),
        wi in arb_spin(5.0), wj in arb_spin(5.0),
    ) {
        let s = if s.dot(&(vi - vj)) > 0.0 { s } else { -s };
        let pc = PairCoefficients { alpha, beta };
        let rule = PairRule::new(&si, &sj, &pc);
        let (mut a, mut b, mut c, mut d) = (vi, wi, vj, wj);
        let contact = |v1: &Vec3, w1: &Vec3, v2: &Vec3, w2: &Vec3| {
            (v1 - s.cross(w1) * (si.sigma / 2.0)) - (v2 + s.cross(w2) * (sj.sigma / 2.0))
        };
        let w0 = contact(&vi, &wi, &vj, &wj);
        let e0 = energy(&si, &sj, [&vi, &wi, &vj, &wj]);
        let out = rule.collide(&s, &mut a, &mut b, &mut c, &mut d);
        // eq. 2.10: exactly in the plane, spins exactly along z
        prop_assert!(a.z == 0.0 && c.z == 0.0, "velocity left the plane: {a:?} {c:?}");
        prop_assert!(b.x == 0.0 && b.y == 0.0 && d.x == 0.0 && d.y == 0.0, "spin tilted");
        let scale = 1.0 + vi.norm() + vj.norm() + wi.norm() * si.sigma + wj.norm() * sj.sigma;
        let tol = 1e-12 * scale;
        // linear momentum
        let dp = (a * si.mass + c * sj.mass) - (vi * si.mass + vj * sj.mass);
        prop_assert!(dp.norm() < tol * (si.mass + sj.mass));
        // z angular momentum of each disk about the contact point (eq. 2.6)
        let ri = -s * (si.sigma / 2.0);
        let rj = s * (sj.sigma / 2.0);
        let li = |v: &Vec3, w: &Vec3| (w * si.inertia() + ri.cross(v) * si.mass).z;
        let lj = |v: &Vec3, w: &Vec3| (w * sj.inertia() + rj.cross(v) * sj.mass).z;
        prop_assert!((li(&a, &b) - li(&vi, &wi)).abs() < tol * si.mass * (1.0 + si.sigma));
        prop_assert!((lj(&c, &d) - lj(&vj, &wj)).abs() < tol * sj.mass * (1.0 + sj.sigma));
        // restitution (eq. 2.2) and the closed-form energy change (eq. 2.7)
        let w1 = contact(&a, &b, &c, &d);
        prop_assert!((s.dot(&w1) + alpha * s.dot(&w0)).abs() < tol);
        prop_assert!((s.cross(&w1) + s.cross(&w0) * beta).norm() < tol);
        let e1 = energy(&si, &sj, [&a, &b, &c, &d]);
        prop_assert!(((e1 - e0) - out.delta_energy).abs() < 1e-10 * e0.max(1e-300) + 1e-14);
        prop_assert!(out.delta_energy <= 0.0);
        if alpha == 1.0 && beta.abs() == 1.0 {
            prop_assert!((e1 - e0).abs() <= 1e-12 * e0);
        }
    }

    /// eq. 2.8 for disks: alpha = 1 with beta = +-1 conserves energy; beta = -1 leaves the
    /// spins untouched exactly.
    #[test]
    fn elastic_limits_of_disks(
        si in arb_disk(), sj in arb_disk(), rough in any::<bool>(),
        s in arb_normal(), vi in arb_plane(3.0), vj in arb_plane(3.0),
        wi in arb_spin(5.0), wj in arb_spin(5.0),
    ) {
        let s = if s.dot(&(vi - vj)) > 0.0 { s } else { -s };
        let pc = PairCoefficients { alpha: 1.0, beta: if rough { 1.0 } else { -1.0 } };
        let rule = PairRule::new(&si, &sj, &pc);
        let (mut a, mut b, mut c, mut d) = (vi, wi, vj, wj);
        let e0 = energy(&si, &sj, [&vi, &wi, &vj, &wj]);
        rule.collide(&s, &mut a, &mut b, &mut c, &mut d);
        let e1 = energy(&si, &sj, [&a, &b, &c, &d]);
        prop_assert!((e1 - e0).abs() <= 1e-12 * e0, "energy {e0} -> {e1}");
        if !rough {
            prop_assert_eq!(b, wi);
            prop_assert_eq!(d, wj);
        }
    }
}

/// kappa's range follows the dimension, and the error names the parameter and the dimension.
#[test]
fn kappa_range_follows_the_dimension() {
    assert!(Species::new_in(Dimension::Two, "1", 1.0, 1.0, 1.0).is_ok());
    let e = Species::new_in(Dimension::Three, "1", 1.0, 1.0, 0.8)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("kappa1") && e.contains("2/3") && e.contains("dimension"),
        "{e}"
    );
    let e = Species::new_in(Dimension::Two, "2", 1.0, 1.0, 1.2)
        .unwrap_err()
        .to_string();
    assert!(e.contains("kappa2") && e.contains("(0, 1]"), "{e}");
}
