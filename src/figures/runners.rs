//! The DSMC and MD implementations of [`super::sim::Simulator`] (adapters from each method's
//! report to what the figures need).
