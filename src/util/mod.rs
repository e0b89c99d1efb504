//! Machine-level helpers shared by the simulators (no physics): a leaf of the layering.

pub(crate) mod prefetch;
pub mod seed;
