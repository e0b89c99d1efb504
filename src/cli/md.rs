//! `roughgas md`: event-driven MD of hosts and impurities in a periodic box (derivations/md.md).
//! The flags are in `md_args`, the output in `md_show`, the zero-density pair of runs in
//! `md_zero`.

pub use super::md_args::MdArgs;
use super::md_show::{print_human, report_json};
use crate::md::{self, MdReport, RunOptions};
use crate::{Error, Result};
use std::io::Write;

/// The sampled series (as `--series` writes it) through the one observer writer (the DSMC layout, observables.md §3),
/// then MD's homogeneity diagnostics and the wall seconds at each sample.
fn write_series(f: &mut impl Write, r: &MdReport, prov: &serde_json::Value) -> std::io::Result<()> {
    write!(f, "{}", crate::provenance::csv_comment(prov))?;
    let obs: Vec<crate::observe::Observation> = r.series.iter().map(|x| x.observation).collect();
    crate::observe::write_series(
        f,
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
}

/// The scene's `[md]` settings with its mixture keys `physics.concentration`,
/// `physics.alpha11`, `physics.beta11` folded in (the same keys `hcs` and `dsmc` read), so a
/// scene that states a mixture is simulated as one; the `md.` spellings of the same settings
/// may not disagree with them.
fn with_scene_mixture(scene: &crate::scene::Scene) -> Result<md::MdSettings> {
    let mut s = scene.md.clone();
    let Some(m) = &scene.mixture else {
        return Ok(s);
    };
    let pairs = [
        ("concentration", &mut s.concentration, Some(m.concentration)),
        ("alpha11", &mut s.alpha11, m.alpha11),
        ("beta11", &mut s.beta11, m.beta11),
    ];
    for (key, slot, value) in pairs {
        match (*slot, value) {
            (Some(a), Some(b)) if a != b => {
                return Err(Error::InvalidInput(format!(
                    "physics.{key} = {b} and md.{key} = {a} disagree: give one of them"
                )))
            }
            (_, Some(b)) => *slot = Some(b),
            _ => {}
        }
    }
    Ok(s)
}

/// A finished (or interrupted) `roughgas md` run (also the Python module's `roughgas.md`).
pub struct MdRun {
    /// The problem simulated (flags over the scene).
    pub problem: crate::ImpurityProblem,
    /// The settings run.
    pub settings: md::MdSettings,
    /// The report (its `failure`, if any, is the run's error).
    pub report: MdReport,
    /// The document of `--json`, with the series (the CLI removes `series` before printing).
    pub json: serde_json::Value,
}

impl MdRun {
    /// The `--series` CSV (provenance comment, header, one row a sample).
    pub fn series_csv(&self) -> Result<Vec<u8>> {
        let mut out = Vec::new();
        write_series(&mut out, &self.report, &self.json["provenance"])
            .map_err(|e| Error::io("<series>", e))?;
        Ok(out)
    }
}

/// The problem and the settings of `args` over the scene (or over the checkpoint resumed).
fn resolve(args: &MdArgs) -> Result<(crate::ImpurityProblem, md::MdSettings)> {
    let scene = crate::scene::load(args.physics.scene.as_deref())?;
    // on resume, the checkpoint's scene is the base; flags still override it
    let (base_problem, base_md) = match &args.resume {
        Some(p) => {
            let h = md::checkpoint::read_header(p)?;
            (h.problem, h.settings)
        }
        None => (scene.problem, with_scene_mixture(&scene)?),
    };
    let problem = args.physics.resolve_over(&base_problem)?;
    let settings = args.settings_over(&base_md)?;
    Ok((problem, settings))
}

/// Resolve and run one MD simulation (not `--zero-density`, which is a pair of runs).
/// `keep_series`: keep the sampled series, as `--series` does. Polls
/// [`crate::interrupt::requested`]; installs no handler.
pub fn simulate(args: &MdArgs, keep_series: bool) -> Result<MdRun> {
    let (problem, settings) = resolve(args)?;
    simulate_resolved(args, problem, settings, keep_series)
}

/// `md --zero-density LOW`'s pair of runs and their extrapolation (md.md eq. 9.7), resolved
/// from the flags as [`run`] resolves them: the route the Python module shares.
pub fn simulate_zero_density(args: &MdArgs) -> Result<super::md_zero::ZeroDensityRun> {
    let (problem, settings) = resolve(args)?;
    let low = args
        .zero_density
        .ok_or_else(|| Error::InvalidInput("simulate_zero_density needs --zero-density".into()))?;
    super::md_zero::simulate_pair(args, &problem, &settings, low)
}

/// [`simulate`] keeping the sampled series only when the run is one trajectory (with
/// `--replicas` above 1 there is no one series, and the series is refused, md.md eq. 6.1):
/// the Python module's `md(...)`, which returns the series of a single run.
pub fn simulate_with_series_of_one(args: &MdArgs) -> Result<MdRun> {
    let (problem, settings) = resolve(args)?;
    let keep_series = settings.replicas <= 1;
    simulate_resolved(args, problem, settings, keep_series)
}

fn simulate_resolved(
    args: &MdArgs,
    problem: crate::ImpurityProblem,
    settings: md::MdSettings,
    keep_series: bool,
) -> Result<MdRun> {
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
        keep_series,
        checkpoint,
        resume: args.resume.clone(),
        progress: None,
    };
    let report = md::simulate_sampling(&problem, &settings, &opts, args.distributions)?;
    let json = report_json(&report, &problem, &settings);
    Ok(MdRun {
        problem,
        settings,
        report,
        json,
    })
}

/// Run `roughgas md`.
pub fn run(args: &MdArgs) -> Result<()> {
    if let Some(path) = &args.series {
        crate::io::check_output_path(path, "--series")?;
    }
    crate::interrupt::install();
    let (problem, settings) = resolve(args)?;
    if let Some(low) = args.zero_density {
        return super::md_zero::run(args, &problem, &settings, low);
    }
    let run = simulate_resolved(args, problem, settings, args.series.is_some())?;
    if let Some(path) = &args.series {
        let mut f = crate::io::AtomicFile::create(path)?;
        f.write_all(&run.series_csv()?)
            .map_err(|e| Error::io(path, e))?;
        f.commit()?;
    }
    if args.json {
        let mut v = run.json;
        if let Some(o) = v.as_object_mut() {
            o.remove("series");
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print_human(&run.problem, &run.settings, &run.report);
    }
    if run.report.interrupted {
        eprintln!("roughgas: interrupted: results so far (\"interrupted\": true)");
    } else {
        super::whole_despite_late_signal("the run had finished: its report is complete");
    }
    match &run.report.failure {
        Some(f) => Err(Error::Simulation(f.clone())),
        None => Ok(()),
    }
}
