//! Every citation of a derivation in the code, the tests, the examples, the README and the
//! derivations themselves names an equation or a section that exists: `md.md eq. 3.4b` needs an
//! equation label `(3.4b)` in derivations/md.md, `observables.md §2` a heading `## 2.` (or a
//! label `(2)`). A renumbered section or a mistyped label fails here with the file and line of
//! the citation (found so: md.md's disks section moved from §10 to §11 and six citations kept
//! "eq. 10.3"; README cited observables.md "eq. 2.2b" for the error bar of eq. 2.6).

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// The files whose text may cite a derivation.
fn sources(root: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
        let Ok(rd) = fs::read_dir(dir) else { return };
        let mut entries: Vec<_> = rd.flatten().map(|e| e.path()).collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, ext, out);
            } else if p.extension().is_some_and(|e| e == ext) {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    for d in ["src", "tests", "examples", "benches"] {
        walk(&root.join(d), "rs", &mut out);
        walk(&root.join(d), "py", &mut out);
    }
    walk(&root.join("derivations"), "md", &mut out);
    out.push(root.join("README.md"));
    out
}

/// `(document, number)` of each citation in `line`: `NAME.md eq. N`, `NAME.md eqs. N`,
/// `NAME.md §N` (an optional comma after `.md`, an optional space after `§`), N digits and dots
/// with an optional letter.
fn citations(line: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = line[from..].find(".md") {
        let at = from + k;
        from = at + 3;
        let start = line[..at]
            .rfind(|c: char| {
                !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '-')
            })
            .map_or(0, |s| s + 1);
        if start == at {
            continue;
        }
        let name = &line[start..at];
        let mut rest = &line[at + 3..];
        rest = rest.strip_prefix(',').unwrap_or(rest);
        let rest = if let Some(r) = rest
            .strip_prefix(" eqs. ")
            .or_else(|| rest.strip_prefix(" eq. "))
        {
            r
        } else if let Some(r) = rest.strip_prefix(" §") {
            r.strip_prefix(' ').unwrap_or(r)
        } else {
            continue;
        };
        // N: digits, then (dot digits)*, then an optional lowercase letter
        let rb = rest.as_bytes();
        let mut n = 0;
        while n < rb.len() && rb[n].is_ascii_digit() {
            n += 1;
        }
        if n == 0 {
            continue;
        }
        while n + 1 < rb.len() && rb[n] == b'.' && rb[n + 1].is_ascii_digit() {
            n += 1;
            while n < rb.len() && rb[n].is_ascii_digit() {
                n += 1;
            }
        }
        if n < rb.len()
            && rb[n].is_ascii_lowercase()
            && !(n + 1 < rb.len() && rb[n + 1].is_ascii_alphabetic())
        {
            n += 1;
        }
        out.push((name.to_string(), rest[..n].to_string()));
    }
    out
}

/// Does derivation `text` have an equation label `(num)` or a heading numbered `num`?
fn has(text: &str, num: &str) -> bool {
    if text.contains(&format!("({num})")) {
        return true;
    }
    text.lines().any(|l| {
        let t = l.trim_start_matches('#');
        t.len() < l.len()
            && t.strip_prefix(' ')
                .and_then(|t| t.strip_prefix(num))
                .is_some_and(|r| {
                    // `## 9. Title` or `### 9.9 Title`, not `### 9.9` for 9
                    r.starts_with(' ')
                        || (r.starts_with('.') && !r[1..].starts_with(|c: char| c.is_ascii_digit()))
                })
    })
}

#[test]
fn the_parser_reads_the_forms_the_code_uses() {
    assert_eq!(
        citations("(derivations/md.md eq. 3.4b; see observables.md §2 and impurity-hcs.md, eqs. 8.10-8.12)."),
        vec![
            ("md".to_string(), "3.4b".to_string()),
            ("observables".to_string(), "2".to_string()),
            ("impurity-hcs".to_string(), "8.10".to_string()),
        ]
    );
    assert_eq!(
        citations("md.md § 9.9, end."),
        vec![("md".into(), "9.9".into())]
    );
    // a word after the number is not a letter suffix; README.md alone is no citation
    assert_eq!(
        citations("md.md §4 and README.md"),
        vec![("md".into(), "4".into())]
    );
    assert_eq!(
        citations("dsmc.md eq. 2.5 then"),
        vec![("dsmc".into(), "2.5".into())]
    );
    let doc = "## 3. Cells\n(3.4b) The balance\n### 9.9 How many\n    x = y    (2.6)\n";
    for n in ["3", "3.4b", "9.9", "2.6"] {
        assert!(has(doc, n), "{n}");
    }
    for n in ["3.4", "9", "2.6b", "10.3"] {
        assert!(!has(doc, n), "{n}");
    }
}

#[test]
fn every_cited_equation_and_section_exists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut docs: BTreeMap<String, Option<String>> = BTreeMap::new();
    let mut missing = Vec::new();
    let mut count = 0;
    for f in sources(root) {
        let Ok(text) = fs::read_to_string(&f) else {
            continue;
        };
        for (ln, line) in text.lines().enumerate() {
            for (name, num) in citations(line) {
                let doc = docs.entry(name.clone()).or_insert_with(|| {
                    fs::read_to_string(root.join("derivations").join(format!("{name}.md"))).ok()
                });
                let Some(doc) = doc else {
                    // a Markdown file outside derivations/ (e.g. ../shared/conventions.md is
                    // copied there; others are not derivations)
                    continue;
                };
                count += 1;
                if !has(doc, &num) {
                    missing.push(format!(
                        "{}:{}: {name}.md {num}",
                        f.strip_prefix(root).unwrap_or(&f).display(),
                        ln + 1
                    ));
                }
            }
        }
    }
    assert!(
        count > 200,
        "only {count} citations found: the parser is broken"
    );
    assert!(
        missing.is_empty(),
        "cited but not in derivations/:\n{}",
        missing.join("\n")
    );
}
