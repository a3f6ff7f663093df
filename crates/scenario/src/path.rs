//! Field paths into a scenario's JSON tree, as `--set PATH=VALUE` and sweep axes write them:
//! object keys joined by `.`, a list element by its 0-based index in brackets
//! (`traffic.classes[1].share`, `road.profile.wavelengths[0]`), the notation every error uses
//! for list elements.
//!
//! A path is written in one spelling only: keys are non-empty and hold no `.`, `[` or `]`; an
//! index is a whole number without a sign, blanks or leading zeros (`[0]`, `[12]`, never `[01]`
//! or `[-1]`). So two paths name the same field exactly when they are the same text, and a case
//! id hashed from the text does not depend on how the path was typed.

use std::fmt;

/// One step of a field path: an object key or a list index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Segment<'a> {
    /// The field `key` of an object.
    Key(&'a str),
    /// The element at this 0-based index of a list.
    Index(usize),
}

/// A parsed field path: its segments in order (never empty, starting with a key).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldPath<'a> {
    /// The steps from the scenario's top.
    pub segments: Vec<Segment<'a>>,
}

impl<'a> FieldPath<'a> {
    /// Parses `text` (see the module docs); the error says what is wrong with it.
    pub fn parse(text: &'a str) -> Result<Self, String> {
        if text.is_empty() {
            return Err("the path is empty".into());
        }
        let mut segments = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(at) => part.split_at(at),
                None => (part, ""),
            };
            if key.is_empty() {
                return Err(if part.is_empty() {
                    "a field name between two dots (or at an end) is empty".into()
                } else {
                    format!("`{part}` has no field name before its index")
                });
            }
            if key.contains(']') {
                return Err(format!("`{part}`: `]` without `[`"));
            }
            segments.push(Segment::Key(key));
            while !rest.is_empty() {
                let Some(inner) = rest.strip_prefix('[') else {
                    return Err(format!(
                        "`{part}`: only indices `[i]` may follow a field name inside one segment"
                    ));
                };
                let Some(close) = inner.find(']') else {
                    return Err(format!("`{part}`: `[` without `]`"));
                };
                let digits = &inner[..close];
                segments.push(Segment::Index(index(digits).ok_or_else(|| {
                    format!(
                        "`[{digits}]` is not a list index: a whole number ≥ 0 without sign, blanks or leading zeros"
                    )
                })?));
                rest = &inner[close + 1..];
            }
        }
        Ok(FieldPath { segments })
    }
}

/// The index `digits` spells, if it is one (no sign, no leading zero, fits a `usize`).
fn index(digits: &str) -> Option<usize> {
    let canonical = !digits.is_empty()
        && digits.bytes().all(|b| b.is_ascii_digit())
        && (digits == "0" || !digits.starts_with('0'));
    canonical.then(|| digits.parse().ok()).flatten()
}

impl fmt::Display for FieldPath<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&render(&self.segments))
    }
}

/// The path text of `segments` (`a.b[1].c`); empty for none.
pub fn render(segments: &[Segment<'_>]) -> String {
    let mut out = String::new();
    for segment in segments {
        match segment {
            Segment::Key(key) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Index(i) => {
                out.push('[');
                out.push_str(&i.to_string());
                out.push(']');
            }
        }
    }
    out
}

/// True when the field at `inner` is the field `outer` or lies inside it: `outer` itself, or
/// `outer` followed by `.key` or `[i]` (`traffic.classes[1].share` lies within
/// `traffic.classes`, `traffic.classes[1]` and itself, not within `traffic.class`).
pub fn within(inner: &str, outer: &str) -> bool {
    inner
        .strip_prefix(outer)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
}

/// `a[0].b[12].c` → `a.b.c`: the field a path names, whichever list elements it goes through.
pub fn without_indices(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    let mut depth = 0usize;
    for ch in path.chars() {
        match ch {
            '[' => depth += 1,
            ']' => depth = depth.saturating_sub(1),
            _ if depth == 0 => out.push(ch),
            _ => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_into_keys_and_indices_and_render_back() {
        let p = FieldPath::parse("traffic.classes[1].share").unwrap();
        assert_eq!(
            p.segments,
            [
                Segment::Key("traffic"),
                Segment::Key("classes"),
                Segment::Index(1),
                Segment::Key("share")
            ]
        );
        for text in [
            "speed",
            "road.profile.wavelengths[0]",
            "a[0][12].b",
            "traffic.classes[10].vehicle.suspension.damping",
        ] {
            assert_eq!(FieldPath::parse(text).unwrap().to_string(), text);
        }
    }

    #[test]
    fn every_other_spelling_is_refused_with_the_reason() {
        for (text, says) in [
            ("", "empty"),
            ("a..b", "empty"),
            (".a", "empty"),
            ("a.", "empty"),
            ("[0]", "no field name"),
            ("a.[0]", "no field name"),
            ("a[01]", "leading zeros"),
            ("a[-1]", "not a list index"),
            ("a[ 1]", "not a list index"),
            ("a[]", "not a list index"),
            ("a[1", "without `]`"),
            ("a]1", "without `[`"),
            ("a[1]b", "only indices"),
            ("a[99999999999999999999999]", "not a list index"),
        ] {
            let e = FieldPath::parse(text).unwrap_err();
            assert!(e.contains(says), "{text}: {e}");
        }
    }

    #[test]
    fn within_follows_keys_and_indices_only() {
        assert!(within("traffic.classes[1].share", "traffic.classes"));
        assert!(within("traffic.classes[1].share", "traffic.classes[1]"));
        assert!(within("traffic.classes[1]", "traffic.classes[1]"));
        assert!(!within("traffic.classes[1]", "traffic.classes[1].share"));
        assert!(!within("traffic.classes[10]", "traffic.classes[1]"));
        assert!(!within(
            "vehicle.suspension.dampingx",
            "vehicle.suspension.damping"
        ));
        assert_eq!(without_indices("a[0].b[12].c"), "a.b.c");
    }
}
