//! The theory's HCS result as a report: the JSON document of `roughgas hcs --json` (also each
//! theory line of a batch) and the classifications the human output and `sweep` share. A
//! library module, so that `batch` does not import `cli`.

use crate::model::{Dimension, ImpurityProblem, MixtureProblem};
use crate::provenance::{provenance, provenance_full};
use crate::theory::mixture::MixtureHcs;
use crate::theory::{relax, HostState, ImpurityHcs, NoHcsReason, RatioState};
use serde_json::{json, Value};

/// Which ratio runs away when there is no HCS, from the time integration (impurity-hcs.md eq. 6.3).
pub fn diverging_ratio(p: &ImpurityProblem, h: &ImpurityHcs) -> Option<&'static str> {
    match h.reason? {
        NoHcsReason::HostRotationDecoupled => Some("theta"),
        // both spins frozen (beta22 = -1 too): T1rot/T2rot keeps its initial value
        NoHcsReason::ImpurityRotationDecoupled => {
            (matches!(h.host, HostState::Hcs(_)) && h.host.zeta() > 0.0).then_some("tau_rot")
        }
        NoHcsReason::Unresolved => None,
        NoHcsReason::NoPositiveRoot | NoHcsReason::NoStableRoot => {
            relax(p, RatioState::equal(), 1e5)
                .ok()
                .and_then(|r| r.diverging)
        }
    }
}

/// The size of the terms whose sum is the cooling rate zeta of `p`'s host (units
/// n2 sigma2^{d_t-1} sqrt(T2tr/m2)): the elastic collision frequency of the host, 4 sqrt(pi) for
/// spheres, 2 sqrt(pi) for disks (production-rates.md eqs. 3.14, 3.25).
/// A zeta below the round-off of this scale is printed as 0 (io::format::zero_below_roundoff).
pub fn zeta_scale(dim: Dimension) -> f64 {
    match dim {
        Dimension::Three => 4.0 * std::f64::consts::PI.sqrt(),
        Dimension::Two => crate::theory::rates::collision_frequency_in(dim, 1.0, 1.0, 1.0, 1.0),
    }
}

/// As [`zeta_scale`] for the mixture: the host's frequency plus that of its collisions with
/// species 1, `nu_22 n1 sigma12^{d_t-1} sqrt((1 + m2/m1)/2)` (density n1 = x1/x2 in units of n2).
pub fn mixture_zeta_scale(m: &MixtureProblem) -> f64 {
    let dim = m.base.dimension;
    let s12 = 0.5 * (1.0 + m.base.size_ratio());
    let s12_area = match dim {
        Dimension::Three => s12 * s12,
        Dimension::Two => s12,
    };
    zeta_scale(dim) * (1.0 + m.n1() * s12_area * (0.5 * (1.0 + 1.0 / m.base.mass_ratio())).sqrt())
}

/// The host's zeta of spheres as printed: 0 below round-off ([`zeta_scale`]).
pub fn shown_zeta(zeta: f64) -> f64 {
    shown_zeta_in(Dimension::Three, zeta)
}

/// The host's zeta as printed in dimension `dim`: 0 below round-off ([`zeta_scale`]).
pub fn shown_zeta_in(dim: Dimension, zeta: f64) -> f64 {
    crate::io::format::zero_below_roundoff(zeta, zeta_scale(dim))
}

/// The unit of zeta in words: `n2 sigma2^2 sqrt(T2tr/m2)` (spheres), `n2 sigma2 sqrt(T2tr/m2)` (disks).
pub fn zeta_units(dim: Dimension) -> &'static str {
    match dim {
        Dimension::Three => "n2 sigma2^2 sqrt(T2tr/m2)",
        Dimension::Two => "n2 sigma2 sqrt(T2tr/m2)",
    }
}

/// The JSON document of `roughgas hcs --json` (issue shape plus extra keys).
pub fn hcs_json(p: &ImpurityProblem, h: &ImpurityHcs) -> Value {
    let branches: Vec<Value> = h
        .branches
        .iter()
        .map(|b| {
            json!({
                "root_re": b.root.re,
                "root_im": b.root.im,
                "tau_tr": b.tau_tr,
                "tau_rot": b.tau_rot,
                "physical": b.physical,
                "stable": b.stable,
                "kind": b.kind,
                "eigenvalues": b.eigenvalues.map(|e| e.iter().map(|z| json!([z.re, z.im])).collect::<Vec<_>>()),
                "residual": b.residual,
            })
        })
        .collect();
    let (theta, host_status) = match h.host {
        HostState::Hcs(hh) => (Some(hh.theta), "hcs"),
        HostState::RotationDecoupled { .. } => (None, "rotation_decoupled"),
    };
    json!({
        "host": {"theta": theta, "zeta": shown_zeta_in(p.dimension, h.host.zeta()), "status": host_status},
        "impurity": {
            "status": h.status(),
            "reason": h.reason.map(|r| r.describe()),
            "reason_code": h.reason,
            "diverging": diverging_ratio(p, h),
            "tau_tr": h.tau_tr(),
            "tau_rot": h.tau_rot(),
            "branches": branches,
            "variable": "x = sqrt(1 + tau_tr/mass_ratio) = v12/sqrt(T2tr/m2)",
            "polynomial": h.polynomial,
            "method": h.method,
            "positive_roots": h.positive_roots,
        },
        "provenance": provenance("hcs", p, &Value::Null, None),
    })
}

/// The JSON document of `roughgas hcs --concentration X --json` (the tracer's keys where they
/// have a meaning, plus `impurity.theta` and `concentration`; derivations/mixture.md).
pub fn mixture_json(m: &MixtureProblem, h: &MixtureHcs) -> Value {
    let branches: Vec<Value> = h
        .branches
        .iter()
        .map(|b| {
            json!({
                "theta": b.theta,
                "tau_tr": b.tau_tr,
                "tau_rot": b.tau_rot,
                "theta1": b.theta1,
                "zeta": b.zeta,
                "physical": b.physical,
                "stable": b.stable,
                "kind": if b.stable { "stable" } else { "unstable" },
                "eigenvalues": b.eigenvalues.iter().map(|z| json!([z.re, z.im])).collect::<Vec<_>>(),
                "residual": b.residual,
            })
        })
        .collect();
    let ph = h.physical_branch();
    let settings =
        json!({"concentration": m.x1, "alpha11": m.pair11.alpha, "beta11": m.pair11.beta});
    json!({
        "theory": "maxwellian",
        "host": {"theta": ph.map(|b| b.theta), "zeta": ph.map(|b| crate::io::format::zero_below_roundoff(b.zeta, mixture_zeta_scale(m))), "status": h.status()},
        "impurity": {
            "status": h.status(),
            "reason": h.reason.map(|r| r.describe()),
            "reason_code": h.reason,
            "tau_tr": ph.map(|b| b.tau_tr),
            "tau_rot": ph.map(|b| b.tau_rot),
            "theta": ph.map(|b| b.theta1),
            "branches": branches,
            "positive_roots": h.branches.len(),
            "method": "bracketing in T1tr/T2tr after eliminating T2rot, T1rot (derivations/mixture.md eq. 2.6)",
        },
        "concentration": m.x1,
        "pair11": {"alpha": m.pair11.alpha, "beta": m.pair11.beta},
        "provenance": crate::provenance::provenance_mixture("hcs", m, &settings, None),
    })
}

/// True when the impurity's rotation is decoupled (beta12 = -1) but translation has an HCS:
/// the translational ratio is reported, the rotational one is undefined.
pub fn translational_only(h: &ImpurityHcs) -> bool {
    h.reason == Some(NoHcsReason::ImpurityRotationDecoupled) && h.tau_tr_only.is_some()
}

/// The document of `roughgas hcs [--theory T] --json` for `p` (with its provenance), by one
/// rule for every theory: the top level (`host`, `impurity`, `theory`) is the theory asked
/// for; any other theory it builds on stays beside it under its own name. The Maxwellian
/// document is [`hcs_json`] plus `"theory": "maxwellian"`; the Sonine one has the Sonine
/// `host`/`impurity` (status, ratios, trust), `sonine_level`, `cumulants`, and the whole
/// Maxwellian answer (with the quartic's `branches`) under `maxwellian` (sonine.md §10).
pub fn hcs_document(p: &ImpurityProblem, theory: crate::theory::sonine::report::Theory) -> Value {
    let h = crate::theory::impurity_hcs(p);
    let mut doc = hcs_json(p, &h);
    doc["theory"] = json!(theory.name());
    if let crate::theory::sonine::report::Theory::Sonine(level) = theory {
        let s = crate::theory::sonine::impurity::sonine_hcs(p, level.into());
        let (obj, cumulants) = crate::theory::sonine::report::sonine_json(&s);
        let maxwellian = json!({"host": doc["host"].take(), "impurity": doc["impurity"].take()});
        doc["host"] = obj["host"].clone();
        doc["impurity"] = obj["impurity"].clone();
        doc["sonine_level"] = json!(level.as_str());
        doc["cumulants"] = cumulants;
        doc["maxwellian"] = maxwellian;
        doc["provenance"] =
            provenance_full("hcs", p, None, theory, &Value::Null, None, &["--json"]);
    }
    doc
}

/// The Galerkin answer of one point as the `host`, `impurity` and `convergence` objects of
/// `hcs --theory galerkin --json` (derivations/galerkin.md §6: the finest rung's numbers, the
/// rungs and the certificate, eq. 6.1).
pub fn galerkin_parts(g: &crate::theory::galerkin::GalerkinPoint) -> (Value, Value, Value) {
    let last = g.finest();
    let host = match (last.theta, last.zeta) {
        (Some(theta), Some(zeta)) => json!({"status": "hcs", "theta": theta, "zeta": zeta}),
        _ => json!({"status": "no_hcs"}),
    };
    let impurity = match (last.tau_tr, last.tau_rot) {
        (Some(a), Some(b)) => json!({"status": "hcs", "tau_tr": a, "tau_rot": b}),
        _ => json!({"status": "no_hcs"}),
    };
    let rung = |r: &crate::theory::galerkin::Rung| {
        let mut v = json!({
            "spin_nodes": r.resolution.spin_nodes,
            "laguerre": r.resolution.laguerre,
            "decades": r.resolution.decades,
            "theta": r.theta,
            "zeta": r.zeta,
            "tau_tr": r.tau_tr,
            "tau_rot": r.tau_rot,
        });
        // E (galerkin.md §8) only when set: the E = 0 documents are unchanged
        if r.resolution.orientation > 0 {
            v["orientation"] = json!(r.resolution.orientation);
        }
        v
    };
    // the certificate, with the quantity its change is of (`largest_change_in`: theta, zeta,
    // tau_tr, tau_rot; null where no change was formed)
    let mut certificate = json!(g.certificate);
    certificate["largest_change_in"] = json!(g.changed_most());
    // the point's status, the word of `sweep --theory galerkin`'s `galerkin_status` column
    // (converged / not_converged / failed, eq. 6.1): the certificate alone said
    // `not_converged` where there was no answer at all, and `converged` where the host
    // converged but the impurity has no answer (beta12 = -1)
    let convergence = json!({
        "status": g.status().as_str(),
        "certificate": certificate,
        "rungs": g.rungs.iter().map(rung).collect::<Vec<_>>(),
    });
    (host, impurity, convergence)
}

/// The provenance of a Galerkin run on `ladder` (coarse, fine): the scene, and the flags
/// `--theory galerkin --galerkin-spin-nodes K --galerkin-laguerre P --galerkin-decades D
/// --galerkin-orientation E` that reproduce it (E at every level, galerkin.md §17); settings
/// `{theory, rungs}` (a rung names `orientation` at E >= 1; absent, as in every earlier
/// document, it is E = 0).
pub fn galerkin_provenance(
    p: &ImpurityProblem,
    ladder: &[crate::theory::galerkin::Resolution],
) -> Value {
    let mut args = vec!["--json".to_string(), "--theory".into(), "galerkin".into()];
    if let Some(fine) = ladder.last() {
        args.extend([
            "--galerkin-spin-nodes".into(),
            fine.spin_nodes.to_string(),
            "--galerkin-laguerre".into(),
            fine.laguerre.to_string(),
            "--galerkin-decades".into(),
            ryu::Buffer::new().format(fine.decades).to_string(),
            // E always (galerkin.md §17): without it the line meant E = 0 before the
            // default became 1
            "--galerkin-orientation".into(),
            fine.orientation.to_string(),
        ]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    provenance_full(
        "hcs",
        p,
        None,
        crate::theory::sonine::report::Theory::Maxwellian,
        &json!({"theory": "galerkin", "rungs": ladder}),
        None,
        &args,
    )
}

/// Why a Galerkin `no_hcs` has none, where the scene alone says (galerkin.md eqs. 4.5, 5.5):
/// `"reason": "rotation_decoupled"` for beta22 = -1 (host) or beta12 = -1 (impurity), and
/// `"no_host_hcs"` for an impurity whose host has none. Other failures keep no reason.
pub fn galerkin_reasons(p: &ImpurityProblem, host: &mut Value, impurity: &mut Value) {
    let none = |v: &Value| v["status"] == "no_hcs";
    if none(host) && p.pair22.beta == -1.0 {
        host["reason"] = json!("rotation_decoupled");
    }
    if none(impurity) {
        if none(host) {
            impurity["reason"] = json!("no_host_hcs");
        } else if p.pair12.beta == -1.0 {
            impurity["reason"] = json!("rotation_decoupled");
        }
    }
}

/// The document of `hcs --theory galerkin --json`: the top-level keys of the other theories
/// (`host`, `impurity`, `theory`, `provenance`; the Maxwellian answer under `maxwellian`) with
/// the Galerkin answer, plus the `convergence` report.
pub fn galerkin_document(p: &ImpurityProblem, g: &crate::theory::galerkin::GalerkinPoint) -> Value {
    let (mut host, mut impurity, convergence) = galerkin_parts(g);
    galerkin_reasons(p, &mut host, &mut impurity);
    let mut doc = hcs_json(p, &crate::theory::impurity_hcs(p));
    let maxwellian = json!({"host": doc["host"].take(), "impurity": doc["impurity"].take()});
    doc["theory"] = json!("galerkin");
    doc["host"] = host;
    doc["impurity"] = impurity;
    doc["convergence"] = convergence;
    doc["maxwellian"] = maxwellian;
    let ladder: Vec<_> = g.rungs.iter().map(|r| r.resolution).collect();
    doc["provenance"] = galerkin_provenance(p, &ladder);
    doc
}
