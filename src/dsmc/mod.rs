//! Homogeneous DSMC of the host (Boltzmann) and tracer impurities (Boltzmann-Lorentz).
//! (Being built: see the DSMC issue.)

mod settings;

pub use settings::DsmcSettings;
