//! `roughgas hcs --theory galerkin` (derivations/galerkin.md §6): the Galerkin answer at the
//! chosen resolution and at the coarser rung below it, with the convergence certificate
//! (eq. 6.1) in the output, never a silent number.

use crate::cli::theory::TheoryArgs;
use crate::model::ImpurityProblem;
use crate::theory::galerkin::{certify, ladder, Certificate, Resolution, Rung};
use serde_json::{json, Value};

/// The certificate's tolerance on the largest relative change (eq. 6.1).
pub const TOLERANCE: f64 = 5e-3;

/// The resolution of the flags (defaults K = 12, P = 3, 3 decades) and the coarser rung
/// the certificate compares it with (K - 4, P - 1; eq. 6.1).
pub fn resolutions(t: &TheoryArgs) -> crate::Result<[Resolution; 2]> {
    let fine = Resolution {
        spin_nodes: t.galerkin_spin_nodes.unwrap_or(12),
        laguerre: t.galerkin_laguerre.unwrap_or(3),
        decades: t.galerkin_decades.unwrap_or(3.0),
        orientation: t.galerkin_orientation.unwrap_or(0),
    };
    fine.validate()?;
    if fine.spin_nodes < 6 || fine.laguerre < 2 {
        return Err(crate::Error::invalid(
            if fine.spin_nodes < 6 {
                "--galerkin-spin-nodes"
            } else {
                "--galerkin-laguerre"
            },
            if fine.spin_nodes < 6 {
                fine.spin_nodes.to_string()
            } else {
                fine.laguerre.to_string()
            },
            ">= 6 and >= 2 respectively (the certificate needs the rung K - 4, P - 1 below)",
        ));
    }
    let coarse = Resolution {
        spin_nodes: fine.spin_nodes - 4,
        laguerre: fine.laguerre - 1,
        ..fine
    };
    Ok([coarse, fine])
}

fn rung_json(r: &Rung) -> Value {
    let mut v = rung_isotropic_json(r);
    if r.resolution.orientation > 0 {
        v["orientation"] = json!(r.resolution.orientation);
    }
    v
}

fn rung_isotropic_json(r: &Rung) -> Value {
    json!({
        "spin_nodes": r.resolution.spin_nodes,
        "laguerre": r.resolution.laguerre,
        "decades": r.resolution.decades,
        "theta": r.theta,
        "zeta": r.zeta,
        "tau_tr": r.tau_tr,
        "tau_rot": r.tau_rot,
    })
}

/// The Galerkin answer and its certificate: `(host, impurity, convergence)` JSON objects.
pub fn galerkin_json(
    p: &ImpurityProblem,
    t: &TheoryArgs,
) -> crate::Result<(Value, Value, Value, Certificate)> {
    let res = resolutions(t)?;
    let rungs = ladder(p, &res, true)?;
    let cert = certify(&rungs, TOLERANCE);
    let last = &rungs[1];
    let host = match (last.theta, last.zeta) {
        (Some(theta), Some(zeta)) => json!({"status": "hcs", "theta": theta, "zeta": zeta}),
        _ => json!({"status": "no_hcs"}),
    };
    let impurity = match (last.tau_tr, last.tau_rot) {
        (Some(a), Some(b)) => json!({"status": "hcs", "tau_tr": a, "tau_rot": b}),
        _ => json!({"status": "no_hcs"}),
    };
    let convergence = json!({
        "certificate": cert,
        "rungs": rungs.iter().map(rung_json).collect::<Vec<_>>(),
    });
    Ok((host, impurity, convergence, cert))
}

/// `hcs --theory galerkin`: JSON (top level = the Galerkin answer, the Maxwellian under
/// `maxwellian`) or human lines.
pub fn run(p: &ImpurityProblem, t: &TheoryArgs, as_json: bool) -> crate::Result<()> {
    let (host, impurity, convergence, cert) = galerkin_json(p, t)?;
    if as_json {
        let mut doc = crate::hcs_report::hcs_json(p, &crate::theory::impurity_hcs(p));
        let maxwellian = json!({"host": doc["host"].take(), "impurity": doc["impurity"].take()});
        doc["theory"] = json!("galerkin");
        doc["host"] = host;
        doc["impurity"] = impurity;
        doc["convergence"] = convergence;
        doc["maxwellian"] = maxwellian;
        if let Some(o) = doc.as_object_mut() {
            // the provenance record reproduces Maxwellian runs only
            o.remove("provenance");
        }
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    println!("roughgas hcs: Galerkin theory (derivations/galerkin.md), beside the Maxwellian one");
    let num = |v: &Value, k: &str| v.get(k).and_then(Value::as_f64);
    match (num(&host, "theta"), num(&host, "zeta")) {
        (Some(th), Some(z)) => println!("  host: theta = T2rot/T2tr = {th:.6}, zeta = {z:.6}"),
        _ => println!("  host: no Galerkin HCS"),
    }
    match (num(&impurity, "tau_tr"), num(&impurity, "tau_rot")) {
        (Some(a), Some(b)) => {
            println!("  impurity: T1tr/T2tr = {a:.6}, T1rot/T2rot = {b:.6}")
        }
        _ => println!("  impurity: no Galerkin HCS"),
    }
    match cert {
        Certificate::Converged {
            last_change,
            tolerance,
        } => println!(
            "  converged: largest relative change from the coarser rung {last_change:.2e} < {tolerance:.0e}"
        ),
        Certificate::NotConverged {
            last_change,
            tolerance,
        } => println!(
            "  NOT converged: last change {} (tolerance {tolerance:.0e}); these numbers are not a prediction",
            last_change.map_or("unavailable".into(), |c| format!("{c:.2e}"))
        ),
    }
    let m = crate::theory::impurity_hcs(p);
    if let (Some(a), Some(b)) = (m.tau_tr(), m.tau_rot()) {
        println!("  (Maxwellian theory: T1tr/T2tr = {a:.6}, T1rot/T2rot = {b:.6})");
    }
    Ok(())
}
