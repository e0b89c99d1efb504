//! A Galerkin theory of the host's and the impurity's HCS whose error goes to zero as its
//! resolution grows (derivations/galerkin.md): each species' distribution is a discrete
//! scale mixture of Gaussians (rotational temperatures on a logarithmic grid, translational
//! ones on a short grid, weights of either sign), tested against `1, x, y` and Gaussian
//! test functions; the collision tensor is derived in closed form from the one collision
//! rule (no quadrature).
//!
//! * [`basis`]: trial and test functions of one species (§2).
//! * [`gauss`]: the exact Gaussian integrals of the pair collision integral (§3).
//! * [`tensor`]: the collision tensor and its contractions (§3).
//! * [`element`]: its elements by the marginals of the colliding particle (§6.2).
//! * [`correlated`]: the same for correlated trials and chi^2 tests (§12), and the quartic
//!   cosh tests of the second orientation level (§18).
//! * [`host`]: the host's HCS, Newton's method on the quadratic equations (§4).
//! * [`impurity`]: the impurity's HCS, a null vector (§5).
//! * [`lsq`]: the same over more tests than trials, a least-squares null vector (§24; library
//!   only, a negative result).
//! * [`reduced`]: the same on the trial span with the tests' near-null combinations removed
//!   (an SVD of the trials' expectations of the tests, §25; library only, a negative result).
//! * [`merged`]: the closed form in the two blocks of a correlated pair (§8).
//! * [`orientation`]: trial Gaussians with a v-omega cross-covariance (§8).
//! * [`axial_trial`]: trial Gaussians with an axis, anti-aligned by construction (uniaxial,
//!   chiral; §20), and [`axial`]: their elements in the impurity's operator.
//! * [`convergence`]: the ladder of resolutions and the certificate (§6).
//! * [`solve`]: dense linear algebra helpers.

pub mod axial;
pub mod axial_trial;
pub mod basis;
pub mod convergence;
pub mod correlated;
pub mod element;
pub mod gauss;
pub mod host;
pub mod impurity;
pub mod lsq;
pub mod merged;
pub mod orientation;
pub mod reduced;
pub mod solve;
pub mod tensor;

pub use basis::{Basis, Resolution};
pub use convergence::{
    certify, ladder, resolutions, Certificate, GalerkinPoint, HostLadder, PointStatus, Rung,
};
pub use host::{galerkin_host, GalerkinHost, HostFailure};
pub use impurity::{galerkin_impurity, GalerkinImpurity, ImpurityFailure};

/// The orientation level E of every ladder whose E is not given (`--galerkin-orientation`,
/// plan key `galerkin_orientation`, Python `galerkin_orientation`): 1, the level that meets
/// the accuracy targets (galerkin.md §8, §14.4), since galerkin.md §17 (E = 0 before: it is
/// 3-21 % high next to the impurity's runaway, where its certificate says `not_converged`). Reproduce lines and
/// provenances name E always; a batch key hashes the resolved E (an E = 0 key is the one
/// earlier versions wrote, eq. 17.1), so none of them changes meaning with this default.
pub const DEFAULT_ORIENTATION: usize = 1;

/// The unequal pair of the element tests (`element.rs`, `correlated.rs`): species i
/// (m 2.1, sigma 1.3, kappa 0.5) against j (m 1, sigma 1, kappa 0.4), as galerkin.md §6.2 and
/// §12 quote them.
#[cfg(test)]
pub(crate) fn unequal_pair() -> (crate::model::Species, crate::model::Species) {
    let si = crate::model::Species {
        mass: 2.1,
        sigma: 1.3,
        kappa: 0.5,
    };
    let sj = crate::model::Species {
        mass: 1.0,
        sigma: 1.0,
        kappa: 0.4,
    };
    (si, sj)
}
