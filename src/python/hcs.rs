//! `roughgas.hcs(...)`: the document of `roughgas hcs --json` as dicts and lists.

use crate::cli::hcs::{document, HcsArgs};
use crate::python::conversions::{argv, number_args, parse, to_python};
use crate::python::errors::to_py;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The homogeneous cooling state of the theory: the host's theta = T2rot/T2tr and cooling
/// rate zeta, the impurity's tau_tr = T1tr/T2tr and tau_rot = T1rot/T2rot, and every root
/// of the HCS quartic, classified (stable, unstable, ...) with the physical one marked.
///
/// The same dict as `roughgas hcs --json` with the same flags (JSON numbers are the same
/// floats, null is None). Keywords are the CLI's flags with `_` for `-`, same defaults:
/// the default scene is alpha = 0.9, beta = -0.5, kappa = 2/5, m1/m2 = sigma1/sigma2 = 1.
///   alpha, beta, kappa       both pairs' (both species') value (shorthands)
///   alpha22, beta22          host-host normal [0, 1] and tangential [-1, 1] restitution
///   alpha12, beta12          impurity-host restitution
///   kappa1, kappa2           reduced moments of inertia, in (0, 2/3] (disks: (0, 1])
///   mass_ratio, size_ratio   m1/m2 > 0, sigma1/sigma2 > 0
///   dimension                3 (spheres, default) or 2 (disks) where supported
///   concentration            x1 = n1/(n1+n2) in (0, 1): the binary mixture (alpha11,
///                            beta11 default to the 12 values); absent: the tracer limit
///   theory                   "maxwellian" (default), "sonine" or "galerkin"; sonine_level
///                            "linear" or "quadratic" (default); galerkin_spin_nodes,
///                            galerkin_laguerre, galerkin_decades, galerkin_orientation: the
///                            Galerkin resolution (derivations/galerkin.md; K in [6, 64], P in
///                            [2, 6], D in [1, 8], E 1 (default, §17: within 1-2 % of DSMC,
///                            ~0.7 s a call, K 20 and P 5 by default) or 0 (isotropic, K 12
///                            and P 3 by default, but 3-21 % high next to the runaway, not_converged there)).
///                            The solve releases the GIL; Ctrl-C stops it after the rung in
///                            progress: KeyboardInterrupt with .partial None (no certified
///                            answer), or the whole dict if the last rung had begun
///   scene                    a scene file (TOML) or a dict from load_scene(); keywords win
///
/// Raises ValueError naming the keyword and its allowed range, as the CLI does.
#[pyfunction]
#[pyo3(signature = (**kwargs), text_signature = "(*, alpha=None, beta=None, kappa=None, alpha22=None, beta22=None, alpha12=None, beta12=None, kappa1=None, kappa2=None, mass_ratio=None, size_ratio=None, dimension=None, concentration=None, alpha11=None, beta11=None, theory=None, sonine_level=None, galerkin_spin_nodes=None, galerkin_laguerre=None, galerkin_decades=None, galerkin_orientation=None, scene=None)")]
pub fn hcs(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Py<PyAny>> {
    // a dict scene's temporary file lives until the document is made
    let mut scene = None;
    let args = match number_keywords(kwargs)? {
        Some(args) => args,
        None => {
            let s = scene.insert(crate::python::scene::SceneArg::take(kwargs)?);
            parse(
                "hcs",
                argv::<HcsArgs>("hcs", kwargs, &[], &["json"], &s.flags())?,
                &[],
            )?
        }
    };
    if args.theory.theory == Some(crate::cli::theory::TheoryKind::Galerkin) {
        let doc = crate::python::galerkin::hcs(py, &args);
        drop(scene);
        return doc;
    }
    let doc = document(&args).map_err(|e| to_py(e, &[]))?;
    drop(scene);
    Ok(to_python(py, &doc)?.unbind())
}

/// The args of a call whose keywords are all physics or mixture numbers, without clap
/// ([`number_args`] over clap's parse of no flags, made once); `None`: parse with clap.
fn number_keywords(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Option<HcsArgs>> {
    static TEMPLATE: std::sync::OnceLock<HcsArgs> = std::sync::OnceLock::new();
    let t = match TEMPLATE.get() {
        Some(t) => t,
        None => {
            let t: HcsArgs = parse("hcs", Vec::new(), &[])?;
            TEMPLATE.get_or_init(|| t)
        }
    };
    let (mut physics, mut mixture) = (t.physics.clone(), t.mixture.clone());
    let fast = number_args(kwargs, &mut physics, &mut mixture)?;
    Ok(fast.then_some(HcsArgs {
        physics,
        mixture,
        json: t.json,
        theory: t.theory,
    }))
}
