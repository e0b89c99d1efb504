//! The one collision rule of inelastic rough hard spheres, shared by DSMC and MD.
//!
//! See `derivations/production-rates.md`, §2 (eqs. 2.1-2.8).

mod lanes;
mod rule;

pub use lanes::{F64x2, Lane, V3};
pub use rule::{CollisionOutcome, PairRule, Vec3};
