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
