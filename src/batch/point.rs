//! One point of a batch plan: a method and a fully resolved scene, identified by a key that is
//! a hash of exactly what determines its result.

use crate::scene::Scene;
use crate::theory::sonine::Theory;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;

/// How a point is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Multi-temperature Maxwellian theory (`roughgas hcs`).
    Theory,
    /// DSMC (`roughgas dsmc`, settings `[dsmc]`).
    Dsmc,
    /// Event-driven MD (`roughgas md`, settings `[md]`).
    Md,
}

impl Method {
    /// Name in plans and output lines.
    pub fn name(self) -> &'static str {
        match self {
            Method::Theory => "theory",
            Method::Dsmc => "dsmc",
            Method::Md => "md",
        }
    }
    /// The CLI command that computes the same thing (for the reproduce line).
    pub fn command(self) -> &'static str {
        match self {
            Method::Theory => "hcs",
            Method::Dsmc => "dsmc",
            Method::Md => "md",
        }
    }
}

/// A resolved point of a plan.
#[derive(Debug, Clone)]
pub struct Point {
    /// Position in the full (unsharded) plan: shards and merged output are ordered by it.
    pub index: usize,
    /// The method.
    pub method: Method,
    /// The resolved scene.
    pub scene: Scene,
    /// Which theory a `theory` point solves (plan key `theory`; ignored by dsmc and md).
    pub theory: Theory,
    /// `theory = "galerkin"`: the ladder of resolutions of the Galerkin theory (coarse, fine;
    /// derivations/galerkin.md §6), which then gives the point's numbers instead of `theory`.
    pub galerkin: Option<[crate::theory::galerkin::Resolution; 2]>,
    /// The values that vary between points (grid / list entries), for humans and plots.
    pub label: BTreeMap<String, Value>,
    /// `method-hash`: identical for identical work, whatever the plan's order or sharding.
    pub key: String,
}

impl Point {
    /// Build a point, computing its key from the method and the scene text the method reads.
    pub fn new(index: usize, method: Method, scene: Scene, label: BTreeMap<String, Value>) -> Self {
        Self::with_theory(index, method, scene, label, Theory::Maxwellian)
    }

    /// As [`Point::new`], for a theory point solved by `theory`. A Maxwellian point keeps the
    /// key it always had; a Sonine point's key also hashes the theory and its level, so a plan
    /// whose theory changed is a changed plan (its output refuses the old lines).
    pub fn with_theory(
        index: usize,
        method: Method,
        scene: Scene,
        label: BTreeMap<String, Value>,
        theory: Theory,
    ) -> Self {
        let theory = if method == Method::Theory {
            theory
        } else {
            Theory::Maxwellian
        };
        let mut text = format!("{}\n{}", method.name(), Self::scene_text(method, &scene));
        if let Theory::Sonine(level) = theory {
            text.push_str(&format!(
                "\ntheory = sonine\nsonine_level = {}\n",
                level.as_str()
            ));
        }
        let key = format!("{}-{:016x}", method.name(), fnv1a64(text.as_bytes()));
        Point {
            index,
            method,
            scene,
            theory,
            galerkin: None,
            label,
            key,
        }
    }

    /// This point solved by the Galerkin theory on `ladder` (a theory point only; dsmc and md
    /// points are returned unchanged). Its key also hashes the theory and the resolved ladder
    /// (E as resolved, not as written: galerkin.md eq. 17.1).
    pub fn with_galerkin(mut self, ladder: [crate::theory::galerkin::Resolution; 2]) -> Self {
        if self.method != Method::Theory {
            return self;
        }
        let mut text = format!(
            "{}\n{}",
            self.method.name(),
            Self::scene_text(self.method, &self.scene)
        );
        text.push_str("\ntheory = galerkin\n");
        for r in ladder {
            text.push_str(&format!(
                "rung = {} {} {}\n",
                r.spin_nodes,
                r.laguerre,
                ryu::Buffer::new().format(r.decades)
            ));
            // E enters the key's text at E >= 1 only: a key without it is an E = 0 point, the
            // key earlier versions wrote, whatever the default (galerkin.md eq. 17.1), so an
            // old output keeps its meaning; a plan without E now resolves to E = 1 and is
            // refused on such an output, the plan with `galerkin_orientation = 0` resumes it
            if r.orientation > 0 {
                text.push_str(&format!("orientation = {}\n", r.orientation));
            }
        }
        self.key = format!("{}-{:016x}", self.method.name(), fnv1a64(text.as_bytes()));
        self.galerkin = Some(ladder);
        self
    }

    /// The theory's name in output lines (`maxwellian`, `sonine`, `galerkin`).
    pub fn theory_name(&self) -> &'static str {
        if self.galerkin.is_some() {
            "galerkin"
        } else {
            self.theory.name()
        }
    }

    /// The part of the scene that determines this point's result, as TOML (the provenance text).
    pub fn scene_text(method: Method, scene: &Scene) -> String {
        // a tracer scene's text is what it always was (the keys of old outputs still match);
        // a mixture adds its three keys to `[physics]`
        let m = scene.mixture_problem();
        use crate::provenance::scene_toml_full as text;
        let (p, mx) = (&scene.problem, m.as_ref());
        let t = Theory::Maxwellian;
        match method {
            Method::Theory => text("hcs", p, mx, t, &()),
            Method::Dsmc => text("dsmc", p, mx, t, &scene.dsmc),
            Method::Md => text("md", p, mx, t, &scene.md),
        }
    }
}

/// FNV-1a, 64 bit: a hash that is the same on every platform, compiler and run.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_matches_reference_values() {
        // Reference values of FNV-1a 64 (from the FNV specification's test suite).
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn key_depends_only_on_what_the_method_reads() {
        let a = Scene::default();
        let mut b = Scene::default();
        b.dsmc.hosts += 1;
        let ka = |s: &Scene, m| Point::new(0, m, s.clone(), BTreeMap::new()).key;
        assert_eq!(ka(&a, Method::Theory), ka(&b, Method::Theory));
        assert_eq!(ka(&a, Method::Md), ka(&b, Method::Md));
        assert_ne!(ka(&a, Method::Dsmc), ka(&b, Method::Dsmc));
        assert_ne!(ka(&a, Method::Dsmc), ka(&a, Method::Md));
        // Index and label do not enter the key.
        assert_eq!(
            Point::new(5, Method::Theory, a.clone(), BTreeMap::new()).key,
            ka(&a, Method::Theory)
        );
    }

    #[test]
    fn key_depends_on_the_theory_of_a_theory_point_only() {
        use crate::theory::sonine::LevelName;
        let a = Scene::default();
        let k = |m, t| Point::with_theory(0, m, a.clone(), BTreeMap::new(), t).key;
        let (mx, l1, l2) = (
            Theory::Maxwellian,
            Theory::Sonine(LevelName::Linear),
            Theory::Sonine(LevelName::Quadratic),
        );
        assert_eq!(
            k(Method::Theory, mx),
            Point::new(0, Method::Theory, a.clone(), BTreeMap::new()).key
        );
        assert_ne!(k(Method::Theory, mx), k(Method::Theory, l2));
        assert_ne!(k(Method::Theory, l1), k(Method::Theory, l2));
        // a simulation does not read the theory
        assert_eq!(k(Method::Dsmc, mx), k(Method::Dsmc, l2));
        // the Maxwellian key is the one earlier versions wrote (resume keeps working)
        assert_eq!(
            k(Method::Theory, mx),
            format!(
                "theory-{:016x}",
                fnv1a64(format!("theory\n{}", Point::scene_text(Method::Theory, &a)).as_bytes())
            )
        );
    }
}
