//! `roughgas md --zero-density PHI`: tracer MD at two packings, extrapolated to phi -> 0
//! (derivations/md.md §9.7, eq. 9.7).

use super::md_args::MdArgs;
use super::md_show::{capped_reason, fmt_est, print_table, report_json, Comparison, RATIO_NAMES};
use crate::io::format as num;
use crate::md::{self, extrapolate::to_zero_packing, ImpurityMode, MdSettings, RunOptions};
use crate::observe::Estimate;
use crate::{Error, ImpurityProblem, Result};
use serde_json::json;

/// Run `settings` at its packing and at `low`, and report both runs and eq. 9.7 (`--json`'s
/// document or the table), the runs' failure as the error.
pub(super) fn run(
    args: &MdArgs,
    problem: &ImpurityProblem,
    settings: &MdSettings,
    low: f64,
) -> Result<()> {
    let z = simulate_pair(args, problem, settings, low)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&z.json)?);
    } else {
        let (a, b) = (&z.runs[0], &z.runs[1]);
        print_human(
            a,
            b,
            z.extrapolated.as_ref(),
            &Comparison::of(problem, &z.settings[0]),
            (&z.settings[0], &z.settings[1]),
            problem.dimension.is_three(),
        );
    }
    if z.interrupted() {
        eprintln!("roughgas: interrupted: results so far (\"interrupted\": true)");
    } else {
        super::whole_despite_late_signal("both runs had finished: the report is complete");
    }
    match z.failure() {
        Some(f) => Err(Error::Simulation(f.clone())),
        None => Ok(()),
    }
}

/// The pair of `--zero-density`: both runs, the settings each ran to (their targets after eq.
/// 9.7c), the extrapolation (eq. 9.7; `None` unless both runs finished) and `--json`'s document.
pub struct ZeroDensityRun {
    /// The runs at `--packing` and at the lower packing.
    pub runs: [md::MdReport; 2],
    /// Their settings (packing and the target each ran to).
    pub settings: [MdSettings; 2],
    /// theta, tau_tr, tau_rot at phi -> 0 (eq. 9.7), with the point's own verdict (eq. 9.7c).
    pub extrapolated: Option<[Estimate; 3]>,
    /// The document `--zero-density --json` prints.
    pub json: serde_json::Value,
}

impl ZeroDensityRun {
    /// Whether a run was interrupted (its results so far are in the document).
    pub fn interrupted(&self) -> bool {
        self.runs.iter().any(|r| r.interrupted)
    }

    /// The first run's failure, if one stopped early (the CLI's error, exit 1).
    pub fn failure(&self) -> Option<&String> {
        self.runs.iter().find_map(|r| r.failure.as_ref())
    }
}

/// Both runs of `--zero-density LOW` (side by side, then re-run to tighter targets by eq. 9.7c
/// under `--until-stationary`) and their extrapolation: the CLI's and Python's one route.
pub fn simulate_pair(
    args: &MdArgs,
    problem: &ImpurityProblem,
    settings: &MdSettings,
    low: f64,
) -> Result<ZeroDensityRun> {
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
        // it ran and dropped the histograms: the pair's runs do not sample them
        ("--distributions", args.distributions),
    ] {
        if set {
            return Err(Error::InvalidInput(format!(
                "--zero-density runs two trajectories and does not take {flag}"
            )));
        }
    }
    // both runs are held at once (side by side): the bound of md.md's memory check is on
    // the pair (a pair of 1.5e7-host runs, each within 8 GiB, needed 11 GiB together)
    let per_run = settings.replicas as f64
        * (settings.hosts + settings.impurities) as f64
        * md::BYTES_PER_PARTICLE as f64;
    crate::error::check_memory(
        2.0 * per_run,
        settings.hosts,
        settings.impurities,
        &format!(
            "--zero-density's 2 runs side by side x --replicas x (--hosts + --impurities) x {} B",
            md::BYTES_PER_PARTICLE
        ),
    )?;
    let group = crate::io::MultiProgress::new();
    let opts = |packing: f64| RunOptions {
        quiet: args.quiet || args.json,
        progress: Some((group.clone(), format!("md phi={packing}"))),
        ..Default::default()
    };
    let at_target = |packing: f64, target_stderr: f64| {
        md::simulate(
            problem,
            &MdSettings {
                packing,
                target_stderr,
                ..settings.clone()
            },
            &opts(packing),
        )
    };
    let at = |packing: f64| at_target(packing, settings.target_stderr);
    // the two packings are independent trajectories: run them side by side (md.md §9.7)
    let (a, b) = rayon::join(|| at(high), || at(low));
    let (a, b) = (a?, b?);
    let complete = |r: &md::MdReport| !r.interrupted && r.failure.is_none();
    let ((a, ta), (b, tb)) = if settings.until_stationary && complete(&a) && complete(&b) {
        within_target(&at_target, (a, high), (b, low), settings.target_stderr)?
    } else {
        let t = settings.target_stderr;
        ((a, t), (b, t))
    };
    let (target, until) = (settings.target_stderr, settings.until_stationary);
    let settings = &MdSettings {
        target_stderr: ta,
        ..settings.clone()
    };
    let low_settings = MdSettings {
        packing: low,
        target_stderr: tb,
        ..settings.clone()
    };
    let low_text = low.to_string();
    let prov = crate::provenance::provenance_with_args(
        "md",
        problem,
        settings,
        Some(settings.seed),
        &["--zero-density", &low_text, "--json"],
    );
    let mut runs = [
        report_json(&a, problem, settings),
        report_json(&b, problem, &low_settings),
    ];
    for r in runs.iter_mut() {
        if let Some(o) = r.as_object_mut() {
            o.remove("series");
        }
    }
    let theory = Comparison::of(problem, settings);
    let extrapolated = (complete(&a) && complete(&b)).then(|| {
        let z = |x: &crate::observe::Estimate, y: &crate::observe::Estimate| {
            to_zero_packing(x, high, y, low)
        };
        let mut zs = [
            z(&a.theta, &b.theta),
            z(&a.tau_tr, &b.tau_tr),
            z(&a.tau_rot, &b.tau_rot),
        ];
        // --until-stationary asks its target of the point, not only of each run (eq. 9.7c)
        for e in zs.iter_mut().filter(|e| until && e.mean.is_finite()) {
            if e.stationary && e.stderr > target * e.mean.abs() {
                e.stationary = false;
                e.reason = Some(format!(
                    "the extrapolation's standard error {} is above --target-stderr {target} of its mean (at most {} re-runs to tighter targets, or fewer if one failed or a run reached its cap; md.md eq. 9.7c)",
                    num::sig(e.stderr, 3),
                    md::extrapolate::MAX_TIGHTENINGS
                ));
            }
        }
        zs
    });
    let zero = extrapolated.as_ref().map(|[theta, tau_tr, tau_rot]| {
        json!({
            "packings": [high, low],
            "theta": theta, "tau_tr": tau_tr, "tau_rot": tau_rot,
            // a run capped before --until-stationary's check passed is not stationary
            // (md.md §10), nor then is the extrapolation from it
            "stationary": theta.stationary && tau_tr.stationary && tau_rot.stationary
                && a.stationary && b.stationary,
            "method": "linear extrapolation in the packing to 0 (md.md eq. 9.7)",
        })
    });
    let json = json!({
        "zero_density": zero,
        "theory": theory.json(),
        "runs": runs,
        "provenance": prov,
    });
    Ok(ZeroDensityRun {
        runs: [a, b],
        settings: [settings.clone(), low_settings],
        extrapolated,
        json,
    })
}

/// The ratios `--until-stationary` judges (md.md eq. 4.6: theta, tau_tr, tau_rot where finite)
/// of the two runs, paired.
fn verdict_pairs(a: &md::MdReport, b: &md::MdReport) -> Vec<(Estimate, Estimate)> {
    [
        (&a.theta, &b.theta),
        (&a.tau_tr, &b.tau_tr),
        (&a.tau_rot, &b.tau_rot),
    ]
    .into_iter()
    .filter(|(x, y)| x.mean.is_finite() && y.mean.is_finite())
    .map(|(x, y)| (x.clone(), y.clone()))
    .collect()
}

/// md.md eq. 9.7c: while eq. 9.7's error of a ratio is above `target`, the run(s)
/// [`md::extrapolate::tightened_targets`] names again (the same seed: the same trajectory,
/// further on) to their tighter targets, at most [`md::extrapolate::MAX_TIGHTENINGS`] times
/// (a re-run that fails ends it, the runs before it kept). Returns both runs with the targets
/// they ran to.
type Run = (md::MdReport, f64);
fn within_target(
    at: &(dyn Fn(f64, f64) -> Result<md::MdReport> + Sync),
    (mut a, high): (md::MdReport, f64),
    (mut b, low): (md::MdReport, f64),
    target: f64,
) -> Result<(Run, Run)> {
    use md::extrapolate::{tightened_targets, MAX_TIGHTENINGS};
    let (mut ta, mut tb) = (target, target);
    for _ in 0..MAX_TIGHTENINGS {
        let p = verdict_pairs(&a, &b);
        let p: Vec<(&Estimate, &Estimate)> = p.iter().map(|(x, y)| (x, y)).collect();
        let Some((na, nb)) = tightened_targets(&p, high, low, target, (ta, tb)) else {
            break;
        };
        // a re-run that fails (e.g. a longer run in a small box tripping the detector, md.md
        // §5) leaves the runs before it, their point above the target (reported so); one
        // interrupted is kept (the results so far) and ends it
        let good = |r: &Result<md::MdReport>| r.as_ref().is_ok_and(|r| r.failure.is_none());
        match (na < ta, nb < tb) {
            (true, true) => match rayon::join(|| at(high, na), || at(low, nb)) {
                (x, y) if good(&x) && good(&y) => (a, b) = (x?, y?),
                _ => break,
            },
            (true, false) => match at(high, na) {
                x if good(&x) => a = x?,
                _ => break,
            },
            _ => match at(low, nb) {
                y if good(&y) => b = y?,
                _ => break,
            },
        }
        (ta, tb) = (na, nb);
        if a.interrupted || b.interrupted {
            break;
        }
    }
    Ok(((a, ta), (b, tb)))
}

/// The table: both packings, the extrapolation (when both runs finished) and the tracer
/// theory it is compared with.
fn print_human(
    a: &md::MdReport,
    b: &md::MdReport,
    zero: Option<&[crate::observe::Estimate; 3]>,
    theory: &Comparison,
    (sa, sb): (&MdSettings, &MdSettings),
    spheres: bool,
) {
    let (high, low) = (sa.packing, sb.packing);
    // as the single run's header names the disks (area fractions, md.md §11)
    let disks = if spheres { "" } else { " (disks)" };
    match zero {
        Some(_) => println!(
            "tracer MD{disks} at packings {high} and {low}, extrapolated to zero density (md.md eq. 9.7)"
        ),
        None => println!(
            "tracer MD{disks} at packings {high} and {low}: a run did not finish, no extrapolation"
        ),
    }
    // the pooling of replicas (md.md §6.1) at each packing
    if a.replicas > 1 {
        println!(
            "{} independent replicas pooled at each packing (one verdict, Student-t error of the replica means)",
            a.replicas
        );
    }
    let mut rows = vec![vec![
        "quantity".to_string(),
        format!("packing {high}"),
        format!("packing {low}"),
        "packing -> 0".into(),
        theory.header(),
    ]];
    let zs: [Option<&crate::observe::Estimate>; 3] = match zero {
        Some(z) => [Some(&z[0]), Some(&z[1]), Some(&z[2])],
        None => [None; 3],
    };
    for (k, name) in RATIO_NAMES.into_iter().enumerate() {
        let pick = |r: &md::MdReport| [&r.theta, &r.tau_tr, &r.tau_rot][k].clone();
        rows.push(vec![
            name.into(),
            fmt_est(&pick(a)),
            fmt_est(&pick(b)),
            zs[k].map_or("n/a".into(), fmt_est),
            num::or_na([theory.theta, theory.tau_tr, theory.tau_rot][k]),
        ]);
    }
    print_table(&rows);
    // both runs' own verdicts too: a run capped before --until-stationary's check passed is
    // not stationary (md.md §10) although its ratios may be
    let stationary =
        zero.is_some_and(|z| z.iter().all(|e| e.stationary)) && a.stationary && b.stationary;
    println!(
        "collisions per particle {} ({}) and {} ({}); {:.1} s and {:.1} s (side by side); stationary: {}",
        num::sig(a.collisions_per_particle, 6),
        a.stopped.name(),
        num::sig(b.collisions_per_particle, 6),
        b.stopped.name(),
        a.wall_seconds,
        b.wall_seconds,
        if stationary { "yes" } else { "NO" }
    );
    for (p, r) in [(high, a), (low, b)] {
        if let Some(f) = &r.failure {
            println!("packing {p} stopped early ({}): {f}", r.stopped.name());
        }
        if !r.homogeneous {
            println!("  packing {p}: the gas did not stay homogeneous");
        }
        if let Some(w) = &r.instability.warning {
            println!("warning (packing {p}): {w}");
        }
    }
    // why not, as the single run's table says it (the reasons name their packing, eq. 9.7)
    for (p, r, s) in [(high, a, sa), (low, b, sb)] {
        if let Some(why) = capped_reason(r, s) {
            println!("  packing {p}: {why}");
        }
    }
    if let Some(z) = zero.filter(|_| !stationary) {
        for (name, e) in ["theta", "tau_tr", "tau_rot"].into_iter().zip(z) {
            if let Some(why) = &e.reason {
                println!("  {name}: {why}");
            }
        }
    }
}
