//! The text of TOML syntax and schema errors: the section and the key at fault, with line and
//! column.

/// "line L, column C" (1-based) of byte `offset` in `text`.
pub(super) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rsplit('\n')
        .next()
        .map(|l| l.chars().count())
        .unwrap_or(0)
        + 1;
    (line, col)
}

fn at(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    match span {
        Some(s) => {
            let (l, c) = line_col(text, s.start);
            format!(" (line {l}, column {c})")
        }
        None => String::new(),
    }
}

/// A TOML syntax error: "invalid TOML: <message> (line L, column C)".
pub(super) fn syntax_message(text: &str, e: &toml::de::Error) -> String {
    format!("invalid TOML: {}{}", e.message().trim(), at(text, e.span()))
}

/// Where an error happened, from the serde path: the section (`[simulation]`, `[[bodies]] #2`,
/// `the top level`) and the key inside it (`mass`, `inertia[1]`), if any.
fn split_path(segs: &[&serde_path_to_error::Segment]) -> (String, Option<String>) {
    use serde_path_to_error::Segment;
    let mut i = 0;
    let section = match (segs.first(), segs.get(1)) {
        (Some(Segment::Map { key }), Some(Segment::Seq { index })) => {
            i = 2;
            format!("[[{key}]] #{}", index + 1)
        }
        (Some(Segment::Map { key }), _) if segs.len() > 1 || !is_top_level_key(key) => {
            i = 1;
            format!("[{key}]")
        }
        _ => "at the top level".to_string(),
    };
    let mut key = String::new();
    for s in &segs[i..] {
        match s {
            Segment::Map { key: k } => {
                if !key.is_empty() {
                    key.push('.');
                }
                key.push_str(k);
            }
            Segment::Seq { index } => key.push_str(&format!("[{index}]")),
            Segment::Enum { .. } | Segment::Unknown => {}
        }
    }
    (section, if key.is_empty() { None } else { Some(key) })
}

/// Top-level keys that are plain values rather than tables (none today: every top-level key of
/// a case is a table or an array of tables).
fn is_top_level_key(_key: &str) -> bool {
    false
}

/// serde's ", expected one of `a`, `b`" / ", expected `a` or `b`" / ", there are no fields" →
/// " (expected one of a, b)" / " (expected a or b)" / "".
fn expected_clause(tail: &str) -> String {
    let t = tail.trim_start_matches(',').trim();
    match t.strip_prefix("expected ") {
        Some(x) => format!(" (expected {})", strip_ticks(x)),
        None => String::new(),
    }
}

/// "`a`, `b`, `c`" → "a, b, c".
fn strip_ticks(s: &str) -> String {
    s.replace('`', "")
}

/// Turns a serde/toml schema error into "unknown key `masss` in [[bodies]] #1 (expected one of
/// name, bem_body, ...) (line 7, column 1)" and the like.
pub(super) fn schema_message(
    text: &str,
    e: &serde_path_to_error::Error<toml::de::Error>,
) -> String {
    let inner = e.inner();
    let msg = inner.message().trim();
    let segs: Vec<&serde_path_to_error::Segment> = e.path().iter().collect();
    let (section, key) = split_path(&segs);
    let loc = at(text, inner.span());
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        // "unknown field `x`, expected one of `a`, `b`" | "..., expected `a`" | "..., there are no
        // fields"
        let (name, tail) = rest.split_once('`').unwrap_or((rest, ""));
        // The unknown key itself is the last path segment; the section is what holds it.
        let ends_with_name =
            matches!(segs.last(), Some(serde_path_to_error::Segment::Map { key }) if key == name);
        let n = if ends_with_name {
            segs.len() - 1
        } else {
            segs.len()
        };
        let (section, _) = split_path(&segs[..n]);
        let expected = expected_clause(tail);
        if section == "at the top level" {
            return format!("unknown key `{name}` at the top level{expected}{loc}");
        }
        return format!("unknown key `{name}` in {section}{expected}{loc}");
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        let name = rest.split('`').next().unwrap_or(rest);
        let full = match &key {
            Some(k) => format!("{k}.{name}"),
            None => name.to_string(),
        };
        if section == "at the top level" {
            return match name {
                "bodies" => format!("missing [[bodies]]: a case needs at least one body{loc}"),
                _ => format!("missing table [{name}]{loc}"),
            };
        }
        return format!("missing key `{full}` in {section}{loc}");
    }
    let key_text = match &key {
        Some(k) => format!("key `{k}` in {section}"),
        None => section.clone(),
    };
    if let Some(rest) = msg.strip_prefix("unknown variant `") {
        let (value, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let expected = expected_clause(tail);
        return format!("unknown value \"{value}\" for {key_text}{expected}{loc}");
    }
    if msg.contains("untagged enum Inertia") {
        return format!(
            "{key_text}: expected [Ixx, Iyy, Izz] or a 3×3 matrix [[..], [..], [..]] \
         of numbers{loc}"
        );
    }
    if msg.contains("untagged enum Matrix6") {
        return format!(
            "{key_text}: expected 6 numbers (the diagonal) or a 6×6 matrix (6 rows of \
         6 numbers){loc}"
        );
    }
    format!("{key_text}: {msg}{loc}")
}

// ---------------------------------------------------------------------------------------------
