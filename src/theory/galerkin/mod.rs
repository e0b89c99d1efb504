//! A Galerkin theory of the host's and the impurity's HCS whose error goes to zero as its
//! resolution grows (derivations/galerkin.md): spin energy on a logarithmic grid of hat
//! functions, translation as Laguerre polynomials times a Maxwellian, the collision tensor
//! derived from the one collision rule by a fixed deterministic quadrature.
//!
//! * [`basis`]: trial and test functions of one species (§2).
//! * [`quadrature`]: the fixed quadrature rule of the pair collision integrals (§4).
//! * [`tensor`]: the collision tensor and the impurity's contracted operator (§3-§5).
//! * [`host`]: the host's HCS, Newton's method on the quadratic equations (§3).
//! * [`impurity`]: the impurity's HCS, a null vector (§5).
//! * [`convergence`]: the ladder of resolutions and the certificate (§6).
//! * [`solve`]: dense linear algebra helpers.

pub mod basis;
pub mod convergence;
pub mod host;
pub mod impurity;
pub mod quadrature;
pub mod solve;
pub mod tensor;

pub use basis::{Basis, Resolution};
pub use convergence::{certify, ladder, Certificate, Rung};
pub use host::{galerkin_host, GalerkinHost, HostFailure};
pub use impurity::{galerkin_impurity, GalerkinImpurity, ImpurityFailure};
