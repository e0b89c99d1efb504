//! `roughgas hcs`: the theory's host and impurity HCS, with every root of the quartic classified.

use crate::cli::physics::MixtureArgs;
use crate::cli::PhysicsArgs;
pub use crate::hcs_report::{
    diverging_ratio, hcs_document, hcs_json, mixture_json, translational_only,
};
use crate::model::{ImpurityProblem, MixtureProblem};
use crate::theory::mixture::mixture_hcs;
use crate::theory::sonine::Theory;
use crate::theory::{impurity::RootKind, impurity_hcs, HostState, ImpurityHcs};
use clap::Args;

/// Arguments of `roughgas hcs`.
#[derive(Debug, Args)]
pub struct HcsArgs {
    /// Physical parameters.
    #[command(flatten)]
    pub physics: PhysicsArgs,
    /// Binary mixture at finite concentration.
    #[command(flatten)]
    pub mixture: MixtureArgs,
    /// Print JSON (stdout holds only the JSON document).
    #[arg(long)]
    pub json: bool,
    /// Theory choice.
    #[command(flatten)]
    pub theory: crate::cli::theory::TheoryArgs,
}

fn run_mixture(m: &MixtureProblem) -> crate::Result<()> {
    use crate::io::format::{num, sig, zero_below_roundoff};
    let h = mixture_hcs(m);
    let p = &m.base;
    println!("roughgas hcs: binary mixture of inelastic rough {} at x1 = n1/(n1+n2) = {}, multi-temperature Maxwellian theory", p.dimension.particles(), num(m.x1));
    println!(
        "scene: alpha11={} beta11={} alpha12={} beta12={} alpha22={} beta22={} kappa1={} kappa2={} m1/m2={} sigma1/sigma2={}",
        num(m.pair11.alpha), num(m.pair11.beta), num(p.pair12.alpha), num(p.pair12.beta),
        num(p.pair22.alpha), num(p.pair22.beta), num(p.impurity.kappa), num(p.host.kappa),
        num(p.mass_ratio()), num(p.size_ratio())
    );
    match h.physical_branch() {
        Some(b) => {
            println!(
                "HCS:      theta2 = T2rot/T2tr = {}   theta1 = T1rot/T1tr = {}   zeta = {} (units {})",
                num(b.theta),
                num(b.theta1),
                num(zero_below_roundoff(b.zeta, crate::hcs_report::mixture_zeta_scale(m))),
                crate::hcs_report::zeta_units(p.dimension)
            );
            println!(
                "          tau_tr = T1tr/T2tr = {}   tau_rot = T1rot/T2rot = {}",
                num(b.tau_tr),
                num(b.tau_rot)
            );
        }
        None => println!("NO HCS. {}", h.reason.map_or("", |r| r.describe())),
    }
    if !h.branches.is_empty() {
        println!("every solution with positive temperatures (derivations/mixture.md eq. 2.6):");
        println!(
            "  {:>14} {:>14} {:>14} {:>14} {:>10} {:>8}",
            "theta2", "tau_tr", "tau_rot", "theta1", "kind", "physical"
        );
        for b in &h.branches {
            println!(
                "  {:>14} {:>14} {:>14} {:>14} {:>10} {:>8}",
                sig(b.theta, 7),
                sig(b.tau_tr, 7),
                sig(b.tau_rot, 7),
                sig(b.theta1, 7),
                if b.stable { "stable" } else { "unstable" },
                if b.physical { "yes" } else { "" }
            );
        }
        println!("  physical: real, positive, linearly stable (3x3 Jacobian); several: the one reached from equal temperatures");
    }
    Ok(())
}

/// The problem, the mixture (`None`: tracer) and the theory of `roughgas hcs`, resolved and
/// checked.
fn resolve(args: &HcsArgs) -> crate::Result<(ImpurityProblem, Option<MixtureProblem>, Theory)> {
    let (scene, mixture) = args.mixture.scene(&args.physics)?;
    let theory = args.theory.resolve(scene.theory)?;
    if mixture.is_some() && theory != Theory::Maxwellian {
        return Err(crate::Error::invalid(
            if args.theory.theory.is_some() {
                "--theory"
            } else {
                "theory.name"
            },
            theory.name(),
            "maxwellian with --concentration (the Sonine theory is built for the tracer limit)",
        ));
    }
    Ok((scene.problem, mixture, theory))
}

/// The document of `roughgas hcs --json` (also the Python module's `roughgas.hcs`).
pub fn document(args: &HcsArgs) -> crate::Result<serde_json::Value> {
    if args.theory.theory == Some(crate::cli::theory::TheoryKind::Galerkin) {
        let p = galerkin_problem(args)?;
        let ladder = crate::cli::galerkin::resolutions(&args.theory)?;
        let point = crate::theory::galerkin::GalerkinPoint::solve(&p, &ladder, None)?;
        return Ok(crate::hcs_report::galerkin_document(&p, &point));
    }
    let (p, mixture, theory) = resolve(args)?;
    Ok(match mixture {
        Some(m) => mixture_json(&m, &mixture_hcs(&m)),
        None => hcs_document(&p, theory),
    })
}

/// The problem of `--theory galerkin`, checked: tracer limit, spheres, its own flags only.
pub fn galerkin_problem(args: &HcsArgs) -> crate::Result<crate::model::ImpurityProblem> {
    let (scene, mixture) = args.mixture.scene(&args.physics)?;
    if mixture.is_some() {
        return Err(crate::Error::invalid(
            "--theory",
            "galerkin",
            "maxwellian with --concentration (the Galerkin theory is built for the tracer limit)",
        ));
    }
    crate::cli::galerkin::check_theory_args(&args.theory)?;
    crate::cli::galerkin::check_dimension(&scene.problem)?;
    Ok(scene.problem)
}

/// `--theory galerkin`: its own report (derivations/galerkin.md), tracer limit only.
fn run_galerkin(args: &HcsArgs) -> crate::Result<()> {
    let p = galerkin_problem(args)?;
    crate::cli::galerkin::run(&p, &args.theory, args.json)
}

/// Run `roughgas hcs`.
pub fn run(args: &HcsArgs) -> crate::Result<()> {
    if args.theory.theory == Some(crate::cli::theory::TheoryKind::Galerkin) {
        return run_galerkin(args);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&document(args)?)?);
        return Ok(());
    }
    let (p, mixture, theory) = resolve(args)?;
    if let Some(m) = mixture {
        return run_mixture(&m);
    }
    let h = impurity_hcs(&p);
    print_human(&p, &h);
    if let Theory::Sonine(level) = theory {
        let s = crate::theory::sonine::sonine_hcs(&p, level.into());
        for line in crate::cli::theory::sonine_lines(&s) {
            println!("{line}");
        }
    }
    Ok(())
}

/// Why tau_rot has no HCS value when beta12 = -1, in words fitting the host's state.
fn rotation_decoupled_why(h: &ImpurityHcs) -> &'static str {
    match h.host {
        HostState::RotationDecoupled { .. } => {
            "beta12 = beta22 = -1: both spins are frozen (smooth collisions never change them), so T1rot/T2rot keeps its initial value"
        }
        HostState::Hcs(hh) if hh.zeta > 0.0 => {
            "beta12 = -1: the impurity's spin never changes while the host cools, so T1rot/T2rot grows without bound"
        }
        HostState::Hcs(_) => {
            "beta12 = -1: the impurity's spin never changes and the host does not cool (zeta = 0), so T1rot/T2rot keeps its initial value"
        }
    }
}

fn print_human(p: &ImpurityProblem, h: &ImpurityHcs) {
    use crate::io::format::{num, opt, sig};
    let dim = p.dimension;
    println!("roughgas hcs: impurity (1) in a host granular gas (2) of inelastic rough {}, multi-temperature Maxwellian theory", dim.particles());
    println!(
        "scene: alpha22={} beta22={} alpha12={} beta12={} kappa1={} kappa2={} m1/m2={} sigma1/sigma2={}",
        num(p.pair22.alpha),
        num(p.pair22.beta),
        num(p.pair12.alpha),
        num(p.pair12.beta),
        num(p.impurity.kappa),
        num(p.host.kappa),
        num(p.mass_ratio()),
        num(p.size_ratio())
    );
    match h.host {
        // κ2 = 1e-200: the host's θ underflows to 0 and ζ is NaN (JSON null); the table
        // printed "zeta = NaN"
        HostState::Hcs(hh) if !hh.zeta.is_finite() => println!(
            "host:     undecided in double precision: zeta is not finite (theta = T2rot/T2tr = {}); the parameters are so extreme that the host's HCS equation loses them (this says nothing about the physics)",
            num(hh.theta)
        ),
        HostState::Hcs(hh) => println!(
            "host:     theta = T2rot/T2tr = {}   zeta = {} (units {})",
            num(hh.theta),
            num(crate::hcs_report::shown_zeta_in(dim, hh.zeta)),
            crate::hcs_report::zeta_units(dim)
        ),
        HostState::RotationDecoupled { zeta } => println!(
            "host:     translational HCS, zeta = {} (units {}); theta undefined (beta22 = -1: the host's spin never changes)",
            num(crate::hcs_report::shown_zeta_in(dim, zeta)),
            crate::hcs_report::zeta_units(dim)
        ),
    }
    match (h.tau_tr(), h.tau_rot(), h.status()) {
        (Some(tt), Some(tr), "hcs") => println!(
            "impurity: HCS   tau_tr = T1tr/T2tr = {}   tau_rot = T1rot/T2rot = {}",
            num(tt),
            num(tr)
        ),
        (Some(tt), _, _) if translational_only(h) => {
            println!(
                "impurity: translational HCS   tau_tr = T1tr/T2tr = {}",
                num(tt)
            );
            println!(
                "          tau_rot = T1rot/T2rot undefined: {}",
                rotation_decoupled_why(h)
            );
        }
        _ => {
            println!(
                "impurity: no HCS: {}",
                h.reason.map_or("", |r| r.describe())
            );
            if let Some(tt) = h.tau_tr() {
                println!("          translational ratio tau_tr = {}", num(tt));
            }
            if let Some(d) = diverging_ratio(p, h) {
                println!(
                    "          time integration from equal temperatures: {d} grows without bound"
                );
            }
        }
    }
    if h.branches.is_empty() {
        return;
    }
    println!(
        "roots of the HCS polynomial in x = sqrt(1 + tau_tr m2/m1) (solver: {}):",
        h.method.map_or("-".into(), |m| format!("{m:?}"))
    );
    println!(
        "  {:>28} {:>13} {:>13} {:>12} {:>8}",
        "x", "tau_tr", "tau_rot", "kind", "physical"
    );
    let mut negative_x = false;
    for b in &h.branches {
        let real = b.root.im == 0.0;
        let x = if real {
            sig(b.root.re, 11)
        } else {
            format!("{}{:+}i", sig(b.root.re, 5), sig(b.root.im, 5)).replace("+-", "-")
        };
        let kind = match b.kind {
            RootKind::NonPositive if real && b.root.re < 0.0 => {
                negative_x = true;
                "x < 0".to_string()
            }
            k => k.name().to_string(),
        };
        let physical = if b.physical {
            "yes"
        } else if translational_only(h) && b.kind == RootKind::Stable && b.tau_tr == h.tau_tr() {
            "tau_tr"
        } else {
            ""
        };
        println!(
            "  {:>28} {:>13} {:>13} {:>12} {:>8}",
            x,
            opt(b.tau_tr),
            opt(b.tau_rot),
            kind,
            physical
        );
    }
    if negative_x {
        println!("  x < 0: not physical even where tau_tr and tau_rot come out positive: x is a speed ratio (x = v12/sqrt(T2tr/m2) > 0)");
    }
    if h.physical.is_some() {
        println!("  physical branch: real, tau_tr > 0, tau_rot > 0, linearly stable (derivations/impurity-hcs.md eq. 5.1)");
    } else if translational_only(h) {
        println!("  translational HCS: the stable real root with tau_tr > 0 of the smooth-impurity cubic (derivations/impurity-hcs.md eq. 2.8)");
    } else {
        println!("  no root is physical (real, tau_tr > 0, tau_rot > 0, linearly stable; derivations/impurity-hcs.md eq. 5.1)");
    }
}
