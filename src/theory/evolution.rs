//! Time integration of the scaled evolution equations of the temperature ratios — the
//! independent route to the HCS (derivations/impurity-hcs.md §6, eqs. 6.1-6.3).
//!
//! In log variables `y = (ln theta, ln tau_tr, ln tau_rot)` and the clock `s` = collisions per
//! host particle (`ds = nu_22 dt`, `nu_22 = 4 sqrt(pi) n2 sigma2^2 sqrt(T2tr/m2)`, eq. 3.14 of
//! production-rates.md):
//!
//! `d ln theta  /ds = (xi_2^tr  - xi_2^rot) / nu_22`
//! `d ln tau_tr /ds = (xi_2^tr  - xi_1^tr ) / nu_22`
//! `d ln tau_rot/ds = (xi_2^rot - xi_1^rot) / nu_22`   (eq. 6.1)
//!
//! The rates are homogeneous of degree 1/2 in the temperatures, so with T2tr = 1 the right-hand
//! side depends on the ratios only. Integrated with the Dormand-Prince 5(4) embedded pair and
//! adaptive steps (eq. 6.2); log variables keep every temperature positive.

use super::host::host_rates;
use super::quartic::impurity_rates;
use super::rates::{collision_frequency_in, PairRates, Temperatures};
use crate::model::ImpurityProblem;
use crate::{Error, Result};
use serde::Serialize;

/// The three temperature ratios.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RatioState {
    /// theta = T2rot/T2tr.
    pub theta: f64,
    /// tau_tr = T1tr/T2tr.
    pub tau_tr: f64,
    /// tau_rot = T1rot/T2rot.
    pub tau_rot: f64,
}

impl RatioState {
    /// Equal temperatures: all ratios 1.
    pub fn equal() -> Self {
        RatioState {
            theta: 1.0,
            tau_tr: 1.0,
            tau_rot: 1.0,
        }
    }
    fn to_log(self) -> Result<[f64; 3]> {
        for (name, v) in [
            ("theta", self.theta),
            ("tau_tr", self.tau_tr),
            ("tau_rot", self.tau_rot),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(
                    format!("initial {name}"),
                    v,
                    "a finite number > 0",
                ));
            }
        }
        Ok([self.theta.ln(), self.tau_tr.ln(), self.tau_rot.ln()])
    }
    fn from_log(y: &[f64; 3]) -> Self {
        RatioState {
            theta: y[0].exp(),
            tau_tr: y[1].exp(),
            tau_rot: y[2].exp(),
        }
    }
}

/// The right-hand side of eq. 6.1.
#[derive(Debug, Clone, Copy)]
pub struct ScaledSystem {
    r22: PairRates,
    r12: PairRates,
    nu: f64,
}

impl ScaledSystem {
    /// Build for a problem.
    pub fn new(p: &ImpurityProblem) -> Self {
        ScaledSystem {
            r22: host_rates(p),
            r12: impurity_rates(p),
            nu: collision_frequency_in(p.dimension, 1.0, 1.0, 1.0, 1.0),
        }
    }
    /// dy/ds (eq. 6.1).
    pub fn rhs(&self, y: &[f64; 3]) -> [f64; 3] {
        let (th, tt, tr) = (y[0].exp(), y[1].exp(), y[2].exp());
        let t2 = Temperatures { tr: 1.0, rot: th };
        let h = self.r22.rates(t2, t2);
        let i = self.r12.rates(
            Temperatures {
                tr: tt,
                rot: th * tr,
            },
            t2,
        );
        [
            (h.tr - h.rot) / self.nu,
            (h.tr - i.tr) / self.nu,
            (h.rot - i.rot) / self.nu,
        ]
    }
}

// Dormand-Prince 5(4) tableau (the right-hand side is autonomous: the nodes c_i are not needed)
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// `relax`: a ratio beyond e^40 that is still moving away is running away (eq. 6.3); past that
/// the impurity equations become too stiff for an explicit method to follow anyway.
const RUNAWAY: f64 = 40.0;
/// `relax`: fixed point reached when max |dy/ds| is below this.
const CONVERGED: f64 = 1e-9;
/// Hard cap on the number of steps of one call (never hang).
const MAX_STEPS: usize = 2_000_000;

/// Tolerances of the integrator.
const RTOL: f64 = 1e-10;
const ATOL: f64 = 1e-12;

struct Stepper<'a> {
    sys: &'a ScaledSystem,
    h: f64,
}

impl Stepper<'_> {
    /// Advance `y` from `t` by at most `hmax` with error control (eq. 6.2); returns the step taken.
    fn step(&mut self, y: &mut [f64; 3], hmax: f64) -> Result<f64> {
        loop {
            let h = self.h.min(hmax);
            let mut k = [[0.0; 3]; 7];
            k[0] = self.sys.rhs(y);
            for s in 1..7 {
                let mut ys = *y;
                for (j, kj) in k.iter().enumerate().take(s) {
                    for d in 0..3 {
                        ys[d] += h * A[s][j] * kj[d];
                    }
                }
                k[s] = self.sys.rhs(&ys);
            }
            let mut y5 = *y;
            let mut err = 0.0f64;
            for d in 0..3 {
                let (mut s5, mut s4) = (0.0, 0.0);
                for s in 0..7 {
                    s5 += B5[s] * k[s][d];
                    s4 += B4[s] * k[s][d];
                }
                y5[d] += h * s5;
                let sc = ATOL + RTOL * y[d].abs().max(y5[d].abs());
                err = err.max((h * (s5 - s4)).abs() / sc);
            }
            if !err.is_finite() || y5.iter().any(|v| !v.is_finite()) {
                self.h *= 0.1;
                if self.h < 1e-14 {
                    return Err(Error::Numerical(
                        "time integration: step size underflow".into(),
                    ));
                }
                continue;
            }
            let fac = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 {
                *y = y5;
                self.h = h * fac;
                return Ok(h);
            }
            self.h = h * fac;
        }
    }
}

/// The ratios at each of `times` (collisions per host particle, ascending, >= 0) from `initial`
/// at time 0 (eq. 6.1).
pub fn evolve(p: &ImpurityProblem, initial: RatioState, times: &[f64]) -> Result<Vec<RatioState>> {
    let sys = ScaledSystem::new(p);
    let mut y = initial.to_log()?;
    let mut st = Stepper { sys: &sys, h: 1e-3 };
    let mut t = 0.0;
    let mut steps = 0usize;
    let mut out = Vec::with_capacity(times.len());
    for &target in times {
        if !(target.is_finite() && target >= t) {
            return Err(Error::invalid("times", target, "finite, ascending, >= 0"));
        }
        while t < target {
            t += st.step(&mut y, target - t)?;
            steps += 1;
            if steps > MAX_STEPS {
                return Err(Error::Numerical(format!("time integration needed more than {MAX_STEPS} steps (stiff) at {t:.3} collisions per particle")));
            }
            if y.iter().any(|v| v.abs() > 700.0) {
                return Err(Error::Numerical(format!(
                    "a temperature ratio left the range of f64 at {t:.3} collisions per particle"
                )));
            }
        }
        out.push(RatioState::from_log(&y));
    }
    Ok(out)
}

/// End of a relaxation run (eq. 6.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Relaxation {
    /// Final state.
    pub state: RatioState,
    /// Time reached (collisions per host particle).
    pub time: f64,
    /// `max |d y/ds| < 1e-9`: reached a fixed point.
    pub converged: bool,
    /// Which ratio runs away (|ln ratio| > 40 and still moving away), if any.
    pub diverging: Option<&'static str>,
    /// d y/ds at the end.
    pub rate: [f64; 3],
}

/// Integrate from `initial` until a fixed point is reached (eq. 6.3), a ratio runs away, or
/// `t_max` collisions per particle have passed.
pub fn relax(p: &ImpurityProblem, initial: RatioState, t_max: f64) -> Result<Relaxation> {
    let sys = ScaledSystem::new(p);
    let mut y = initial.to_log()?;
    let mut st = Stepper { sys: &sys, h: 1e-3 };
    let mut t = 0.0;
    let names = ["theta", "tau_tr", "tau_rot"];
    let mut steps = 0usize;
    let mut rate_at_20: [Option<f64>; 3] = [None; 3];
    loop {
        let f = sys.rhs(&y);
        let fmax = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for d in 0..3 {
            if y[d].abs() > 20.0 && rate_at_20[d].is_none() {
                rate_at_20[d] = Some(f[d].abs());
            }
        }
        // runaway (eq. 6.3): still moving away and beyond e^40, or beyond e^30 with a rate that
        // has not decayed to half its value at e^20 (a persistent exponential growth)
        let run = (0..3).find(|&d| {
            let a = y[d].abs();
            f[d] * y[d] > 0.0
                && (a > RUNAWAY
                    || (a > 30.0 && rate_at_20[d].is_some_and(|r0| f[d].abs() >= 0.5 * r0)))
        });
        steps += 1;
        if fmax < CONVERGED || run.is_some() || t >= t_max || steps > MAX_STEPS {
            return Ok(Relaxation {
                state: RatioState::from_log(&y),
                time: t,
                converged: fmax < CONVERGED,
                diverging: run.map(|d| names[d]),
                rate: f,
            });
        }
        t += st.step(&mut y, (t_max - t).max(1e-12))?;
    }
}
