//! `roughgas scene`: print the default (or resolved) scene as TOML, or check a scene file.

use crate::cli::PhysicsArgs;
use clap::Args;

/// Arguments of `roughgas scene`.
#[derive(Debug, Args)]
pub struct SceneArgs {
    /// Physical parameters (and `--scene FILE.toml`): the printed scene is the file with the
    /// flags applied over it, or the built-in default scene.
    #[command(flatten)]
    pub physics: PhysicsArgs,
    /// The binary mixture's keys (`physics.concentration`, `physics.alpha11`, `physics.beta11`).
    #[command(flatten)]
    pub mixture: crate::cli::physics::MixtureArgs,
    /// Print the resolved scene as TOML on stdout (parses back to the same scene). Without it,
    /// only check the scene and print a one-line summary.
    #[arg(long)]
    pub print: bool,
}

/// Run `roughgas scene`.
pub fn run(args: &SceneArgs) -> crate::Result<()> {
    let (scene, mixture) = args.mixture.scene(&args.physics)?;
    if args.print {
        print!("{}{}", crate::scene::PRINT_HEADER, scene.to_toml());
    } else {
        let p = &scene.problem;
        println!(
            "ok: {}: alpha22={} beta22={} alpha12={} beta12={} kappa1={} kappa2={} mass_ratio={} size_ratio={}",
            args.physics.scene.as_ref().map_or("default scene".to_string(), |s| s.display().to_string()),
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
            // the check of a disks scene said nothing of the disks: it read as the spheres'
            println!(
                "    dimension: {} ({})",
                p.dimension,
                p.dimension.particles()
            );
        }
        if let Some(m) = mixture {
            println!(
                "    mixture: concentration={} alpha11={} beta11={}",
                m.x1, m.pair11.alpha, m.pair11.beta
            );
        }
        if scene.theory != crate::theory::sonine::Theory::Maxwellian {
            println!("    theory: {}", scene.theory.name());
        }
    }
    Ok(())
}
