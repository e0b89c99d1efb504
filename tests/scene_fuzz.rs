//! Random TOML into the scene parser: it never panics, and every error names a key
//! (`section.key` / a known key) or a line.

mod common;

use proptest::prelude::*;
use roughgas::scene::Scene;

const SECTIONS: &[&str] = &["physics", "dsmc", "md", "phys", ""];
const KEYS: &[&str] = &[
    "alpha",
    "beta",
    "kappa",
    "alpha22",
    "beta22",
    "alpha12",
    "beta12",
    "kappa1",
    "kappa2",
    "mass_ratio",
    "size_ratio",
    "hosts",
    "impurities",
    "collisions_per_particle",
    "replicas",
    "seed",
    "packing",
    "no_impurity_collisions",
    "bogus",
];

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|x| format!("{x:?}")),
        (-1.5f64..1.5).prop_map(|x| format!("{x}")),
        any::<i64>().prop_map(|x| x.to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("true".to_string()),
        "[a-z0-9 .]{0,8}".prop_map(|s| format!("\"{s}\"")),
        Just("[1, 2]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("".to_string()),
        "[ -~]{0,12}",
    ]
}

fn document() -> impl Strategy<Value = String> {
    prop::collection::vec(
        (
            prop::sample::select(SECTIONS),
            prop::collection::vec((prop::sample::select(KEYS), value()), 0..5),
        ),
        0..4,
    )
    .prop_map(|sections| {
        let mut t = String::new();
        for (s, kvs) in sections {
            if !s.is_empty() {
                t.push_str(&format!("[{s}]\n"));
            }
            for (k, v) in kvs {
                t.push_str(&format!("{k} = {v}\n"));
            }
        }
        t
    })
}

/// An error must point somewhere: a line, or a key the user wrote.
fn names_a_place(msg: &str) -> bool {
    msg.contains("line ")
        || KEYS
            .iter()
            .chain(SECTIONS.iter().filter(|s| !s.is_empty()))
            .any(|k| msg.contains(k))
}

proptest! {
    #![proptest_config(common::proptest_config(1000))]

    #[test]
    fn structured_random_toml_never_panics_and_errors_name_a_key_or_line(doc in document()) {
        match Scene::parse(&doc, "fuzz.toml") {
            Ok(scene) => {
                // Whatever parsed must print and parse back to the same scene (compared as text, so
                // that a NaN a placeholder validation let through still compares equal).
                let again = Scene::parse(&scene.to_toml(), "again").unwrap();
                prop_assert_eq!(again.to_toml(), scene.to_toml());
            }
            Err(e) => {
                prop_assert!(e.is_usage(), "{}", e);
                let msg = e.to_string();
                prop_assert!(names_a_place(&msg), "error names neither key nor line: {}\n--- input:\n{}", msg, doc);
            }
        }
    }

    #[test]
    fn random_text_never_panics(text in "[ -~\n\t\u{80}-\u{10FFFF}]{0,200}") {
        if let Err(e) = Scene::parse(&text, "fuzz.toml") {
            prop_assert!(e.is_usage());
            prop_assert!(e.to_string().starts_with("fuzz.toml"));
        }
    }

    #[test]
    fn random_bytes_through_the_file_loader_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.toml");
        std::fs::write(&p, &bytes).unwrap();
        if let Err(e) = roughgas::scene::load(Some(&p)) {
            prop_assert!(e.is_usage(), "{}", e);
            prop_assert!(e.to_string().contains("s.toml"), "{}", e);
        }
    }
}
