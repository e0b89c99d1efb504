//! Helpers shared by several test binaries (each includes this folder with `mod common;`).
#![allow(dead_code)] // each binary uses only some of the helpers

pub mod interrupt;
