//! `roughgas dsmc`: DSMC of the host and tracer impurities in the scaled HCS, compared with the
//! Maxwellian theory (derivations/dsmc.md).

use crate::cli::sweep::{MassLaw, SweepParam};
use crate::cli::PhysicsArgs;
use crate::dsmc::{
    self, DsmcReport, DsmcSettings, InitialState, RunOptions, Selection, SpeciesSet,
};
use crate::io::format as num;
use crate::model::ImpurityProblem;
use crate::{Error, Result};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use std::io::Write;
use std::path::PathBuf;

/// Candidate selection flag values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SelectionArg {
    /// Bird's no-time-counter majorant on |g| with the global bound 2 vmax (default).
    Ntc,
    /// Speed-class majorant |g| <= b_i + b_j, host i drawn with weight b_i.
    Classes,
    /// Uniform sigma_hat on the sphere with a majorant on |g.sigma_hat|.
    Sphere,
}

/// Arguments of `roughgas dsmc`.
#[derive(Debug, Args)]
pub struct DsmcArgs {
    /// Physical parameters.
    #[command(flatten)]
    pub physics: PhysicsArgs,
    /// Binary mixture (derivations/dsmc.md §8, mixture.md §5): with --concentration species 1
    /// is back-reacting (11, 12, 22 collisions, both partners recoil), run by the same driver
    /// as the tracer mode (--until-stationary, --series, --initial, checkpoints); the tracer
    /// mode is the default.
    #[command(flatten)]
    pub mixture: crate::cli::physics::MixtureArgs,
    /// Mixture only: total particles N = N1 + N2, N1 = round(x1 N). Default 20000.
    #[arg(long, value_parser = crate::cli::whole_number::<usize>, value_name = "N", allow_negative_numbers = true)]
    pub particles: Option<usize>,
    /// Several tracer species in one host (derivations/dsmc.md §8): their size ratios
    /// sigma1/sigma2, comma separated (e.g. `0.5,1.25,1.5`), each with its own estimates and
    /// verdict; --impurities tracers of each. Not with --size-ratio or --concentration.
    #[arg(
        long,
        value_name = "S1,S2,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub size_ratios: Option<Vec<f64>>,
    /// How the mass ratio follows the size ratio of each tracer species: `equal-density`,
    /// m1/m2 = (sigma1/sigma2)^3 (disks, --dimension 2: ^2). Without it every species has the
    /// --mass-ratio.
    #[arg(long, value_enum)]
    pub mass_law: Option<MassLaw>,
    /// Number of host particles N2 (>= 100). Default 10000.
    #[arg(long, value_parser = crate::cli::whole_number::<usize>, value_name = "N2", allow_negative_numbers = true)]
    pub hosts: Option<usize>,
    /// Number of tracer impurities N1 (>= 0). Default 10000.
    #[arg(long, value_parser = crate::cli::whole_number::<usize>, value_name = "N1", allow_negative_numbers = true)]
    pub impurities: Option<usize>,
    /// Run length in collisions per host particle (> 0). Default 1000.
    #[arg(long, value_name = "C", allow_negative_numbers = true)]
    pub collisions_per_particle: Option<f64>,
    /// Independent replicas, run in parallel: 1 to 1024 (the cap of md's). Default 4.
    #[arg(long, value_parser = crate::cli::whole_number::<usize>, value_name = "R", allow_negative_numbers = true)]
    pub replicas: Option<usize>,
    /// Run seed (replica seeds are derived from it). Default 1.
    #[arg(long, value_parser = crate::cli::whole_number::<u64>, value_name = "S", allow_negative_numbers = true)]
    pub seed: Option<u64>,
    /// Collisions per host particle between samples (> 0). Default 1.
    #[arg(long, value_name = "C", allow_negative_numbers = true)]
    pub sample_interval: Option<f64>,
    /// Candidate selection scheme.
    #[arg(long, value_enum)]
    pub selection: Option<SelectionArg>,
    /// Initial state as ratios THETA,TAU_TR,TAU_ROT (T2rot/T2tr, T1tr/T2tr, T1rot/T2rot), e.g.
    /// `1,1,1` (equal temperatures, the default; each ratio in [1e-6, 1e6]), or `theory`: the
    /// Maxwellian theory's HCS ratios (with --concentration, the mixture theory's). That shortens
    /// the run only where the Maxwellian ratios are close to the simulated ones; where they are
    /// not it can lengthen it (issue 21: sigma1/sigma2 = 1.5 with --until-stationary took 8675
    /// collisions per particle from `theory` against 5783 from equal temperatures). Use with
    /// --series for the transient.
    #[arg(long, value_name = "THETA,TAU_TR,TAU_ROT|theory", value_parser = parse_initial, allow_hyphen_values = true)]
    pub initial: Option<InitialArg>,
    /// Run in chunks until every reported ratio (theta, tau_tr, tau_rot) is stationary with
    /// relative standard error <= --target-stderr; --collisions-per-particle is the cap.
    #[arg(long)]
    pub until_stationary: bool,
    /// Relative standard error asked by --until-stationary (in (0, 1)). Default 0.01. Only with
    /// --until-stationary.
    #[arg(long, value_name = "REL", allow_negative_numbers = true)]
    pub target_stderr: Option<f64>,
    /// Write the replica-averaged time series to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub series: Option<PathBuf>,
    /// Print only JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Write the full state of every replica to this file (atomically) every --every seconds,
    /// on Ctrl-C/SIGTERM (the run then exits 3 with its partial result) and at the end; not
    /// with --selection classes. `--resume FILE` continues it: the numbers
    /// are byte-identical to an uninterrupted run with the same seed.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Seconds of wall time between checkpoints (> 0). Default 600.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub every: Option<f64>,
    /// Continue the run stored in this checkpoint, bit for bit (same scene and flags; only
    /// --collisions-per-particle may change, e.g. raised to run longer). A checkpoint of other
    /// physics or flags, another format version, truncated or altered is refused (exit 2).
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Add the distributions of c^2 = m v^2/(2 T_tr) and w^2 = I omega^2/(2 T_rot) of each
    /// species to the JSON (key "distributions": densities on a log grid, survival functions,
    /// tail exponents, <c^2|w^2>; derivations/observables.md §4). Tracer mode only; not with
    /// --checkpoint/--resume, nor --dimension 2 (the references are the spheres' law).
    #[arg(long)]
    pub distributions: bool,
}

/// `--initial` values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InitialArg {
    /// The Maxwellian theory's HCS ratios.
    Theory,
    /// Given ratios.
    Ratios(InitialState),
}

fn parse_initial(s: &str) -> std::result::Result<InitialArg, String> {
    if s.trim().eq_ignore_ascii_case("theory") {
        return Ok(InitialArg::Theory);
    }
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err("expected three numbers THETA,TAU_TR,TAU_ROT, each > 0".into());
    }
    let mut x = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        x[k] = p.parse::<f64>().map_err(|e| format!("`{p}`: {e}"))?;
        if !(x[k].is_finite() && x[k] > 0.0) {
            return Err(format!("`{p}`: each ratio must be a finite number > 0"));
        }
    }
    Ok(InitialArg::Ratios(InitialState {
        theta: x[0],
        tau_tr: x[1],
        tau_rot: x[2],
    }))
}

impl DsmcArgs {
    /// The flags laid over the scene's `[dsmc]` settings, validated.
    pub fn settings_over(&self, base: &DsmcSettings) -> Result<DsmcSettings> {
        let mut s = base.clone();
        if let Some(v) = self.hosts {
            s.hosts = v;
        }
        if let Some(v) = self.impurities {
            s.impurities = v;
        }
        if let Some(v) = self.collisions_per_particle {
            s.collisions_per_particle = v;
        }
        if let Some(v) = self.replicas {
            s.replicas = v;
        }
        if let Some(v) = self.seed {
            s.seed = v;
        }
        if let Some(v) = self.sample_interval {
            s.sample_interval = v;
        }
        if let Some(v) = self.selection {
            s.selection = match v {
                SelectionArg::Classes => Selection::Classes,
                SelectionArg::Ntc => Selection::Ntc,
                SelectionArg::Sphere => Selection::Sphere,
            };
        }
        match self.initial {
            Some(InitialArg::Ratios(v)) => {
                s.initial = Some(v);
                s.initial_theory = false;
            }
            Some(InitialArg::Theory) => {
                s.initial = None;
                s.initial_theory = true;
            }
            None => {}
        }
        if self.until_stationary {
            s.until_stationary = true;
        }
        if let Some(v) = self.target_stderr {
            s.target_stderr = v;
        }
        s.validate()?;
        // a fixed-length run has no error target: the flag was recorded in the provenance and
        // changed nothing
        if self.target_stderr.is_some() && !s.until_stationary {
            return Err(Error::given(
                "--target-stderr",
                "only with --until-stationary (or a scene's until_stationary = true): a run of fixed length has no error target",
            ));
        }
        Ok(s)
    }
}

/// The mixture's particle numbers from `--particles N` (default 20000; N1 = round(x1 N)) in
/// `settings` (N2 hosts, N1 of species 1); `--hosts`/`--impurities` are refused.
fn mixture_settings(
    args: &DsmcArgs,
    m: &crate::model::MixtureProblem,
    settings: &mut DsmcSettings,
) -> Result<()> {
    if args.hosts.is_some() || args.impurities.is_some() {
        return Err(Error::given(
            if args.hosts.is_some() {
                "--hosts"
            } else {
                "--impurities"
            },
            "not with --concentration: the mixture takes --particles N (N1 = round(x1 N))",
        ));
    }
    for (flag, given) in [
        ("--size-ratios", args.size_ratios.is_some()),
        ("--mass-law", args.mass_law.is_some()),
    ] {
        if given {
            return Err(Error::given(
                flag,
                "not with --concentration: several species share a host only in the tracer limit",
            ));
        }
    }
    let particles = args.particles.unwrap_or(20_000);
    let (n1, n2) = dsmc::mixture::split_particles(particles, m.x1)?;
    if n2 < dsmc::MIN_HOSTS {
        return Err(Error::invalid(
            "--particles",
            particles,
            format!(
                "large enough that N2 = N - round(x1 N) >= {} at --concentration {}",
                dsmc::MIN_HOSTS,
                m.x1
            ),
        ));
    }
    settings.hosts = n2;
    settings.impurities = n1;
    settings.validate()
}

/// The tracer species: `--size-ratios` (with `--mass-law`), or the one species of the
/// problem (with `--mass-law` applied to its size ratio).
fn tracer_species(args: &DsmcArgs, problem: &ImpurityProblem) -> Result<SpeciesSet> {
    if args.particles.is_some() {
        return Err(Error::given(
            "--particles",
            "only together with --concentration (the tracer mode takes --hosts and --impurities)",
        ));
    }
    if args.mass_law.is_some() && args.physics.mass_ratio.is_some() {
        return Err(Error::given(
            "--mass-law",
            "not with --mass-ratio (the law sets the mass ratio)",
        ));
    }
    let Some(sizes) = &args.size_ratios else {
        let p = match args.mass_law {
            Some(law) => crate::cli::sweep::vary(
                problem,
                SweepParam::SizeRatio,
                problem.size_ratio(),
                Some(law),
            )?,
            None => *problem,
        };
        return Ok(SpeciesSet::tracer(&p));
    };
    if args.physics.size_ratio.is_some() {
        return Err(Error::given(
            "--size-ratios",
            "not with --size-ratio (give every size in the list)",
        ));
    }
    let problems = sizes
        .iter()
        .map(|&s| {
            crate::cli::sweep::vary(problem, SweepParam::SizeRatio, s, args.mass_law).map_err(|e| {
                match e {
                    Error::InvalidParameter { value, allowed, .. } => Error::InvalidParameter {
                        name: "--size-ratios".into(),
                        value,
                        allowed,
                    },
                    other => other,
                }
            })
        })
        .collect::<Result<Vec<_>>>()?;
    SpeciesSet::tracers(problems)
}

/// The extra reproduce arguments of a run of `set` (the species and the mixture are not
/// scene keys yet: src/scene/physics.rs gains `physics.concentration`, `alpha11`, `beta11`).
fn species_args(args: &DsmcArgs, set: &SpeciesSet, x1: Option<f64>) -> Vec<String> {
    let mut extra = vec!["--json".to_string()];
    if let (Some(x1), Some(p11)) = (x1, set.pair11) {
        extra.extend([
            "--concentration".into(),
            num_exact(x1),
            "--alpha11".into(),
            num_exact(p11.alpha),
            "--beta11".into(),
            num_exact(p11.beta),
            "--particles".into(),
            args.particles.unwrap_or(20_000).to_string(),
        ]);
    }
    if let Some(sizes) = &args.size_ratios {
        let list: Vec<String> = sizes.iter().map(|s| num_exact(*s)).collect();
        extra.extend(["--size-ratios".into(), list.join(",")]);
    }
    if args.mass_law.is_some() {
        extra.extend(["--mass-law".into(), "equal-density".into()]);
    }
    extra
}

/// The shortest text that parses back to `x`.
fn num_exact(x: f64) -> String {
    x.to_string()
}

/// The provenance of a run of `set`: the first species' problem and the settings as the
/// scene, the species and the mixture as extra arguments of the reproduce line and, for a
/// mixture, as `problem.concentration`, `problem.alpha11`, `problem.beta11` (the names of
/// the scene keys `physics.concentration`, ...).
fn provenance_of(
    args: &DsmcArgs,
    set: &SpeciesSet,
    settings: &DsmcSettings,
    requested_x1: Option<f64>,
) -> Value {
    let extra = species_args(args, set, requested_x1);
    let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
    let mut v = crate::provenance::provenance_with_args(
        "dsmc",
        set.first(),
        settings,
        Some(settings.seed),
        &extra,
    );
    if let (Some(x1), Some(p11), Some(Value::Object(problem))) =
        (requested_x1, set.pair11, v.get_mut("problem"))
    {
        problem.insert("concentration".into(), json!(x1));
        problem.insert("alpha11".into(), json!(p11.alpha));
        problem.insert("beta11".into(), json!(p11.beta));
    }
    v
}

/// The mixture theory at the run's own concentration, keyed as the tracer theory.
fn mixture_theory(m: &crate::model::MixtureProblem) -> Value {
    let th = crate::theory::mixture::mixture_hcs(m);
    let tb = th.physical_branch();
    json!({
        "theta": tb.map(|b| b.theta),
        "theta1": tb.map(|b| b.theta1),
        "tau_tr": tb.map(|b| b.tau_tr),
        "tau_rot": tb.map(|b| b.tau_rot),
        // the common cooling rate, so the table's zeta* row has its theory (it said n/a)
        "zeta": tb.map(|b| b.zeta),
        "status": th.status(),
    })
}

/// `--checkpoint FILE --every SECONDS` and `--resume FILE`, checked.
fn checkpointing(args: &DsmcArgs) -> Result<dsmc::Checkpointing> {
    let checkpoint = match (&args.checkpoint, args.every) {
        (Some(p), every) => {
            let every = every.unwrap_or(600.0);
            if !(every.is_finite() && every > 0.0) {
                return Err(Error::invalid("--every", every, "a number of seconds > 0"));
            }
            crate::io::check_output_path(p, "--checkpoint")?;
            Some((p.clone(), every))
        }
        (None, Some(_)) => {
            return Err(Error::InvalidInput(
                "--every needs --checkpoint FILE".into(),
            ))
        }
        (None, None) => None,
    };
    Ok(dsmc::Checkpointing {
        checkpoint,
        resume: args.resume.clone(),
    })
}

/// A finished (or interrupted) `roughgas dsmc` run: what the JSON, the series file and the
/// human output are made of (also the Python module's `roughgas.dsmc`).
pub struct DsmcRun {
    /// The species simulated.
    pub set: SpeciesSet,
    /// The settings run (flags over the scene).
    pub settings: DsmcSettings,
    /// One report per tracer species (one for a mixture).
    pub reports: Vec<DsmcReport>,
    /// The theory compared with, one per report.
    pub theories: Vec<Value>,
    /// The provenance of the run.
    pub provenance: Value,
}

/// Resolve the flags over the scene and run the simulation (`keep_series`: fill the report's
/// series, as `--series` does, when there is one species). Polls [`crate::interrupt::requested`]; installs no handler.
pub fn simulate(args: &DsmcArgs, keep_series: bool) -> Result<DsmcRun> {
    let scene = crate::scene::load(args.physics.scene.as_deref())?;
    let ck = checkpointing(args)?;
    // on resume, the checkpoint's scene is the base; flags still override it
    let (base_problem, base_dsmc) = match &args.resume {
        Some(p) => {
            let h = dsmc::checkpoint::read_header(p)?;
            (h.problem, h.settings)
        }
        None => (scene.problem, scene.dsmc.clone()),
    };
    let problem = args.physics.resolve_over(&base_problem)?;
    let mut settings = args.settings_over(&base_dsmc)?;
    let mixture = args.mixture.resolve(&problem)?;
    let set = match &mixture {
        Some(m) => {
            mixture_settings(args, m, &mut settings)?;
            SpeciesSet::mixture(m)
        }
        None => tracer_species(args, &problem)?,
    };
    if let Some(path) = &args.series {
        if set.len() > 1 {
            return Err(Error::invalid(
                "--series",
                path.display(),
                "one tracer species (a series file holds one species: run the sizes of --size-ratios one at a time for their series)",
            ));
        }
        crate::io::check_output_path(path, "--series")?;
    }
    let opts = RunOptions {
        quiet: args.quiet,
        keep_series: keep_series && set.len() == 1,
        initial: None,
    };
    let reports = dsmc::simulate_species_sampling(&set, &settings, &opts, &ck, args.distributions)?;
    let x1_run = set
        .back_reacting()
        .then(|| dsmc::mixture::concentration_of(settings.hosts, settings.impurities));
    let provenance = provenance_of(args, &set, &settings, mixture.map(|m| m.x1));
    let theories: Vec<Value> = match x1_run.and_then(|x| set.mixture_at(x)) {
        Some(m) => vec![mixture_theory(&m)],
        None => set.problems.iter().map(theory_values).collect(),
    };
    Ok(DsmcRun {
        set,
        settings,
        reports,
        theories,
        provenance,
    })
}

impl DsmcRun {
    /// The document of `roughgas dsmc --json`.
    pub fn json(&self) -> Result<Value> {
        let entry = |report: &DsmcReport, theory: &Value, provenance: Value| -> Result<Value> {
            let mut v = serde_json::to_value(report)?;
            if let Value::Object(m) = &mut v {
                m.remove("series");
                m.remove("series_rates");
                m.insert("theory".into(), theory.clone());
                m.insert("provenance".into(), provenance);
            }
            Ok(v)
        };
        let settings = &self.settings;
        Ok(if self.reports.len() == 1 {
            entry(&self.reports[0], &self.theories[0], self.provenance.clone())?
        } else {
            let tracers = self
                .reports
                .iter()
                .zip(&self.theories)
                .zip(&self.set.problems)
                .map(|((r, t), p)| {
                    let prov =
                        crate::provenance::provenance("dsmc", p, settings, Some(settings.seed));
                    entry(r, t, prov)
                })
                .collect::<Result<Vec<_>>>()?;
            json!({ "tracers": tracers, "provenance": self.provenance })
        })
    }

    /// The `--series` CSV of the first species (provenance comment, header, one row a sample).
    pub fn series_csv(&self) -> Option<Vec<u8>> {
        let report = self.reports.first()?;
        let mut out = Vec::new();
        write_series(&mut out, report, &self.provenance).ok()?;
        Some(out)
    }
}

/// Run `roughgas dsmc`.
pub fn run(args: &DsmcArgs) -> Result<()> {
    crate::interrupt::install();
    let run = simulate(args, args.series.is_some())?;
    if let (Some(path), Some(text)) = (&args.series, run.series_csv()) {
        let mut f = crate::io::AtomicFile::create(path)?;
        f.write_all(&text).map_err(|e| Error::io(path, e))?;
        f.commit()?;
    }
    if args.json {
        let out = serde_json::to_string_pretty(&run.json()?)?;
        writeln!(std::io::stdout(), "{out}").map_err(|e| Error::io("<stdout>", e))?;
    } else {
        for ((report, theory), p) in run.reports.iter().zip(&run.theories).zip(&run.set.problems) {
            print_human(p, &run.settings, report, theory);
        }
    }
    // as md says it (a --json run's stdout is the document only: the notice is on stderr)
    if run.reports.iter().any(|r| r.interrupted) {
        eprintln!("roughgas: interrupted: results so far (\"interrupted\": true)");
    } else {
        super::whole_despite_late_signal("the run had finished: its report is complete");
    }
    Ok(())
}

/// Maxwellian-theory values for the same problem: host HCS and impurity HCS (physical branch).
fn theory_values(problem: &ImpurityProblem) -> Value {
    let host = crate::theory::host_hcs(problem);
    let imp = crate::theory::impurity_hcs(problem);
    let p = problem;
    let sigma12 = 0.5 * (p.impurity.sigma + p.host.sigma);
    let nu12 = imp.tau_tr().map(|t| {
        crate::theory::rates::collision_frequency_12_in(
            p.dimension,
            1.0,
            sigma12,
            t,
            p.impurity.mass,
            1.0,
            p.host.mass,
        )
    });
    json!({
        "theta": host.theta(),
        "zeta": host.zeta(),
        "collision_frequency_host": crate::theory::rates::collision_frequency_in(p.dimension, 1.0, p.host.sigma, 1.0, p.host.mass),
        "tau_tr": imp.tau_tr(),
        "tau_rot": imp.tau_rot(),
        "collision_frequency_impurity": nu12,
        "impurity_status": imp.status(),
    })
}

fn write_series(f: &mut impl Write, r: &DsmcReport, provenance: &Value) -> std::io::Result<()> {
    write!(f, "{}", crate::provenance::csv_comment(provenance))?;
    crate::observe::write_series(
        f,
        &r.series,
        &["zeta", "nu_host", "nu_impurity"],
        |k| match k.checked_sub(1).and_then(|k| r.series_rates.get(k)) {
            Some(x) => vec![Some(x.zeta), Some(x.nu_host), Some(x.nu_impurity)],
            None => vec![None, None, None],
        },
    )
}

fn fmt_est(e: &crate::observe::Estimate) -> String {
    let flag = if e.stationary || !e.mean.is_finite() {
        ""
    } else {
        "  (NOT STATIONARY)"
    };
    format!("{}{flag}", crate::io::format::pm(e.mean, e.stderr))
}

fn print_human(problem: &ImpurityProblem, s: &DsmcSettings, r: &DsmcReport, theory: &Value) {
    let p = problem;
    println!(
        "DSMC  alpha22={} beta22={} alpha12={} beta12={} kappa1={} kappa2={} m1/m2={} sigma1/sigma2={}",
        p.pair22.alpha,
        p.pair22.beta,
        p.pair12.alpha,
        p.pair12.beta,
        p.impurity.kappa,
        p.host.kappa,
        p.mass_ratio(),
        p.size_ratio()
    );
    if !p.dimension.is_three() {
        println!("      disks (--dimension 2): rates in units of n2 sigma2 sqrt(T2tr/m2)");
    }
    println!(
        "      N2={} N1={} replicas={} run={} collisions/particle (reached {}) seed={}",
        s.hosts,
        s.impurities,
        r.replicas,
        num::num(s.collisions_per_particle),
        num::sig(r.collisions_per_particle, 6),
        s.seed
    );
    let th = |k: &str| {
        theory
            .get(k)
            .and_then(Value::as_f64)
            .map_or("n/a".to_string(), num::num)
    };
    let row = |name: &str, dsmc: String, theory: String| println!("{name:<28} {dsmc:<42} {theory}");
    row(
        "quantity",
        "DSMC (mean +- stderr)".into(),
        if r.mixture.is_some() {
            "mixture theory".into()
        } else {
            "Maxwellian theory".into()
        },
    );
    row("theta = T2rot/T2tr", fmt_est(&r.theta), th("theta"));
    row("zeta* (host cooling rate)", fmt_est(&r.zeta), th("zeta"));
    row(
        "nu* host",
        fmt_est(&r.collision_frequency.host),
        th("collision_frequency_host"),
    );
    row("tau_tr = T1tr/T2tr", fmt_est(&r.tau_tr), th("tau_tr"));
    row("tau_rot = T1rot/T2rot", fmt_est(&r.tau_rot), th("tau_rot"));
    row(
        "nu* impurity",
        fmt_est(&r.collision_frequency.impurity),
        th("collision_frequency_impurity"),
    );
    let c = &r.cumulants;
    for (name, e) in [
        ("host a20", &c.host.a20),
        ("host a02", &c.host.a02),
        ("host a11", &c.host.a11),
        ("host b", &c.host.b),
        ("impurity a20", &c.impurity.a20),
        ("impurity a02", &c.impurity.a02),
        ("impurity a11", &c.impurity.a11),
        ("impurity b", &c.impurity.b),
    ] {
        if name.ends_with(" b") && !p.dimension.is_three() {
            // not an estimate: V . omega = 0 for disks (it printed "0 +- 0 (NOT STATIONARY)")
            println!("{name:<28} 0 (identically zero for disks: V . omega = 0)");
            continue;
        }
        println!("{:<28} {}", name, fmt_est(e));
    }
    println!(
        "collisions {} (host {}, impurity {}{}), acceptance {}, wall {} s, {} collisions/s",
        r.collisions,
        r.host_collisions,
        r.impurity_collisions,
        r.mixture
            .as_ref()
            .map_or(String::new(), |m| format!(", 11 pairs {}", m.collisions_11)),
        num::sig(r.collisions as f64 / r.candidates.max(1) as f64, 3),
        num::sig(r.wall_seconds, 3),
        num::sig(r.collisions as f64 / r.wall_seconds.max(1e-12), 3)
    );
    for (name, e) in [
        ("theta", &r.theta),
        ("tau_tr", &r.tau_tr),
        ("tau_rot", &r.tau_rot),
    ] {
        if e.mean.is_finite() {
            println!("{name:<8} {}", e.times_text());
        }
    }
    let stopped = serde_json::to_value(r.stopped).unwrap_or(Value::Null);
    println!(
        "stopped: {} at {} collisions/particle",
        stopped.as_str().unwrap_or("?"),
        num::sig(r.collisions_per_particle, 6)
    );
    if r.short_replicas > 0 {
        println!(
            "{} of {} replicas too short to pool (interrupted early)",
            r.short_replicas, r.replicas
        );
    }
    if r.stationary {
        println!("stationary: yes");
    } else {
        println!("stationary: NO");
        for why in &r.nonstationary {
            println!("  {why}");
        }
    }
    if let Some(m) = &r.mixture {
        println!(
            "mixture x1 = {} (N1 = {}, N2 = {}): theta1 = T1rot/T1tr {}   theory {}; 11 collisions {}",
            num::sig(m.concentration, 6),
            m.n1,
            m.n2,
            fmt_est(&m.theta1),
            th("theta1"),
            m.collisions_11
        );
    }
    if r.interrupted {
        println!("INTERRUPTED: estimates use the samples taken so far");
    }
}
