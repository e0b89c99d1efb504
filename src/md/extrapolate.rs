//! Tracer MD at zero density: linear extrapolation in the volume fraction phi of estimates
//! measured at two packings (derivations/md.md §9.7, eq. 9.7).
//!
//! Tracer MD is the Boltzmann-Lorentz counterpart only as phi -> 0: at finite phi a tracer
//! that has entered the host it hit rides along with it (§9.3), a correlation of order phi.
//! Measured on the fig2 scenes (md.md Table 9.2) the effect is linear in phi over
//! 0.005 <= phi <= 0.02, so two packings phi_a > phi_b give the phi -> 0 value
//!
//! ```text
//! y_0 = (phi_a y_b - phi_b y_a) / (phi_a - phi_b),
//! se_0 = sqrt(phi_a^2 se_b^2 + phi_b^2 se_a^2) / (phi_a - phi_b).                    (9.7)
//! ```

use crate::observe::Estimate;

/// The phi -> 0 estimate (eq. 9.7) from `a` measured at `phi_a` and `b` at `phi_b`
/// (`phi_a != phi_b`, both > 0). It is stationary only when both are; the sample and time
/// records are the larger of the two, the replicas their sum.
pub fn to_zero_packing(a: &Estimate, phi_a: f64, b: &Estimate, phi_b: f64) -> Estimate {
    assert!(
        phi_a > 0.0 && phi_b > 0.0 && phi_a != phi_b,
        "two distinct positive packings"
    );
    let d = phi_a - phi_b;
    let mean = (phi_a * b.mean - phi_b * a.mean) / d;
    let stderr = (phi_a * phi_a * b.stderr * b.stderr + phi_b * phi_b * a.stderr * a.stderr).sqrt()
        / d.abs();
    let reason = match (&a.reason, &b.reason) {
        (None, None) => None,
        (Some(r), None) => Some(format!("at packing {phi_a}: {r}")),
        (None, Some(r)) => Some(format!("at packing {phi_b}: {r}")),
        (Some(r), Some(s)) => Some(format!("at packing {phi_a}: {r}; at packing {phi_b}: {s}")),
    };
    let finite = mean.is_finite() && stderr.is_finite();
    Estimate {
        mean,
        stderr,
        start: a.start.max(b.start),
        samples: a.samples + b.samples,
        stationary: a.stationary && b.stationary && finite,
        reason,
        relaxation_time: a.relaxation_time.max(b.relaxation_time),
        correlation_time: a.correlation_time.max(b.correlation_time),
        replicas: a.replicas + b.replicas,
    }
}

/// How many times a phi -> 0 point's runs are re-run to tighter targets ([`tightened_targets`],
/// md.md eq. 9.7c) before its extrapolated error is reported as it is, above the target and not
/// stationary.
pub const MAX_TIGHTENINGS: usize = 3;

/// The until-stationary targets (relative standard errors) of the two runs of a phi -> 0 point
/// that bring its extrapolated error within `target` (md.md eq. 9.7c), or `None` when it is
/// there already (or a run is not stationary, which no target fixes). Each run passing its own
/// target leaves eq. 9.7's error up to `sqrt(w_a^2 + w_b^2)` targets, `w_a = phi_b/(phi_a -
/// phi_b)`, `w_b = phi_a/(phi_a - phi_b)` (x1.37 for the packings 0.02 and 0.005). For each
/// ratio `(a, b)` above the target, with `V = (target y_0)^2` and the runs' shares `v_a = w_a^2
/// se_a^2`, `v_b = w_b^2 se_b^2` of eq. 9.7's variance: the run of the larger share alone is
/// asked for what is left, `se_b' = sqrt(V - v_a)/w_b` (or `a`'s), when that is at least `V/4`;
/// otherwise both by the factor `sqrt(V/(v_a + v_b))`. The new target of a run is its smallest
/// over the ratios, relative to its own mean, and never above its `current` one.
pub fn tightened_targets(
    pairs: &[(&Estimate, &Estimate)],
    phi_a: f64,
    phi_b: f64,
    target: f64,
    current: (f64, f64),
) -> Option<(f64, f64)> {
    let d = (phi_a - phi_b).abs();
    let (wa, wb) = (phi_b / d, phi_a / d);
    let (mut ta, mut tb) = current;
    for (a, b) in pairs {
        let z = to_zero_packing(a, phi_a, b, phi_b);
        if !z.stationary {
            return None;
        }
        let v = (target * z.mean).powi(2);
        if z.stderr * z.stderr <= v {
            continue;
        }
        let (va, vb) = ((wa * a.stderr).powi(2), (wb * b.stderr).powi(2));
        // the standard errors asked of the runs (None: the run keeps its target)
        let (se_a, se_b) = if vb >= va && v - va >= 0.25 * v {
            (None, Some((v - va).sqrt() / wb))
        } else if va > vb && v - vb >= 0.25 * v {
            (Some((v - vb).sqrt() / wa), None)
        } else {
            let f = (v / (va + vb)).sqrt();
            (Some(f * a.stderr), Some(f * b.stderr))
        };
        if let Some(se) = se_a {
            ta = ta.min(se / a.mean.abs());
        }
        if let Some(se) = se_b {
            tb = tb.min(se / b.mean.abs());
        }
    }
    (ta < current.0 || tb < current.1).then_some((ta, tb))
}

/// Whether every ratio's phi -> 0 estimate (eq. 9.7) is within `target` of its mean: the
/// check [`tightened_targets`] works toward (md.md eq. 9.7c).
pub fn within_target(
    pairs: &[(&Estimate, &Estimate)],
    phi_a: f64,
    phi_b: f64,
    target: f64,
) -> bool {
    pairs.iter().all(|(a, b)| {
        let z = to_zero_packing(a, phi_a, b, phi_b);
        z.stderr <= target * z.mean.abs()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn est(mean: f64, stderr: f64) -> Estimate {
        Estimate {
            mean,
            stderr,
            start: 0,
            samples: 100,
            stationary: true,
            reason: None,
            relaxation_time: 1.0,
            correlation_time: 1.0,
            replicas: 1,
        }
    }

    /// A quantity exactly linear in phi is extrapolated exactly, in either argument order,
    /// and the error follows eq. 9.7 (checked against the variance of the linear combination).
    #[test]
    fn linear_data_extrapolate_exactly() {
        let y = |phi: f64| 2.5 - 40.0 * phi;
        let (pa, pb) = (0.02, 0.005);
        let z = to_zero_packing(&est(y(pa), 0.03), pa, &est(y(pb), 0.01), pb);
        assert!((z.mean - 2.5).abs() < 1e-12, "{}", z.mean);
        let w = to_zero_packing(&est(y(pb), 0.01), pb, &est(y(pa), 0.03), pa);
        assert!((w.mean - 2.5).abs() < 1e-12);
        // y0 = (4/3) y_b - (1/3) y_a: var = (16/9) 1e-4 + (1/9) 9e-4
        let se = ((16.0 / 9.0) * 1e-4 + (1.0 / 9.0) * 9e-4f64).sqrt();
        assert!((z.stderr - se).abs() < 1e-14 && (w.stderr - se).abs() < 1e-14);
        assert!(z.stationary && z.reason.is_none());
    }

    /// Eq. 9.7c: runs at their own 1 % whose extrapolation is at 1.37 % (packings 0.02 and
    /// 0.005, equal relative errors): the low packing's run, the larger share, is asked for
    /// what is left, and with errors at the new targets the point is at 1 % exactly.
    #[test]
    fn tightened_targets_bring_the_extrapolation_to_the_target() {
        let (pa, pb, t) = (0.02, 0.005, 0.01);
        // y rising with phi (y_0 = 1), each run at its own 1 %
        let (a, b) = (est(1.2, 0.012), est(1.05, 0.0105));
        let z = to_zero_packing(&a, pa, &b, pb);
        assert!(z.stderr > t * z.mean.abs());
        assert!(!within_target(&[(&a, &b)], pa, pb, t));
        let (ta, tb) = tightened_targets(&[(&a, &b)], pa, pb, t, (t, t)).unwrap();
        assert_eq!(ta, t, "the small share's run keeps its target");
        assert!(tb < t);
        let b1 = est(1.05, tb * 1.05);
        let z1 = to_zero_packing(&a, pa, &b1, pb);
        assert!(
            (z1.stderr / (t * z1.mean.abs()) - 1.0).abs() < 1e-12,
            "{}",
            z1.stderr
        );
        assert!(within_target(&[(&a, &b1)], pa, pb, t * (1.0 + 1e-9)));
        assert!(!within_target(&[(&a, &b1)], pa, pb, t * 0.98));
        // a point within its target, or one with a run not stationary: nothing to tighten
        let ok = est(1.0, 0.005);
        assert_eq!(tightened_targets(&[(&a, &ok)], pa, pb, t, (t, t)), None);
        let mut moving = est(1.0, 0.01);
        moving.stationary = false;
        assert_eq!(tightened_targets(&[(&a, &moving)], pa, pb, t, (t, t)), None);
        // the high packing's run the larger share: it alone is asked for what is left
        let (a2, b2) = (est(1.0, 0.036), est(1.0, 0.001));
        let (ta2, tb2) = tightened_targets(&[(&a2, &b2)], pa, pb, 0.01, (0.03, 0.03)).unwrap();
        assert_eq!(tb2, 0.03);
        let z2 = to_zero_packing(&est(1.0, ta2), pa, &b2, pb);
        assert!((z2.stderr / 0.01 - 1.0).abs() < 1e-12);
        // each share above 3/4 of the budget (0.90 and 0.85 of it): both by one factor
        let (a3, b3) = (est(1.0, 0.0285), est(1.0, 0.0069));
        let (ta3, tb3) = tightened_targets(&[(&a3, &b3)], pa, pb, t, (0.03, 0.03)).unwrap();
        let z3 = to_zero_packing(&est(1.0, ta3), pa, &est(1.0, tb3), pb);
        assert!((z3.stderr / (t * z3.mean.abs()) - 1.0).abs() < 1e-12);
        assert!((ta3 / 0.0285 - tb3 / 0.0069).abs() < 1e-12, "one factor");
    }

    #[test]
    fn not_stationary_if_either_is_not() {
        let mut b = est(1.0, 0.01);
        b.stationary = false;
        b.reason = Some("drift".into());
        let z = to_zero_packing(&est(1.0, 0.01), 0.02, &b, 0.005);
        assert!(!z.stationary);
        assert!(z.reason.unwrap().contains("0.005: drift"));
        let n = to_zero_packing(&Estimate::missing("none"), 0.02, &est(1.0, 0.01), 0.005);
        assert!(!n.stationary);
    }
}
