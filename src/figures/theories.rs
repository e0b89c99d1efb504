//! `figure --theory maxwellian|sonine|both`: which theory lines a figure draws.

/// Which theory lines a figure draws (`figure --theory`): fig2a, fig2b, cumulants,
/// stability-map and accuracy-vs-cost honour it (the Galerkin theory: all but cumulants); branches, transient, mixture and mimicry are
/// Maxwellian-theory figures and draw the same for every choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum FigureTheory {
    /// The multi-temperature Maxwellian theory only.
    Maxwellian,
    /// The Sonine (cumulant) theory only (derivations/sonine.md).
    Sonine,
    /// Both (the default).
    #[default]
    Both,
    /// The Galerkin theory only (derivations/galerkin.md; fig2a, fig2b, stability-map,
    /// accuracy-vs-cost).
    Galerkin,
    /// Maxwellian, Sonine and Galerkin.
    All,
}

impl FigureTheory {
    /// Draw the Maxwellian theory.
    pub fn maxwellian(self) -> bool {
        matches!(
            self,
            FigureTheory::Maxwellian | FigureTheory::Both | FigureTheory::All
        )
    }
    /// Draw the Sonine theory.
    pub fn sonine(self) -> bool {
        matches!(
            self,
            FigureTheory::Sonine | FigureTheory::Both | FigureTheory::All
        )
    }
    /// Draw the Galerkin theory (each point with its certificate, galerkin.md eq. 6.1).
    pub fn galerkin(self) -> bool {
        matches!(self, FigureTheory::Galerkin | FigureTheory::All)
    }
    /// The flag of this choice for a figure that honours it (empty for the default).
    pub fn flag(self) -> &'static str {
        match self {
            FigureTheory::Maxwellian => " --theory maxwellian",
            FigureTheory::Sonine => " --theory sonine",
            FigureTheory::Both => "",
            FigureTheory::Galerkin => " --theory galerkin",
            FigureTheory::All => " --theory all",
        }
    }
}

/// The orientation level E of the figures' Galerkin lines and cells (galerkin.md §8): 1, the
/// level that holds next to the rotational runaway (§11; E = 0 misses DSMC there by 3-18 %),
/// affordable since the correlated marginal elements and their rank-one sums (§12-13, §15:
/// 20-40 ms an impurity point with the host solved once). `hcs`, `sweep` and `batch` keep E = 0 as their
/// default (`--galerkin-orientation`).
pub const FIGURE_ORIENTATION: usize = 1;

/// The Galerkin ladder of the figures: the default resolution at [`FIGURE_ORIENTATION`]
/// (K 20, P 5, 3 decades at E = 1) and its certificate's rung (K 16, P 4; galerkin.md §6,
/// §14.3), what `hcs --theory galerkin --galerkin-orientation 1` computes.
pub fn galerkin_ladder() -> [crate::theory::galerkin::Resolution; 2] {
    crate::theory::galerkin::resolutions(None, None, None, Some(FIGURE_ORIENTATION))
        .expect("the defaults are valid")
}
