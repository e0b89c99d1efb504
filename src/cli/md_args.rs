//! The flags of `roughgas md` and their overlay on the scene's `[md]` section.

use crate::cli::physics::MixtureArgs;
use crate::cli::PhysicsArgs;
use crate::md::{self, MdSettings};
use crate::{Error, Result};
use clap::Args;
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
    /// default --packing 0.02. With --until-stationary the target is the extrapolated
    /// point's: a run whose share of its error leaves it above runs again, longer (md.md eq.
    /// 9.7c). Not with --resume, --checkpoint, --series or --distributions.
    #[arg(long, value_name = "PHI", allow_negative_numbers = true)]
    pub zero_density: Option<f64>,
    /// Run length in collisions per host particle. Default 200.
    #[arg(long, allow_negative_numbers = true)]
    pub collisions_per_particle: Option<f64>,
    /// Seed of the start configuration. Default 1.
    #[arg(long, value_parser = crate::cli::whole_number::<u64>, allow_negative_numbers = true)]
    pub seed: Option<u64>,
    /// Independent replicas, run in parallel and pooled (as DSMC's: one stationarity verdict,
    /// Student-t error of the replica means); 1 to 1024 (the cap of dsmc's); replica r of
    /// R >= 2 is seeded like a DSMC replica and equals a single run with that seed. With
    /// --until-stationary the replicas run in lockstep chunks and one pooled verdict stops them
    /// all (md.md eq. 6.1a; at R = 2 the spread of two means in the bar makes the stop later
    /// than one trajectory's, md.md 6.1b). Not with --checkpoint, --resume, --series. Default 1.
    #[arg(long, value_parser = crate::cli::whole_number::<usize>, allow_negative_numbers = true)]
    pub replicas: Option<usize>,
    /// How impurities act: `tracer` (default; an impurity-host collision changes only the
    /// impurity, hosts never feel impurities, impurities never meet each other: the tracer limit
    /// of the theory and DSMC) or `mixture` (every collision two-sided: a finite concentration).
    #[arg(long, value_enum, value_name = "MODE")]
    pub impurity_mode: Option<md::ImpurityMode>,
    /// Mixture mode: `--concentration` x1 = N1/(N1+N2) (N1 is then derived from --hosts; not
    /// with --impurities) and the impurity-impurity restitution `--alpha11`, `--beta11`
    /// (default: the 12 values); all need --impurity-mode mixture.
    #[command(flatten)]
    pub mixture: MixtureArgs,
    /// Switch impurity-impurity collisions off (they pass through each other); only with
    /// --impurity-mode mixture.
    #[arg(long)]
    pub no_impurity_collisions: bool,
    /// Run in chunks until every reported ratio (theta, tau_tr, tau_rot where defined) is
    /// stationary with relative standard error <= --target-stderr; --collisions-per-particle is
    /// then the cap, where the last check runs (a run that does not pass there is reported not
    /// stationary, md.md eq. 4.6b). With --replicas R >= 2 the
    /// verdict is on the replicas pooled, after chunks all replicas run to the same length.
    #[arg(long)]
    pub until_stationary: bool,
    /// Relative standard error --until-stationary waits for, in (0, 1). Default 0.01. Only with
    /// --until-stationary.
    #[arg(long, value_name = "REL", allow_negative_numbers = true)]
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
    /// Smallest cell edge in host diameters, >= 1. Default 2. The edge is also at least the
    /// largest contact diameter and, in a dilute gas, the edge of least cost (md.md eq. 3.4b).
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
    /// Write checkpoints of the full state to this file (atomically): every --every seconds, on
    /// Ctrl-C/SIGTERM (the run then exits 3 with its partial result) and at the end.
    /// `--resume FILE` continues it.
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
    /// --checkpoint/--resume, nor --dimension 2 (the references are the spheres' law).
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
        if let Some(x) = self.replicas {
            s.replicas = x;
        }
        if let Some(x) = self.impurity_mode {
            s.impurity_mode = x;
        }
        if self.mixture.concentration.is_some() && self.impurities.is_some() {
            return Err(Error::InvalidInput(
                "--concentration and --impurities both set N1: give one of them".into(),
            ));
        }
        if let Some(x) = self.mixture.concentration {
            s.concentration = Some(x);
        }
        if let Some(x) = self.mixture.alpha11 {
            s.alpha11 = Some(x);
        }
        if let Some(x) = self.mixture.beta11 {
            s.beta11 = Some(x);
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
