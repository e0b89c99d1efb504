//! The Python module `roughgas` (feature `python`; `pip install .` builds it with maturin):
//! the CLI's commands as functions whose keywords are the CLI's flags (`size_ratio=2.0` is
//! `--size-ratio 2`), parsed by the CLI's own argument types, so defaults, ranges and error
//! messages are the CLI's; results are the CLI's JSON documents as dicts and its CSV columns
//! as numpy arrays (the same floats, bit for bit). One file a concept:
//! * `conversions`: keywords -> flags, JSON -> dicts, CSV -> arrays;
//! * `errors`: the library's errors as `ValueError` (and others), named as keywords;
//! * `interrupt`: long runs without the GIL, Ctrl-C -> the library's interrupt flag;
//! * `galerkin`: the Galerkin theory's calls (hcs without the GIL, sweep in short chunks);
//! * `hcs`, `sweep`, `dsmc`, `md`, `mimic`, `scene`: one function each (`scene`: also the
//!   `scene=` keyword every function takes).

mod conversions;
mod dsmc;
mod errors;
mod galerkin;
mod hcs;
mod interrupt;
mod md;
mod mimic;
mod scene;
mod sweep;

use pyo3::prelude::*;

/// roughgas: kinetic theory of granular gases of inelastic rough hard spheres, an impurity
/// (species 1) in a host (species 2) homogeneous cooling state, with DSMC and event-driven MD.
///
/// Functions (keywords as the CLI's flags, `_` for `-`): hcs, sweep, dsmc, md, mimic,
/// load_scene. help(roughgas.sweep) for each.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(hcs::hcs, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(dsmc::dsmc, m)?)?;
    m.add_function(wrap_pyfunction!(md::md, m)?)?;
    m.add_function(wrap_pyfunction!(mimic::mimic, m)?)?;
    m.add_function(wrap_pyfunction!(scene::load_scene, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
