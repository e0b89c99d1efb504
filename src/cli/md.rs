//! `roughgas md`: event-driven MD of hosts and impurities in a periodic box (derivations/md.md).

use crate::cli::PhysicsArgs;
use crate::io::format as num;
use crate::md::{self, MdReport, MdSettings, RunOptions};
use crate::{Error, Result};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `roughgas md`. Method flags override the scene's `[md]` section.
#[derive(Debug, Args)]
pub struct MdArgs {
    /// Physical parameters.
    #[command(flatten)]
    pub physics: PhysicsArgs,
    /// Number of host particles N2 (>= 100). Default 4000.
    #[arg(long, value_parser = crate::cli::whole_number::<usize>, allow_negative_numbers = true)]
    pub hosts: Option<usize>,
    /// Number of impurities N1 (>= 0). Default 40.
    #[arg(long, value_parser = crate::cli::whole_number::<usize>, allow_negative_numbers = true)]
    pub impurities: Option<usize>,
    /// Volume fraction phi in (0, 0.5]. Default 0.02.
    #[arg(long, allow_negative_numbers = true)]
    pub packing: Option<f64>,
    /// Tracer mode: also run at this lower volume fraction and report the ratios extrapolated
    /// linearly to phi -> 0 (md.md §9.7; tracer MD is exact only there), e.g. 0.005 with the
    /// default --packing 0.02. Not with --resume, --checkpoint or --series.
    #[arg(long, value_name = "PHI", allow_negative_numbers = true)]
    pub zero_density: Option<f64>,
    /// Run length in collisions per host particle. Default 200.
    #[arg(long, allow_negative_numbers = true)]
    pub collisions_per_particle: Option<f64>,
    /// Seed of the start configuration. Default 1.
    #[arg(long, value_parser = crate::cli::whole_number::<u64>, allow_negative_numbers = true)]
    pub seed: Option<u64>,
    /// How impurities act: `tracer` (default; an impurity-host collision changes only the
    /// impurity, hosts never feel impurities, impurities never meet each other: the tracer limit
    /// of the theory and DSMC) or `mixture` (every collision two-sided: a finite concentration).
    #[arg(long, value_enum, value_name = "MODE")]
    pub impurity_mode: Option<md::ImpurityMode>,
    /// Mixture mode: number fraction x1 = N1/(N1+N2) in (0, 1); N1 is derived from --hosts
    /// (not with --impurities).
    #[arg(long, allow_negative_numbers = true)]
    pub concentration: Option<f64>,
    /// Switch impurity-impurity collisions off (they pass through each other); only with
    /// --impurity-mode mixture.
    #[arg(long)]
    pub no_impurity_collisions: bool,
    /// Run in chunks until every reported ratio (theta, tau_tr, tau_rot where defined) is
    /// stationary with relative standard error <= --target-stderr; --collisions-per-particle is
    /// then the cap (a capped run is reported not stationary).
    #[arg(long)]
    pub until_stationary: bool,
    /// Relative standard error --until-stationary waits for, in (0, 1]. Default 0.01.
    #[arg(long, allow_negative_numbers = true)]
    pub target_stderr: Option<f64>,
    /// Start temperatures: `equal` (default, all 1) or `theory` (the Maxwellian theory's HCS
    /// ratios, a shorter transient for heavy impurities).
    #[arg(long, value_enum, value_name = "START")]
    pub initial: Option<md::Initial>,
    /// Sampling and rescaling interval in collisions per host particle. Default 0.5.
    #[arg(
        long = "sample-interval",
        alias = "sample-every",
        allow_negative_numbers = true
    )]
    pub sample_every: Option<f64>,
    /// Cell edge in units of the largest contact diameter, >= 1. Default 2.
    #[arg(long, allow_negative_numbers = true)]
    pub cell_factor: Option<f64>,
    /// Write the sampled time series to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub series: Option<PathBuf>,
    /// Print only JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Write checkpoints of the full state to this file (every --every seconds and at the end).
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Seconds of wall time between checkpoints. Default 600.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub every: Option<f64>,
    /// Continue the trajectory stored in this checkpoint (same scene and flags; only
    /// --collisions-per-particle may change).
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Add the distributions of c^2 and w^2 of each species to the JSON (key
    /// "distributions", as `dsmc --distributions`; derivations/observables.md §4). Not with
    /// --checkpoint/--resume.
    #[arg(long)]
    pub distributions: bool,
}

impl MdArgs {
    /// Overlay the flags on `base` and validate (errors name the flag).
    pub fn settings_over(&self, base: &MdSettings) -> Result<MdSettings> {
        let mut s = base.clone();
        if let Some(x) = self.hosts {
            s.hosts = x;
        }
        if let Some(x) = self.impurities {
            s.impurities = x;
        }
        if let Some(x) = self.packing {
            s.packing = x;
        }
        if let Some(x) = self.collisions_per_particle {
            s.collisions_per_particle = x;
        }
        if let Some(x) = self.seed {
            s.seed = x;
        }
        if let Some(x) = self.impurity_mode {
            s.impurity_mode = x;
        }
        if self.concentration.is_some() && self.impurities.is_some() {
            return Err(Error::InvalidInput(
                "--concentration and --impurities both set N1: give one of them".into(),
            ));
        }
        if let Some(x) = self.concentration {
            s.concentration = Some(x);
        }
        if self.no_impurity_collisions {
            s.no_impurity_collisions = true;
        }
        if self.until_stationary {
            s.until_stationary = true;
        }
        if let Some(x) = self.target_stderr {
            s.target_stderr = x;
        }
        if let Some(x) = self.initial {
            s.initial = x;
        }
        if let Some(x) = self.sample_every {
            s.sample_every = x;
        }
        if let Some(x) = self.cell_factor {
            s.cell_factor = x;
        }
        s.resolve_concentration()?;
        s.validate()?;
        Ok(s)
    }
}

/// The JSON of a report (same keys as `roughgas dsmc` plus the MD ones).
pub fn report_json(
    r: &MdReport,
    problem: &crate::ImpurityProblem,
    s: &MdSettings,
) -> serde_json::Value {
    let mut v = serde_json::to_value(r).unwrap_or_default();
    if let Some(o) = v.as_object_mut() {
        o.insert("impurity_mode".into(), s.impurity_mode.name().into());
        o.insert("concentration".into(), s.simulated_concentration().into());
        o.insert(
            "provenance".into(),
            crate::provenance::provenance("md", problem, s, Some(s.seed)),
        );
    }
    v
}

/// The sampled series through the one observer writer (the DSMC layout, observables.md §3),
/// then MD's homogeneity diagnostics and the wall seconds at each sample.
fn write_series(path: &std::path::Path, r: &MdReport, prov: &serde_json::Value) -> Result<()> {
    let mut f = crate::io::AtomicFile::create(path)?;
    let io = |e| Error::io(path, e);
    write!(f, "{}", crate::provenance::csv_comment(prov)).map_err(io)?;
    let obs: Vec<crate::observe::Observation> = r.series.iter().map(|x| x.observation).collect();
    crate::observe::write_series(
        &mut f,
        &obs,
        &["flow_fraction", "density_ratio", "elapsed"],
        |k| {
            let x = &r.series[k];
            vec![
                Some(x.homogeneity.flow_fraction),
                Some(x.homogeneity.density_ratio),
                Some(x.elapsed),
            ]
        },
    )
    .map_err(io)?;
    f.commit()
}

/// Run `roughgas md`.
pub fn run(args: &MdArgs) -> Result<()> {
    if let Some(path) = &args.series {
        crate::io::check_output_path(path, "--series")?;
    }
    crate::interrupt::install();
    let scene = crate::scene::load(args.physics.scene.as_deref())?;
    // on resume, the checkpoint's scene is the base; flags still override it
    let (base_problem, base_md) = match &args.resume {
        Some(p) => {
            let h = md::checkpoint::read_header(p)?;
            (h.problem, h.settings)
        }
        None => (scene.problem, scene.md.clone()),
    };
    let problem = args.physics.resolve_over(&base_problem)?;
    let settings = args.settings_over(&base_md)?;
    if let Some(low) = args.zero_density {
        return super::md_zero::run(args, &problem, &settings, low);
    }
    let checkpoint = match (&args.checkpoint, args.every) {
        (Some(p), every) => {
            let every = every.unwrap_or(600.0);
            if !(every.is_finite() && every > 0.0) {
                return Err(Error::invalid("every", every, "a number of seconds > 0"));
            }
            Some((p.clone(), every))
        }
        (None, Some(_)) => {
            return Err(Error::InvalidInput(
                "--every needs --checkpoint FILE".into(),
            ))
        }
        (None, None) => None,
    };
    let opts = RunOptions {
        quiet: args.quiet || args.json,
        keep_series: args.series.is_some(),
        checkpoint,
        resume: args.resume.clone(),
    };
    let report = md::simulate_sampling(&problem, &settings, &opts, args.distributions)?;
    let json = report_json(&report, &problem, &settings);
    if let Some(path) = &args.series {
        write_series(path, &report, &json["provenance"])?;
    }
    if args.json {
        let mut v = json;
        if let Some(o) = v.as_object_mut() {
            o.remove("series");
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print_human(&problem, &settings, &report);
    }
    if report.interrupted {
        eprintln!("roughgas: interrupted: results so far (\"interrupted\": true)");
    }
    match &report.failure {
        Some(f) => Err(Error::Simulation(f.clone())),
        None => Ok(()),
    }
}

pub(super) fn fmt_est(e: &crate::observe::Estimate) -> String {
    let flag = if e.stationary || !e.mean.is_finite() {
        ""
    } else {
        "  (NOT STATIONARY)"
    };
    format!("{}{flag}", num::pm(e.mean, e.stderr))
}

fn fmt_opt(x: Option<f64>, digits: usize) -> String {
    x.filter(|v| v.is_finite())
        .map_or("n/a".into(), |v| num::sig(v, digits))
}

fn print_human(problem: &crate::ImpurityProblem, s: &MdSettings, r: &MdReport) {
    println!(
        "MD ({} impurities): N2 = {}, N1 = {}, packing = {}, box = {}, {}^3 cells",
        s.impurity_mode.name(),
        r.hosts,
        r.impurities,
        num::num(r.packing),
        num::sig(r.box_length, 4),
        r.cells_per_side
    );
    let host = crate::theory::host_hcs(problem);
    let imp = crate::theory::impurity_hcs(problem);
    let th = num::or_na;
    let row = |name: &str, md: String, theory: String| println!("{name:<24} {md:<42} {theory}");
    row(
        "quantity",
        "MD (mean +- stderr)".into(),
        "Maxwellian theory".into(),
    );
    row("theta = T2rot/T2tr", fmt_est(&r.theta), th(host.theta()));
    row("tau_tr = T1tr/T2tr", fmt_est(&r.tau_tr), th(imp.tau_tr()));
    row(
        "tau_rot = T1rot/T2rot",
        fmt_est(&r.tau_rot),
        th(imp.tau_rot()),
    );
    println!(
        "collisions {} ({} per host particle), events {}, crossings {}, {} collisions/s, {} s",
        r.collisions,
        num::sig(r.collisions_per_particle, 6),
        r.events,
        r.crossings,
        num::sig(r.collisions_per_second, 3),
        num::sig(r.wall_seconds, 3)
    );
    println!(
        "homogeneous: {} (max flow fraction {}, max density variance/mean {})",
        r.homogeneous,
        fmt_opt(r.instability.flow_fraction_max, 4),
        fmt_opt(r.instability.density_ratio_max, 3)
    );
    if let Some(w) = &r.instability.warning {
        println!("warning: {w}");
    }
    if r.stationary {
        println!("stationary: yes");
    } else {
        println!("stationary: NO");
        let ratios = [
            ("theta", &r.theta),
            ("tau_tr", &r.tau_tr),
            ("tau_rot", &r.tau_rot),
        ];
        // without impurities only theta is reported (tau_* are n/a, not a reason)
        let reported = if r.impurities > 0 { 3 } else { 1 };
        for (name, e) in ratios.into_iter().take(reported) {
            if let Some(why) = &e.reason {
                println!("  {name}: {why}");
            }
        }
        if !r.homogeneous {
            println!("  the gas did not stay homogeneous");
        }
    }
}
