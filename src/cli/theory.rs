//! `--theory maxwellian|sonine` for `hcs` and `sweep` (derivations/sonine.md §10): which theory
//! gives the numbers, and the Sonine outputs (JSON object, human lines, CSV fields).

use crate::model::ImpurityProblem;
use crate::theory::sonine::{Cumulants, Level, SonineHcs, SonineHostState, SonineImpurityState};
use clap::ValueEnum;

/// The theory that gives the numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum TheoryKind {
    /// Multi-temperature Maxwellian (the seed's theory; derivations/production-rates.md).
    #[default]
    Maxwellian,
    /// Sonine (cumulant) expansion beyond the Maxwellian (derivations/sonine.md).
    Sonine,
    /// Galerkin theory converging with resolution, with its certificate (derivations/galerkin.md;
    /// `hcs`, `sweep`, `batch`).
    Galerkin,
}

/// Level of the Sonine expansion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum LevelArg {
    /// Level 1: balances linearised in the cumulants (sonine.md eq. 4.4).
    Linear,
    /// Level 2: bilinear terms kept (sonine.md eq. 4.5).
    #[default]
    Quadratic,
}

impl From<LevelArg> for Level {
    fn from(l: LevelArg) -> Level {
        match l {
            LevelArg::Linear => Level::Linear,
            LevelArg::Quadratic => Level::Quadratic,
        }
    }
}

impl From<crate::theory::sonine::LevelName> for LevelArg {
    fn from(l: crate::theory::sonine::LevelName) -> Self {
        match l {
            crate::theory::sonine::LevelName::Linear => Self::Linear,
            crate::theory::sonine::LevelName::Quadratic => Self::Quadratic,
        }
    }
}

impl From<LevelArg> for crate::theory::sonine::LevelName {
    fn from(l: LevelArg) -> Self {
        match l {
            LevelArg::Linear => Self::Linear,
            LevelArg::Quadratic => Self::Quadratic,
        }
    }
}

/// `--theory` and `--sonine-level` (hcs, sweep): over the scene's `[theory]`.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct TheoryArgs {
    /// Theory: maxwellian (default, or the scene's `[theory] name`), sonine (the cumulant
    /// theory, derivations/sonine.md) or galerkin (derivations/galerkin.md). `hcs --json`'s top
    /// level is then that theory's answer, the Maxwellian one under `maxwellian`; `sweep`'s
    /// main columns are that theory's, followed by its own (see --out).
    #[arg(long, value_enum)]
    pub theory: Option<TheoryKind>,
    /// Level of the Sonine expansion: linear or quadratic (default). Only with --theory sonine
    /// (or a scene's `[theory] name = "sonine"`).
    #[arg(long, value_enum)]
    pub sonine_level: Option<LevelArg>,
    /// Galerkin theory: number of rotational temperatures K, in [6, 64] (default 20; 12 with
    /// --galerkin-orientation 0; the certificate's coarser rung has K - 4). Only with --theory
    /// galerkin.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::cli::whole_number::<usize>)]
    pub galerkin_spin_nodes: Option<usize>,
    /// Galerkin theory: P, the number of translational temperatures minus one, in [2, 6]
    /// (default 5; 3 with --galerkin-orientation 0; the coarser rung has P - 1). Only with
    /// --theory galerkin.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::cli::whole_number::<usize>)]
    pub galerkin_laguerre: Option<usize>,
    /// Galerkin theory: decades spanned by the rotational temperatures, in [1, 8] (default 3).
    /// Only with --theory galerkin.
    #[arg(long, allow_hyphen_values = true)]
    pub galerkin_decades: Option<f64>,
    /// Galerkin theory: E, orientation levels of v-omega cross-covariance (0 or 1, default 1:
    /// the v-omega orientation correlation the rotational runaway needs, every fig2 size
    /// certified and within 1-2 % of DSMC, host theta within 0.22 %, at 6.4 ms wall an impurity
    /// point in a line with the host solved once (as sweep and figure solve it), 12-21 ms a
    /// standalone point and 0.40-0.44 CPU-s a whole hcs call (galerkin.md §21); 0 is the isotropic
    /// representation, 4-10 ms an impurity point, but host theta up to +1.8 % although its
    /// certificate says converged, and 3-21 % high next to the runaway (not_converged there);
    /// derivations/galerkin.md §8-15, §17). Only with --theory galerkin.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::cli::whole_number::<usize>)]
    pub galerkin_orientation: Option<usize>,
}

impl TheoryArgs {
    /// The theory: the flags over the scene's; `--sonine-level` without the Sonine theory is
    /// an error naming it.
    pub fn resolve(
        &self,
        scene: crate::theory::sonine::Theory,
    ) -> crate::Result<crate::theory::sonine::Theory> {
        use crate::theory::sonine::Theory;
        refuse_galerkin_flags(self)?;
        let sonine = match self.theory {
            Some(TheoryKind::Galerkin) => return Err(galerkin_only_hcs()),
            Some(TheoryKind::Sonine) => true,
            Some(TheoryKind::Maxwellian) => false,
            None => matches!(scene, Theory::Sonine(_)),
        };
        match (sonine, self.sonine_level) {
            (true, Some(l)) => Ok(Theory::Sonine(l.into())),
            (true, None) => Ok(match scene {
                Theory::Sonine(l) => Theory::Sonine(l),
                _ => Theory::Sonine(Default::default()),
            }),
            (false, None) => Ok(Theory::Maxwellian),
            (false, Some(_)) => Err(crate::Error::given(
                "--sonine-level",
                "only with --theory sonine (the Maxwellian theory has no levels)",
            )),
        }
    }
}

/// The library's [`Theory`](crate::theory::sonine::Theory) of `--theory` and `--sonine-level`
/// (the Galerkin theory is not one of them: an error).
pub fn theory_choice(
    kind: TheoryKind,
    level: LevelArg,
) -> crate::Result<crate::theory::sonine::Theory> {
    match kind {
        TheoryKind::Maxwellian => Ok(crate::theory::sonine::Theory::Maxwellian),
        TheoryKind::Sonine => Ok(crate::theory::sonine::Theory::Sonine(level.into())),
        TheoryKind::Galerkin => Err(galerkin_only_hcs()),
    }
}

/// `hcs --theory galerkin`: see [`crate::cli::galerkin`].
/// The error for `--theory galerkin` outside `hcs`.
pub fn galerkin_only_hcs() -> crate::Error {
    crate::Error::invalid(
        "--theory",
        "galerkin",
        "maxwellian or sonine here (the Galerkin theory is offered by `roughgas hcs`, `sweep`, `batch` and `figure`)",
    )
}

/// `--galerkin-*` flags without `--theory galerkin`: an error naming the first one.
pub fn refuse_galerkin_flags(t: &TheoryArgs) -> crate::Result<()> {
    if t.theory == Some(TheoryKind::Galerkin) {
        return Ok(());
    }
    let given = [
        (
            "--galerkin-spin-nodes",
            t.galerkin_spin_nodes.map(|v| v.to_string()),
        ),
        (
            "--galerkin-laguerre",
            t.galerkin_laguerre.map(|v| v.to_string()),
        ),
        (
            "--galerkin-decades",
            t.galerkin_decades.map(|v| v.to_string()),
        ),
        (
            "--galerkin-orientation",
            t.galerkin_orientation.map(|v| v.to_string()),
        ),
    ];
    match given.into_iter().find_map(|(n, v)| v.map(|v| (n, v))) {
        Some((name, _)) => Err(crate::Error::given(name, "only with --theory galerkin")),
        None => Ok(()),
    }
}

pub use crate::theory::sonine::report::{host_status, impurity_status, sonine_json};

/// Human-readable lines of the Sonine result.
pub fn sonine_lines(s: &SonineHcs) -> Vec<String> {
    use crate::io::format::{num, sig};
    let level = match s.level {
        Level::Linear => "level 1, linearised",
        Level::Quadratic => "level 2, quadratic terms kept",
    };
    let cum = |c: &Cumulants| {
        format!(
            "a20 = {}  a02 = {}  a11 = {}  b = {}",
            sig(c.a20, 4),
            sig(c.a02, 4),
            sig(c.a11, 4),
            sig(c.b, 4)
        )
    };
    let mut out = vec![format!("Sonine theory ({level}; derivations/sonine.md):")];
    match &s.host {
        SonineHostState::Hcs(h) => {
            out.push(format!(
                "host:     theta = {}   zeta = {}   trust: {}",
                num(h.theta),
                num(h.zeta),
                h.trust.as_str()
            ));
            out.push(format!("          {}", cum(&h.cumulants)));
        }
        SonineHostState::RotationDecoupled { zeta, a20 } => out.push(format!(
            "host:     spin decoupled (beta22 = -1): zeta = {}, a20 = {}",
            num(*zeta),
            sig(*a20, 4)
        )),
        SonineHostState::NoConvergence(e) => out.push(format!(
            "host:     NO CONVERGENCE ({}, continuation reached {:.3})",
            residual(e.residual),
            e.lambda
        )),
    }
    match &s.impurity {
        SonineImpurityState::Hcs(i) => {
            out.push(format!(
                "impurity: tau_tr = {}   tau_rot = {}   trust: {}",
                num(i.tau_tr),
                num(i.tau_rot),
                i.trust.as_str()
            ));
            out.push(format!("          {}", cum(&i.cumulants)));
        }
        SonineImpurityState::NoConvergence(e) => out.push(format!(
            "impurity: NO CONVERGENCE from the Maxwellian branch ({}, continuation reached {:.3})",
            residual(e.residual),
            e.lambda
        )),
        other => out.push(format!(
            "impurity: no Sonine HCS ({})",
            impurity_status(other)
        )),
    }
    out
}

/// A failed solve's best residual for the human lines: "best residual 1.97e-1", or, where no
/// trial point had a finite one (parameters beyond double precision, `--kappa 1e-300`), that
/// it had none (it printed "best residual inf"; the JSON has null).
fn residual(r: f64) -> String {
    if r.is_finite() {
        format!("best residual {r:.2e}")
    } else {
        "no finite residual: the parameters are beyond double precision".to_string()
    }
}

/// Solve the Sonine theory for a problem (the library entry point, re-exported for the CLI).
pub fn solve(p: &ImpurityProblem, level: LevelArg) -> SonineHcs {
    crate::theory::sonine::sonine_hcs(p, level.into())
}
