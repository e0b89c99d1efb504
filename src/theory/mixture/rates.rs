//! Production rates of both species of a binary mixture at finite concentration
//! (derivations/mixture.md §1, eqs. 1.1-1.3): each species' rate is the sum of its pair rates
//! (production-rates.md eqs. 3.10-3.13) over both partners, with the partner's density.

use crate::model::{MixtureProblem, Species};
use crate::theory::rates::{collision_frequency_in, PairRates, Rates, Temperatures};

/// The four pair forms of a mixture (eq. 1.1): `r_ij` is species i colliding with species j at
/// density n_j (n2 = 1, n1 = x1/(1 - x1)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MixtureRates {
    /// 1 with 1 (one-component rates of species 1 at density n1).
    pub r11: PairRates,
    /// 1 with 2 (the tracer's pair, n2 = 1).
    pub r12: PairRates,
    /// 2 with 1 (the back-reaction on the host, density n1).
    pub r21: PairRates,
    /// 2 with 2 (the host's one-component rates, n2 = 1).
    pub r22: PairRates,
    /// Host-host collision frequency per host particle at T2tr = 1 (the clock, eq. 3.14 of
    /// production-rates.md).
    pub nu22: f64,
}

/// Both species' temperatures, in units of T2tr (so `t2.tr` is 1 in the scaled HCS).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MixtureTemperatures {
    /// Species 1.
    pub t1: Temperatures,
    /// Species 2.
    pub t2: Temperatures,
}

impl MixtureTemperatures {
    /// From the ratios theta = T2rot/T2tr, tau_tr = T1tr/T2tr, tau_rot = T1rot/T2rot (T2tr = 1).
    pub fn from_ratios(theta: f64, tau_tr: f64, tau_rot: f64) -> Self {
        MixtureTemperatures {
            t1: Temperatures {
                tr: tau_tr,
                rot: theta * tau_rot,
            },
            t2: Temperatures {
                tr: 1.0,
                rot: theta,
            },
        }
    }
}

/// Rates of both species (eq. 1.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeciesRates {
    /// xi_1 = xi_11 + xi_12.
    pub s1: Rates,
    /// xi_2 = xi_21 + xi_22.
    pub s2: Rates,
}

fn add(a: Rates, b: Rates) -> Rates {
    Rates {
        tr: a.tr + b.tr,
        rot: a.rot + b.rot,
    }
}

impl MixtureRates {
    /// The pair forms of a mixture (eq. 1.1).
    pub fn new(p: &MixtureProblem) -> Self {
        let (s1, s2): (&Species, &Species) = (&p.base.impurity, &p.base.host);
        let n1 = p.n1();
        let d = p.base.dimension;
        MixtureRates {
            r11: PairRates::in_dimension(d, s1, s1, &p.pair11, n1),
            r12: PairRates::in_dimension(d, s1, s2, &p.base.pair12, 1.0),
            r21: PairRates::in_dimension(d, s2, s1, &p.base.pair12, n1),
            r22: PairRates::in_dimension(d, s2, s2, &p.base.pair22, 1.0),
            nu22: collision_frequency_in(d, 1.0, s2.sigma, 1.0, s2.mass),
        }
    }

    /// xi_i^tr and xi_i^rot of both species (eq. 1.2).
    #[inline]
    pub fn rates(&self, t: MixtureTemperatures) -> SpeciesRates {
        SpeciesRates {
            s1: add(self.r11.rates(t.t1, t.t1), self.r12.rates(t.t1, t.t2)),
            s2: add(self.r22.rates(t.t2, t.t2), self.r21.rates(t.t2, t.t1)),
        }
    }

    /// Right-hand side of the scaled evolution (eq. 3.1) in `y = (ln theta, ln tau_tr, ln tau_rot)`,
    /// clock s = host-host collisions per host particle.
    #[inline]
    pub fn scaled_rhs(&self, y: &[f64; 3]) -> [f64; 3] {
        let t = MixtureTemperatures::from_ratios(y[0].exp(), y[1].exp(), y[2].exp());
        let r = self.rates(t);
        [
            (r.s2.tr - r.s2.rot) / self.nu22,
            (r.s2.tr - r.s1.tr) / self.nu22,
            (r.s2.rot - r.s1.rot) / self.nu22,
        ]
    }

    /// Species 1's spin never changes: both of its pairs are perfectly smooth (eta = 0).
    pub fn rotation1_decoupled(&self) -> bool {
        self.r11.eta == 0.0 && self.r12.eta == 0.0
    }

    /// Species 2's spin never changes.
    pub fn rotation2_decoupled(&self) -> bool {
        self.r22.eta == 0.0 && self.r21.eta == 0.0
    }
}

/// Collision frequencies per particle of each pair (eq. 1.4): `[nu_11, nu_12, nu_21, nu_22]`,
/// nu_ij = collisions of one i particle with j particles per unit time; for disks
/// `p_0 n_j sigma_ij v_ij` (production-rates.md eq. 3.25).
pub fn pair_collision_frequencies(p: &MixtureProblem, t: MixtureTemperatures) -> [f64; 4] {
    let (s1, s2) = (&p.base.impurity, &p.base.host);
    let dim = p.base.dimension;
    let two_sqrt_2pi = 2.0 * (2.0 * std::f64::consts::PI).sqrt();
    let flux = crate::theory::moments::CollisionMoments::of(dim).flux;
    let nu = |n_j: f64, si: &Species, sj: &Species, ti: f64, tj: f64| {
        let s = 0.5 * (si.sigma + sj.sigma);
        let v = (ti / si.mass + tj / sj.mass).sqrt();
        match dim {
            crate::model::Dimension::Three => two_sqrt_2pi * n_j * s * s * v,
            crate::model::Dimension::Two => flux * n_j * s * v,
        }
    };
    let n1 = p.n1();
    [
        nu(n1, s1, s1, t.t1.tr, t.t1.tr),
        nu(1.0, s1, s2, t.t1.tr, t.t2.tr),
        nu(n1, s2, s1, t.t2.tr, t.t1.tr),
        nu(1.0, s2, s2, t.t2.tr, t.t2.tr),
    ]
}
