//! Findings of the newuser22 pass (session 22): each test failed before its fix.

mod common;

use common::cli::{csv_provenance, quick_figure_csv};

/// `figure fig2a --quick --theory-only` ran no DSMC and no MD ("dsmc": null, "md": null), yet
/// its provenance listed `sim_sizes`, `md_sizes`, `md_packings_extrapolated_to_zero` and
/// `md_runaway_packings`, as if those runs were in the CSV; the mixture listed `dsmc_x1` and
/// `md_x1`, mimicry its DSMC `sim_sizes`. The record now names only what ran; with the
/// simulators the keys are there as before.
#[test]
fn theory_only_provenance_names_no_runs_that_did_not_run() {
    let sim_keys: [(&str, &[&str]); 3] = [
        (
            "fig2a",
            &[
                "sim_sizes",
                "md_sizes",
                "md_packings_extrapolated_to_zero",
                "md_runaway_packings",
            ],
        ),
        ("mixture", &["dsmc_x1", "md_x1"]),
        ("mimicry", &["sim_sizes"]),
    ];
    for (name, keys) in sim_keys {
        let p = csv_provenance(&quick_figure_csv(name, &["--theory-only"]));
        let s = &p["settings"];
        assert!(s["dsmc"].is_null() && s["md"].is_null(), "{name}: {s}");
        for k in keys {
            assert!(
                s["figure"].get(k).is_none(),
                "{name} --theory-only lists `{k}`: {}",
                s["figure"]
            );
        }
    }
    // with the simulators (fig2a's quick runs: 2.5 s) every key is there
    let p = csv_provenance(&quick_figure_csv("fig2a", &[]));
    let f = &p["settings"]["figure"];
    assert_eq!(f["sim_sizes"], serde_json::json!([0.5, 1.0, 1.25]), "{f}");
    assert_eq!(f["md_sizes"], serde_json::json!([0.5, 1.0, 1.25]), "{f}");
    assert_eq!(
        f["md_packings_extrapolated_to_zero"],
        serde_json::json!([0.02, 0.005]),
        "{f}"
    );
    assert_eq!(f["md_runaway_packings"]["from_size_ratio"], 1.4, "{f}");
}
