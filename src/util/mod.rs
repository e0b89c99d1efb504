//! Machine-level helpers shared by the simulators (no physics): a leaf of the layering.

pub mod lanes;
pub(crate) mod prefetch;
pub mod seed;
