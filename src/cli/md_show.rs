//! What `roughgas md` shows of a report: the JSON (with provenance and the theory it is
//! compared with) and the human table.

use crate::io::format as num;
use crate::md::{MdReport, MdSettings};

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
        o.insert("theory".into(), Comparison::of(problem, s).json());
    }
    v
}

/// The Maxwellian theory an MD run is compared with: the tracer theory (impurity-hcs.md) in
/// tracer mode or without impurities, the binary-mixture theory (mixture.md) at the simulated
/// concentration N1/(N1+N2) and the run's 11 coefficients in mixture mode.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Comparison {
    /// What it is, for the table header and the JSON.
    pub name: &'static str,
    /// x1 of the mixture theory (0: the tracer limit).
    pub concentration: f64,
    /// theta, tau_tr, tau_rot (None: no physical HCS, or undefined).
    pub theta: Option<f64>,
    pub tau_tr: Option<f64>,
    pub tau_rot: Option<f64>,
}

impl Comparison {
    pub(super) fn of(problem: &crate::ImpurityProblem, s: &MdSettings) -> Self {
        let x1 = s.simulated_concentration();
        if x1 > 0.0 {
            let pair11 = s.pair11(problem);
            if let Ok(m) = crate::model::MixtureProblem::new(*problem, pair11, x1) {
                let h = crate::theory::mixture::mixture_hcs(&m);
                let b = h.physical_branch();
                return Comparison {
                    name: "Maxwellian theory (mixture)",
                    concentration: x1,
                    theta: b.map(|b| b.theta),
                    tau_tr: b.map(|b| b.tau_tr),
                    tau_rot: b.map(|b| b.tau_rot),
                };
            }
        }
        let host = crate::theory::host_hcs(problem);
        let imp = crate::theory::impurity_hcs(problem);
        Comparison {
            name: "Maxwellian theory (tracer)",
            concentration: 0.0,
            theta: host.theta(),
            tau_tr: imp.tau_tr(),
            tau_rot: imp.tau_rot(),
        }
    }

    /// `{"name", "concentration", "theta", "tau_tr", "tau_rot"}` (null where undefined).
    pub(super) fn json(&self) -> serde_json::Value {
        let f = |x: Option<f64>| x.filter(|v| v.is_finite());
        serde_json::json!({
            "name": self.name,
            "concentration": self.concentration,
            "theta": f(self.theta),
            "tau_tr": f(self.tau_tr),
            "tau_rot": f(self.tau_rot),
        })
    }

    /// The header of its table column.
    pub(super) fn header(&self) -> String {
        if self.concentration > 0.0 {
            format!("{} at x1 = {}", self.name, num::num(self.concentration))
        } else {
            self.name.into()
        }
    }
}

/// Print rows of cells as a table, each column as wide as its widest cell (two spaces apart).
pub(super) fn print_table(rows: &[Vec<String>]) {
    let cols = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    let width: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|x| x.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    for r in rows {
        let mut line = String::new();
        for (c, x) in r.iter().enumerate() {
            if c + 1 < r.len() {
                line.push_str(&format!("{x:<w$}  ", w = width[c]));
            } else {
                line.push_str(x);
            }
        }
        println!("{line}");
    }
}

/// The names of the three ratios in the tables.
pub(super) const RATIO_NAMES: [&str; 3] = [
    "theta = T2rot/T2tr",
    "tau_tr = T1tr/T2tr",
    "tau_rot = T1rot/T2rot",
];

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

pub(super) fn print_human(problem: &crate::ImpurityProblem, s: &MdSettings, r: &MdReport) {
    println!(
        "MD ({} impurities{}): N2 = {}, N1 = {}, packing = {}, box = {}, {}^{} cells",
        s.impurity_mode.name(),
        if problem.dimension.is_three() {
            ""
        } else {
            ", disks"
        },
        r.hosts,
        r.impurities,
        num::num(r.packing),
        num::sig(r.box_length, 4),
        r.cells_per_side,
        problem.dimension.number()
    );
    // the pooling of replicas (md.md §6.1), which the counts below sum over
    if r.replicas > 1 {
        println!(
            "{} independent replicas pooled (one verdict, Student-t error of the replica means; counts summed over them)",
            r.replicas
        );
    }
    let th = Comparison::of(problem, s);
    let mut rows = vec![vec![
        "quantity".to_string(),
        "MD (mean +- stderr)".into(),
        th.header(),
    ]];
    for (name, e, t) in RATIO_NAMES
        .into_iter()
        .zip([&r.theta, &r.tau_tr, &r.tau_rot])
        .zip([th.theta, th.tau_tr, th.tau_rot])
        .map(|((n, e), t)| (n, e, t))
    {
        rows.push(vec![name.into(), fmt_est(e), num::or_na(t)]);
    }
    print_table(&rows);
    println!(
        "collisions {}{} ({} per host particle), events {}, crossings {}, {} collisions/s, {} s",
        r.collisions,
        if r.replicas > 1 {
            format!(" in {} replicas", r.replicas)
        } else {
            String::new()
        },
        num::sig(r.collisions_per_particle, 6),
        r.events,
        r.crossings,
        num::sig(r.collisions_per_second, 3),
        num::sig(r.wall_seconds, 3)
    );
    if let Some(line) = event_costs_line(&r.event_costs) {
        println!("{line}");
    }
    println!(
        "homogeneous: {} (max flow fraction {}, max density variance/mean {})",
        r.homogeneous,
        fmt_opt(r.instability.flow_fraction_max, 4),
        fmt_opt(r.instability.density_ratio_max, 3)
    );
    if let Some(w) = &r.instability.warning {
        println!("warning: {w}");
    }
    // the times the verdict and the bars rest on, as DSMC's table prints them (MD printed none)
    let reported = if r.impurities > 0 { 3 } else { 1 };
    for (name, e) in [
        ("theta", &r.theta),
        ("tau_tr", &r.tau_tr),
        ("tau_rot", &r.tau_rot),
    ]
    .into_iter()
    .take(reported)
    {
        if e.mean.is_finite() {
            println!("{name:<8} {}", e.times_text());
        }
    }
    // how the run ended, as DSMC's table says it (md.md §5.1): the table said nothing of it,
    // so a capped --until-stationary run printed "stationary: NO" with every ratio stationary
    println!("{}", stopped_line(r));
    if r.stationary {
        println!("stationary: yes");
    } else {
        println!("stationary: NO");
        if let Some(why) = capped_reason(r, s) {
            println!("  {why}");
        }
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

/// "stopped: KIND at N collisions/particle" (the JSON's `stopped` and `collisions_per_particle`,
/// md.md §5.1), with replicas whose length it is.
pub(super) fn stopped_line(r: &MdReport) -> String {
    let whose = match (r.replicas, r.stopped) {
        (1, _) => String::new(),
        (n, crate::md::Stopped::Stationary | crate::md::Stopped::Cap) => {
            format!(" (each of the {n} replicas)")
        }
        // an interrupted or failed replica set: the report's length is the shortest replica's
        (n, _) => format!(" (the shortest of the {n} replicas)"),
    };
    format!(
        "stopped: {} at {} collisions/particle{whose}",
        r.stopped.name(),
        num::sig(r.collisions_per_particle, 6)
    )
}

/// Why a run told to last `--until-stationary` is not stationary when its ratios may all be:
/// it reached the cap without a check passing, the cap's included (md.md §10, eq. 4.6b).
pub(super) fn capped_reason(r: &MdReport, s: &MdSettings) -> Option<String> {
    (s.until_stationary && r.stopped == crate::md::Stopped::Cap && r.failure.is_none()).then(|| {
        format!(
            "reached the cap (--collisions-per-particle {}) before an --until-stationary check passed (target stderr {}; the last check is at the cap, md.md eq. 4.6b)",
            num::num(s.collisions_per_particle),
            num::num(s.target_stderr)
        )
    })
}

/// The event loop's time per collision by event kind (md.md eq. 8.5), e.g. `event loop 3.9 us
/// a collision = crossing 8.17 x 210 ns + collision 1 x 1.1 us + stale 0.18 x 600 ns`; None
/// when the loop made no collision or timed no event.
fn event_costs_line(c: &crate::md::EventCosts) -> Option<String> {
    let total = c.ns_per_collision?;
    let parts: Vec<String> = [
        ("crossing", c.crossing),
        ("collision", c.collision),
        ("tracer", c.tracer),
        ("stale", c.stale),
    ]
    .into_iter()
    .filter_map(|(name, k)| {
        k.map(|k| {
            format!(
                "{name} {} x {}",
                num::sig(k.events_per_collision, 3),
                duration_ns(k.ns_per_event)
            )
        })
    })
    .collect();
    (!parts.is_empty()).then(|| {
        format!(
            "event loop {} a collision = {}",
            duration_ns(total),
            parts.join(" + ")
        )
    })
}

/// `ns` nanoseconds as `210 ns`, `3.9 us` or `1.2 ms` (3 significant digits).
fn duration_ns(ns: f64) -> String {
    if ns < 1e3 {
        format!("{} ns", num::sig(ns, 3))
    } else if ns < 1e6 {
        format!("{} us", num::sig(ns / 1e3, 3))
    } else {
        format!("{} ms", num::sig(ns / 1e6, 3))
    }
}
