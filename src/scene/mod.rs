//! Scene files: the physical parameters and method settings of a run, as TOML.
//! (Scene-file parsing is being built: see the scenes issue.)

use crate::dsmc::DsmcSettings;
use crate::md::MdSettings;
use crate::model::ImpurityProblem;
use crate::{Error, Result};
use serde::Serialize;
use std::path::Path;

/// A fully resolved scene: physics plus method settings.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Scene {
    /// The impurity problem.
    pub problem: ImpurityProblem,
    /// DSMC settings.
    pub dsmc: DsmcSettings,
    /// MD settings.
    pub md: MdSettings,
}

/// Load a scene file, or the built-in default scene when `path` is `None`.
pub fn load(path: Option<&Path>) -> Result<Scene> {
    match path {
        None => Ok(Scene::default()),
        Some(p) => Err(Error::InvalidInput(format!(
            "{}: scene files are not supported in this build",
            p.display()
        ))),
    }
}
