//! `roughgas hcs --theory galerkin` (derivations/galerkin.md §6): the Galerkin answer at the
//! chosen resolution and at the coarser rung below it, with the convergence certificate
//! (eq. 6.1) in the output, never a silent number.

use crate::cli::theory::TheoryArgs;
use crate::model::ImpurityProblem;
use crate::theory::galerkin::{Certificate, GalerkinPoint, Resolution};
use serde_json::{json, Value};

pub use crate::theory::galerkin::convergence::TOLERANCE;

/// The resolution of the flags (defaults E = 1 with K = 20, P = 5, 3 decades; K = 12, P = 3 at
/// `--galerkin-orientation 0`; galerkin.md §17) and the coarser rung
/// the certificate compares it with (K - 4, P - 1; eq. 6.1): see
/// [`crate::theory::galerkin::resolutions`], whose range errors name the flag and the whole
/// range (exit 2).
pub fn resolutions(t: &TheoryArgs) -> crate::Result<[Resolution; 2]> {
    crate::theory::galerkin::resolutions(
        t.galerkin_spin_nodes,
        t.galerkin_laguerre,
        t.galerkin_decades,
        t.galerkin_orientation,
    )
}

/// The theory flags with `--theory galerkin` (any command): the resolution flags in range, no
/// `--sonine-level`. Errors name the flag and the allowed range (exit 2).
pub fn check_theory_args(t: &TheoryArgs) -> crate::Result<()> {
    if t.sonine_level.is_some() {
        return Err(crate::Error::given(
            "--sonine-level",
            "only with --theory sonine (the Galerkin theory's resolution is --galerkin-spin-nodes, --galerkin-laguerre, --galerkin-decades)",
        ));
    }
    resolutions(t).map(|_| ())
}

/// The Galerkin theory is 3D only (derivations/galerkin.md §4): `--dimension 2` is refused.
pub fn check_dimension(p: &ImpurityProblem) -> crate::Result<()> {
    if p.dimension != crate::model::Dimension::Three {
        return Err(crate::Error::invalid(
            "--dimension",
            2,
            "3 with --theory galerkin (the Galerkin theory is 3D only)",
        ));
    }
    Ok(())
}

/// The flags that reproduce the theory choice (provenance of sweep), E included at every level
/// (galerkin.md §17).
pub fn reproduce_args(t: &TheoryArgs) -> Vec<String> {
    let mut out = vec!["--theory".to_string(), "galerkin".to_string()];
    if let Ok([_, fine]) = resolutions(t) {
        out.push("--galerkin-spin-nodes".into());
        out.push(fine.spin_nodes.to_string());
        out.push("--galerkin-laguerre".into());
        out.push(fine.laguerre.to_string());
        out.push("--galerkin-decades".into());
        out.push(ryu::Buffer::new().format(fine.decades).to_string());
        // E always (galerkin.md §17): a line without it meant E = 0 before the default
        // became 1
        out.push("--galerkin-orientation".into());
        out.push(fine.orientation.to_string());
    }
    out
}

/// The ladder and tolerance as a settings object (provenance).
pub fn settings_json(t: &TheoryArgs) -> crate::Result<Value> {
    let [coarse, fine] = resolutions(t)?;
    Ok(json!({"rungs": [coarse, fine], "tolerance": TOLERANCE}))
}

/// `hcs --theory galerkin`: JSON ([`crate::hcs_report::galerkin_document`]: the Galerkin
/// answer on top, the Maxwellian under `maxwellian`) or human lines.
pub fn run(p: &ImpurityProblem, t: &TheoryArgs, as_json: bool) -> crate::Result<()> {
    let ladder = resolutions(t)?;
    let point = GalerkinPoint::solve(p, &ladder, None)?;
    if as_json {
        let doc = crate::hcs_report::galerkin_document(p, &point);
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    use crate::io::format as fmt;
    let (mut host, mut impurity, _) = crate::hcs_report::galerkin_parts(&point);
    crate::hcs_report::galerkin_reasons(p, &mut host, &mut impurity);
    // the reason, where the scene gives one (galerkin.md eqs. 4.5, 5.5)
    let why = |v: &Value, pair: &str, species: &str| match v["reason"].as_str() {
        Some("rotation_decoupled") => format!(
            " (beta{pair} = -1: the {species}'s spin is decoupled, no stationary spin distribution)"
        ),
        Some("no_host_hcs") => " (the host has none)".to_string(),
        _ => String::new(),
    };
    let cert = point.certificate.clone();
    println!("roughgas hcs: Galerkin theory (derivations/galerkin.md), beside the Maxwellian one");
    let num = |v: &Value, k: &str| v.get(k).and_then(Value::as_f64);
    match (num(&host, "theta"), num(&host, "zeta")) {
        (Some(th), Some(z)) => println!(
            "  host: theta = T2rot/T2tr = {}, zeta = {}",
            fmt::num(th),
            fmt::num(z)
        ),
        _ => println!("  host: no Galerkin HCS{}", why(&host, "22", "host")),
    }
    match (num(&impurity, "tau_tr"), num(&impurity, "tau_rot")) {
        (Some(a), Some(b)) => {
            println!(
                "  impurity: T1tr/T2tr = {}, T1rot/T2rot = {}",
                fmt::num(a),
                fmt::num(b)
            )
        }
        _ => println!(
            "  impurity: no Galerkin HCS{}",
            why(&impurity, "12", "impurity")
        ),
    }
    // the quantity that moved most, as the lines above name it
    let of = match point.changed_most() {
        Some("theta") => "theta = T2rot/T2tr",
        Some("zeta") => "zeta",
        Some("tau_tr") => "T1tr/T2tr",
        Some("tau_rot") => "T1rot/T2rot",
        _ => "",
    };
    let of = if of.is_empty() {
        String::new()
    } else {
        format!(" (of {of})")
    };
    let failed = point.status() == crate::theory::galerkin::PointStatus::Failed;
    match cert {
        Certificate::Converged {
            last_change,
            tolerance,
        } => println!(
            "  {}converged: largest relative change from the coarser rung {last_change:.2e}{of} < {tolerance:.0e}",
            if failed { "host " } else { "" }
        ),
        Certificate::NotConverged { .. } if failed => {
            println!("  nothing to certify: no Galerkin answer at the finest rung")
        }
        Certificate::NotConverged {
            last_change,
            tolerance,
        } => println!(
            "  NOT converged: last change {}{of}, tolerance {tolerance:.0e}; these numbers are not a prediction",
            last_change.map_or("unavailable".into(), |c| format!("{c:.2e}"))
        ),
    }
    // the point's status word, as `sweep --theory galerkin` prints it (eq. 6.1)
    println!("  status: {}", point.status().as_str());
    let [coarse, fine] = ladder;
    println!(
        "  resolution: K = {}, P = {}, D = {} decades, E = {} orientation levels (against K = {}, P = {})",
        fine.spin_nodes, fine.laguerre, fine.decades, fine.orientation, coarse.spin_nodes, coarse.laguerre
    );
    if fine.orientation == 0 {
        println!(
            "  note: E = 0 has no v-omega orientation correlation; near and past the rotational runaway it misses DSMC by up to 20 % (derivations/galerkin.md §7, §11); --galerkin-orientation 1 closes that gap, at ~0.7 s a call (§13-15)"
        );
    }
    let m = crate::theory::impurity_hcs(p);
    if let (Some(a), Some(b)) = (m.tau_tr(), m.tau_rot()) {
        println!(
            "  (Maxwellian theory: T1tr/T2tr = {}, T1rot/T2rot = {})",
            fmt::num(a),
            fmt::num(b)
        );
    }
    Ok(())
}
