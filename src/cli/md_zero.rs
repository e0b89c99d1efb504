//! `roughgas md --zero-density PHI`: tracer MD at two packings, extrapolated to phi -> 0
//! (derivations/md.md §9.7, eq. 9.7).

use super::md_args::MdArgs;
use super::md_show::{fmt_est, report_json};
use crate::md::{self, extrapolate::to_zero_packing, ImpurityMode, MdSettings, RunOptions};
use crate::{Error, ImpurityProblem, Result};
use serde_json::json;

/// Run `settings` at its packing and at `low`, and report both runs and eq. 9.7.
pub(super) fn run(
    args: &MdArgs,
    problem: &ImpurityProblem,
    settings: &MdSettings,
    low: f64,
) -> Result<()> {
    let high = settings.packing;
    if !(low.is_finite() && low > 0.0 && low < high) {
        return Err(Error::invalid(
            "--zero-density",
            low,
            format!("a volume fraction in (0, --packing = {high})"),
        ));
    }
    if settings.impurity_mode != ImpurityMode::Tracer || settings.impurities == 0 {
        return Err(Error::InvalidInput(
            "--zero-density needs tracers (--impurity-mode tracer, the default, and --impurities >= 1): the extrapolation removes the tracer artefact of md.md §9.3".into(),
        ));
    }
    for (flag, set) in [
        ("--resume", args.resume.is_some()),
        ("--checkpoint", args.checkpoint.is_some()),
        ("--series", args.series.is_some()),
    ] {
        if set {
            return Err(Error::InvalidInput(format!(
                "--zero-density runs two trajectories and does not take {flag}"
            )));
        }
    }
    let opts = RunOptions {
        quiet: args.quiet || args.json,
        ..Default::default()
    };
    let at = |packing: f64| {
        md::simulate(
            problem,
            &MdSettings {
                packing,
                ..settings.clone()
            },
            &opts,
        )
    };
    let a = at(high)?;
    let b = if a.interrupted || a.failure.is_some() {
        None
    } else {
        Some(at(low)?)
    };
    let Some(b) = b else {
        // the first run did not finish: report it alone, without an extrapolation
        if args.json {
            let v = report_json(&a, problem, settings);
            println!("{}", serde_json::to_string_pretty(&json!({"runs": [v]}))?);
        } else {
            println!(
                "tracer MD at packing {high} did not finish: no run at {low}, no extrapolation"
            );
            for (name, x) in [
                ("theta = T2rot/T2tr", &a.theta),
                ("tau_tr = T1tr/T2tr", &a.tau_tr),
                ("tau_rot = T1rot/T2rot", &a.tau_rot),
            ] {
                println!("{name:<24} {}", fmt_est(x));
            }
        }
        if a.interrupted {
            eprintln!("roughgas: interrupted: results so far (\"interrupted\": true)");
        }
        return match &a.failure {
            Some(f) => Err(Error::Simulation(f.clone())),
            None => Ok(()),
        };
    };
    let z = |x: &crate::observe::Estimate, y: &crate::observe::Estimate| {
        to_zero_packing(x, high, y, low)
    };
    let (theta, tau_tr, tau_rot) = (
        z(&a.theta, &b.theta),
        z(&a.tau_tr, &b.tau_tr),
        z(&a.tau_rot, &b.tau_rot),
    );
    let stationary = theta.stationary && tau_tr.stationary && tau_rot.stationary;
    if args.json {
        let low_settings = MdSettings {
            packing: low,
            ..settings.clone()
        };
        let mut runs = [
            report_json(&a, problem, settings),
            report_json(&b, problem, &low_settings),
        ];
        for r in runs.iter_mut() {
            if let Some(o) = r.as_object_mut() {
                o.remove("series");
            }
        }
        let v = json!({
            "zero_density": {
                "packings": [high, low],
                "theta": theta, "tau_tr": tau_tr, "tau_rot": tau_rot,
                "stationary": stationary,
                "method": "linear extrapolation in the packing to 0 (md.md eq. 9.7)",
            },
            "runs": runs,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "tracer MD at packings {high} and {low}, extrapolated to zero density (md.md eq. 9.7)"
        );
        let row = |name: &str, x: String, y: String, w: String| {
            println!("{name:<24} {x:<30} {y:<30} {w}")
        };
        row(
            "quantity",
            format!("packing {high}"),
            format!("packing {low}"),
            "packing -> 0".into(),
        );
        for (name, x, y, w) in [
            ("theta = T2rot/T2tr", &a.theta, &b.theta, &theta),
            ("tau_tr = T1tr/T2tr", &a.tau_tr, &b.tau_tr, &tau_tr),
            ("tau_rot = T1rot/T2rot", &a.tau_rot, &b.tau_rot, &tau_rot),
        ] {
            row(name, fmt_est(x), fmt_est(y), fmt_est(w));
        }
        println!(
            "collisions per particle {:.0} and {:.0}; {:.1} s and {:.1} s; stationary: {}",
            a.collisions_per_particle,
            b.collisions_per_particle,
            a.wall_seconds,
            b.wall_seconds,
            if stationary { "yes" } else { "NO" }
        );
    }
    if a.interrupted || b.interrupted {
        eprintln!("roughgas: interrupted: results so far (\"interrupted\": true)");
    }
    match (&a.failure, &b.failure) {
        (Some(f), _) | (_, Some(f)) => Err(Error::Simulation(f.clone())),
        _ => Ok(()),
    }
}
