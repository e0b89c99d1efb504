//! Event-driven molecular dynamics of rough inelastic hard spheres in a periodic box.
//! (Being built: see the MD issue.)

mod settings;

pub use settings::MdSettings;
