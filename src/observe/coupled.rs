//! The error bars and verdicts of one run's coupled series (derivations/observables.md
//! eq. 2.5b): a ratio whose autocorrelation has a small slow tail that follows a slower
//! partner (the impurity's tau_tr following its tau_rot near the rotational runaway) gets its
//! autocorrelation bar (eq. 2.6b) from a window of at least five times the slowest
//! integrated time among the series it is coupled to, and the span test (eq. 2.7) on that
//! time. Each series' own integrated time is Sokal's (eq. 2.5); the window is at least three
//! times the largest significant relaxation time among them, and the span test counts a
//! fifth of that window (eq. 2.5c); the rest is eqs. 2.1-2.11.
//!
//! Coupled (eq. 2.5b): the host's series (theta, and the cooling rate zeta where it is
//! reported) are functions of the host's state only, so they are coupled to one another; the
//! impurity's ratios (tau_tr, tau_rot) are driven by the host (their denominators are the
//! host's temperatures, their collisions are with hosts) and by each other, so they are
//! coupled to every series of the run. A tracer never acts on the host, so the host's series
//! are coupled to the impurity's only when the impurity acts back (a mixture).

use super::estimate::Estimate;
use super::stationarity::Stationary;

/// The estimates of one run's host series `host` and impurity series `impurity` (each
/// quantity given as its replicas' series), all sampled every `interval` (eq. 2.5b). With
/// `impurity_acts_back` (a mixture) the host's series are coupled to the impurity's too.
/// A quantity alone in its group is [`super::analyze_replicas`] exactly.
pub fn analyze_coupled(
    host: &[Vec<Vec<f64>>],
    impurity: &[Vec<Vec<f64>>],
    interval: f64,
    impurity_acts_back: bool,
) -> (Vec<Estimate>, Vec<Estimate>) {
    let prepare = |qs: &[Vec<Vec<f64>>]| -> Vec<Result<Stationary, Estimate>> {
        qs.iter()
            .map(|q| {
                let refs: Vec<&[f64]> = q.iter().map(|x| x.as_slice()).collect();
                Stationary::of(&refs, interval)
            })
            .collect()
    };
    let (h, i) = (prepare(host), prepare(impurity));
    // a quantity without samples has no correlation time and couples nothing
    let slowest = |qs: &[Result<Stationary, Estimate>]| {
        qs.iter()
            .filter_map(|q| q.as_ref().ok())
            .map(Stationary::correlation_time)
            .fold(0.0, f64::max)
    };
    // eq. 2.5c: the widest window floor (3 relaxation times) among them
    let floor = |qs: &[Result<Stationary, Estimate>]| {
        qs.iter()
            .filter_map(|q| q.as_ref().ok())
            .map(Stationary::relaxation_window)
            .fold(0.0, f64::max)
    };
    let (slow_h, slow_i) = (slowest(&h), slowest(&i));
    let (floor_h, floor_i) = (floor(&h), floor(&i));
    let (slow_all, floor_all) = (slow_h.max(slow_i), floor_h.max(floor_i));
    let finish = |qs: Vec<Result<Stationary, Estimate>>, (slow, floor): (f64, f64)| {
        qs.into_iter()
            .map(|q| match q {
                Ok(s) => s.estimate(slow, floor),
                Err(e) => e,
            })
            .collect::<Vec<Estimate>>()
    };
    let host = if impurity_acts_back {
        (slow_all, floor_all)
    } else {
        (slow_h, floor_h)
    };
    (finish(h, host), finish(i, (slow_all, floor_all)))
}
