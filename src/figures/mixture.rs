//! mixture — a binary mixture at number fraction x1 = n1/(n1 + n2) from the tracer limit
//! (x1 -> 0) to x1 -> 1, at the seed scene sigma1/sigma2 = 1.25, m1/m2 = 1.953125, alpha 0.9,
//! beta -0.5, kappa 2/5 (all four pairs with the same coefficients): T1tr/T2tr and T1rot/T2rot
//! (left), theta2 = T2rot/T2tr and theta1 = T1rot/T1tr (right). Maxwellian mixture theory
//! (derivations/mixture.md) as lines, its tracer limit (impurity-hcs.md) at x1 = 0, mixture DSMC
//! (11, 12 and 22 collisions, both recoil) filled and mixture MD (phi = 0.02) open symbols.

use super::chart::{auto_range, palette, y_extent, Axis, Figure, LegendAt, Panel, Series};
use super::curves::{sim_series, theory_series, Curves};
use super::sim::{Source, Value};
use crate::dsmc::mixture::{simulate_mixture, MixtureDsmcSettings};
use crate::md::{self, ImpurityMode, MdSettings};
use crate::model::{Dimension, ImpurityProblem, MixtureProblem};
use crate::observe::Estimate;
use crate::theory::mixture::mixture_hcs;
use crate::Result;

/// Quantities of this figure: T1tr/T2tr, T1rot/T2rot, T2rot/T2tr, T1rot/T1tr.
pub const QUANTITIES: [&str; 4] = ["tau_tr", "tau_rot", "theta", "theta1"];

/// The figure's scene (fig2a's seed point): sigma1/sigma2 = 1.25, m1/m2 = 1.25^3.
pub fn scene() -> Result<ImpurityProblem> {
    scene_in(Dimension::Three)
}

/// [`scene`] for disks or spheres (m1/m2 = 1.25^d_t, kappa the dimension's default).
pub fn scene_in(dim: Dimension) -> Result<ImpurityProblem> {
    super::fig2::scene_in(dim, 0.9, 1.25)
}

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct MixtureSpec {
    /// Concentrations of the theory line, in (0, 1).
    pub theory_x1: Vec<f64>,
    /// Concentrations of the DSMC points.
    pub dsmc_x1: Vec<f64>,
    /// Concentrations of the MD points.
    pub md_x1: Vec<f64>,
    /// DSMC settings (None: no DSMC).
    pub dsmc: Option<MixtureDsmcSettings>,
    /// MD settings, `concentration` set per point (None: no MD).
    pub md: Option<MdSettings>,
    /// Disks or spheres.
    pub dimension: Dimension,
}

fn value(e: &Estimate) -> Value {
    e.into()
}

/// theta1 = tau_rot theta / tau_tr from MD's three estimates (first-order error propagation
/// with independent errors; stationary when all three are).
fn theta1_of(tau_tr: &Estimate, tau_rot: &Estimate, theta: &Estimate) -> Value {
    let mean = tau_rot.mean * theta.mean / tau_tr.mean;
    let rel = ((tau_rot.stderr / tau_rot.mean).powi(2)
        + (theta.stderr / theta.mean).powi(2)
        + (tau_tr.stderr / tau_tr.mean).powi(2))
    .sqrt();
    Value {
        mean,
        stderr: mean.abs() * rel,
        stationary: tau_tr.stationary && tau_rot.stationary && theta.stationary,
    }
}

/// Compute the data: theory always, DSMC and MD when given settings.
pub fn compute(spec: &MixtureSpec, quiet: bool) -> Result<Curves> {
    let base = scene_in(spec.dimension)?;
    let mut data = Curves::new("concentration");
    // the tracer limit at x1 = 0 (impurity-hcs.md), then the mixture theory
    let h = crate::theory::impurity_hcs(&base);
    let theta = h.host.theta();
    data.theory(0.0, "tau_tr", h.tau_tr());
    data.theory(0.0, "tau_rot", h.tau_rot());
    data.theory(0.0, "theta", theta);
    let theta1 = match (h.tau_tr(), h.tau_rot(), theta) {
        (Some(tt), Some(tr), Some(th)) => Some(tr * th / tt),
        _ => None,
    };
    data.theory(0.0, "theta1", theta1);
    for &x1 in &spec.theory_x1 {
        let m = MixtureProblem::new(base, None, x1)?;
        let b = mixture_hcs(&m).physical_branch().copied();
        data.theory(x1, "tau_tr", b.map(|b| b.tau_tr));
        data.theory(x1, "tau_rot", b.map(|b| b.tau_rot));
        data.theory(x1, "theta", b.map(|b| b.theta));
        data.theory(x1, "theta1", b.map(|b| b.theta1));
    }
    if let Some(s) = spec.dsmc {
        let pb = crate::io::progress_bar(spec.dsmc_x1.len() as u64, "mixture DSMC", quiet);
        // the concentrations side by side: seeded runs, independent of order and threads
        let runs = super::sim::par_points(&spec.dsmc_x1, |&x1| {
            let m = MixtureProblem::new(base, None, x1)?;
            let r = simulate_mixture(&m, &s);
            pb.inc(1);
            r
        })?;
        for r in runs {
            let x = r.concentration;
            data.sim(x, Source::Dsmc, "tau_tr", value(&r.tau_tr));
            data.sim(x, Source::Dsmc, "tau_rot", value(&r.tau_rot));
            data.sim(x, Source::Dsmc, "theta", value(&r.theta));
            data.sim(x, Source::Dsmc, "theta1", value(&r.theta1));
        }
        pb.finish_and_clear();
    }
    if let Some(s) = &spec.md {
        let pb = crate::io::progress_bar(spec.md_x1.len() as u64, "mixture MD", quiet);
        let runs = super::sim::par_points(&spec.md_x1, |&x1| {
            let mut settings = MdSettings {
                impurity_mode: ImpurityMode::Mixture,
                concentration: Some(x1),
                no_impurity_collisions: false,
                ..s.clone()
            };
            settings.resolve_concentration()?;
            let x = settings.simulated_concentration();
            let r = md::simulate(
                &base,
                &settings,
                &md::RunOptions {
                    quiet: true,
                    ..Default::default()
                },
            )?;
            pb.inc(1);
            Ok((x, r))
        })?;
        for (x, r) in runs {
            let reliable = r.homogeneous && r.failure.is_none();
            let v = |e: &Estimate| {
                let mut v = value(e);
                v.stationary &= reliable;
                v
            };
            data.sim(x, Source::Md, "tau_tr", v(&r.tau_tr));
            data.sim(x, Source::Md, "tau_rot", v(&r.tau_rot));
            data.sim(x, Source::Md, "theta", v(&r.theta));
            let mut t1 = theta1_of(&r.tau_tr, &r.tau_rot, &r.theta);
            t1.stationary &= reliable;
            data.sim(x, Source::Md, "theta1", t1);
        }
        pb.finish_and_clear();
    }
    Ok(data)
}

/// Render: two panels against x1.
pub fn figure(data: &Curves) -> Figure {
    figure_in(Dimension::Three, data)
}

/// [`figure`] for disks or spheres (the title gives the scene's mass ratio and material).
pub fn figure_in(dim: Dimension, data: &Curves) -> Figure {
    let scene = match dim {
        Dimension::Three => "σ1/σ2 = 1.25, m1/m2 = 1.953125",
        Dimension::Two => "disks, κ = 1/2, σ1/σ2 = 1.25, m1/m2 = 1.5625",
    };
    let x = (0.0, 1.0);
    let mut panels = Vec::new();
    for (title, qs, labels) in [
        (
            "temperature ratios of the species",
            [QUANTITIES[0], QUANTITIES[1]],
            ["T1tr/T2tr", "T1rot/T2rot"],
        ),
        (
            "rotational-to-translational ratios",
            [QUANTITIES[2], QUANTITIES[3]],
            ["θ2 = T2rot/T2tr", "θ1 = T1rot/T1tr"],
        ),
    ] {
        let colors = [palette::BLUE, palette::RED];
        let mut series = Vec::new();
        for k in 0..2 {
            series.push(theory_series(data, qs[k], labels[k], colors[k], false));
            for src in [Source::Dsmc, Source::Md] {
                series.extend(sim_series(data, src, qs[k], labels[k], colors[k]));
            }
        }
        let y = auto_range(y_extent(&series), false);
        panels.push(Panel {
            title: format!("{title}: {scene}, α = 0.9, β = −0.5"),
            x: Axis::linear("x1 = n1/(n1 + n2)", x),
            y: Axis::linear("ratio", y),
            series,
            legend: LegendAt::UpperLeft,
        });
    }
    for n in &data.notes {
        panels[1].series.push(Series::note(n.clone()));
    }
    Figure {
        panels,
        columns: 2,
        panel_size: (600, 480),
    }
}
