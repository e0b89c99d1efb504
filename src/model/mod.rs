//! Model types: species, pair restitution coefficients, and the impurity problem.
//!
//! Units throughout the library: host mass `m2 = 1`, host diameter `sigma2 = 1`, host number
//! density `n2 = 1` and host translational temperature `T2tr = 1` (see `derivations/production-rates.md`, §1).

mod dimension;
mod mixture;
mod pair;
mod problem;
mod species;

pub use dimension::Dimension;
pub use mixture::MixtureProblem;
pub use pair::PairCoefficients;
pub use problem::{ImpurityParams, ImpurityProblem};
pub use species::{kappa_allowed, Species};
