//! `roughgas sweep`: the theory along one parameter, as CSV, parallel over points and streamed.

use crate::cli::PhysicsArgs;
use crate::io::AtomicFile;
use crate::model::ImpurityProblem;
use crate::theory::{host_hcs, impurity::impurity_hcs_with_host};
use crate::{Error, Result};
use clap::{Args, ValueEnum};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

/// Parameters that can be varied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SweepParam {
    /// Both alpha22 and alpha12.
    Alpha,
    /// Both beta22 and beta12.
    Beta,
    /// Both kappa1 and kappa2.
    Kappa,
    /// alpha22.
    Alpha22,
    /// beta22.
    Beta22,
    /// alpha12.
    Alpha12,
    /// beta12.
    Beta12,
    /// kappa1.
    Kappa1,
    /// kappa2.
    Kappa2,
    /// m1/m2.
    MassRatio,
    /// sigma1/sigma2.
    SizeRatio,
    /// x1 = n1/(n1 + n2): the binary-mixture theory (derivations/mixture.md).
    Concentration,
}

/// How the mass ratio follows the size ratio.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MassLaw {
    /// mass-ratio = size-ratio^3 (impurity of the host's material density; disks: size-ratio^2).
    EqualDensity,
}

/// Arguments of `roughgas sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// Physical parameters (the fixed ones).
    #[command(flatten)]
    pub physics: PhysicsArgs,
    /// Binary mixture at finite concentration (fixed x1; or `--vary concentration`).
    #[command(flatten)]
    pub mixture: crate::cli::physics::MixtureArgs,
    /// The parameter to vary.
    #[arg(long, value_enum)]
    pub vary: SweepParam,
    /// First value.
    #[arg(long, allow_negative_numbers = true)]
    pub from: f64,
    /// Last value.
    #[arg(long, allow_negative_numbers = true)]
    pub to: f64,
    /// Number of points, >= 1 (>= 2 unless from = to); `1e4` is accepted. Outputs estimated
    /// above 1 GB (6.25 million points) are refused unless --force.
    #[arg(long, default_value_t = 101, allow_hyphen_values = true,
          value_parser = crate::cli::whole_number::<u64>)]
    pub points: u64,
    /// Space the points logarithmically (from, to > 0).
    #[arg(long)]
    pub log: bool,
    /// Tie the mass ratio to the size ratio.
    #[arg(long, value_enum)]
    pub mass_law: Option<MassLaw>,
    /// Write the CSV here (atomically) instead of stdout.
    ///
    /// Columns: `<varied>`,mass_ratio,size_ratio,theta,zeta,tau_tr,tau_rot,status, where
    /// `<varied>` is the --vary name (`varied_mass_ratio`, `varied_size_ratio`,
    /// `varied_concentration` for those, so no two columns share a name) and status is `hcs`,
    /// `no_hcs`, `rotation_decoupled` (beta12 = -1: tau_tr given, tau_rot undefined) or
    /// `invalid` (a point outside the parameters' ranges); a missing value is an empty field.
    /// Then the theory's own: theta1,concentration for the mixture (--concentration or --vary
    /// concentration); host_a20,host_a02,host_a11,host_b,a20,a02,a11,b,host_status,trust for
    /// --theory sonine; galerkin_status,galerkin_change,galerkin_change_in for --theory galerkin
    /// (galerkin_change_in: the quantity that change is of, theta, zeta, tau_tr or tau_rot, as
    /// hcs --json's largest_change_in).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Write outputs larger than 1 GB (estimated from --points).
    #[arg(long)]
    pub force: bool,
    /// No progress bar on stderr (it is drawn only on a terminal, and only for a sweep that
    /// takes a while: a Galerkin line at E = 1 takes minutes).
    #[arg(long)]
    pub quiet: bool,
    /// Theory choice (the main columns are the theory asked for).
    #[command(flatten)]
    pub theory: crate::cli::theory::TheoryArgs,
}

/// Estimated CSV bytes per row (measured: 120-150 with every field present; an upper bound).
pub const ROW_BYTES_ESTIMATE: u64 = 160;

/// Outputs estimated above this many bytes need `--force`.
pub const MAX_BYTES_WITHOUT_FORCE: u64 = 1_000_000_000;

/// Refuse a sweep whose estimated output exceeds [`MAX_BYTES_WITHOUT_FORCE`] unless `force`.
pub fn check_output_size(points: u64, force: bool) -> Result<()> {
    let bytes = points.saturating_mul(ROW_BYTES_ESTIMATE);
    if bytes > MAX_BYTES_WITHOUT_FORCE && !force {
        return Err(Error::invalid(
            "--points",
            points,
            format!(
                "at most {} without --force (this sweep would write about {} of CSV)",
                MAX_BYTES_WITHOUT_FORCE / ROW_BYTES_ESTIMATE,
                crate::io::format::bytes(bytes)
            ),
        ));
    }
    Ok(())
}

/// Whether varying `param` leaves the host unchanged (then its Sonine table is derived once).
fn host_fixed(param: SweepParam) -> bool {
    matches!(
        param,
        SweepParam::MassRatio
            | SweepParam::SizeRatio
            | SweepParam::Alpha12
            | SweepParam::Beta12
            | SweepParam::Kappa1
    )
}

/// Whether varying `param` leaves the impurity-host pair's moment table unchanged (derived
/// once): the host's coefficients, or the size ratio at a fixed mass ratio (the table does not
/// depend on the diameters, sonine.md eq. 3.12).
fn pair12_fixed(param: SweepParam, mass_law: bool) -> bool {
    matches!(param, SweepParam::Alpha22 | SweepParam::Beta22)
        || (param == SweepParam::SizeRatio && !mass_law)
}

/// Extra CSV columns of `--theory sonine`.
const SONINE_COLUMNS: &str = ",host_a20,host_a02,host_a11,host_b,a20,a02,a11,b,host_status,trust";

/// The CSV fields of the Sonine theory after the varied value (sonine.md §10): the same columns
/// as [`csv_row`], then the cumulants, the host's status and the trust. Tables given are those of
/// `p` (derived from the sweep's first point when the varied parameter leaves them unchanged).
pub fn csv_row_sonine(
    out: &mut String,
    p: &ImpurityProblem,
    host_table: Option<&crate::theory::sonine::MomentTable>,
    impurity_table: Option<&crate::theory::sonine::MomentTable>,
    level: crate::theory::sonine::Level,
) {
    use crate::theory::sonine::host::host_table as derive_host;
    let owned;
    let table = match host_table {
        Some(t) => t,
        None => {
            owned = derive_host(p);
            &owned
        }
    };
    // the pair's table holds for any diameters (sonine.md eq. 3.12): only its prefactor moves
    let resized = impurity_table.map(|t| t.for_sizes(p.impurity.sigma, p.host.sigma, 1.0));
    let s = crate::theory::sonine::sonine_hcs_with_tables(p, table, resized.as_ref(), level);
    sonine_fields(out, p, &s);
}

/// As [`csv_row_sonine`] from a sweep's cached tables and host (sonine.md §9: the pair's table
/// resized or interpolated in the mass ratio, the impurity by the reduced route).
pub fn csv_row_sonine_cached(
    out: &mut String,
    p: &ImpurityProblem,
    cache: &crate::theory::sonine::SweepCache,
) {
    sonine_fields(out, p, &cache.point(p));
}

fn sonine_fields(out: &mut String, p: &ImpurityProblem, s: &crate::theory::sonine::SonineHcs) {
    push_cells(out, &sonine_cells(p, s));
}

/// One field of a sweep row after the varied value: a number (`None`: empty, NaN in Python)
/// or a word (the status columns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// A number, or nothing.
    Num(Option<f64>),
    /// A word.
    Text(&'static str),
}

/// The fields of one row after the varied value (at most 17: the Sonine columns).
pub type Cells = arrayvec::ArrayVec<Cell, 17>;

/// Append `cells` to a CSV row, each after a comma (numbers as the shortest round-trip text).
pub fn push_cells(out: &mut String, cells: &[Cell]) {
    let mut buf = ryu::Buffer::new();
    for c in cells {
        out.push(',');
        match *c {
            Cell::Num(Some(v)) => out.push_str(buf.format(v)),
            Cell::Num(None) => {}
            Cell::Text(t) => out.push_str(t),
        }
    }
}

/// The Sonine fields (see [`csv_row_sonine`]).
pub fn sonine_cells(p: &ImpurityProblem, s: &crate::theory::sonine::SonineHcs) -> Cells {
    use crate::cli::theory::{host_status, impurity_status};
    use crate::theory::sonine::SonineImpurityState;
    let h = s.host.hcs();
    let imp = match &s.impurity {
        SonineImpurityState::Hcs(i) => Some(i),
        _ => None,
    };
    let mut c = Cells::new();
    c.push(Cell::Num(Some(p.mass_ratio())));
    c.push(Cell::Num(Some(p.size_ratio())));
    c.push(Cell::Num(h.map(|h| h.theta)));
    c.push(Cell::Num(h.map(|h| h.zeta)));
    c.push(Cell::Num(imp.map(|i| i.tau_tr)));
    c.push(Cell::Num(imp.map(|i| i.tau_rot)));
    c.push(Cell::Text(impurity_status(&s.impurity)));
    for k in 0..4 {
        c.push(Cell::Num(h.map(|h| h.cumulants.to_array()[k])));
    }
    for k in 0..4 {
        c.push(Cell::Num(imp.map(|i| i.cumulants.to_array()[k])));
    }
    c.push(Cell::Text(host_status(&s.host)));
    c.push(Cell::Text(imp.map_or("", |i| i.trust.as_str())));
    c
}

/// A physical flag the user gave that `--vary param` would silently override.
fn overridden_flag(a: &PhysicsArgs, param: SweepParam) -> Option<&'static str> {
    let given = |v: Option<f64>, name: &'static str| v.map(|_| name);
    match param {
        SweepParam::Alpha => given(a.alpha, "--alpha")
            .or(given(a.alpha22, "--alpha22"))
            .or(given(a.alpha12, "--alpha12")),
        SweepParam::Beta => given(a.beta, "--beta")
            .or(given(a.beta22, "--beta22"))
            .or(given(a.beta12, "--beta12")),
        SweepParam::Kappa => given(a.kappa, "--kappa")
            .or(given(a.kappa1, "--kappa1"))
            .or(given(a.kappa2, "--kappa2")),
        SweepParam::Alpha22 => given(a.alpha22, "--alpha22"),
        SweepParam::Beta22 => given(a.beta22, "--beta22"),
        SweepParam::Alpha12 => given(a.alpha12, "--alpha12"),
        SweepParam::Beta12 => given(a.beta12, "--beta12"),
        SweepParam::Kappa1 => given(a.kappa1, "--kappa1"),
        SweepParam::Kappa2 => given(a.kappa2, "--kappa2"),
        SweepParam::MassRatio => given(a.mass_ratio, "--mass-ratio"),
        SweepParam::SizeRatio => given(a.size_ratio, "--size-ratio"),
        SweepParam::Concentration => None,
    }
}

/// Flag name of a parameter.
pub fn flag_name(p: SweepParam) -> &'static str {
    match p {
        SweepParam::Alpha => "alpha",
        SweepParam::Beta => "beta",
        SweepParam::Kappa => "kappa",
        SweepParam::Alpha22 => "alpha22",
        SweepParam::Beta22 => "beta22",
        SweepParam::Alpha12 => "alpha12",
        SweepParam::Beta12 => "beta12",
        SweepParam::Kappa1 => "kappa1",
        SweepParam::Kappa2 => "kappa2",
        SweepParam::MassRatio => "mass-ratio",
        SweepParam::SizeRatio => "size-ratio",
        SweepParam::Concentration => "concentration",
    }
}

/// The problem at one value of the varied parameter, over an already resolved `base`.
pub fn problem_at(
    base: &ImpurityProblem,
    fixed: &PhysicsArgs,
    param: SweepParam,
    value: f64,
    law: Option<MassLaw>,
) -> Result<ImpurityProblem> {
    let mut a = fixed.clone();
    a.scene = None;
    match param {
        SweepParam::Alpha => (a.alpha22, a.alpha12) = (Some(value), Some(value)),
        SweepParam::Beta => (a.beta22, a.beta12) = (Some(value), Some(value)),
        SweepParam::Kappa => (a.kappa1, a.kappa2) = (Some(value), Some(value)),
        SweepParam::Alpha22 => a.alpha22 = Some(value),
        SweepParam::Beta22 => a.beta22 = Some(value),
        SweepParam::Alpha12 => a.alpha12 = Some(value),
        SweepParam::Beta12 => a.beta12 = Some(value),
        SweepParam::Kappa1 => a.kappa1 = Some(value),
        SweepParam::Kappa2 => a.kappa2 = Some(value),
        SweepParam::MassRatio => a.mass_ratio = Some(value),
        SweepParam::SizeRatio => a.size_ratio = Some(value),
        SweepParam::Concentration => {}
    }
    if law == Some(MassLaw::EqualDensity) {
        let s = a.size_ratio.unwrap_or(base.size_ratio());
        let dim = a.section().dimension_over(base.dimension, "--")?;
        a.mass_ratio = Some(crate::io::format::exact_power(
            s,
            dim.equal_density_exponent(),
        ));
    }
    a.resolve_over(base)
}

/// The problem at one value of the varied parameter over `fixed`, the problem already resolved
/// from the scene and every fixed flag (e.g. the sweep's first point): the varied fields are
/// replaced, the mass law applied, and the result validated. Equivalent to [`problem_at`]
/// (tested) without re-resolving the flags at every point.
pub fn vary(
    fixed: &ImpurityProblem,
    param: SweepParam,
    value: f64,
    law: Option<MassLaw>,
) -> Result<ImpurityProblem> {
    let (mut a22, mut b22) = (fixed.pair22.alpha, fixed.pair22.beta);
    let (mut a12, mut b12) = (fixed.pair12.alpha, fixed.pair12.beta);
    let (mut k1, mut k2) = (fixed.impurity.kappa, fixed.host.kappa);
    let (mut mu, mut size) = (fixed.mass_ratio(), fixed.size_ratio());
    match param {
        SweepParam::Alpha => (a22, a12) = (value, value),
        SweepParam::Beta => (b22, b12) = (value, value),
        SweepParam::Kappa => (k1, k2) = (value, value),
        SweepParam::Alpha22 => a22 = value,
        SweepParam::Beta22 => b22 = value,
        SweepParam::Alpha12 => a12 = value,
        SweepParam::Beta12 => b12 = value,
        SweepParam::Kappa1 => k1 = value,
        SweepParam::Kappa2 => k2 = value,
        SweepParam::MassRatio => mu = value,
        SweepParam::SizeRatio => size = value,
        SweepParam::Concentration => {}
    }
    if law == Some(MassLaw::EqualDensity) {
        mu = crate::io::format::exact_power(size, fixed.dimension.equal_density_exponent());
    }
    // `ImpurityParams::build` validates every parameter; those equal (bit for bit) to the
    // fixed problem's are valid already and build to the same fields, so only the parts that
    // changed are rebuilt, by the same constructors in build's order (the same problem, or
    // the same first error)
    use crate::model::{PairCoefficients, Species};
    let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
    let d = fixed.dimension;
    let (h, i) = (&fixed.host, &fixed.impurity);
    if !(same(mu, i.mass) && same(size, i.sigma)) {
        crate::error::check_positive("mass-ratio", mu)?;
        crate::error::check_positive("size-ratio", size)?;
    }
    let host = if same(k2, h.kappa) {
        *h
    } else {
        Species::new_in(d, "2", 1.0, 1.0, k2)?
    };
    let impurity = if same(mu, i.mass) && same(size, i.sigma) && same(k1, i.kappa) {
        *i
    } else {
        Species::new_in(d, "1", mu, size, k1)?
    };
    let pair = |label: &str, old: &PairCoefficients, a: f64, b: f64| {
        if same(a, old.alpha) && same(b, old.beta) {
            Ok(*old)
        } else {
            PairCoefficients::new(label, a, b)
        }
    };
    Ok(ImpurityProblem {
        host,
        impurity,
        pair22: pair("22", &fixed.pair22, a22, b22)?,
        pair12: pair("12", &fixed.pair12, a12, b12)?,
        dimension: d,
    })
}

/// The values of the varied parameter.
pub fn sweep_values(from: f64, to: f64, points: u64, log: bool) -> Result<impl Fn(u64) -> f64> {
    for (name, v) in [("--from", from), ("--to", to)] {
        if !v.is_finite() {
            return Err(Error::invalid(name, v, "a finite number"));
        }
        if log && v <= 0.0 {
            return Err(Error::invalid(name, v, "> 0 with --log"));
        }
    }
    if points == 0 || points > 1_000_000_000 {
        return Err(Error::invalid("--points", points, "[1, 1e9]"));
    }
    if points == 1 && from != to {
        return Err(Error::invalid(
            "--points",
            points,
            ">= 2 when --from != --to",
        ));
    }
    let n1 = points.max(2) - 1;
    // the ends' decimals derived once, not at every point
    let grid = crate::io::decimal::LinearGrid::new(from, to, n1);
    let decades = (from.log10(), to.log10());
    Ok(move |k: u64| {
        if points == 1 || k == 0 {
            from
        } else if k == n1 {
            to
        } else if log {
            let f = k as f64 / n1 as f64;
            let x = (from.ln() + f * (to.ln() - from.ln())).exp();
            log_decade(decades, k, n1, x).unwrap_or_else(|| near_decimal(x))
        } else {
            grid.point(k)
        }
    })
}

/// The power of ten that point `k` of `n1` of a logarithmic grid is, when it is one: its
/// exponent (log10 of the ends interpolated, exact for decade ends) within rounding of an
/// integer j, and `x` (the grid's `exp` value) within 1e-12 of 10^j. `exp` of the interpolated
/// natural log is off by ~|ln x| ulp, more than [`near_decimal`]'s 8 ulp on wide grids:
/// `--from 1e-4 --to 1e4 --points 9 --log` gave 10.000000000000028. Other points: `None`
/// (and the grid's value unchanged).
fn log_decade((lf, lt): (f64, f64), k: u64, n1: u64, x: f64) -> Option<f64> {
    let e = (lf * (n1 - k) as f64 + lt * k as f64) / n1 as f64;
    let j = e.round();
    let tol = 64.0 * f64::EPSILON * lf.abs().max(lt.abs()).max(1.0);
    if (e - j).abs() > tol {
        return None;
    }
    let y: f64 = format!("1e{}", j as i32).parse().ok()?;
    (y.is_finite() && y > 0.0 && (x / y - 1.0).abs() <= 1e-12).then_some(y)
}

/// A logarithmic grid point `x` (from `exp`, a few ulp off) snapped to the decimal of 12
/// significant digits it lies within 8 ulp of, if any: a decade grid gives 0.1, 1, 10 instead
/// of 0.10000000000000006, 1.0000000000000009, 10.00000000000001. Other points are `x`.
fn near_decimal(x: f64) -> f64 {
    const DIGITS: i32 = 12;
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    // x = n 10^shift with n < 10^12 an integer, the power exact (|shift| <= 22)
    let shift = x.log10().floor() as i32 + 1 - DIGITS;
    if !(-22..=22).contains(&shift) {
        return x;
    }
    let p = 10f64.powi(shift.abs());
    let y = if shift >= 0 {
        (x / p).round() * p
    } else {
        (x * p).round() / p
    };
    if (y - x).abs() <= 8.0 * f64::EPSILON * x {
        y
    } else {
        x
    }
}

/// The name of the varied column (`alpha`, `varied_size_ratio`, ...).
pub fn varied_column(vary: SweepParam) -> String {
    let name = flag_name(vary).replace('-', "_");
    if matches!(
        vary,
        SweepParam::MassRatio | SweepParam::SizeRatio | SweepParam::Concentration
    ) {
        format!("varied_{name}")
    } else {
        name
    }
}

/// The CSV fields after the varied value (without newline); empty where a value does not exist.
pub fn csv_row(out: &mut String, p: &ImpurityProblem) {
    push_cells(out, &cells(p));
}

/// The fields of [`csv_row`]: mass_ratio, size_ratio, theta, zeta, tau_tr, tau_rot, status.
pub fn cells(p: &ImpurityProblem) -> Cells {
    cells_with_host(p, host_hcs(p))
}

/// The fields of [`cells`] with the host's state given (`host_hcs(p)`: a sweep whose varied
/// parameter leaves the host unchanged solves it once).
pub fn cells_with_host(p: &ImpurityProblem, host: crate::theory::HostState) -> Cells {
    let h = impurity_hcs_with_host(p, host);
    let mut c = Cells::new();
    c.push(Cell::Num(Some(p.mass_ratio())));
    c.push(Cell::Num(Some(p.size_ratio())));
    c.push(Cell::Num(host.theta()));
    c.push(Cell::Num(Some(crate::hcs_report::shown_zeta_in(
        p.dimension,
        host.zeta(),
    ))));
    c.push(Cell::Num(h.tau_tr()));
    c.push(Cell::Num(h.tau_rot()));
    c.push(Cell::Text(row_status(&h)));
    c
}

/// The `status` column: `hcs`; `rotation_decoupled` when beta12 = -1 leaves the impurity's
/// rotation without an HCS value but translation has one (`tau_tr` given, `tau_rot` empty;
/// e.g. smooth spheres, `--beta -1`); else `no_hcs`.
pub fn row_status(h: &crate::theory::ImpurityHcs) -> &'static str {
    if crate::hcs_report::translational_only(h) {
        "rotation_decoupled"
    } else {
        h.status()
    }
}

/// The CSV fields of the mixture at x1 (derivations/mixture.md): the tracer's columns, then
/// `theta1` (T1rot/T1tr) and `concentration`; `theta` and `zeta` are the mixture's.
pub fn mixture_csv_row(
    out: &mut String,
    p: &ImpurityProblem,
    pair11: Option<crate::model::PairCoefficients>,
    x1: f64,
) {
    push_cells(out, &mixture_cells(p, pair11, x1));
}

/// The fields of [`mixture_csv_row`] (an invalid mixture: empty numbers, status `invalid`).
pub fn mixture_cells(
    p: &ImpurityProblem,
    pair11: Option<crate::model::PairCoefficients>,
    x1: f64,
) -> Cells {
    let Ok(m) = crate::model::MixtureProblem::new(*p, pair11, x1) else {
        return invalid_cells(Mode::Mixture);
    };
    let h = crate::theory::mixture::mixture_hcs(&m);
    let b = h.physical_branch();
    let mut c = Cells::new();
    c.push(Cell::Num(Some(p.mass_ratio())));
    c.push(Cell::Num(Some(p.size_ratio())));
    c.push(Cell::Num(b.map(|b| b.theta)));
    c.push(Cell::Num(b.map(|b| {
        crate::io::format::zero_below_roundoff(b.zeta, crate::hcs_report::mixture_zeta_scale(&m))
    })));
    c.push(Cell::Num(b.map(|b| b.tau_tr)));
    c.push(Cell::Num(b.map(|b| b.tau_rot)));
    c.push(Cell::Text(h.status()));
    c.push(Cell::Num(b.map(|b| b.theta1)));
    c.push(Cell::Num(Some(x1)));
    c
}

/// Which theory a sweep's rows come from (and so its columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The Maxwellian theory of the tracer.
    Tracer,
    /// The binary mixture's Maxwellian theory.
    Mixture,
    /// The Sonine theory of the tracer.
    Sonine,
    /// The Galerkin theory of the tracer, with each point's certificate
    /// (derivations/galerkin.md §6).
    Galerkin,
}

/// The columns after the varied one, and whether each holds words (else numbers).
pub fn columns(mode: Mode) -> Vec<(&'static str, bool)> {
    let mut c: Vec<(&str, bool)> = [
        "mass_ratio",
        "size_ratio",
        "theta",
        "zeta",
        "tau_tr",
        "tau_rot",
    ]
    .map(|n| (n, false))
    .to_vec();
    c.push(("status", true));
    match mode {
        Mode::Tracer => {}
        Mode::Mixture => c.extend([("theta1", false), ("concentration", false)]),
        Mode::Sonine => {
            for n in [
                "host_a20", "host_a02", "host_a11", "host_b", "a20", "a02", "a11", "b",
            ] {
                c.push((n, false));
            }
            c.extend([("host_status", true), ("trust", true)]);
        }
        Mode::Galerkin => c.extend([
            ("galerkin_status", true),
            ("galerkin_change", false),
            ("galerkin_change_in", true),
        ]),
    }
    c
}

/// Extra CSV columns of `--theory galerkin`.
const GALERKIN_COLUMNS: &str = ",galerkin_status,galerkin_change,galerkin_change_in";

/// The Galerkin theory of a sweep: the ladder of resolutions and the host solved once at the
/// sweep's first point (used by every point with that host; derivations/galerkin.md §6).
pub struct GalerkinSweep {
    ladder: [crate::theory::galerkin::Resolution; 2],
    hosts: crate::theory::galerkin::HostLadder,
}

impl GalerkinSweep {
    /// The ladder of `--galerkin-*` and the host of `base`.
    pub fn new(base: &ImpurityProblem, t: &crate::cli::theory::TheoryArgs) -> Result<Self> {
        let ladder = crate::cli::galerkin::resolutions(t)?;
        Ok(GalerkinSweep {
            ladder,
            hosts: crate::theory::galerkin::HostLadder::solve(base, &ladder)?,
        })
    }

    /// A line block on the sweep's host ladder (galerkin.md §16): each point on its own host
    /// ladder if its host differs from the first point's, its references started from the
    /// points before it in the block (eq. 16.2).
    pub fn line(&self) -> crate::theory::galerkin::convergence::GalerkinLine<'_> {
        crate::theory::galerkin::convergence::GalerkinLine::new(&self.ladder, Some(&self.hosts))
    }
}

/// The Galerkin fields: the tracer's columns at the finest rung (status `hcs` or `no_hcs`),
/// then `galerkin_status` (converged / not_converged / failed, eq. 6.1) and `galerkin_change`
/// (the certificate's last relative change, empty if it could not be formed) and
/// `galerkin_change_in` (the quantity that change is of, hcs --json's `largest_change_in`;
/// empty likewise).
pub fn galerkin_cells(p: &ImpurityProblem, g: &crate::theory::galerkin::GalerkinPoint) -> Cells {
    use crate::theory::galerkin::PointStatus;
    let f = g.finest();
    let status = g.status();
    let mut c = Cells::new();
    c.push(Cell::Num(Some(p.mass_ratio())));
    c.push(Cell::Num(Some(p.size_ratio())));
    c.push(Cell::Num(f.theta));
    c.push(Cell::Num(f.zeta));
    c.push(Cell::Num(f.tau_tr));
    c.push(Cell::Num(f.tau_rot));
    c.push(Cell::Text(if status == PointStatus::Failed {
        "no_hcs"
    } else {
        "hcs"
    }));
    c.push(Cell::Text(status.as_str()));
    c.push(Cell::Num(g.change()));
    c.push(Cell::Text(g.changed_most().unwrap_or("")));
    c
}

/// The fields of a point outside the parameters' ranges: status `invalid`, the rest empty.
pub fn invalid_cells(mode: Mode) -> Cells {
    columns(mode)
        .iter()
        .map(|&(name, text)| match (name, text) {
            ("status", _) => Cell::Text("invalid"),
            (_, true) => Cell::Text(""),
            _ => Cell::Num(None),
        })
        .collect()
}

/// Rows a tracer sweep continues the physical branch along (derivations/impurity-hcs.md §8):
/// blocks of this many rows from row 0, each block's first row by the full route; the
/// parallel tasks of [`chunking`] are such blocks.
pub const CONTINUATION_BLOCK: u64 = 1024;

/// Blocks of [`CONTINUATION_BLOCK`] rows [`Plan::tracer_rows_lanes`] advances in lockstep
/// (impurity-hcs.md §8.27); a tracer sweep's parallel tasks are groups of this many blocks.
pub const LANES: usize = 4;

/// One row of a tracer sweep: the varied value, the numbers after it (`None`: an empty
/// field) and the status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TracerRow {
    /// The varied parameter's value.
    pub value: f64,
    /// mass_ratio, size_ratio, theta, zeta, tau_tr, tau_rot.
    pub fields: [Option<f64>; 6],
    /// hcs, no_hcs, rotation_decoupled or invalid.
    pub status: &'static str,
    /// Whether the row was continued from the row before it (impurity-hcs.md §8), else
    /// solved by the full route.
    pub continued: bool,
}

impl TracerRow {
    /// The row of `p` (valid) with the host's state and the impurity's ratios and status.
    #[inline(always)]
    fn of(
        p: &ImpurityProblem,
        host: crate::theory::HostState,
        tau_tr: Option<f64>,
        tau_rot: Option<f64>,
        status: &'static str,
        value: f64,
    ) -> TracerRow {
        TracerRow {
            value,
            fields: [
                Some(p.mass_ratio()),
                Some(p.size_ratio()),
                host.theta(),
                Some(crate::hcs_report::shown_zeta_in(p.dimension, host.zeta())),
                tau_tr,
                tau_rot,
            ],
            status,
            continued: false,
        }
    }

    /// A point outside the parameters' ranges.
    fn invalid(value: f64) -> TracerRow {
        TracerRow {
            value,
            fields: [None; 6],
            status: "invalid",
            continued: false,
        }
    }

    /// The numbers, NaN for an empty field (the Python module's columns).
    pub fn nums(&self) -> [f64; 6] {
        self.fields.map(|x| x.unwrap_or(f64::NAN))
    }

    /// The [`Cells`] of [`cells_with_host`] (`Err(())` for an invalid point).
    fn cells(&self) -> std::result::Result<Cells, ()> {
        if self.status == "invalid" {
            return Err(());
        }
        let mut c: Cells = self.fields.iter().map(|&x| Cell::Num(x)).collect();
        c.push(Cell::Text(self.status));
        Ok(c)
    }

    /// Append the CSV row (with its newline), as [`Plan::csv_row`] writes it.
    fn push_csv(&self, s: &mut String) {
        match self.cells() {
            Ok(c) => {
                s.push_str(ryu::Buffer::new().format(self.value));
                push_cells(s, &c);
            }
            Err(()) => {
                let _ = write!(s, "{}", self.value);
                push_cells(s, &invalid_cells(Mode::Tracer));
            }
        }
        s.push('\n');
    }
}

/// Whether the CPU has the features [`Plan::tracer_rows`]'s x86-64-v3 version is compiled for
/// (std caches the detection: after the first call an atomic load and tests of its bits).
#[cfg(target_arch = "x86_64")]
fn x86_64_v3() -> bool {
    is_x86_feature_detected!("avx")
        && is_x86_feature_detected!("avx2")
        && is_x86_feature_detected!("bmi1")
        && is_x86_feature_detected!("bmi2")
        && is_x86_feature_detected!("fma")
        && is_x86_feature_detected!("lzcnt")
        && is_x86_feature_detected!("popcnt")
        && is_x86_feature_detected!("sse3")
        && is_x86_feature_detected!("ssse3")
        && is_x86_feature_detected!("sse4.1")
        && is_x86_feature_detected!("sse4.2")
}

/// A sweep resolved for evaluation: the values of the varied parameter and the rows' theory
/// (shared by the CSV of `roughgas sweep` and the Python module's `roughgas.sweep`).
pub struct Plan {
    values: Box<dyn Fn(u64) -> f64 + Send + Sync>,
    base: ImpurityProblem,
    vary: SweepParam,
    mass_law: Option<MassLaw>,
    mixture_x1: Option<f64>,
    pair11: Option<crate::model::PairCoefficients>,
    cache: Option<crate::theory::sonine::SweepCache>,
    /// The host's Maxwellian HCS when the varied parameter leaves it unchanged (solved once).
    host: Option<crate::theory::HostState>,
    galerkin: Option<GalerkinSweep>,
    /// The theory of the rows (and so the columns).
    pub mode: Mode,
    /// Number of points.
    pub points: u64,
}

impl Plan {
    /// The plan of `args` (resolved, see [`prepare`]) over `scene`'s problem.
    pub fn new(args: &SweepArgs, scene: &ImpurityProblem) -> Result<Plan> {
        let values = sweep_values(args.from, args.to, args.points, args.log)?;
        let base = problem_at(scene, &args.physics, args.vary, args.from, args.mass_law)?;
        let sonine = is_sonine(args);
        let level: crate::theory::sonine::Level = sonine_level(args).into();
        let pair11 = args.mixture.pair11(&base)?;
        let mixture_x1 = match args.vary {
            SweepParam::Concentration => None,
            _ => args.mixture.concentration,
        };
        let mixture = args.vary == SweepParam::Concentration || mixture_x1.is_some();
        let galerkin = if is_galerkin(args) {
            Some(GalerkinSweep::new(&base, &args.theory)?)
        } else {
            None
        };
        // sonine.md §9: the host and the pair's table derived once when the varied parameter
        // leaves them unchanged, the pair's table symbolic in the mass ratio when the mass changes
        let cache = sonine.then(|| {
            crate::theory::sonine::SweepCache::new(
                &base,
                level,
                host_fixed(args.vary),
                pair12_fixed(args.vary, args.mass_law.is_some()),
                args.mass_law.is_some() || args.vary == SweepParam::MassRatio,
            )
        });
        let tracer = !sonine && !mixture;
        let host = (tracer && host_fixed(args.vary)).then(|| host_hcs(&base));
        Ok(Plan {
            host,
            values: Box::new(values),
            base,
            vary: args.vary,
            mass_law: args.mass_law,
            mixture_x1,
            pair11,
            cache,
            mode: if galerkin.is_some() {
                Mode::Galerkin
            } else if sonine {
                Mode::Sonine
            } else if mixture {
                Mode::Mixture
            } else {
                Mode::Tracer
            },
            points: args.points,
            galerkin,
        })
    }

    /// The first point's problem (the scene with every fixed flag).
    pub fn base(&self) -> &ImpurityProblem {
        &self.base
    }

    /// Points `lo..hi`, each as [`Plan::point`]. A Galerkin sweep solves its points as a line
    /// in blocks of `LINE_BLOCK` counted from point 0 (galerkin.md eq. 16.1), each block from
    /// its first point: a point's numbers depend on its block only, not on `lo`, `hi` or the
    /// number of threads.
    pub fn points(&self, lo: u64, hi: u64) -> Vec<(f64, std::result::Result<Cells, ()>)> {
        if self.mode == Mode::Tracer {
            // one pass along the blocks (a row alone would replay its block)
            let mut out = Vec::with_capacity((hi - lo) as usize);
            self.tracer_rows(lo, hi, |_, row| out.push((row.value, row.cells())));
            return out;
        }
        let Some(g) = &self.galerkin else {
            return (lo..hi).map(|k| self.point(k)).collect();
        };
        let block = crate::theory::galerkin::convergence::LINE_BLOCK as u64;
        let mut out = Vec::with_capacity((hi - lo) as usize);
        let mut k = lo - lo % block;
        while k < hi {
            let mut line = g.line();
            for j in k..(k + block).min(hi) {
                let v = (self.values)(j);
                // an invalid point is skipped: the block goes on from the points before it
                let cells = match vary(&self.base, self.vary, v, self.mass_law) {
                    Ok(p) => line
                        .point(&p)
                        .map(|g| galerkin_cells(&p, &g))
                        .map_err(|_| ()),
                    Err(_) => Err(()),
                };
                if j >= lo {
                    out.push((v, cells));
                }
            }
            k += block;
        }
        out
    }

    /// Point `k`: the varied value, and its fields (`Err(())`: outside the ranges, `invalid`).
    /// A Galerkin point is solved in its line block ([`Plan::points`]).
    pub fn point(&self, k: u64) -> (f64, std::result::Result<Cells, ()>) {
        if self.galerkin.is_some() {
            return self.points(k, k + 1).remove(0);
        }
        let v = (self.values)(k);
        let cells = match vary(&self.base, self.vary, v, self.mass_law) {
            Ok(p) => Ok(if let Some(cache) = &self.cache {
                sonine_cells(&p, &cache.point(&p))
            } else if self.mode == Mode::Mixture {
                let x1 = match self.vary {
                    SweepParam::Concentration => v,
                    _ => self.mixture_x1.unwrap_or(v),
                };
                mixture_cells(&p, self.pair11, x1)
            } else {
                return (v, self.tracer_cells(k));
            }),
            Err(_) => Err(()),
        };
        (v, cells)
    }

    /// Point `k` of a tracer sweep ([`Mode::Tracer`]) as the numbers of its row after the
    /// varied value (NaN where [`Plan::point`] has an empty field) and its status: the same
    /// values without the [`Cells`] (the Python module's columns). `None` in another mode.
    /// The row of [`Plan::tracer_rows`] (its block replayed from the block's first row).
    pub fn tracer_row(&self, k: u64) -> Option<(f64, [f64; 6], &'static str)> {
        if self.mode != Mode::Tracer {
            return None;
        }
        let mut out = None;
        self.tracer_rows(k - k % CONTINUATION_BLOCK, k + 1, |j, row| {
            if j == k {
                out = Some((row.value, row.nums(), row.status));
            }
        });
        out
    }

    /// The problem of a tracer row at the varied value `v`: [`vary`]'s (the same problem, or
    /// `None` where it errs), without its general rebuild when only the impurity's mass and
    /// size move (`--vary size-ratio` or `mass-ratio`, impurity-hcs.md eq. 8.15): then `vary`
    /// validates both as finite and > 0 and rebuilds the impurity with the fixed problem's
    /// (valid) kappa, so a finite positive pair gives the fixed problem with that impurity;
    /// anything else goes through `vary`.
    #[inline(always)]
    fn row_problem(&self, v: f64) -> Option<ImpurityProblem> {
        let b = &self.base;
        let (mu, size) = match self.vary {
            SweepParam::SizeRatio => (b.mass_ratio(), v),
            SweepParam::MassRatio => (v, b.size_ratio()),
            _ => return vary(b, self.vary, v, self.mass_law).ok(),
        };
        let mu = if self.mass_law == Some(MassLaw::EqualDensity) {
            crate::io::format::exact_power(size, b.dimension.equal_density_exponent())
        } else {
            mu
        };
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !(ok(mu) && ok(size)) {
            return vary(b, self.vary, v, self.mass_law).ok();
        }
        Some(ImpurityProblem {
            impurity: crate::model::Species {
                mass: mu,
                sigma: size,
                kappa: b.impurity.kappa,
            },
            ..*b
        })
    }

    /// Rows `lo..hi` of a tracer sweep ([`Mode::Tracer`]), each given to `emit` with its index.
    /// Each row continues the physical branch of the row before it in its block of
    /// [`CONTINUATION_BLOCK`] rows (derivations/impurity-hcs.md §8), a block's first row and
    /// any row not certified by the full route: a row's numbers depend on the plan and its
    /// index only (`lo` is rounded down to its block's start, the rows before `lo` computed
    /// and not emitted), never on threads or chunks.
    ///
    /// The kernel is compiled twice, for baseline x86-64 and for x86-64-v3 (AVX2, BMI, FMA,
    /// SSE4.1's `roundsd`), and the second runs where the CPU has them, detected at run time
    /// (impurity-hcs.md eq. 8.26): the same floating-point operations in the same order
    /// (Rust never fuses `a * b + c`; `mul_add` is the correctly rounded fma either way), so
    /// the same rows bit for bit.
    pub fn tracer_rows(&self, lo: u64, hi: u64, emit: impl FnMut(u64, &TracerRow)) {
        #[cfg(target_arch = "x86_64")]
        if x86_64_v3() {
            // SAFETY: the CPU has every feature `tracer_rows_v3` is compiled for
            return unsafe { self.tracer_rows_v3(lo, hi, emit) };
        }
        self.tracer_rows_body(lo, hi, emit)
    }

    /// [`Plan::tracer_rows`] compiled for x86-64-v3 (eq. 8.26).
    ///
    /// # Safety
    /// The CPU must have the features enabled here ([`x86_64_v3`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,avx2,bmi1,bmi2,fma,lzcnt,popcnt,sse3,ssse3,sse4.1,sse4.2")]
    unsafe fn tracer_rows_v3(&self, lo: u64, hi: u64, emit: impl FnMut(u64, &TracerRow)) {
        self.tracer_rows_body(lo, hi, emit)
    }

    /// The body of [`Plan::tracer_rows`], inlined into each of its versions with the hot
    /// kernel it calls (`continued_hcs` and its stages are `#[inline(always)]`).
    #[inline(always)]
    fn tracer_rows_body(&self, lo: u64, hi: u64, mut emit: impl FnMut(u64, &TracerRow)) {
        use crate::theory::continuation::{continued_hcs, Continued, Trail};
        let mut trail = Trail::default();
        for k in lo - lo % CONTINUATION_BLOCK..hi {
            if k % CONTINUATION_BLOCK == 0 {
                trail.clear();
            }
            let v = (self.values)(k);
            let Some(p) = self.row_problem(v) else {
                trail.clear();
                if k >= lo {
                    emit(k, &TracerRow::invalid(v));
                }
                continue;
            };
            let host = self.host.unwrap_or_else(|| host_hcs(&p));
            // a `match`, not `and_then`: a closure would be a function of its own, outside
            // the version being compiled (eq. 8.26)
            let fast = match trail.start() {
                Some(c) => continued_hcs(&p, host, c),
                None => None,
            };
            let row = if let Some(c) = fast {
                trail.continued(c);
                TracerRow {
                    continued: true,
                    ..TracerRow::of(&p, host, Some(c.tau_tr), Some(c.tau_rot), "hcs", v)
                }
            } else {
                let h = impurity_hcs_with_host(&p, host);
                trail.full(Continued::from_full(&h));
                TracerRow::of(&p, host, h.tau_tr(), h.tau_rot(), row_status(&h), v)
            };
            if k >= lo {
                emit(k, &row);
            }
        }
    }

    /// Rows `lo..hi` of a tracer sweep as [`Plan::tracer_rows`] computes them, bit for bit,
    /// with [`LANES`] blocks of [`CONTINUATION_BLOCK`] rows advanced in lockstep (blocks from
    /// `lo`'s block start, in groups of [`LANES`]): row i of the group's blocks goes through
    /// the continued kernel as one structure of arrays (`continuation_lanes`,
    /// derivations/impurity-hcs.md §8.27); a lane it rejects (by the scalar kernel's own test
    /// on the same numbers) goes to the full route, one it does not follow (complex other
    /// roots) through the scalar kernel
    /// ([`continued_hcs`](crate::theory::continuation::continued_hcs)) first. `emit` gets each
    /// block's rows in order, but the group's blocks interleaved (row i of every block of the
    /// group before row i + 1 of any).
    pub fn tracer_rows_lanes(&self, lo: u64, hi: u64, emit: impl FnMut(u64, &TracerRow)) {
        #[cfg(target_arch = "x86_64")]
        if x86_64_v3() {
            // SAFETY: the CPU has every feature `tracer_rows_lanes_v3` is compiled for
            return unsafe { self.tracer_rows_lanes_v3(lo, hi, emit) };
        }
        self.tracer_rows_lanes_body(lo, hi, emit)
    }

    /// [`Plan::tracer_rows_lanes`] compiled for x86-64-v3 (eq. 8.26).
    ///
    /// # Safety
    /// The CPU must have the features enabled here ([`x86_64_v3`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,avx2,bmi1,bmi2,fma,lzcnt,popcnt,sse3,ssse3,sse4.1,sse4.2")]
    unsafe fn tracer_rows_lanes_v3(&self, lo: u64, hi: u64, emit: impl FnMut(u64, &TracerRow)) {
        self.tracer_rows_lanes_body(lo, hi, emit)
    }

    /// The body of [`Plan::tracer_rows_lanes`] (inlined into each version, eq. 8.26).
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane l of several per-lane arrays
    fn tracer_rows_lanes_body(&self, lo: u64, hi: u64, mut emit: impl FnMut(u64, &TracerRow)) {
        use crate::theory::continuation::{continued_hcs, Continued, Trail};
        use crate::theory::continuation_lanes::{continued_lanes, LaneRows};
        use crate::theory::impurity::in_verified_range;
        use crate::theory::quartic::impurity_rates;
        use crate::theory::HostState;
        use crate::util::lanes::M4;
        const B: u64 = CONTINUATION_BLOCK;
        // what a lane's row is this round
        const PAST: u8 = 0; // past its block's end (or hi)
        const INVALID: u8 = 1;
        const FULL: u8 = 2; // the full route (no start, or continued_hcs's first tests fail)
        const LANE: u8 = 3; // through the lanes' kernel
        let mut g = lo - lo % B;
        while g < hi {
            let mut trails = [Trail::default(); LANES];
            let starts: [u64; LANES] = std::array::from_fn(|l| g + l as u64 * B);
            let ends: [u64; LANES] = std::array::from_fn(|l| (starts[l] + B).min(hi));
            let mut ps = [self.base; LANES];
            let mut hosts = [crate::theory::HostState::RotationDecoupled { zeta: 0.0 }; LANES];
            let mut vs = [0.0; LANES];
            let mut from = [Continued {
                tau_tr: 1.0,
                tau_rot: 1.0,
                spare: 1.0,
            }; LANES];
            let mut rows = LaneRows::new();
            for i in 0..B {
                let mut kinds = [PAST; LANES];
                let mut live = M4::splat(false);
                for l in 0..LANES {
                    let k = starts[l] + i;
                    if k >= ends[l] {
                        continue;
                    }
                    let v = (self.values)(k);
                    vs[l] = v;
                    let Some(p) = self.row_problem(v) else {
                        trails[l].clear();
                        kinds[l] = INVALID;
                        continue;
                    };
                    let host = self.host.unwrap_or_else(|| host_hcs(&p));
                    kinds[l] = FULL;
                    // `continued_hcs`'s first tests, then its kernel in the lanes (the rate
                    // forms of spheres formed there too)
                    if let (Some(s), HostState::Hcs(h)) = (trails[l].start(), host) {
                        if in_verified_range(&p) {
                            if p.dimension == crate::model::Dimension::Three {
                                let sp = (&p.impurity, &p.host, &p.pair12);
                                rows.set_species(l, sp, h.theta, h.zeta, s);
                            } else {
                                let r12 = impurity_rates(&p);
                                rows.set(l, &r12, p.mass_ratio(), h.theta, h.zeta, s);
                            }
                            from[l] = s;
                            live.set(l, true);
                            kinds[l] = LANE;
                        }
                    }
                    ps[l] = p;
                    hosts[l] = host;
                }
                let (ok, redo, fast) = if live.any() {
                    continued_lanes(&mut rows, live)
                } else {
                    (live, live, from)
                };
                for l in 0..LANES {
                    let k = starts[l] + i;
                    let (p, host, v) = (&ps[l], hosts[l], vs[l]);
                    let c = match kinds[l] {
                        PAST => continue,
                        INVALID => {
                            if k >= lo {
                                emit(k, &TracerRow::invalid(v));
                            }
                            continue;
                        }
                        LANE if ok.get(l) => Some(fast[l]),
                        LANE if redo.get(l) => continued_hcs(p, host, from[l]),
                        _ => None,
                    };
                    let row = if let Some(c) = c {
                        trails[l].continued(c);
                        TracerRow {
                            continued: true,
                            ..TracerRow::of(p, host, Some(c.tau_tr), Some(c.tau_rot), "hcs", v)
                        }
                    } else {
                        let h = impurity_hcs_with_host(p, host);
                        trails[l].full(Continued::from_full(&h));
                        TracerRow::of(p, host, h.tau_tr(), h.tau_rot(), row_status(&h), v)
                    };
                    if k >= lo {
                        emit(k, &row);
                    }
                }
            }
            g += LANES as u64 * B;
        }
    }

    /// Point `k` of a tracer sweep by the full route alone (every row solved on its own,
    /// [`impurity_hcs_with_host`]): what [`Plan::tracer_rows`] agrees with (tests, §8).
    pub fn full_tracer_row(&self, k: u64) -> Option<TracerRow> {
        if self.mode != Mode::Tracer {
            return None;
        }
        let v = (self.values)(k);
        let Ok(p) = vary(&self.base, self.vary, v, self.mass_law) else {
            return Some(TracerRow::invalid(v));
        };
        let host = self.host.unwrap_or_else(|| host_hcs(&p));
        let h = impurity_hcs_with_host(&p, host);
        Some(TracerRow::of(
            &p,
            host,
            h.tau_tr(),
            h.tau_rot(),
            row_status(&h),
            v,
        ))
    }

    /// Append the CSV rows of points `lo..hi` (each with its newline) to `s`: a tracer sweep's
    /// by [`Plan::tracer_rows`], a Galerkin sweep's by [`Plan::points`] (line blocks), the
    /// others point by point.
    pub fn csv_rows(&self, s: &mut String, lo: u64, hi: u64) {
        if self.mode == Mode::Tracer {
            // a group of LANES blocks at a time, its blocks' rows in order (eq. 8.27)
            const B: u64 = CONTINUATION_BLOCK;
            let mut g = lo - lo % B;
            while g < hi {
                let end = (g + LANES as u64 * B).min(hi);
                let mut rest: [String; LANES - 1] = Default::default();
                self.tracer_rows_lanes(g.max(lo), end, |k, row| match ((k - g) / B) as usize {
                    0 => row.push_csv(s),
                    l => row.push_csv(&mut rest[l - 1]),
                });
                for part in &rest {
                    s.push_str(part);
                }
                g = end;
            }
            return;
        }
        if self.galerkin.is_none() {
            return (lo..hi).for_each(|k| self.csv_row(s, k));
        }
        for point in self.points(lo, hi) {
            self.push_row(s, point);
        }
    }

    /// The cells of tracer row `k` (that of [`Plan::tracer_rows`]).
    fn tracer_cells(&self, k: u64) -> std::result::Result<Cells, ()> {
        let mut out = Err(());
        self.tracer_rows(k - k % CONTINUATION_BLOCK, k + 1, |j, row| {
            if j == k {
                out = row.cells();
            }
        });
        out
    }

    /// Append point `k`'s CSV row (with its newline) to `s`.
    pub fn csv_row(&self, s: &mut String, k: u64) {
        self.push_row(s, self.point(k));
    }

    /// Append one point's CSV row (with its newline) to `s`.
    fn push_row(&self, s: &mut String, point: (f64, std::result::Result<Cells, ()>)) {
        match point {
            (v, Ok(c)) => {
                s.push_str(ryu::Buffer::new().format(v));
                push_cells(s, &c);
            }
            (v, Err(())) => {
                let _ = write!(s, "{v}");
                push_cells(s, &invalid_cells(self.mode));
            }
        }
        s.push('\n');
    }
}

/// Run `roughgas sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let (eff, scene) = prepare(args)?;
    crate::interrupt::install();
    let whole = match &eff.out {
        Some(path) => {
            let mut f = AtomicFile::create(path)?;
            let whole =
                write_sweep(&eff, &scene.problem, &mut f).map_err(|e| Error::io(path, e))?;
            f.commit()?;
            whole
        }
        None => {
            let mut w = std::io::BufWriter::with_capacity(1 << 20, std::io::stdout().lock());
            match write_sweep(&eff, &scene.problem, &mut w)
                .and_then(|whole| w.flush().map(|_| whole))
            {
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => return Ok(()),
                r => r.map_err(|e| Error::io("stdout", e))?,
            }
        }
    };
    if whole {
        super::whole_despite_late_signal("every point was written: the CSV is complete");
    }
    Ok(())
}

/// The sweep's arguments with the scene's mixture keys and `[theory]` folded in, and the
/// scene, every flag validated (nothing is written yet): the input of [`Plan::new`].
pub fn prepare(args: &SweepArgs) -> Result<(SweepArgs, crate::scene::Scene)> {
    // the scene is loaded once (`--scene -` reads standard input, which can be read only once);
    // its mixture keys and `[theory]` become the flags they stand for (flags win)
    let scene = crate::scene::load(args.physics.scene.as_deref())?;
    let mut eff = args.clone();
    if let Some(m) = scene.mixture {
        eff.mixture.alpha11 = args.mixture.alpha11.or(m.alpha11);
        eff.mixture.beta11 = args.mixture.beta11.or(m.beta11);
        if args.vary != SweepParam::Concentration {
            eff.mixture.concentration = args.mixture.concentration.or(Some(m.concentration));
        }
    }
    if is_galerkin(args) {
        crate::cli::galerkin::check_theory_args(&args.theory)?;
        eff.theory = args.theory;
    } else {
        let theory = args.theory.resolve(scene.theory)?;
        eff.theory = match theory {
            crate::theory::sonine::Theory::Maxwellian => crate::cli::theory::TheoryArgs::default(),
            crate::theory::sonine::Theory::Sonine(l) => crate::cli::theory::TheoryArgs {
                theory: Some(crate::cli::theory::TheoryKind::Sonine),
                sonine_level: Some(l.into()),
                ..Default::default()
            },
        };
    }
    check(&eff, &scene)?;
    Ok((eff, scene))
}

fn sonine_level(args: &SweepArgs) -> crate::cli::theory::LevelArg {
    args.theory.sonine_level.unwrap_or_default()
}

fn is_sonine(args: &SweepArgs) -> bool {
    args.theory.theory == Some(crate::cli::theory::TheoryKind::Sonine)
}

fn is_galerkin(args: &SweepArgs) -> bool {
    args.theory.theory == Some(crate::cli::theory::TheoryKind::Galerkin)
}

fn check(args: &SweepArgs, scene: &crate::scene::Scene) -> Result<()> {
    if args.vary == SweepParam::Concentration {
        if args.mixture.concentration.is_some() {
            return Err(Error::invalid(
                "--concentration",
                "given",
                "not together with --vary concentration (which sets it)",
            ));
        }
        for (name, v) in [("--from", args.from), ("--to", args.to)] {
            if !(v.is_finite() && v > 0.0 && v < 1.0) {
                return Err(Error::invalid(
                    format!("{name} (--vary concentration)"),
                    v,
                    "(0, 1) (open interval)",
                ));
            }
        }
    }
    if is_sonine(args)
        && (args.vary == SweepParam::Concentration || args.mixture.concentration.is_some())
    {
        return Err(Error::invalid(
            "--theory",
            "sonine",
            "maxwellian with --concentration / --vary concentration (the Sonine theory is built for the tracer limit)",
        ));
    }
    if is_galerkin(args)
        && (args.vary == SweepParam::Concentration || args.mixture.concentration.is_some())
    {
        return Err(Error::invalid(
            "--theory",
            "galerkin",
            "maxwellian with --concentration / --vary concentration (the Galerkin theory is built for the tracer limit)",
        ));
    }
    if is_galerkin(args) {
        crate::cli::galerkin::check_dimension(&args.physics.resolve_over(&scene.problem)?)?;
    }
    if args.mass_law.is_some() && args.physics.mass_ratio.is_some() {
        return Err(Error::invalid(
            "--mass-law",
            "equal-density",
            "not together with --mass-ratio",
        ));
    }
    if args.mass_law.is_some() && args.vary == SweepParam::MassRatio {
        return Err(Error::invalid(
            "--mass-law",
            "equal-density",
            "not together with --vary mass-ratio",
        ));
    }
    let _ = sweep_values(args.from, args.to, args.points, args.log)?;
    check_output_size(args.points, args.force)?;
    // every fixed flag is validated (naming it) even where the varied parameter overrides it
    {
        let base = args.physics.resolve_over(&scene.problem)?;
        args.mixture.pair11(&base)?;
        if args.vary != SweepParam::Concentration {
            args.mixture.resolve(&base)?;
        }
    }
    if let Some(flag) = overridden_flag(&args.physics, args.vary) {
        return Err(Error::invalid(
            flag,
            "given",
            format!(
                "not together with --vary {} (which sets it)",
                flag_name(args.vary)
            ),
        ));
    }
    if let Some(out) = &args.out {
        crate::io::check_output_path(out, "--out")?;
    }
    // validate both ends before writing anything (every parameter range is an interval)
    for (end, v) in [("from", args.from), ("to", args.to)] {
        problem_at(&scene.problem, &args.physics, args.vary, v, args.mass_law).map_err(
            |e| match e {
                Error::InvalidParameter {
                    name,
                    value,
                    allowed,
                } => Error::InvalidParameter {
                    name: format!("--{end} (--vary {} sets {name})", flag_name(args.vary)),
                    value,
                    allowed,
                },
                other => other,
            },
        )?;
    }
    Ok(())
}

/// The arguments that, after `--scene -` with the first point's scene, reproduce the sweep.
fn reproduce_args(args: &SweepArgs) -> Vec<String> {
    let mut buf = ryu::Buffer::new();
    let mut out: Vec<String> = vec!["--vary".into(), flag_name(args.vary).into()];
    out.push("--from".into());
    out.push(buf.format(args.from).into());
    out.push("--to".into());
    out.push(buf.format(args.to).into());
    out.push("--points".into());
    out.push(args.points.to_string());
    if args.log {
        out.push("--log".into());
    }
    if args.mass_law.is_some() {
        out.extend(["--mass-law".into(), "equal-density".into()]);
    }
    if args.force {
        out.push("--force".into());
    }
    let mut num = |flag: &str, v: Option<f64>| {
        if let Some(v) = v {
            out.push(flag.into());
            out.push(ryu::Buffer::new().format(v).into());
        }
    };
    if args.vary != SweepParam::Concentration {
        num("--concentration", args.mixture.concentration);
    }
    num("--alpha11", args.mixture.alpha11);
    num("--beta11", args.mixture.beta11);
    if is_sonine(args) {
        out.extend(["--theory".into(), "sonine".into()]);
        out.push("--sonine-level".into());
        out.push(
            clap::ValueEnum::to_possible_value(&sonine_level(args))
                .map_or_else(|| "quadratic".to_string(), |v| v.get_name().to_string()),
        );
    }
    if is_galerkin(args) {
        out.extend(crate::cli::galerkin::reproduce_args(&args.theory));
    }
    out
}

/// Points of a Sonine sweep a parallel task (a point costs ~1 ms on an equal-density line, where
/// the host is solved once, to 40-50 ms where every point solves its host, e.g. `--vary alpha`;
/// each is solved on its own: the tasks change no number), and tasks a thread in a sweep's first
/// chunk. Tasks of [`CONTINUATION_BLOCK`] points made a Sonine sweep below 1024 points one task on
/// one thread, and its 32768-point chunks kept a Ctrl-C waiting for minutes.
pub const SONINE_TASK: u64 = 4;
/// Tasks a thread in the first chunk of a Sonine sweep (see [`SONINE_TASK`]): 0.1-0.5 s of work
/// where a point solves its host; the CLI grows a chunk that took under [`CHUNK_SECONDS`] / 2 to
/// the size that takes [`CHUNK_SECONDS`].
pub const SONINE_TASKS_PER_THREAD: u64 = 4;
/// The wall time a chunk of a Sonine sweep aims at in the CLI: a Ctrl-C is answered within about
/// this, and a chunk's last task (4 points) idles the other threads for a small part of it.
pub const CHUNK_SECONDS: f64 = 0.25;

/// `(chunk, task)`: points between two looks for Ctrl-C, and points per parallel task, of a
/// sweep in `mode` on `threads` threads (the CLI's and Python's sweeps share it). The split
/// changes no number: every point is computed on its own, a Galerkin point in its line block
/// of `LINE_BLOCK` points counted from point 0 (galerkin.md eq. 16.1), one block a task and
/// one block a thread a chunk (a block costs ~0.1 s (E = 0) to ~0.5 s (E = 1)); a tracer row
/// continued within its block of [`CONTINUATION_BLOCK`] rows from row 0 (impurity-hcs.md
/// §8), whatever the chunks.
pub fn chunking(mode: Mode, threads: usize) -> (u64, u64) {
    let block = crate::theory::galerkin::convergence::LINE_BLOCK as u64;
    match mode {
        Mode::Galerkin => (block * threads.max(1) as u64, block),
        // a tracer task is a group of the lanes' blocks (eq. 8.27)
        Mode::Tracer => (1 << 15, LANES as u64 * CONTINUATION_BLOCK),
        Mode::Sonine => {
            let first = SONINE_TASK * SONINE_TASKS_PER_THREAD * threads.max(1) as u64;
            (first, SONINE_TASK)
        }
        _ => (1 << 15, CONTINUATION_BLOCK),
    }
}

/// Stream the CSV: provenance comment line, header, one row per point (parallel in chunks).
/// On Ctrl-C/SIGTERM it stops after the current chunk; the rows written are complete and a
/// last comment line `# interrupted: K of N points written` says where it stopped.
/// Returns whether every point was written (no such line).
fn write_sweep(
    args: &SweepArgs,
    scene: &ImpurityProblem,
    sink: &mut impl Write,
) -> std::io::Result<bool> {
    let plan = Plan::new(args, scene).map_err(std::io::Error::other)?;
    let base = *plan.base();
    let sonine = plan.mode == Mode::Sonine;
    let level: crate::theory::sonine::Level = sonine_level(args).into();
    let mixture = plan.mode == Mode::Mixture;
    let galerkin = plan.mode == Mode::Galerkin;
    let header = format!(
        "{},mass_ratio,size_ratio,theta,zeta,tau_tr,tau_rot,status{}\n",
        varied_column(args.vary),
        if galerkin {
            GALERKIN_COLUMNS
        } else if sonine {
            SONINE_COLUMNS
        } else if mixture {
            ",theta1,concentration"
        } else {
            ""
        }
    );
    let mut settings = serde_json::json!({"vary": flag_name(args.vary), "from": args.from, "to": args.to, "points": args.points,
        "log": args.log, "mass_law": args.mass_law.map(|_| "equal-density")});
    if sonine {
        settings["theory"] = serde_json::json!("sonine");
        settings["sonine_level"] = serde_json::json!(level);
    }
    if galerkin {
        settings["theory"] = serde_json::json!("galerkin");
        settings["galerkin"] =
            crate::cli::galerkin::settings_json(&args.theory).map_err(std::io::Error::other)?;
    }
    if mixture {
        settings["concentration"] = serde_json::json!(args.mixture.concentration);
        settings["alpha11"] = serde_json::json!(args.mixture.alpha11);
        settings["beta11"] = serde_json::json!(args.mixture.beta11);
    }
    let extra = reproduce_args(args);
    let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
    let prov = crate::provenance::provenance_with_args("sweep", &base, &settings, None, &extra);
    write!(sink, "{}{header}", crate::provenance::csv_comment(&prov))?;
    // a chunk takes well under a second: Ctrl-C is answered promptly (a Galerkin point costs
    // milliseconds to tens of milliseconds: one line block a task, one a thread a chunk)
    let threads = rayon::current_num_threads().max(1) as u64;
    let (mut chunk, mut sub) = chunking(plan.mode, threads as usize);
    // progress by chunk (a Maxwellian chunk is 32768 points: a 10^6-point sweep moves it 31
    // times; a Galerkin chunk a few points)
    let pb = crate::io::progress_bar(args.points, "sweep", args.quiet);
    let mut start = 0;
    while start < args.points {
        if crate::interrupt::requested() {
            pb.finish_and_clear();
            writeln!(
                sink,
                "# interrupted: {start} of {} points written",
                args.points
            )?;
            return Ok(false);
        }
        let end = (start + chunk).min(args.points);
        let clock = std::time::Instant::now();
        let block: Vec<String> = (0..(end - start).div_ceil(sub) as usize)
            .into_par_iter()
            .map(|c| {
                let lo = start + c as u64 * sub;
                let hi = (lo + sub).min(end);
                let mut s = String::with_capacity((hi - lo) as usize * 192);
                plan.csv_rows(&mut s, lo, hi);
                s
            })
            .collect();
        for part in block {
            sink.write_all(part.as_bytes())?;
        }
        pb.inc(end - start);
        start = end;
        // a Sonine chunk grows to about CHUNK_SECONDS of work, its tasks with it (the points
        // are independent: no number depends on the chunks or tasks)
        let seconds = clock.elapsed().as_secs_f64();
        if sonine && seconds < CHUNK_SECONDS / 2.0 {
            // to the size that takes CHUNK_SECONDS at this chunk's rate, at most x64 a step
            let grow = (CHUNK_SECONDS / seconds.max(1e-9)).min(64.0);
            chunk = ((chunk as f64 * grow) as u64).min(1 << 15);
            sub = (chunk / (threads * SONINE_TASKS_PER_THREAD))
                .clamp(SONINE_TASK, CONTINUATION_BLOCK);
        }
    }
    pb.finish_and_clear();
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `vary` over the resolved first point gives exactly the problem `problem_at` resolves from
    /// the scene and the flags, for every parameter, with fixed flags that the varied one
    /// overrides or not, and with the equal-density law.
    #[test]
    fn vary_equals_problem_at_for_every_parameter() {
        let scene = ImpurityProblem::new(0.8, 0.1, 0.7, -0.3, 0.3, 0.5, 2.0, 1.5).unwrap();
        let flags = PhysicsArgs {
            alpha: Some(0.85),
            beta22: Some(0.4),
            kappa1: Some(0.2),
            mass_ratio: Some(3.0),
            ..Default::default()
        };
        let params = [
            (SweepParam::Alpha, 0.6),
            (SweepParam::Beta, -0.9),
            (SweepParam::Kappa, 0.1),
            (SweepParam::Alpha22, 0.95),
            (SweepParam::Beta22, 0.9),
            (SweepParam::Alpha12, 0.5),
            (SweepParam::Beta12, -1.0),
            (SweepParam::Kappa1, 0.6),
            (SweepParam::Kappa2, 0.05),
            (SweepParam::MassRatio, 0.01),
            (SweepParam::SizeRatio, 4.0),
        ];
        for law in [None, Some(MassLaw::EqualDensity)] {
            for (param, value) in params {
                let first = problem_at(&scene, &flags, param, 0.5, law).unwrap();
                let want = problem_at(&scene, &flags, param, value, law).unwrap();
                assert_eq!(
                    vary(&first, param, value, law).unwrap(),
                    want,
                    "{param:?} {law:?}"
                );
            }
        }
        // out of range: both reject
        let first = problem_at(&scene, &flags, SweepParam::Alpha12, 0.5, None).unwrap();
        assert!(vary(&first, SweepParam::Alpha12, 1.5, None).is_err());
        assert!(problem_at(&scene, &flags, SweepParam::Alpha12, 1.5, None).is_err());
    }
}

/// The per-point shortcuts of [`Plan`] change no number.
#[cfg(test)]
mod plan_shortcut_tests {
    use super::*;

    /// Every parameter [`host_fixed`] names leaves the host's HCS unchanged, bit for bit, over
    /// its whole range (with the equal-density law too): solving the host once is exact.
    #[test]
    fn host_solved_once_is_the_hosts_hcs_at_every_point() {
        let scene = ImpurityProblem::new(0.8, 0.1, 0.7, -0.3, 0.3, 0.5, 2.0, 1.5).unwrap();
        let params = [
            (SweepParam::MassRatio, [1e-3, 0.5, 7.0, 1e4]),
            (SweepParam::SizeRatio, [1e-2, 0.5, 3.0, 50.0]),
            (SweepParam::Alpha12, [0.0, 0.3, 0.95, 1.0]),
            (SweepParam::Beta12, [-1.0, -0.2, 0.5, 1.0]),
            (SweepParam::Kappa1, [0.01, 0.2, 0.4, 2.0 / 3.0]),
        ];
        let host = host_hcs(&scene);
        for (param, values) in params {
            assert!(host_fixed(param));
            let law = (param == SweepParam::SizeRatio).then_some(MassLaw::EqualDensity);
            for v in values {
                let p = vary(&scene, param, v, law).unwrap();
                assert_eq!(host_hcs(&p), host, "{param:?} = {v}");
                assert_eq!(cells_with_host(&p, host), cells(&p), "{param:?} = {v}");
            }
        }
        // and a parameter that moves the host is not among them
        assert!(!host_fixed(SweepParam::Alpha22));
        let p = vary(&scene, SweepParam::Alpha22, 0.5, None).unwrap();
        assert_ne!(host_hcs(&p), host);
    }
}

/// [`Plan::tracer_row`] is [`Plan::point`] without the cells.
#[cfg(test)]
mod tracer_row_tests {
    use super::*;
    use clap::{FromArgMatches, Parser};

    #[derive(Parser)]
    #[command(no_binary_name = true)]
    struct Wrap {
        #[command(flatten)]
        args: SweepArgs,
    }

    /// Equal bit for bit (NaN for an empty field) over sweeps with the host fixed or not,
    /// the equal-density law, beta12 = -1 (rotation_decoupled) and no_hcs points.
    #[test]
    fn tracer_rows_equal_the_points_cells() {
        let sweeps: &[&[&str]] = &[
            &[
                "--vary",
                "size-ratio",
                "--from",
                "0.3",
                "--to",
                "4",
                "--points",
                "301",
                "--mass-law",
                "equal-density",
            ],
            &[
                "--vary", "alpha", "--from", "0", "--to", "1", "--points", "101",
            ],
            &[
                "--vary",
                "beta12",
                "--from",
                "-1",
                "--to",
                "1",
                "--points",
                "101",
                "--size-ratio",
                "3",
            ],
            &[
                "--vary",
                "mass-ratio",
                "--from",
                "1e-3",
                "--to",
                "1e3",
                "--points",
                "101",
                "--log",
            ],
        ];
        for argv in sweeps {
            let w = Wrap::from_arg_matches(
                &<Wrap as clap::CommandFactory>::command().get_matches_from(*argv),
            )
            .unwrap();
            let (eff, scene) = prepare(&w.args).unwrap();
            let plan = Plan::new(&eff, &scene.problem).unwrap();
            for k in 0..plan.points {
                let (v, cells) = plan.point(k);
                let (tv, nums, status) = plan.tracer_row(k).unwrap();
                assert_eq!(v.to_bits(), tv.to_bits());
                let cells = cells.unwrap_or_else(|()| invalid_cells(Mode::Tracer));
                let want: Vec<f64> = cells
                    .iter()
                    .filter_map(|c| match c {
                        Cell::Num(x) => Some(x.unwrap_or(f64::NAN)),
                        Cell::Text(_) => None,
                    })
                    .collect();
                let got: Vec<u64> = nums.iter().map(|x| x.to_bits()).collect();
                let want_bits: Vec<u64> = want.iter().map(|x| x.to_bits()).collect();
                assert_eq!(got, want_bits, "{argv:?} point {k}");
                assert_eq!(Cell::Text(status), cells[6], "{argv:?} point {k}");
            }
        }
    }

    /// The kernel's two versions (eq. 8.26: baseline x86-64 and x86-64-v3, chosen at run time)
    /// give the same rows bit for bit — value, every number, status and which rows were
    /// continued — along the benchmark's equal-density sweep through the runaway (3D and 2D),
    /// a log mass-ratio sweep into no_hcs and beta12 from -1 (rotation_decoupled); and over a
    /// third of each sweep's rows are continued, so the versions' kernels are what is compared. Skipped (passes)
    /// on a CPU without x86-64-v3.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn tracer_rows_versions_are_bit_identical() {
        if !x86_64_v3() {
            return;
        }
        let sweeps: &[&str] = &[
            "--vary size-ratio --from 0.3 --to 4.2 --points 40000 --mass-law equal-density",
            "--dimension 2 --vary size-ratio --from 0.3 --to 4.2 --points 40000 --mass-law equal-density",
            "--vary mass-ratio --log --from 1e-3 --to 1e6 --points 20000",
            "--vary beta12 --from -1 --to 1 --points 20000 --size-ratio 3",
        ];
        for argv in sweeps {
            let w = Wrap::from_arg_matches(
                &<Wrap as clap::CommandFactory>::command()
                    .try_get_matches_from(argv.split(' '))
                    .unwrap(),
            )
            .unwrap();
            let (eff, scene) = prepare(&w.args).unwrap();
            let plan = Plan::new(&eff, &scene.problem).unwrap();
            let bits = |r: &TracerRow| {
                let mut b: Vec<u64> = r.nums().iter().map(|x| x.to_bits()).collect();
                b.push(r.value.to_bits());
                (b, r.status, r.continued)
            };
            let mut base = Vec::new();
            plan.tracer_rows_body(0, plan.points, |_, r| base.push(bits(r)));
            let mut v3 = Vec::new();
            // SAFETY: x86_64_v3() holds
            unsafe { plan.tracer_rows_v3(0, plan.points, |_, r| v3.push(bits(r))) };
            assert_eq!(base.len() as u64, plan.points);
            for (k, (a, b)) in base.iter().zip(&v3).enumerate() {
                assert_eq!(a, b, "{argv}: row {k}");
            }
            let continued = base.iter().filter(|r| r.2).count();
            assert!(
                continued * 3 > base.len(),
                "{argv}: {continued} rows continued"
            );
        }
    }

    /// The lanes' rows (eq. 8.27: four blocks in lockstep, the continued kernel over
    /// `[f64; 4]`) are the scalar rows bit for bit — value, every number, status and which
    /// rows were continued (so the lanes' kernel accepts exactly the rows the scalar kernel
    /// continues, with its numbers) — along the benchmark's equal-density sweep through the
    /// runaway (3D and 2D), a log mass-ratio sweep into no_hcs and beta12 from -1
    /// (rotation_decoupled), over the whole sweep and over ranges not aligned on blocks or
    /// groups (a last group of fewer than four blocks, a block cut short); and the comparison
    /// sees a 2 % change of one number in one row of a lane other than the first.
    #[test]
    fn tracer_rows_lanes_are_the_scalar_rows() {
        let sweeps: &[&str] = &[
            "--vary size-ratio --from 0.3 --to 4.2 --points 40000 --mass-law equal-density",
            "--dimension 2 --vary size-ratio --from 0.3 --to 4.2 --points 40000 --mass-law equal-density",
            "--vary mass-ratio --log --from 1e-3 --to 1e6 --points 20000",
            "--dimension 2 --vary mass-ratio --log --from 1e-3 --to 1e4 --points 20000",
            "--vary beta12 --from -1 --to 1 --points 20000 --size-ratio 3",
        ];
        type Bits = (Vec<u64>, &'static str, bool);
        let bits = |r: &TracerRow| -> Bits {
            let mut b: Vec<u64> = r.nums().iter().map(|x| x.to_bits()).collect();
            b.push(r.value.to_bits());
            (b, r.status, r.continued)
        };
        for argv in sweeps {
            let w = Wrap::from_arg_matches(
                &<Wrap as clap::CommandFactory>::command()
                    .try_get_matches_from(argv.split(' '))
                    .unwrap(),
            )
            .unwrap();
            let (eff, scene) = prepare(&w.args).unwrap();
            let plan = Plan::new(&eff, &scene.problem).unwrap();
            let n = plan.points;
            let mut scalar = Vec::new();
            plan.tracer_rows(0, n, |_, r| scalar.push(bits(r)));
            assert_eq!(scalar.len() as u64, n);
            let continued = scalar.iter().filter(|r| r.2).count();
            assert!(
                continued * 3 > scalar.len(),
                "{argv}: {continued} continued"
            );
            for (lo, hi) in [(0, n), (1500, 9000), (4096, 4096 * 3 + 17), (n - 5000, n)] {
                let mut lanes: Vec<Option<Bits>> = vec![None; (hi - lo) as usize];
                plan.tracer_rows_lanes(lo, hi, |k, r| {
                    let slot = &mut lanes[(k - lo) as usize];
                    assert!(slot.is_none(), "{argv}: row {k} twice");
                    *slot = Some(bits(r));
                });
                let same = |lanes: &[Option<Bits>]| {
                    lanes
                        .iter()
                        .zip(&scalar[lo as usize..hi as usize])
                        .position(|(a, b)| a.as_ref() != Some(b))
                };
                assert_eq!(
                    same(&lanes),
                    None,
                    "{argv}: rows {lo}..{hi}, first difference"
                );
                // a 2 % change of tau_tr in one continued row of the third lane is seen
                if (lo, hi) == (0, n) {
                    let k = (2 * CONTINUATION_BLOCK + 500..3 * CONTINUATION_BLOCK)
                        .find(|&k| scalar[k as usize].2)
                        .expect("a continued row in the third block")
                        as usize;
                    let mut bad = lanes.clone();
                    let row = bad[k].as_mut().unwrap();
                    row.0[4] = (f64::from_bits(row.0[4]) * 1.02).to_bits();
                    assert_eq!(same(&bad), Some(k), "{argv}");
                }
            }
        }
        // and the CSV of a tracer sweep (groups of four blocks, each block's rows in order)
        // is the scalar rows' CSV
        let argv = "--vary size-ratio --from 0.5 --to 4 --points 9000 --mass-law equal-density";
        let w = Wrap::from_arg_matches(
            &<Wrap as clap::CommandFactory>::command()
                .try_get_matches_from(argv.split(' '))
                .unwrap(),
        )
        .unwrap();
        let (eff, scene) = prepare(&w.args).unwrap();
        let plan = Plan::new(&eff, &scene.problem).unwrap();
        let mut want = String::new();
        plan.tracer_rows(0, plan.points, |_, r| r.push_csv(&mut want));
        for (lo, hi) in [(0, plan.points), (1000, 8300)] {
            let mut got = String::new();
            plan.csv_rows(&mut got, lo, hi);
            let lines: Vec<&str> = want
                .lines()
                .skip(lo as usize)
                .take((hi - lo) as usize)
                .collect();
            assert_eq!(
                got.lines().collect::<Vec<_>>(),
                lines,
                "csv rows {lo}..{hi}"
            );
        }
    }

    /// A tracer row's problem ([`Plan::row_problem`], eq. 8.15) is [`vary`]'s, field for field
    /// (or both refuse), for size-ratio and mass-ratio sweeps with and without the
    /// equal-density law, spheres and disks, at grid values and at values `vary` refuses
    /// (0, negative, NaN, infinite, a cube that overflows); a wrong kappa or mass fails it.
    #[test]
    fn row_problem_is_varys_problem() {
        let values = [
            0.5,
            1.0,
            3.999,
            1e-3,
            7.25,
            0.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            1e120,
            1e-320,
        ];
        for dim in ["3", "2"] {
            for (param, law) in [
                ("size-ratio", Some("equal-density")),
                ("size-ratio", None),
                ("mass-ratio", None),
            ] {
                let mut argv = vec![
                    "--vary",
                    param,
                    "--from",
                    "0.5",
                    "--to",
                    "4",
                    "--points",
                    "11",
                    "--dimension",
                    dim,
                    "--kappa1",
                    "0.3",
                ];
                if let Some(l) = law {
                    argv.extend(["--mass-law", l]);
                }
                let w = Wrap::from_arg_matches(
                    &<Wrap as clap::CommandFactory>::command().get_matches_from(argv.clone()),
                )
                .unwrap();
                let (eff, scene) = prepare(&w.args).unwrap();
                let plan = Plan::new(&eff, &scene.problem).unwrap();
                for v in values {
                    let want = vary(plan.base(), plan.vary, v, plan.mass_law).ok();
                    assert_eq!(plan.row_problem(v), want, "{argv:?} {v}");
                }
            }
        }
    }
}
