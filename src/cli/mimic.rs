//! `roughgas mimic`: the mass ratio m1/m2 at which species 1 has the host's temperatures
//! (derivations/mixture.md §4), at one size ratio or along a curve of size ratios.

use crate::cli::physics::MixtureArgs;
use crate::cli::PhysicsArgs;
use crate::io::format::num;
use crate::io::AtomicFile;
use crate::model::{ImpurityProblem, MixtureProblem};
use crate::theory::mimic::{
    common_coefficient_mass_ratio_in, common_coefficients, mimic_checked, CrossCheck, Mimic,
    Setting, MU_MAX, MU_MIN,
};
use crate::{Error, Result};
use clap::Args;
use serde_json::{json, Value};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `roughgas mimic`.
#[derive(Debug, Args)]
pub struct MimicArgs {
    /// Physical parameters (`--mass-ratio` is what is solved for, so it is not accepted).
    #[command(flatten)]
    pub physics: PhysicsArgs,
    /// Mixture at finite concentration (absent: tracer limit).
    #[command(flatten)]
    pub mixture: MixtureArgs,
    /// Print JSON (single size ratio).
    #[arg(long)]
    pub json: bool,
    /// Curve: first sigma1/sigma2 (> 0); with --to and --points, CSV like `sweep`.
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<f64>,
    /// Curve: last sigma1/sigma2 (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<f64>,
    /// Curve: number of points, >= 2.
    #[arg(long, default_value_t = 21, allow_hyphen_values = true,
          value_parser = crate::cli::whole_number::<u64>)]
    pub points: u64,
    /// Curve: space the size ratios logarithmically.
    #[arg(long)]
    pub log: bool,
    /// Curve: write the CSV here (atomically) instead of stdout.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
}

fn setting(m: Option<&MixtureProblem>) -> Setting {
    match m {
        Some(m) => Setting::Mixture {
            x1: m.x1,
            pair11: Some(m.pair11),
        },
        None => Setting::Tracer,
    }
}

fn x1_of(s: Setting) -> f64 {
    match s {
        Setting::Tracer => 0.0,
        Setting::Mixture { x1, .. } => x1,
    }
}

/// The provenance of a mimic result: the scene (with the mixture keys for a mixture) and the
/// curve's flags after `--scene -`.
fn mimic_provenance(
    base: &ImpurityProblem,
    m: Option<&MixtureProblem>,
    settings: &Value,
    extra: &[&str],
) -> Value {
    crate::provenance::provenance_full(
        "mimic",
        base,
        m,
        crate::theory::sonine::Theory::Maxwellian,
        settings,
        None,
        extra,
    )
}

/// The JSON document of `roughgas mimic --json`: the solutions, and `cross_check`, the
/// run-time comparison of the HCS route with the closed condition (mixture.md eq. 4.3-4.5).
pub fn mimic_json(
    base: &ImpurityProblem,
    m: Option<&MixtureProblem>,
    sols: &[Mimic],
    check: &CrossCheck,
) -> Value {
    let s = setting(m);
    let closed = common_coefficients(base, s)
        .then(|| common_coefficient_mass_ratio_in(base.dimension, base.size_ratio(), x1_of(s)));
    let first = sols.first();
    json!({
        "status": if first.is_some() { "solved" } else { "no_solution" },
        "mass_ratio": first.map(|m| m.mass_ratio),
        "tau_tr": first.map(|m| m.tau_tr),
        "tau_rot": first.and_then(|m| m.tau_rot),
        "theta": first.and_then(|m| m.theta),
        "condition": first.map_or(
            format!("no m1/m2 in [{MU_MIN:e}, {MU_MAX:e}] gives T1tr = T2tr"),
            |m| m.condition.describe().to_string()
        ),
        "condition_code": first.map(|m| m.condition),
        "size_ratio": base.size_ratio(),
        "concentration": m.map(|m| m.x1),
        "pair11": m.map(|m| json!({"alpha": m.pair11.alpha, "beta": m.pair11.beta})),
        "common_coefficients_mass_ratio": closed,
        "cross_check": check,
        "equal_density_mass_ratio": crate::io::format::exact_power(base.size_ratio(), base.dimension.equal_density_exponent()),
        "solutions": sols,
        "provenance": mimic_provenance(base, m, &json!({"concentration": m.map(|m| m.x1)}), &["--json"]),
    })
}

/// The problem (the scene with the flags) and the mixture (`None`: tracer), checked.
fn resolve(args: &MimicArgs) -> Result<(ImpurityProblem, Option<MixtureProblem>)> {
    if args.physics.mass_ratio.is_some() {
        return Err(Error::given(
            "--mass-ratio",
            "not accepted: mimic solves for m1/m2",
        ));
    }
    // a flag of the other mode would be ignored silently
    if args.from.is_some() || args.to.is_some() {
        if let Some(s) = args.physics.size_ratio {
            return Err(Error::invalid(
                "--size-ratio",
                s,
                "not together with --from/--to (the curve sets sigma1/sigma2)",
            ));
        }
        if args.json {
            return Err(Error::given(
                "--json",
                "at one size ratio only (a curve, --from/--to, is CSV)",
            ));
        }
    } else {
        if let Some(out) = &args.out {
            return Err(Error::invalid(
                "--out",
                out.display(),
                "only with a curve (--from, --to); at one size ratio use --json",
            ));
        }
        if args.log {
            return Err(Error::given("--log", "only with a curve (--from, --to)"));
        }
    }
    let (scene, mixture) = args.mixture.scene(&args.physics)?;
    Ok((scene.problem, mixture))
}

/// The document of `roughgas mimic --json` at one size ratio (also the Python module's
/// `roughgas.mimic`).
pub fn document(args: &MimicArgs) -> Result<Value> {
    let (base, mixture) = resolve(args)?;
    let (sols, check) = mimic_checked(&base, setting(mixture.as_ref()));
    Ok(mimic_json(&base, mixture.as_ref(), &sols, &check))
}

/// The CSV of a curve (`--from`, `--to`, `--points`, `--log`): provenance comment, header, one
/// row a size ratio (also the Python module's `roughgas.mimic(start=..., stop=...)`).
pub fn curve_csv(args: &MimicArgs) -> Result<String> {
    let (base, mixture) = resolve(args)?;
    match (args.from, args.to) {
        (Some(from), Some(to)) => Ok(curve_text(args, &base, mixture.as_ref(), from, to)?.0),
        _ => Err(Error::InvalidInput(
            "--from and --to are required for a curve over sigma1/sigma2".into(),
        )),
    }
}

/// Run `roughgas mimic`.
pub fn run(args: &MimicArgs) -> Result<()> {
    let (base, mixture) = resolve(args)?;
    let s = setting(mixture.as_ref());
    match (args.from, args.to) {
        (None, None) => {
            let (sols, check) = mimic_checked(&base, s);
            if args.json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&mimic_json(
                        &base,
                        mixture.as_ref(),
                        &sols,
                        &check
                    ))?
                );
                return Ok(());
            }
            println!(
                "roughgas mimic: m1/m2 at which species 1 has the host's temperatures, sigma1/sigma2 = {}{}",
                num(base.size_ratio()),
                match s {
                    Setting::Tracer => " (tracer limit)".to_string(),
                    Setting::Mixture { x1, .. } => format!(" (mixture, x1 = {})", num(x1)),
                }
            );
            if sols.is_empty() {
                println!("NO SOLUTION: no m1/m2 in [{MU_MIN:e}, {MU_MAX:e}] gives T1tr = T2tr");
            }
            for m in &sols {
                println!(
                    "m1/m2 = {}   tau_tr = {}   tau_rot = {}   ({})",
                    num(m.mass_ratio),
                    num(m.tau_tr),
                    m.tau_rot.map_or("undefined".to_string(), num),
                    m.condition.describe()
                );
            }
            if check != CrossCheck::NotApplicable {
                println!("{}", check.describe());
            }
            Ok(())
        }
        (Some(from), Some(to)) => curve(args, &base, mixture.as_ref(), from, to),
        (Some(_), None) => Err(Error::InvalidInput(
            "--to is required with --from (a curve over sigma1/sigma2 from --from to --to)".into(),
        )),
        (None, Some(_)) => Err(Error::InvalidInput(
            "--from is required with --to (a curve over sigma1/sigma2 from --from to --to)".into(),
        )),
    }
}

fn curve(
    args: &MimicArgs,
    base: &ImpurityProblem,
    mixture: Option<&MixtureProblem>,
    from: f64,
    to: f64,
) -> Result<()> {
    let (text, disagreements) = curve_text(args, base, mixture, from, to)?;
    if disagreements > 0 {
        eprintln!(
            "mimic: WARNING: at {disagreements} of {} size ratios the HCS route and the closed condition (mixture.md eq. 4.3-4.4) DISAGREE (column cross_check)",
            args.points
        );
    }
    match &args.out {
        Some(path) => {
            let mut f = AtomicFile::create(path)?;
            f.write_all(text.as_bytes())
                .map_err(|e| Error::io(path, e))?;
            f.commit()
        }
        None => {
            let mut o = std::io::stdout().lock();
            match o.write_all(text.as_bytes()) {
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                r => r.map_err(|e| Error::io("stdout", e)),
            }
        }
    }
}

/// The curve's CSV text and the number of size ratios whose cross-check disagrees.
fn curve_text(
    args: &MimicArgs,
    base: &ImpurityProblem,
    mixture: Option<&MixtureProblem>,
    from: f64,
    to: f64,
) -> Result<(String, usize)> {
    let s = setting(mixture);
    for (name, v) in [("--from", from), ("--to", to)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(name, v, "a finite sigma1/sigma2 > 0"));
        }
    }
    if args.points < 2 || args.points > 100_000 {
        return Err(Error::invalid("--points", args.points, "[2, 100000]"));
    }
    if let Some(out) = &args.out {
        crate::io::check_output_path(out, "--out")?;
    }
    let sizes = crate::cli::sweep::sweep_values(from, to, args.points, args.log)?;
    let mut extra: Vec<String> = ["--from", &fmt(from), "--to", &fmt(to), "--points"]
        .map(String::from)
        .to_vec();
    extra.push(args.points.to_string());
    if args.log {
        extra.push("--log".into());
    }
    let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
    let settings = json!({"from": from, "to": to, "points": args.points, "log": args.log, "concentration": mixture.map(|m| m.x1)});
    let mut text = format!(
        "# provenance: {}\nsize_ratio,mass_ratio,tau_tr,tau_rot,theta,condition,common_coefficients_mass_ratio,equal_density_mass_ratio,cross_check\n",
        mimic_provenance(base, mixture, &settings, &extra)
    );
    let mut disagreements = 0;
    let mut buf = ryu::Buffer::new();
    for k in 0..args.points {
        // the rows so far on the library's interrupt flag (raised by the Python module's
        // Ctrl-C; the CLI's mimic installs no handler, SIGINT ends it): a curve of 10^5
        // points takes tens of seconds
        if crate::interrupt::requested() {
            break;
        }
        let size = sizes(k);
        let mut p = *base;
        p.impurity.sigma = size * p.host.sigma;
        let (sols, check) = mimic_checked(&p, s);
        let closed = common_coefficients(&p, s)
            .then(|| common_coefficient_mass_ratio_in(p.dimension, size, x1_of(s)));
        let mut field = |t: &mut String, v: Option<f64>| {
            if let Some(v) = v {
                t.push_str(buf.format(v));
            }
        };
        field(&mut text, Some(size));
        let m = sols.first();
        for v in [
            m.map(|m| m.mass_ratio),
            m.map(|m| m.tau_tr),
            m.and_then(|m| m.tau_rot),
            m.and_then(|m| m.theta),
        ] {
            text.push(',');
            field(&mut text, v);
        }
        text.push(',');
        text.push_str(match m {
            None => "no_solution",
            Some(m) => match m.condition {
                crate::theory::mimic::MimicCondition::Both => "both",
                crate::theory::mimic::MimicCondition::TauTrOnly => "tau_tr_only",
                crate::theory::mimic::MimicCondition::RotationUndefined => "rotation_undefined",
            },
        });
        text.push(',');
        field(&mut text, closed);
        text.push(',');
        field(
            &mut text,
            Some(crate::io::format::exact_power(
                size,
                p.dimension.equal_density_exponent(),
            )),
        );
        text.push(',');
        text.push_str(match check {
            CrossCheck::NotApplicable => "not_applicable",
            CrossCheck::Agree { .. } => "agree",
            CrossCheck::Disagree { .. } => {
                disagreements += 1;
                "disagree"
            }
        });
        text.push('\n');
    }
    Ok((text, disagreements))
}

/// Shortest round-trip decimal of `x` (for the reproduce line).
fn fmt(x: f64) -> String {
    ryu::Buffer::new().format(x).to_string()
}
