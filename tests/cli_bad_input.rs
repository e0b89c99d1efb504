//! Bad input, tried systematically: every flag of every command and every scene key, with
//! out-of-range, non-finite, negative, empty and absurd values. Each row must exit with status 2,
//! name the flag (or key / file) on stderr, never panic, and create no file.
//!
//! Rows for commands or validations that are not yet in this build carry a tag listed in
//! [`PENDING`]; they are skipped, and [`pending_tags_are_still_pending`] FAILS as soon as the
//! real command/validation appears, so whoever merges it must delete the tag from `PENDING`
//! (and fix any row whose expected flag name differs from the implementation).

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

/// Tags of rows not yet enabled (see the module docs). LEAD: remove each tag once merged.
///
/// * `sweep-fix`: defects of `roughgas sweep` found by this table: a flag the sweep overrides
///   (`--vary alpha --alpha22 1.5`) is silently ignored instead of rejected; `--from`, `--to`,
///   `--points` errors say `from`/`to`/`points` instead of the flag; `--points -1` is a clap
///   "unexpected argument" (needs `allow_hyphen_values`); `--out no/such/folder/x.csv` exits 1
///   (I/O error) and `--out .` does not name `--out`.
/// * `dsmc-fix`, `md-fix` (found with the dsmc/md branches merged locally): `--series
///   no/such/folder/s.csv` exits 1 after the whole run and `--series .` does not name the flag
///   (fix: call `crate::io::check_output_path(path, "--series")` before running);
///   dsmc `--collisions-per-particle 1e300` blames `sample-interval`; md accepts
///   `--collisions-per-particle 0` (DSMC rejects it).
const PENDING: &[&str] = &[];

/// One bad invocation.
struct Row {
    /// Arguments after `roughgas`.
    args: Vec<String>,
    /// Substring that stderr must contain (the flag, key or file).
    names: String,
    /// Files to create in the (otherwise empty) working folder first.
    files: Vec<(&'static str, Vec<u8>)>,
    /// Command/validation this row needs (a [`PENDING`] tag or "live").
    tag: &'static str,
}

fn row(tag: &'static str, args: &[&str], names: &str) -> Row {
    Row {
        args: args.iter().map(|s| s.to_string()).collect(),
        names: names.into(),
        files: vec![],
        tag,
    }
}

/// Physical flags shared by every command, with bad values.
fn physics_cases() -> Vec<(&'static str, Vec<&'static str>)> {
    let alpha = vec![
        "1.5", "-0.1", "nan", "NaN", "inf", "-inf", "", "1e400", "abc", "0.9.1",
    ];
    let beta = vec!["1.01", "-1.5", "nan", "inf", "-inf", "", "2", "x"];
    let kappa = vec!["0", "-0.1", "0.7", "1", "nan", "inf", "", "1e-400"];
    let ratio = vec![
        "0", "-1", "-0", "nan", "inf", "-inf", "", "1e400", "1e-400", "two",
    ];
    vec![
        ("--alpha", alpha.clone()),
        ("--alpha22", alpha.clone()),
        ("--alpha12", alpha),
        ("--beta", beta.clone()),
        ("--beta22", beta.clone()),
        ("--beta12", beta),
        ("--kappa", kappa.clone()),
        ("--kappa1", kappa.clone()),
        ("--kappa2", kappa),
        ("--mass-ratio", ratio.clone()),
        ("--size-ratio", ratio),
    ]
}

/// Small, valid method flags so a wrongly accepted row finishes fast; `skip` is the flag under test.
fn method_base(cmd: &str, skip: &str) -> Vec<String> {
    let base: &[(&str, &str)] = match cmd {
        "dsmc" => &[
            ("--hosts", "200"),
            ("--impurities", "20"),
            ("--collisions-per-particle", "1"),
            ("--replicas", "1"),
            ("--series", "series.csv"),
        ],
        "md" => &[
            ("--hosts", "200"),
            ("--impurities", "2"),
            ("--collisions-per-particle", "1"),
            ("--series", "series.csv"),
        ],
        // Vary a parameter the flag under test does not set (else the sweep overrides it).
        "sweep" if matches!(skip, "--size-ratio" | "--mass-ratio") => &[
            ("--vary", "alpha"),
            ("--from", "0.5"),
            ("--to", "0.9"),
            ("--points", "3"),
            ("--out", "out.csv"),
        ],
        "sweep" => &[
            ("--vary", "size-ratio"),
            ("--from", "1"),
            ("--to", "2"),
            ("--points", "3"),
            ("--out", "out.csv"),
        ],
        "hcs" => &[("--json", "")],
        _ => &[],
    };
    let mut v = Vec::new();
    for (f, x) in base {
        if *f != skip {
            v.push(f.to_string());
            if !x.is_empty() {
                v.push(x.to_string());
            }
        }
    }
    v
}

fn with_base(tag: &'static str, cmd: &str, flag: &str, value: &str, names: &str) -> Row {
    let mut args = vec![cmd.to_string()];
    args.extend(method_base(cmd, flag));
    args.push(flag.to_string());
    args.push(value.to_string());
    Row {
        args,
        names: names.into(),
        files: vec![],
        tag,
    }
}

fn scene_row(tag: &'static str, text: &[u8], names: &str) -> Row {
    Row {
        args: vec!["scene".into(), "--scene".into(), "s.toml".into()],
        names: names.into(),
        files: vec![("s.toml", text.to_vec())],
        tag,
    }
}

fn plan_row(tag: &'static str, text: &str, extra: &[&str], names: &str) -> Row {
    let mut args = vec![
        "batch".to_string(),
        "p.toml".to_string(),
        "--out".to_string(),
        "out.jsonl".to_string(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    Row {
        args,
        names: names.into(),
        files: vec![("p.toml", text.as_bytes().to_vec())],
        tag,
    }
}

fn rows() -> Vec<Row> {
    let mut rows = Vec::new();
    // 1. Physical flags on every command that has them.
    for cmd in ["scene", "hcs", "sweep", "dsmc", "md"] {
        let tag = if cmd == "scene" { "live" } else { cmd };
        for (flag, values) in physics_cases() {
            for v in values {
                rows.push(with_base(tag, cmd, flag, v, flag));
            }
        }
        rows.push(with_base(
            tag,
            cmd,
            "--scene",
            "missing.toml",
            "missing.toml",
        ));
        rows.push(with_base(tag, cmd, "--scene", "", "--scene"));
        let mut r = with_base(tag, cmd, "--scene", "s.toml", "physics.alpha");
        r.files.push(("s.toml", b"[physics]\nalpha = 2\n".to_vec()));
        rows.push(r);
    }
    // 2. hcs (issue 2): no flags beyond the physical ones and --json.
    rows.push(row("hcs", &["hcs", "--json", "--json"], "--json"));
    // 3. sweep (issue 2).
    for (flag, values, names) in [
        (
            "--vary",
            vec!["bogus", "", "seed", "alpha22,alpha12"],
            "--vary",
        ),
        ("--from", vec!["nan", "inf", "", "-0.5", "0", "x"], "--from"),
        ("--to", vec!["nan", "-inf", "", "-2", "x"], "--to"),
        (
            "--points",
            vec!["0", "-1", "", "1.5", "1e12", "x", "18446744073709551616"],
            "--points",
        ),
        ("--mass-law", vec!["bogus", ""], "--mass-law"),
        ("--out", vec!["", "no/such/folder/out.csv", "."], "--out"),
    ] {
        for v in values {
            // --vary/--mass-law rows pass today; the others wait for the fixes listed at PENDING.
            let tag = if matches!(flag, "--vary" | "--mass-law") {
                "sweep"
            } else {
                "sweep-fix"
            };
            rows.push(with_base(tag, "sweep", flag, v, names));
        }
    }
    // A physical flag that the sweep's varied parameter overrides must still be validated.
    for flag in ["--alpha22", "--alpha12"] {
        let mut r = with_base("sweep-fix", "sweep", "--vary", "alpha", "--vary");
        r.args.extend([flag.to_string(), "1.5".to_string()]);
        r.names = flag.to_string();
        rows.push(r);
    }
    // --log with a range that includes 0 or negatives.
    rows.push(row(
        "sweep",
        &[
            "sweep", "--vary", "beta", "--from", "-1", "--to", "1", "--points", "3", "--log",
            "--out", "out.csv",
        ],
        "--log",
    ));
    // Varying a parameter into its invalid range names the varied flag.
    rows.push(row(
        "sweep",
        &[
            "sweep",
            "--vary",
            "mass-ratio",
            "--from",
            "-1",
            "--to",
            "1",
            "--points",
            "3",
            "--out",
            "out.csv",
        ],
        "mass-ratio",
    ));
    // 4. dsmc (issue 3).
    for (flag, values) in [
        (
            "--hosts",
            vec![
                "0",
                "1",
                "-1",
                "",
                "1.5e3.5",
                "150.5",
                "x",
                "100000000000000",
            ],
        ),
        ("--impurities", vec!["-1", "", "x", "100000000000000"]),
        (
            "--collisions-per-particle",
            vec!["0", "-1", "nan", "inf", "", "1e300"],
        ),
        ("--replicas", vec!["0", "-1", "", "x", "1000000000"]),
        ("--seed", vec!["-1", "", "x", "1.5", "18446744073709551616"]),
        ("--series", vec!["", "no/such/folder/s.csv", "."]),
    ] {
        for v in values {
            rows.push(with_base("dsmc", "dsmc", flag, v, flag));
        }
    }
    // 5. md (issue 4).
    for (flag, values) in [
        ("--hosts", vec!["0", "1", "-1", "", "x", "100000000000000"]),
        ("--impurities", vec!["-1", "", "x", "100000000000000"]),
        (
            "--packing",
            vec!["0.8", "0.75", "0", "-0.1", "nan", "inf", "", "1"],
        ),
        (
            "--collisions-per-particle",
            vec!["0", "-1", "nan", "inf", "", "1e300"],
        ),
        ("--seed", vec!["-1", "", "x", "1.5"]),
        ("--series", vec!["", "no/such/folder/s.csv", "."]),
    ] {
        for v in values {
            rows.push(with_base("md", "md", flag, v, flag));
        }
    }
    // (No "more impurities than fit" row for MD: the box is sized from the total volume of both
    // species, so any N1 fits up to the packing cap, which the --packing rows test.)
    // 6. Scene keys: every physics key with out-of-range, non-finite, negative and wrong-typed values.
    let bad_for = |k: &str| -> Vec<&'static str> {
        match k {
            k if k.starts_with("alpha") => vec!["1.5", "-0.1", "nan", "inf", "-inf", "2"],
            k if k.starts_with("beta") => vec!["1.01", "-1.5", "nan", "+inf", "-2"],
            k if k.starts_with("kappa") => vec!["0", "-0.1", "0.7", "nan", "inf", "1"],
            _ => vec!["0", "-1", "-0.0", "nan", "inf", "-inf"],
        }
    };
    let keys = [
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
    ];
    for k in keys {
        for v in bad_for(k) {
            rows.push(scene_row(
                "live",
                format!("[physics]\n{k} = {v}\n").as_bytes(),
                &format!("physics.{k}"),
            ));
        }
        for v in [
            "\"0.9\"",
            "\"\"",
            "[0.9]",
            "true",
            "{ x = 1 }",
            "1979-05-27",
        ] {
            rows.push(scene_row(
                "live",
                format!("[physics]\n{k} = {v}\n").as_bytes(),
                &format!("physics.{k}"),
            ));
        }
        rows.push(scene_row(
            "live",
            format!("[physics]\n{k} =\n").as_bytes(),
            "line 2",
        ));
    }
    for (text, names) in [
        ("[physics]\nalfa = 0.9\n", "physics.alfa"),
        ("[physics]\nalpha = 0.9\nalpha = 0.8\n", "line 3"),
        ("[phys]\nalpha = 0.9\n", "phys"),
        ("alpha = 0.9\n", "alpha"),
        ("physics = 1\n", "physics"),
        ("[dsmc]\nhosts = -1\n", "dsmc.hosts"),
        ("[dsmc]\nhosts = 1.5\n", "dsmc.hosts"),
        ("[dsmc]\nhosts = \"x\"\n", "dsmc.hosts"),
        ("[dsmc]\nseed = -1\n", "dsmc.seed"),
        ("[dsmc]\nhostz = 10\n", "dsmc.hostz"),
        (
            "[dsmc]\ncollisions_per_particle = \"many\"\n",
            "dsmc.collisions_per_particle",
        ),
        ("[md]\npacking = \"x\"\n", "md.packing"),
        (
            "[md]\nno_impurity_collisions = 3\n",
            "md.no_impurity_collisions",
        ),
        // 1e3 is a count (issue 14); a fraction is not
        ("[md]\nhosts = 1e3\nseed = 0.5\n", "md.seed"),
        ("[md]\nbox = 3\n", "md.box"),
        ("[physics\nalpha = 0.9\n", "line 1"),
        ("[physics]\nalpha = 0.9 0.8\n", "line 2"),
    ] {
        rows.push(scene_row("live", text.as_bytes(), names));
    }
    rows.push(scene_row(
        "live",
        b"[physics]\nalpha = 0.9\n\xff\xfe\n",
        "UTF-8",
    ));
    rows.push(scene_row("live", &[0u8, 159, 146, 150, 10], "UTF-8"));
    // Method setting ranges in a scene: validated by DsmcSettings/MdSettings::validate.
    for (text, names) in [
        ("[dsmc]\nhosts = 0\n", "dsmc.hosts"),
        (
            "[dsmc]\ncollisions_per_particle = nan\n",
            "dsmc.collisions_per_particle",
        ),
        (
            "[dsmc]\ncollisions_per_particle = -1\n",
            "dsmc.collisions_per_particle",
        ),
        ("[dsmc]\nreplicas = 0\n", "dsmc.replicas"),
    ] {
        rows.push(scene_row("dsmc-validate", text.as_bytes(), names));
    }
    for (text, names) in [
        ("[md]\npacking = 0.8\n", "md.packing"),
        ("[md]\npacking = 0\n", "md.packing"),
        ("[md]\npacking = nan\n", "md.packing"),
        ("[md]\nhosts = 0\n", "md.hosts"),
        (
            "[md]\ncollisions_per_particle = inf\n",
            "md.collisions_per_particle",
        ),
    ] {
        rows.push(scene_row("md-validate", text.as_bytes(), names));
    }
    // 7. scene command: only --print beyond physics.
    rows.push(row("live", &["scene", "--print", "--print"], "--print"));
    rows.push(row("live", &["scene", "--bogus"], "--bogus"));
    // 8. batch: flags and plan contents.
    let ok_plan = "[grid]\nalpha = [0.9, 0.8]\n";
    for (extra, names) in [
        (&["--shard", "4/4"][..], "--shard"),
        (&["--shard", "0/0"], "--shard"),
        (&["--shard", "-1/4"], "--shard"),
        (&["--shard", "x"], "--shard"),
        (&["--shard", ""], "--shard"),
        (&["--shard", "1/2/3"], "--shard"),
        (&["--threads", "-1"], "--threads"),
        (&["--threads", ""], "--threads"),
        (&["--threads", "1000000"], "--threads"),
        (&["--threads", "x"], "--threads"),
        (&["--out", ""], "--out"),
        (&["--out", "no/such/folder/o.jsonl"], "--out"),
        (&["--out", "."], "--out"),
        (&["--bogus"], "--bogus"),
    ] {
        let mut r = plan_row("live", ok_plan, extra, names);
        // --out given twice is its own clap error; drop the default one when testing --out.
        if extra.first() == Some(&"--out") {
            r.args.drain(2..4);
        }
        rows.push(r);
    }
    rows.push(row("live", &["batch", "missing.toml"], "missing.toml"));
    rows.push(row("live", &["batch"], "PLAN"));
    for (text, names) in [
        ("[grid]\nalpha = [0.9, 1.5]\n", "grid.alpha"),
        ("[grid]\nalpha = [nan]\n", "grid.alpha"),
        ("[grid]\nkappa1 = [0]\n", "grid.kappa1"),
        ("[grid]\nmass_ratio = [-1]\n", "grid.mass_ratio"),
        ("[grid]\nsize_ratio = [inf]\n", "grid.size_ratio"),
        ("[grid]\nsize_ratio = [\"big\"]\n", "line 2"),
        ("[grid]\nalfa = [0.9]\n", "alfa"),
        ("[grid]\nalpha = 0.9\n", "line 2"),
        ("[grid.dsmc]\nseed = []\n", "grid.dsmc.seed"),
        ("[grid.dsmc]\nhostz = [1]\n", "hostz"),
        ("[grid.dsmc]\nhosts = [-1]\n", "hosts"),
        ("[base.physics]\nbeta = 3\n", "base.physics.beta"),
        ("[base.md]\npacking = \"x\"\n", "packing"),
        ("[[point]]\nphysics = { kappa2 = 0.9 }\n", "point[0].physics.kappa2"),
        ("[[point]]\nmethod = \"exact\"\n", "exact"),
        ("[[point]]\nmethods = []\n", "point[0].methods"),
        ("methods = []\n", "methods"),
        ("methods = [\"theory\", \"fem\"]\n", "fem"),
        ("mass_law = \"heavy\"\n", "heavy"),
        ("scene = \"missing-scene.toml\"\n", "missing-scene.toml"),
        ("outptu = \"x.jsonl\"\n", "outptu"),
        ("[grid]\nalpha = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]\nbeta = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]\nkappa = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.1, 0.2, 0.3, 0.4]\nsize_ratio = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\nmass_ratio = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\nalpha12 = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]\nbeta12 = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]\n", "grid"),
    ] {
        rows.push(plan_row("live", text, &[], names));
    }
    rows.push(Row {
        files: vec![("p.toml", vec![0xff, 0xfe, 0, 1])],
        ..plan_row("live", "", &[], "p.toml")
    });
    rows.push(plan_row(
        "dsmc-validate",
        "methods = [\"dsmc\"]\n[grid.dsmc]\nhosts = [0]\n",
        &[],
        "grid.dsmc.hosts",
    ));
    rows.push(plan_row(
        "md-validate",
        "methods = [\"md\"]\n[grid.md]\npacking = [0.9]\n",
        &[],
        "grid.md.packing",
    ));
    // 9. merge.
    rows.push(row("live", &["merge", "out.jsonl"], "SHARD"));
    rows.push(row(
        "live",
        &["merge", "out.jsonl", "missing.jsonl"],
        "missing.jsonl",
    ));
    rows.push(row("live", &["merge"], "OUT"));
    let mut r = row("live", &["merge", ".", "a.jsonl"], "OUT");
    r.files
        .push(("a.jsonl", b"{\"key\":\"k\",\"index\":0}\n".to_vec()));
    rows.push(r);
    let mut r = row(
        "live",
        &["merge", "no/such/folder/o.jsonl", "a.jsonl"],
        "OUT",
    );
    r.files
        .push(("a.jsonl", b"{\"key\":\"k\",\"index\":0}\n".to_vec()));
    rows.push(r);
    // 10. Issue 14 (the edge table): each with the behaviour chosen.
    // A sweep whose CSV would exceed 1 GB is refused unless --force.
    rows.push(row(
        "live",
        &[
            "sweep", "--vary", "alpha", "--from", "0", "--to", "1", "--points", "1e9",
        ],
        "--force",
    ));
    rows.push(row(
        "live",
        &[
            "sweep", "--vary", "alpha", "--from", "0", "--to", "1", "--points", "2.5",
        ],
        "--points",
    ));
    rows.push(row(
        "live",
        &[
            "sweep",
            "--vary",
            "alpha",
            "--from",
            "0",
            "--to",
            "1",
            "--mass-law",
            "equal-density",
            "--mass-ratio",
            "2",
        ],
        "--mass-law",
    ));
    // counts in scene and plan files: integral floats are accepted, fractions are not
    rows.push(scene_row(
        "live",
        b"[dsmc]\nhosts = 1e3\nimpurities = 1.5\n",
        "dsmc.impurities",
    ));
    rows.push(scene_row("live", b"[md]\nhosts = 2.5\n", "md.hosts"));
    rows.push(plan_row(
        "live",
        "[grid.dsmc]\nhosts = [1.5]\n",
        &[],
        "grid.dsmc.hosts",
    ));
    rows.push(plan_row(
        "live",
        "[base.dsmc]\nhosts = 1e3\nreplicas = 0.5\n",
        &[],
        "base.dsmc.replicas",
    ));
    // an empty grid axis is an empty product: an error, not one point
    rows.push(plan_row("live", "[grid]\nalpha = []\n", &[], "grid.alpha"));
    rows.push(plan_row(
        "live",
        "[grid]\nalpha = [0.9]\nsize_ratio = []\n",
        &[],
        "grid.size_ratio",
    ));
    // a changed plan into an output that holds another plan's points
    let mut r = plan_row("live", "[grid]\nalpha = [0.9]\n", &[], "--out");
    r.files.push((
        "out.jsonl",
        b"{\"key\":\"theory-0000000000000000\",\"index\":0,\"status\":\"ok\"}\n".to_vec(),
    ));
    rows.push(r);
    // merge of something that is not a batch output (the plan), or of no result lines
    let mut r = row("live", &["merge", "out.jsonl", "p.toml"], "p.toml");
    r.files
        .push(("p.toml", b"[grid]\nalpha = [0.9]\n".to_vec()));
    rows.push(r);
    let mut r = row(
        "live",
        &["merge", "out.jsonl", "e.jsonl"],
        "nothing to merge",
    );
    r.files.push(("e.jsonl", Vec::new()));
    rows.push(r);
    // DSMC checkpoints (issue 14) and MD at zero density (md.md §9.7): refusals before any
    // file is written.
    for (args, names) in [
        (vec!["dsmc", "--every", "5"], "--every"),
        (
            vec!["dsmc", "--checkpoint", "c.ck", "--every", "0"],
            "--every",
        ),
        (vec!["dsmc", "--resume", "missing.ck"], "missing.ck"),
        (
            vec![
                "dsmc",
                "--concentration",
                "0.5",
                "--particles",
                "1000",
                "--selection",
                "classes",
                "--checkpoint",
                "c.ck",
            ],
            "--selection",
        ),
        (
            vec!["dsmc", "--selection", "classes", "--checkpoint", "c.ck"],
            "--selection",
        ),
        (vec!["md", "--zero-density", "0.05"], "--zero-density"),
        (vec!["md", "--zero-density", "nan"], "--zero-density"),
        (
            vec!["md", "--zero-density", "0.005", "--checkpoint", "c.ck"],
            "--checkpoint",
        ),
    ] {
        rows.push(row("live", &args, names));
    }
    let mut r = row("live", &["dsmc", "--resume", "bad.ck"], "bad.ck");
    r.files.push(("bad.ck", b"garbage\n".to_vec()));
    rows.push(r);
    // Rows that fail today on defects of the DSMC/MD commands (see PENDING).
    for r in rows.iter_mut() {
        let (cmd, last) = (
            r.args[0].as_str(),
            r.args.last().map(String::as_str).unwrap_or(""),
        );
        let fix = match (cmd, r.names.as_str(), last) {
            ("dsmc", "--series", "no/such/folder/s.csv" | ".") => Some("dsmc-fix"),
            ("dsmc", "--collisions-per-particle", "1e300") => Some("dsmc-fix"),
            ("md", "--series", "no/such/folder/s.csv" | ".") => Some("md-fix"),
            ("md", "--collisions-per-particle", "0") => Some("md-fix"),
            _ => None,
        };
        if let Some(tag) = fix {
            r.tag = tag;
        }
    }
    rows
}

fn files_in(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect()
}

#[test]
fn every_bad_input_exits_2_names_the_flag_and_writes_nothing() {
    let rows = rows();
    let (live, pending): (Vec<&Row>, Vec<&Row>) =
        rows.iter().partition(|r| !PENDING.contains(&r.tag));
    // README ("Tests"): "a table of over 800 bad inputs"
    assert!(live.len() > 800, "table shrank: {} live rows", live.len());
    let failures: Vec<String> = std::thread::scope(|s| {
        let chunks: Vec<_> = live.chunks(live.len().div_ceil(4)).collect();
        let handles: Vec<_> = chunks
            .into_iter()
            .map(|chunk| {
                s.spawn(move || {
                    chunk
                        .iter()
                        .filter_map(|r| check(r).err())
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    eprintln!(
        "{} rows checked, {} rows pending ({:?})",
        live.len(),
        pending.len(),
        PENDING
    );
    assert!(
        failures.is_empty(),
        "{} of {} rows failed:\n{}",
        failures.len(),
        live.len(),
        failures.join("\n")
    );
}

/// Run one row in a fresh folder.
fn check(r: &Row) -> Result<(), String> {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in &r.files {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    let before = files_in(dir.path());
    let o = Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(&r.args)
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    let shown = format!("roughgas {:?}", r.args);
    if o.status.code() != Some(2) {
        return Err(format!(
            "{shown}: exit {:?}, stderr: {err}",
            o.status.code()
        ));
    }
    if err.contains("panicked") {
        return Err(format!("{shown}: panic: {err}"));
    }
    // A flag may be named `--hosts` or, as the shared settings validation does, `hosts`.
    let named = err.contains(&r.names)
        || r.names
            .strip_prefix("--")
            .is_some_and(|bare| err.contains(&format!("`{bare}`")));
    if !named {
        return Err(format!(
            "{shown}: stderr does not name `{}`: {err}",
            r.names
        ));
    }
    if !o.stdout.is_empty() {
        return Err(format!(
            "{shown}: wrote to stdout: {}",
            String::from_utf8_lossy(&o.stdout)
        ));
    }
    let after = files_in(dir.path());
    if after != before {
        return Err(format!(
            "{shown}: created files {:?}",
            after.difference(&before).collect::<Vec<_>>()
        ));
    }
    Ok(())
}

/// A pending tag whose command/validation now exists must be enabled (removed from `PENDING`):
/// command tags are detected from `--help`, the others by all their rows passing.
#[test]
fn pending_tags_are_still_pending() {
    let help = |cmd: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_roughgas"))
            .args([cmd, "--help"])
            .output()
            .unwrap();
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let rows = rows();
    for tag in PENDING {
        let real = match *tag {
            "hcs" => help("hcs").contains("--json"),
            "sweep" => help("sweep").contains("--vary"),
            "dsmc" => help("dsmc").contains("--hosts"),
            "md" => help("md").contains("--packing"),
            "dsmc-validate" => roughgas::dsmc::DsmcSettings {
                hosts: 0,
                ..Default::default()
            }
            .validate()
            .is_err(),
            "md-validate" => roughgas::md::MdSettings {
                packing: 0.8,
                ..Default::default()
            }
            .validate()
            .is_err(),
            other => {
                let mine: Vec<&Row> = rows.iter().filter(|r| r.tag == other).collect();
                assert!(!mine.is_empty(), "unknown tag {other}");
                mine.iter().all(|r| check(r).is_ok())
            }
        };
        assert!(!real, "`{tag}` now exists: remove it from PENDING in tests/cli_bad_input.rs to enable its rows");
    }
}

/// Issue 14's edge cases that are not bad input: the behaviour chosen for each, so none comes
/// back. (args, expected exit status, substrings stdout+stderr must contain, must not contain).
#[test]
fn edge_cases_behave_as_chosen() {
    /// (args, exit status, must contain, must not contain)
    type Case<'a> = (&'a [&'a str], i32, &'a [&'a str], &'a [&'a str]);
    let cases: &[Case] = &[
        // smooth spheres: the translational HCS, tau_rot undefined, no shouting, no footer
        (
            &["hcs", "--beta", "-1"],
            0,
            &[
                "translational HCS",
                "both spins are frozen",
                "tau_tr = T1tr/T2tr = 1",
            ],
            &[
                "NO HCS",
                "physical branch:",
                "grows without bound",
                "while the host cools",
            ],
        ),
        // elastic smooth spheres: nothing cools
        (
            &["hcs", "--alpha", "1", "--beta", "-1"],
            0,
            &["zeta = 0 ", "keeps its initial value"],
            &["while the host cools", "-0.000000"],
        ),
        // large and tiny numbers in significant digits
        (
            &["hcs", "--mass-ratio", "1e-20"],
            0,
            &["m1/m2=1e-20", "tau_tr = T1tr/T2tr = 1.02271e-19"],
            &["0.000000"],
        ),
        // roots with x < 0 say why they are not physical
        (
            &["hcs"],
            0,
            &["x < 0", "x is a speed ratio", "physical branch:"],
            &["nonpositive         \n  physical"],
        ),
        // smooth spheres in a sweep: rotation_decoupled, not no_hcs
        (
            &[
                "sweep", "--beta", "-1", "--vary", "alpha", "--from", "0.5", "--to", "1",
                "--points", "3",
            ],
            0,
            &["rotation_decoupled"],
            &["no_hcs"],
        ),
        // counts accept integral floats
        (
            &[
                "sweep", "--vary", "alpha", "--from", "0.5", "--to", "1", "--points", "1e1",
            ],
            0,
            &["\n0.5,", "\n1.0,"],
            &[],
        ),
        // md's sample interval has the name dsmc's has; the old name is a hidden alias
        (
            &["md", "--help"],
            0,
            &["--sample-interval"],
            &["--sample-every"],
        ),
        // every --help documents the exit status of an interrupted run
        (&["sweep", "--help"], 0, &["3 interrupted"], &[]),
        (&["dsmc", "--help"], 0, &["3 interrupted"], &[]),
        (&["batch", "--help"], 0, &["3 interrupted"], &[]),
    ];
    for (args, code, has, hasnt) in cases {
        let o = Command::new(env!("CARGO_BIN_EXE_roughgas"))
            .args(*args)
            .output()
            .unwrap();
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(o.status.code(), Some(*code), "{args:?}: {text}");
        for h in *has {
            assert!(text.contains(h), "{args:?}: no `{h}` in:\n{text}");
        }
        for h in *hasnt {
            assert!(!text.contains(h), "{args:?}: `{h}` in:\n{text}");
        }
    }
}

/// (args, must contain, must not contain) of a refusal (exit status 2, nothing on stdout).
type Refusal<'a> = (&'a [&'a str], &'a [&'a str], &'a [&'a str]);

fn check_refusals(cases: &[Refusal]) {
    for (args, has, hasnt) in cases {
        let o = Command::new(env!("CARGO_BIN_EXE_roughgas"))
            .args(*args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
        for h in *has {
            assert!(err.contains(h), "{args:?}: no `{h}` in:\n{err}");
        }
        for h in *hasnt {
            assert!(!err.contains(h), "{args:?}: `{h}` in:\n{err}");
        }
    }
}

/// A flag refused whatever its value says "invalid use of" (it said "invalid value given for
/// `--alpha11`: allowed only together with ...").
#[test]
fn flags_refused_whatever_their_value_say_invalid_use() {
    check_refusals(&[
        (
            &["hcs", "--alpha11", "0.5"],
            &["invalid use of `--alpha11`: only together with --concentration"],
            &["value given", "allowed only"],
        ),
        (
            &["dsmc", "--particles", "100"],
            &["invalid use of `--particles`: only together with --concentration"],
            &["value given"],
        ),
        (
            &["mimic", "--mass-ratio", "2"],
            &["invalid use of `--mass-ratio`: not accepted"],
            &["value given"],
        ),
        (
            &["hcs", "--alpha", "2"],
            &["invalid value 2 for `--alpha`: allowed [0, 1]"],
            &[],
        ),
    ]);
}

/// A value clap refuses reads like the project's own refusals: the flag as `--alpha` (clap
/// wrote `'--alpha <ALPHA>'`) and what is allowed (the choices, or the flag's help with its
/// range).
#[test]
fn refused_values_name_the_flag_and_what_is_allowed() {
    check_refusals(&[
        (
            &["hcs", "--alpha", "x"],
            &[
                "roughgas: error: invalid value 'x' for `--alpha`: invalid float literal",
                "in [0, 1]",
            ],
            &["<ALPHA>", "For more information"],
        ),
        (
            &["hcs", "--theory", "foo"],
            &["invalid value 'foo' for `--theory`: allowed maxwellian, sonine, galerkin"],
            &["<THEORY>"],
        ),
        (
            &[
                "sweep", "--vary", "alpha", "--from", "0", "--to", "1", "--points", "1.5",
            ],
            &["invalid value '1.5' for `--points`: `1.5` is not a whole number >= 0"],
            &["<POINTS>"],
        ),
        (
            &["dsmc", "--hosts", "x"],
            &["for `--hosts`: `x` is not a whole number", "(`--hosts`: "],
            &["<N2>"],
        ),
        (
            &["figure", "nosuch"],
            &["invalid value 'nosuch' for `NAME`: allowed fig2a, fig2b,"],
            &["'<NAME>'"],
        ),
    ]);
}

/// A negative number given to a number flag is refused naming the flag and its range (clap
/// said "unexpected argument '-1' found" for `--dimension`, the `--galerkin-*` flags and
/// mimic's `--from`, `--to`, `--points`, which lacked `allow_hyphen_values`).
#[test]
fn negative_numbers_are_values_of_every_number_flag() {
    check_refusals(&[
        (
            &["hcs", "--dimension", "-1"],
            &["for `--dimension`"],
            &["unexpected argument"],
        ),
        (
            &["md", "--dimension", "-2"],
            &["for `--dimension`"],
            &["unexpected argument"],
        ),
        (
            &["figure", "fig2a", "--dimension", "-1"],
            &["for `--dimension`"],
            &["unexpected argument"],
        ),
        (
            &["hcs", "--theory", "galerkin", "--galerkin-decades", "-1"],
            &["invalid value -1 for `--galerkin-decades`: allowed [1, 8]"],
            &[],
        ),
        (
            &[
                "sweep",
                "--vary",
                "alpha",
                "--from",
                "0.5",
                "--to",
                "1",
                "--theory",
                "galerkin",
                "--galerkin-spin-nodes",
                "-4",
            ],
            &["for `--galerkin-spin-nodes`"],
            &["unexpected argument"],
        ),
        (
            &[
                "hcs",
                "--theory",
                "galerkin",
                "--galerkin-orientation",
                "-1",
            ],
            &["for `--galerkin-orientation`"],
            &["unexpected argument"],
        ),
        (
            &["batch", "p.toml", "--galerkin-laguerre", "-1"],
            &["`--galerkin-laguerre`"],
            &["unexpected argument"],
        ),
        (
            &["mimic", "--from", "-1", "--to", "2"],
            &["for `--from`"],
            &["unexpected argument"],
        ),
        (
            &["mimic", "--from", "0.5", "--to", "2", "--points", "-3"],
            &["for `--points`"],
            &["unexpected argument"],
        ),
    ]);
    // counts accept integral floats (README), like sweep's --points
    let o = Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(["mimic", "--from", "0.5", "--to", "2", "--points", "1e1"])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 2 + 10);
}

/// A huge or tiny value is written in scientific form in a refusal (`--alpha 1e300` was
/// printed with 301 digits).
#[test]
fn refused_huge_values_print_in_scientific_form() {
    check_refusals(&[
        (
            &["hcs", "--alpha", "1e300"],
            &["invalid value 1e300 for `--alpha`: allowed [0, 1]"],
            &["0000000000"],
        ),
        (
            &["hcs", "--theory", "galerkin", "--galerkin-decades", "1e300"],
            &["invalid value 1e300 for `--galerkin-decades`"],
            &["0000000000"],
        ),
        (
            &["hcs", "--mass-ratio", "-1e-320"],
            &["invalid value -1e-320 for `--mass-ratio`"],
            &["0000000000"],
        ),
    ]);
}
