//! Helpers shared by several test binaries (each includes this folder with `mod common;`).
#![allow(dead_code)] // each binary uses only some of the helpers

pub mod cli;
pub mod galerkin;
pub mod galerkin_mc;
pub mod interrupt;
pub mod mc;

/// A proptest configuration with `cases` cases and a fixed seed, so that a run of the suite is
/// reproducible (a red CI names a case anyone can re-run). `PROPTEST_RNG_SEED=<u64>` explores
/// other cases, `PROPTEST_CASES=<n>` overrides `cases` (how a fuzzing session runs them).
pub fn proptest_config(cases: u32) -> proptest::test_runner::Config {
    let mut config = proptest::test_runner::Config::default(); // reads PROPTEST_* variables
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        config.rng_seed = proptest::test_runner::RngSeed::Fixed(0x726f_7567_6867_6173);
        // "roughgas"
    }
    if std::env::var_os("PROPTEST_CASES").is_none() {
        config.cases = cases;
    }
    config
}
