//! The convergence report: answers along a ladder of resolutions and the certificate
//! (derivations/galerkin.md §6, eq. 6.1). Never a silent number: the last answer is certified
//! only if it moved by less than the tolerance from the previous resolution.

use super::basis::Resolution;
use super::host::{galerkin_host, GalerkinHost};
use super::impurity::galerkin_impurity_from;
use crate::error::Result;
use crate::model::ImpurityProblem;
use serde::Serialize;

/// One rung of the ladder.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rung {
    /// The resolution.
    pub resolution: Resolution,
    /// theta, zeta, tau_tr, tau_rot (NaN-free: `None` where the solve failed).
    pub theta: Option<f64>,
    /// Host cooling rate.
    pub zeta: Option<f64>,
    /// T1tr/T2tr.
    pub tau_tr: Option<f64>,
    /// T1rot/T2rot.
    pub tau_rot: Option<f64>,
}

/// The certificate of eq. 6.1.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Certificate {
    /// The largest relative change of the reported quantities from the previous rung is below
    /// the tolerance.
    Converged {
        /// That change.
        last_change: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// It is not (or a rung failed, or there is only one rung).
    NotConverged {
        /// The last change (`None` if it could not be formed).
        last_change: Option<f64>,
        /// The tolerance.
        tolerance: f64,
    },
}

/// Largest relative change between two rungs over the quantities both report (eq. 6.1).
fn change(a: &Rung, b: &Rung) -> Option<f64> {
    let pairs = [
        (a.theta, b.theta),
        (a.zeta, b.zeta),
        (a.tau_tr, b.tau_tr),
        (a.tau_rot, b.tau_rot),
    ];
    let mut m = 0.0f64;
    let mut any = false;
    for (x, y) in pairs {
        match (x, y) {
            (Some(x), Some(y)) => {
                m = m.max(((y - x) / y).abs());
                any = true;
            }
            (None, None) => {}
            _ => return None,
        }
    }
    any.then_some(m)
}

/// Which of θ, ζ, τ_tr, τ_rot (their JSON names `theta`, `zeta`, `tau_tr`, `tau_rot`) moved
/// most between two rungs: the quantity whose relative change [`change`] reports (the first of
/// equal ones); `None` where `change` is `None`. Reporting only: the certificate is `change`'s.
pub fn changed_most(a: &Rung, b: &Rung) -> Option<&'static str> {
    change(a, b)?;
    let pairs = [
        ("theta", a.theta, b.theta),
        ("zeta", a.zeta, b.zeta),
        ("tau_tr", a.tau_tr, b.tau_tr),
        ("tau_rot", a.tau_rot, b.tau_rot),
    ];
    let mut best: Option<(&'static str, f64)> = None;
    for (name, x, y) in pairs {
        if let (Some(x), Some(y)) = (x, y) {
            let c = ((y - x) / y).abs();
            if best.is_none_or(|(_, m)| c > m) {
                best = Some((name, c));
            }
        }
    }
    best.map(|(name, _)| name)
}

/// Certify the last rung of a ladder against the previous one (eq. 6.1).
pub fn certify(rungs: &[Rung], tolerance: f64) -> Certificate {
    let last_change = match rungs {
        [.., a, b] => change(a, b),
        _ => None,
    };
    match last_change {
        Some(c) if c < tolerance => Certificate::Converged {
            last_change: c,
            tolerance,
        },
        _ => Certificate::NotConverged {
            last_change,
            tolerance,
        },
    }
}

/// Solve the host (and the impurity when `impurity` is true) at every resolution of `ladder`.
pub fn ladder(p: &ImpurityProblem, ladder: &[Resolution], impurity: bool) -> Result<Vec<Rung>> {
    let hosts = HostLadder::solve(p, ladder)?;
    if impurity {
        hosts.impurity_rungs(p)
    } else {
        Ok(hosts.rungs.iter().map(|(r, _)| r.clone()).collect())
    }
}

/// The tolerance of the certificate on the largest relative change (eq. 6.1).
pub const TOLERANCE: f64 = 5e-3;

/// Default (K, P) of the certified rung at E = 0 (eq. 6.1, §6).
pub const ISOTROPIC_DEFAULT: (usize, usize) = (12, 3);

/// Default (K, P) of the certified rung with orientation levels (E >= 1): the certificate
/// then compares (20, 5, E) with (16, 4, E). With the spin grid placed by eq. 14.1 the
/// answer converges at every size of fig2 (galerkin.md §14.2), but the former ladder (16, 4, E)
/// against (12, 3, E) (§12.10) left 8 of its heavy scenes uncertified, its coarse rung's P
/// error (5e-3 to 1.6e-2) standing in for a fine rung within 1e-3 of (24, 5, E); this one
/// certifies them and none farther than the tolerance from the finer rungs (§14.3).
pub const ORIENTED_DEFAULT: (usize, usize) = (20, 5);

/// The range of K (`--galerkin-spin-nodes`) on the certified ladder: the basis takes K <= 64
/// (galerkin.md §2) and the coarser rung K - 4 needs K - 4 >= 2 (eq. 6.1).
pub const SPIN_NODES: (usize, usize) = (6, 64);
/// The range of P (`--galerkin-laguerre`) on the certified ladder: the basis takes P <= 6 and
/// the coarser rung P - 1 needs P - 1 >= 1 (eq. 6.1).
pub const LAGUERRE: (usize, usize) = (2, 6);

/// The allowed range of K or P as one message.
pub fn range_message((lo, hi): (usize, usize)) -> String {
    format!("[{lo}, {hi}] (the certificate compares with the rung K - 4, P - 1 below)")
}

/// The certified resolution of K, P, D, E and the coarser rung the certificate compares it
/// with (K - 4, P - 1; eq. 6.1; E kept on both rungs, §8). Defaults: D 3 decades, E
/// [`super::DEFAULT_ORIENTATION`] = 1 (galerkin.md §17), and K, P = 12, 3 at E = 0 but
/// [`ORIENTED_DEFAULT`] = 20, 5 at E >= 1, whose rung (16, 4, E) is
/// fine enough for the change to bound the distance to the finest affordable resolution
/// (galerkin.md §12.10, §14.3). The one place where the ladder's resolutions are built (the CLI's
/// `--galerkin-*` flags, sweep, batch, figures, Python). Errors name the flags.
pub fn resolutions(
    spin_nodes: Option<usize>,
    laguerre: Option<usize>,
    decades: Option<f64>,
    orientation: Option<usize>,
) -> Result<[Resolution; 2]> {
    let orientation = orientation.unwrap_or(super::DEFAULT_ORIENTATION);
    let (k, p) = if orientation == 0 {
        ISOTROPIC_DEFAULT
    } else {
        ORIENTED_DEFAULT
    };
    let fine = Resolution {
        spin_nodes: spin_nodes.unwrap_or(k),
        laguerre: laguerre.unwrap_or(p),
        decades: decades.unwrap_or(3.0),
        orientation,
    };
    // K and P in the ladder's ranges, one message with the whole range whichever end is
    // crossed (the basis's own bounds, 2..=64 and 1..=6, are the coarser rung's)
    for (flag, v, range) in [
        ("--galerkin-spin-nodes", fine.spin_nodes, SPIN_NODES),
        ("--galerkin-laguerre", fine.laguerre, LAGUERRE),
    ] {
        if !(range.0..=range.1).contains(&v) {
            return Err(crate::Error::invalid(flag, v, range_message(range)));
        }
    }
    fine.validate()?;
    let coarse = Resolution {
        spin_nodes: fine.spin_nodes - 4,
        laguerre: fine.laguerre - 1,
        ..fine
    };
    Ok([coarse, fine])
}

/// The host solved at every rung of a ladder (eq. 4.2), kept to serve many impurities.
#[derive(Debug, Clone)]
pub struct HostLadder {
    /// The host problem's parameters (species, pair, dimension) it was solved for.
    key: (crate::model::Species, crate::model::PairCoefficients),
    /// Each rung with theta, zeta filled, and its host (`None` where it failed).
    rungs: Vec<(Rung, Option<GalerkinHost>)>,
}

impl HostLadder {
    /// Solve `p`'s host at every resolution of `ladder`.
    pub fn solve(p: &ImpurityProblem, ladder: &[Resolution]) -> Result<Self> {
        let mut rungs = Vec::with_capacity(ladder.len());
        for &res in ladder {
            let mut rung = Rung {
                resolution: res,
                theta: None,
                zeta: None,
                tau_tr: None,
                tau_rot: None,
            };
            let host = galerkin_host(p, res)?.ok();
            if let Some(h) = &host {
                rung.theta = Some(h.theta);
                rung.zeta = Some(h.zeta);
            }
            rungs.push((rung, host));
        }
        Ok(HostLadder {
            key: (p.host, p.pair22),
            rungs,
        })
    }

    /// Whether `p` has this host (same species and host-host coefficients).
    pub fn serves(&self, p: &ImpurityProblem) -> bool {
        self.key == (p.host, p.pair22) && p.dimension == crate::model::Dimension::Three
    }

    /// The rungs with `p`'s impurity solved on the host of each (eq. 5.2).
    /// Each rung's references start at the previous rung's ratios (galerkin.md eq. 13.8).
    pub fn impurity_rungs(&self, p: &ImpurityProblem) -> Result<Vec<Rung>> {
        self.impurity_rungs_from(p, None)
    }

    /// [`Self::impurity_rungs`] with the first rung's references started at `start = (tau_tr,
    /// tau_rot)`, the ratios of a coarser rung solved before (eq. 13.8; `None`: the Maxwellian
    /// theory's), so that a ladder solved rung by rung (Python's interruptible `hcs`) gives
    /// the numbers of the whole ladder at once.
    pub fn impurity_rungs_from(
        &self,
        p: &ImpurityProblem,
        start: Option<(f64, f64)>,
    ) -> Result<Vec<Rung>> {
        Ok(self.rungs_started(p, start, |_, own| own)?.0)
    }

    /// The rungs with `p`'s impurity solved on each, coarse to fine, the references of rung
    /// `r` started at `guess(r, own)` (eq. 5.4): `own` the start of eq. 13.8 (the last solved
    /// rung's ratios, `start` before the first). Only the iteration's path depends on the
    /// guess (eq. 16.3): where the guess differs from `own` and its iteration stops at the pass
    /// cap instead of a fixed point, the rung is solved again from `own` (eq. 16.4). Also the
    /// passes each rung took (0: no answer).
    fn rungs_started(
        &self,
        p: &ImpurityProblem,
        start: Option<(f64, f64)>,
        guess: impl Fn(usize, Option<(f64, f64)>) -> Option<(f64, f64)>,
    ) -> Result<(Vec<Rung>, Vec<usize>)> {
        let mut start = start;
        let mut rungs: Vec<Rung> = Vec::with_capacity(self.rungs.len());
        let mut passes = Vec::with_capacity(self.rungs.len());
        for (r, (rung, host)) in self.rungs.iter().enumerate() {
            let mut rung = rung.clone();
            if let Some(h) = host {
                let from = guess(r, start);
                let mut solved = galerkin_impurity_from(p, h, rung.resolution, from)?;
                if from != start && !matches!(&solved, Ok(i) if i.settled) {
                    let spent = solved.as_ref().map_or(0, |i| i.passes);
                    solved = galerkin_impurity_from(p, h, rung.resolution, start)?;
                    if let Ok(i) = &mut solved {
                        i.passes += spent;
                    }
                }
                if let Ok(i) = solved {
                    rung.tau_tr = Some(i.tau_tr);
                    rung.tau_rot = Some(i.tau_rot);
                    start = Some((i.tau_tr, i.tau_rot));
                    passes.push(i.passes);
                } else {
                    passes.push(0);
                }
            } else {
                passes.push(0);
            }
            rungs.push(rung);
        }
        Ok((rungs, passes))
    }
}

/// Points of a line solved in sequence, each from its predecessors (galerkin.md eq. 16.1): a
/// line is cut into blocks of this many consecutive points (from its first point, whatever the
/// number of threads), the first of each block solved as a point alone.
pub const LINE_BLOCK: usize = 8;

/// One rung's ratios `(tau_tr, tau_rot)`, where it has them.
fn ratios(r: &Rung) -> Option<(f64, f64)> {
    r.tau_tr.zip(r.tau_rot)
}

/// The geometric extrapolation of eq. 16.2 from the last value `a` and the one before, `b`:
/// `a^2/b` componentwise, `a` alone without `b`.
fn extrapolate(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some(a), Some(b)) => Some((a.0 * a.0 / b.0, a.1 * a.1 / b.1)),
        (a, _) => a,
    }
}

/// A block of a line of impurity points (galerkin.md §16): each point's references of eq. 5.4
/// started from the points solved before it in the block (eq. 16.2) instead of the Maxwellian
/// theory's (rung 0) and the previous rung's (eq. 13.8): only the iteration's path changes,
/// its stopping rule and so its fixed point do not (eq. 16.3).
#[derive(Debug, Clone)]
pub struct GalerkinLine<'a> {
    ladder: &'a [Resolution],
    hosts: Option<&'a HostLadder>,
    /// The rungs of the last two points solved, the latest first.
    history: [Option<Vec<Rung>>; 2],
    /// The passes of eq. 5.4 of each rung of the last point (0: no answer).
    passes: Vec<usize>,
}

impl<'a> GalerkinLine<'a> {
    /// A new block on `ladder`, on `hosts` where it serves a point (as [`GalerkinPoint::solve`]).
    pub fn new(ladder: &'a [Resolution], hosts: Option<&'a HostLadder>) -> Self {
        GalerkinLine {
            ladder,
            hosts,
            history: [None, None],
            passes: Vec::new(),
        }
    }

    /// The passes of eq. 5.4 each rung of the last point took (0 where it has no answer).
    pub fn last_passes(&self) -> &[usize] {
        &self.passes
    }

    /// The start of rung `r` of the next point (eq. 16.2): at the coarsest rung the
    /// geometric extrapolation of that rung's ratios over the last two points of the block
    /// (the last point's alone after the block's first; the Maxwellian theory's at the first);
    /// at a finer rung `own`, the start of eq. 13.8 (this point's coarser rung), as a point
    /// alone: the fine rung's path, and so its fixed point, is then the point alone's wherever
    /// the coarse rung's answer is (eq. 16.3).
    fn guess(&self, r: usize, own: Option<(f64, f64)>) -> Option<(f64, f64)> {
        let at = |k: usize| self.history[k].as_ref().and_then(|h| ratios(&h[0]));
        if r == 0 {
            extrapolate(at(0), at(1)).or(own)
        } else {
            own
        }
    }

    /// The next point of the block: `p` with its rungs and certificate (eq. 6.1).
    pub fn point(&mut self, p: &ImpurityProblem) -> Result<GalerkinPoint> {
        let own;
        let hosts = match self.hosts {
            Some(h) if h.serves(p) => h,
            _ => {
                own = HostLadder::solve(p, self.ladder)?;
                &own
            }
        };
        let (rungs, passes) = hosts.rungs_started(p, None, |r, own| self.guess(r, own))?;
        self.passes = passes;
        let certificate = certify(&rungs, TOLERANCE);
        let [last, _] = std::mem::take(&mut self.history);
        self.history = [Some(rungs.clone()), last];
        Ok(GalerkinPoint { rungs, certificate })
    }
}

/// The points of a line (galerkin.md §16, eq. 16.1): `problems` cut into blocks of
/// [`LINE_BLOCK`] counted from the first, each block solved in order by a [`GalerkinLine`] on
/// `hosts`, the blocks in parallel (rayon; `figure`'s fig2 lines): each point with the passes
/// of eq. 5.4 its rungs took (0: no answer). A point depends on its block only, not on the
/// number of threads.
pub fn line_points(
    ladder: &[Resolution],
    hosts: &HostLadder,
    problems: &[ImpurityProblem],
) -> Result<Vec<(GalerkinPoint, Vec<usize>)>> {
    use rayon::prelude::*;
    let blocks: Vec<Vec<(GalerkinPoint, Vec<usize>)>> = problems
        .par_chunks(LINE_BLOCK)
        .map(|block| {
            let mut line = GalerkinLine::new(ladder, Some(hosts));
            block
                .iter()
                .map(|p| Ok((line.point(p)?, line.last_passes().to_vec())))
                .collect()
        })
        .collect::<Result<_>>()?;
    Ok(blocks.into_iter().flatten().collect())
}

/// A point's status for tables and figures (eq. 6.1): `converged`, `not_converged` (an answer
/// at the finest rung that moved by more than the tolerance, or whose coarser rung failed),
/// `failed` (no answer at the finest rung).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PointStatus {
    /// Certified.
    Converged,
    /// An answer, not certified.
    NotConverged,
    /// No answer.
    Failed,
}

impl PointStatus {
    /// The CSV word.
    pub fn as_str(self) -> &'static str {
        match self {
            PointStatus::Converged => "converged",
            PointStatus::NotConverged => "not_converged",
            PointStatus::Failed => "failed",
        }
    }
}

/// One impurity point of the Galerkin theory: its rungs and certificate (eq. 6.1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GalerkinPoint {
    /// The rungs, coarse to fine.
    pub rungs: Vec<Rung>,
    /// The certificate of the finest rung.
    pub certificate: Certificate,
}

impl GalerkinPoint {
    /// The point of `p` on `hosts` if it serves `p`'s host, else on its own host ladder.
    pub fn solve(
        p: &ImpurityProblem,
        ladder: &[Resolution],
        hosts: Option<&HostLadder>,
    ) -> Result<Self> {
        let rungs = match hosts {
            Some(h) if h.serves(p) => h.impurity_rungs(p)?,
            _ => HostLadder::solve(p, ladder)?.impurity_rungs(p)?,
        };
        let certificate = certify(&rungs, TOLERANCE);
        Ok(GalerkinPoint { rungs, certificate })
    }

    /// The quantity (`theta`, `zeta`, `tau_tr`, `tau_rot`) whose change from the coarser rung
    /// the certificate reports ([`changed_most`]); `None` where no change could be formed.
    pub fn changed_most(&self) -> Option<&'static str> {
        match self.rungs.as_slice() {
            [.., a, b] => changed_most(a, b),
            _ => None,
        }
    }

    /// The finest rung.
    pub fn finest(&self) -> &Rung {
        self.rungs.last().expect("a ladder has rungs")
    }

    /// converged / not_converged / failed.
    pub fn status(&self) -> PointStatus {
        let f = self.finest();
        if f.tau_tr.is_none() || f.tau_rot.is_none() || f.theta.is_none() {
            PointStatus::Failed
        } else if matches!(self.certificate, Certificate::Converged { .. }) {
            PointStatus::Converged
        } else {
            PointStatus::NotConverged
        }
    }

    /// The certificate's last change (`None` if it could not be formed).
    pub fn change(&self) -> Option<f64> {
        match self.certificate {
            Certificate::Converged { last_change, .. } => Some(last_change),
            Certificate::NotConverged { last_change, .. } => last_change,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rung(theta: f64, tau: Option<f64>) -> Rung {
        Rung {
            resolution: Resolution {
                spin_nodes: 8,
                laguerre: 1,
                decades: 4.0,
                orientation: 0,
            },
            theta: Some(theta),
            zeta: Some(1.0),
            tau_tr: tau,
            tau_rot: tau,
        }
    }

    #[test]
    fn certificate_needs_two_rungs_and_a_small_last_change() {
        let tol = 1e-3;
        assert!(matches!(
            certify(&[rung(1.0, None)], tol),
            Certificate::NotConverged {
                last_change: None,
                ..
            }
        ));
        // 0.05 % change: converged; 2 % change: not, with the change reported
        match certify(&[rung(1.0, Some(2.0)), rung(1.0005, Some(2.0))], tol) {
            Certificate::Converged { last_change, .. } => {
                assert!((last_change - 0.0005 / 1.0005).abs() < 1e-12)
            }
            c => panic!("{c:?}"),
        }
        match certify(&[rung(1.0, Some(2.0)), rung(1.0, Some(2.04))], tol) {
            Certificate::NotConverged {
                last_change: Some(c),
                ..
            } => assert!((c - 0.04 / 2.04).abs() < 1e-12),
            c => panic!("{c:?}"),
        }
        // a rung that lost the impurity cannot certify
        assert!(matches!(
            certify(&[rung(1.0, Some(2.0)), rung(1.0, None)], tol),
            Certificate::NotConverged {
                last_change: None,
                ..
            }
        ));
    }
}
