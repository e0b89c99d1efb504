//! Scenes from Python: `roughgas.load_scene(path)` gives the resolved scene as a dict (the
//! sections and keys of a scene file, every key spelled out); every function takes `scene=`
//! as a path to a TOML file or as such a dict (written to a temporary TOML file that the
//! CLI's scene loader then reads, so a dict means exactly what the file would).

use crate::cli::scene::SceneArgs;
use crate::python::conversions::{argv, parse, to_python};
use crate::python::errors::to_py;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicU64, Ordering};

/// File-name prefix of the temporary file a dict scene is written to.
const TEMP_PREFIX: &str = "roughgas-scene-";

/// An error message with the temporary file of a dict scene (`/tmp/roughgas-scene-PID-N.toml`)
/// named as what the caller gave: `scene (dict)`.
pub fn dict_origin(msg: &str) -> String {
    let dir = std::env::temp_dir().join(TEMP_PREFIX);
    let dir = dir.display().to_string();
    let Some(start) = msg.find(&dir) else {
        return msg.to_string();
    };
    let Some(len) = msg[start..].find(".toml").map(|i| i + ".toml".len()) else {
        return msg.to_string();
    };
    format!("{}scene (dict){}", &msg[..start], &msg[start + len..])
}

/// The `scene=` keyword of a call: nothing, a path (left in the keywords, it becomes
/// `--scene PATH`), or a dict taken out of them and written to a temporary file (removed
/// when this is dropped).
pub struct SceneArg {
    temp: Option<std::path::PathBuf>,
}

impl SceneArg {
    /// Take a dict `scene` out of `kwargs` (a path stays).
    pub fn take(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<SceneArg> {
        let Some(kw) = kwargs else {
            return Ok(SceneArg { temp: None });
        };
        let Some(v) = kw.get_item("scene")? else {
            return Ok(SceneArg { temp: None });
        };
        let Ok(d) = v.cast::<PyDict>() else {
            // a path stays for the CLI's loader; anything else (`scene=123` was read as the
            // file "123": "No such file") is the wrong type
            if !v.is_none() && v.extract::<std::path::PathBuf>().is_err() {
                return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                    "scene: a path (str or os.PathLike) to a scene file or a dict (load_scene()), not {}",
                    v.get_type().name()?
                )));
            }
            return Ok(SceneArg { temp: None });
        };
        let value: serde_json::Value = pythonize::depythonize(d.as_any())
            .map_err(|e| PyValueError::new_err(format!("scene: {e}")))?;
        let text = toml::to_string(&without_nulls(value))
            .map_err(|e| PyValueError::new_err(format!("scene: not a scene table: {e}")))?;
        static COUNT: AtomicU64 = AtomicU64::new(0);
        let path = std::env::temp_dir().join(format!(
            "{TEMP_PREFIX}{}-{}.toml",
            std::process::id(),
            COUNT.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::write(&path, text).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("scene: {}: {e}", path.display()))
        })?;
        kw.del_item("scene")?;
        Ok(SceneArg { temp: Some(path) })
    }

    /// The flags standing for a dict scene (`--scene=TEMPFILE`), else none.
    pub fn flags(&self) -> Vec<String> {
        self.temp
            .iter()
            .map(|p| format!("--scene={}", p.display()))
            .collect()
    }
}

impl Drop for SceneArg {
    fn drop(&mut self) {
        if let Some(p) = &self.temp {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// A JSON value with every null key and element left out (TOML has no null: an absent key
/// takes its default).
fn without_nulls(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Object(m) => Value::Object(
            m.into_iter()
                .filter(|(_, v)| !v.is_null())
                .map(|(k, v)| (k, without_nulls(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.into_iter().map(without_nulls).collect()),
        other => other,
    }
}

/// The scene as a dict: the file at `path` (TOML; None: the built-in default scene, the seed
/// paper's alpha = 0.9, beta = -0.5, kappa = 2/5) with the physics keywords of hcs() applied
/// over it, every key spelled out: sections "physics", "theory", "dsmc", "md" as in the file
/// that `roughgas scene --print` prints. Pass it (changed or not) as `scene=` to any function.
#[pyfunction]
#[pyo3(signature = (path=None, **kwargs), text_signature = "(path=None, **physics)")]
pub fn load_scene(
    py: Python<'_>,
    path: Option<std::path::PathBuf>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<Py<PyAny>> {
    let mut flags = Vec::new();
    if let Some(p) = path {
        flags.push(format!("--scene={}", p.display()));
    }
    flags.push("--print".to_string());
    let args: SceneArgs = parse(
        "load_scene",
        argv::<SceneArgs>("load_scene", kwargs, &[], &["print", "scene"], &flags)?,
        &[],
    )?;
    let (scene, _) = args
        .mixture
        .scene(&args.physics)
        .map_err(|e| to_py(e, &[]))?;
    let v = serde_json::to_value(scene.to_file()).map_err(|e| to_py(e.into(), &[]))?;
    Ok(to_python(py, &v)?.unbind())
}
