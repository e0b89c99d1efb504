//! `roughgas hcs` human output against its JSON (README "Output").

mod common;

use common::cli::run;

/// The roots table's kind column uses the JSON's names (it printed `nonpositive` where the JSON
/// says `non_positive`); only a real root with x < 0 is marked `x < 0` instead.
#[test]
fn roots_table_kinds_are_the_json_kinds() {
    for args in [
        &["hcs"][..],
        &["hcs", "--size-ratio", "3", "--mass-ratio", "0.1"],
        &["hcs", "--alpha", "0.3", "--beta", "0.8"],
    ] {
        let table = run(args).ok();
        let mut json_args = args.to_vec();
        json_args.push("--json");
        let v = run(&json_args).json();
        let branches = v["impurity"]["branches"].as_array().unwrap();
        let rows: Vec<&str> = table
            .lines()
            .skip_while(|l| !l.starts_with("roots of the HCS polynomial"))
            .skip(2)
            .take(branches.len())
            .collect();
        assert_eq!(rows.len(), branches.len(), "{args:?}: {table}");
        for (row, b) in rows.iter().zip(branches) {
            let kind = b["kind"].as_str().unwrap();
            let x_negative =
                b["root_im"].as_f64() == Some(0.0) && b["root_re"].as_f64().unwrap() < 0.0;
            let shown = if kind == "non_positive" && x_negative {
                "x < 0"
            } else {
                kind
            };
            assert!(
                row.contains(&format!(" {shown} ")) || row.ends_with(&format!(" {shown}")),
                "{args:?}: row {row:?} does not show kind {shown:?}"
            );
        }
    }
    assert!(!run(&["hcs"]).ok().contains("nonpositive"));
}
