//! SVG inspection for the figure tests (parses with roxmltree; never compares bytes).
#![allow(dead_code)]

/// A parsed SVG document.
pub struct Svg {
    doc_text: String,
}

impl Svg {
    pub fn parse(text: &str) -> Svg {
        roxmltree::Document::parse(text).expect("the SVG is well-formed XML");
        Svg { doc_text: text.to_string() }
    }
    fn with<R>(&self, f: impl FnOnce(&roxmltree::Document) -> R) -> R {
        let doc = roxmltree::Document::parse(&self.doc_text).unwrap();
        f(&doc)
    }
    /// Text content of every `<text>` element.
    pub fn texts(&self) -> Vec<String> {
        self.with(|d| {
            d.descendants().filter(|n| n.has_tag_name("text")).map(|n| n.text().unwrap_or("").trim().to_string()).collect()
        })
    }
    pub fn has_text(&self, t: &str) -> bool {
        self.texts().iter().any(|x| x == t)
    }
    pub fn count_text(&self, t: &str) -> usize {
        self.texts().iter().filter(|x| *x == t).count()
    }
    /// Number of `<circle>` elements, filled (`fill` not none) or open.
    pub fn circles(&self, filled: bool) -> usize {
        self.with(|d| {
            d.descendants()
                .filter(|n| n.has_tag_name("circle"))
                .filter(|n| (n.attribute("fill").unwrap_or("none") != "none") == filled)
                .count()
        })
    }
    /// Elements with tag `tag` whose stroke or fill is `color` (e.g. "#0072B2").
    pub fn count_colored(&self, tag: &str, color: &str) -> usize {
        self.with(|d| {
            d.descendants()
                .filter(|n| n.has_tag_name(tag))
                .filter(|n| {
                    n.attribute("stroke").is_some_and(|c| c.eq_ignore_ascii_case(color))
                        || n.attribute("fill").is_some_and(|c| c.eq_ignore_ascii_case(color))
                })
                .count()
        })
    }
}
