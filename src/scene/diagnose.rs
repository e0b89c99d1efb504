//! Turn a TOML error into a message that names the line and, when it can, the key
//! (`line 4: dsmc.hostz: unknown field ...`).

/// Line number (1-based) of byte `offset` in `text`.
pub fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    // `offset` may fall inside a multi-byte character of random input: count bytes, not chars.
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// The `[section]` header in force at line `line` (1-based), if any. An array of tables
/// (a batch plan's `[[point]]`) is named by its element, `point[i]`, also in a sub-table
/// header of that element (`[point.physics]` is `point[i].physics`).
pub fn section_at(text: &str, line: usize) -> Option<String> {
    let mut section = None;
    let mut arrays: Vec<(String, usize)> = Vec::new();
    for l in text.lines().take(line) {
        let t = l.trim();
        if let Some(rest) = t.strip_prefix("[[") {
            if let Some(end) = rest.find("]]") {
                let name = rest[..end].trim().to_string();
                let i = match arrays.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, count)) => {
                        *count += 1;
                        *count - 1
                    }
                    None => {
                        arrays.push((name.clone(), 1));
                        0
                    }
                };
                section = Some(format!("{name}[{i}]"));
            }
        } else if t.starts_with('[') {
            if let Some(end) = t.find(']') {
                let name = t[1..end].trim();
                // `[a.b]` after `[[a]]` is a table of a's last element
                let element = arrays.iter().find_map(|(a, count)| {
                    name.strip_prefix(a.as_str())
                        .and_then(|r| r.strip_prefix('.'))
                        .map(|r| format!("{a}[{}].{r}", count - 1))
                });
                section = Some(element.unwrap_or_else(|| name.to_string()));
            }
        }
    }
    section
}

/// The bare key assigned on line `line` (text before `=`), if it looks like one.
pub fn key_at(text: &str, line: usize) -> Option<String> {
    let l = text.lines().nth(line.checked_sub(1)?)?;
    let (k, _) = l.split_once('=')?;
    let k = k.trim().trim_matches('"');
    let ok = !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.');
    ok.then(|| k.to_string())
}

/// The line (1-based) where `key` is assigned in `[section]` (or before any section when
/// `section` is `None`), if it is there.
pub fn line_of_key(text: &str, section: Option<&str>, key: &str) -> Option<usize> {
    let mut current: Option<String> = None;
    for (i, l) in text.lines().enumerate() {
        let t = l.trim();
        if t.starts_with('[') && !t.starts_with("[[") {
            if let Some(end) = t.find(']') {
                current = Some(t[1..end].trim().to_string());
            }
            continue;
        }
        if current.as_deref() == section && key_at(text, i + 1).as_deref() == Some(key) {
            return Some(i + 1);
        }
    }
    None
}

/// `origin: line L: section.key: message` for a TOML error at `span`.
pub fn describe(
    origin: &str,
    text: &str,
    span: Option<std::ops::Range<usize>>,
    message: &str,
) -> String {
    let message = message.trim();
    let Some(span) = span else {
        return format!("{origin}: {message}");
    };
    let line = line_of(text, span.start);
    // an unknown field inside an inline table (`physics = { alpah = 0.8 }`) is a key of it
    let inner = text
        .lines()
        .nth(line - 1)
        .filter(|l| l.contains('{'))
        .and_then(|_| message.strip_prefix("unknown field `"))
        .and_then(|r| r.split('`').next());
    let key = key_at(text, line).map(|k| match inner {
        Some(f) => format!("{k}.{f}"),
        None => k,
    });
    let key = match (section_at(text, line), key) {
        (Some(s), Some(k)) => format!("`{s}.{k}`: "),
        (None, Some(k)) => format!("`{k}`: "),
        _ => String::new(),
    };
    format!("{origin}: line {line}: {key}{message}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_line_section_and_key() {
        let t = "# c\n[physics]\nalpha = 0.9\n\n[dsmc]\nhostz = 3\n";
        assert_eq!(line_of(t, t.find("hostz").unwrap()), 6);
        assert_eq!(section_at(t, 6).as_deref(), Some("dsmc"));
        assert_eq!(key_at(t, 6).as_deref(), Some("hostz"));
        assert_eq!(section_at(t, 1), None);
        let d = describe(
            "s.toml",
            t,
            Some(t.find("hostz").unwrap()..t.find("hostz").unwrap() + 5),
            "unknown field",
        );
        assert_eq!(d, "s.toml: line 6: `dsmc.hostz`: unknown field");
    }
}
