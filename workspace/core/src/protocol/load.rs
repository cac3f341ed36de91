//! Reading a protocol file. The one place that knows the YAML library, so swapping it is one change.

use std::path::Path;

use super::error::{Problem, ProtocolError};
use super::raw::RawProtocol;

/// Reads and parses `path`. Every error carries the file and, where the parser knows it, line and column.
pub fn load(path: &Path) -> Result<(RawProtocol, String), ProtocolError> {
    let text = std::fs::read_to_string(path).map_err(|e| ProtocolError {
        file: path.to_path_buf(),
        text: String::new(),
        problems: vec![Problem {
            path: String::new(),
            message: format!("cannot read the protocol: {e}"),
            line: None,
            column: None,
            offset: None,
        }],
    })?;
    let raw = load_str(path, &text)?;
    Ok((raw, text))
}

pub fn load_str(path: &Path, text: &str) -> Result<RawProtocol, ProtocolError> {
    serde_yaml::from_str::<RawProtocol>(text).map_err(|e| {
        let location = e.location();
        let message = suggest(&tidy(&e.to_string()));
        let (field, message) = split_path(&message);
        let (field, place) = match location {
            Some(l) => {
                let (field, place) =
                    refine(text, &field, &message, (l.line(), l.column(), l.index()));
                (field, Some(place))
            }
            None => (field, None),
        };
        ProtocolError {
            file: path.to_path_buf(),
            text: text.to_string(),
            problems: vec![Problem {
                path: field,
                message,
                line: place.map(|p| p.0),
                column: place.map(|p| p.1),
                offset: place.map(|p| p.2),
            }],
        }
    })
}

/// For a bad value, serde_yaml points at the start of the mapping that holds it and leaves the field out of the
/// path. When the message names the value it found, look for `key: value` in that mapping (the next lines, at most
/// 60) and point at the value itself, with the key added to the path.
fn refine(
    text: &str,
    path: &str,
    message: &str,
    place: (usize, usize, usize),
) -> (String, (usize, usize, usize)) {
    let unchanged = (path.to_string(), place);
    let Some(found) = message
        .rsplit_once("found ")
        .map(|(_, v)| v.trim_matches('`'))
    else {
        return unchanged;
    };
    if found.is_empty() {
        return unchanged;
    }
    let (mut line, mut line_start) = (place.0, place.2.min(text.len()));
    let mut from = line_start;
    for _ in 0..60 {
        let line_end = text[line_start..]
            .find('\n')
            .map_or(text.len(), |i| line_start + i);
        let segment = &text[from..line_end];
        let needle = format!(": {found}");
        if let Some(i) = segment.find(&needle) {
            let after = segment[i + needle.len()..].chars().next();
            if matches!(after, None | Some(' ' | ',' | '}' | '\r' | '#')) {
                let key_end = from + i;
                let key_start = text[..key_end]
                    .rfind(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .map_or(0, |k| k + 1);
                let key = &text[key_start..key_end];
                let value_at = key_end + 2;
                let column = value_at - text[..value_at].rfind('\n').map_or(0, |k| k + 1) + 1;
                let path = if path.is_empty() || path.ends_with(key) {
                    path.to_string()
                } else {
                    format!("{path}.{key}")
                };
                return (path, (line, column, value_at));
            }
        }
        if line_end >= text.len() {
            break;
        }
        line += 1;
        line_start = line_end + 1;
        from = line_start;
    }
    unchanged
}

/// serde_yaml appends " at line L column C"; the diagnostic shows the place itself.
/// Edit distance, for "did you mean": field names are short, so the plain quadratic table is fine.
fn distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let here = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(here + 1);
            prev = here;
        }
    }
    row[b.len()]
}

/// serde lists every field it expected after an unknown one; a misspelling deserves the nearest of them named.
fn suggest(message: &str) -> String {
    let Some(rest) = message.strip_prefix("unknown field `").or_else(|| {
        message
            .find(": unknown field `")
            .map(|i| &message[i + ": unknown field `".len()..])
    }) else {
        return message.to_string();
    };
    let Some((unknown, expected)) = rest.split_once('`') else {
        return message.to_string();
    };
    let nearest = expected
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|name| (distance(unknown, name), name))
        .min();
    match nearest {
        Some((d, name)) if d > 0 && d <= 2.max(unknown.chars().count() / 3) => {
            format!("{message}; did you mean `{name}`?")
        }
        _ => message.to_string(),
    }
}

fn tidy(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

/// serde_yaml prefixes the field path as `a.b[1].c: `; keep it apart so it can be shown first.
fn split_path(message: &str) -> (String, String) {
    if let Some((head, rest)) = message.split_once(": ") {
        let looks_like_path = !head.is_empty()
            && head
                .chars()
                .all(|c| c.is_alphanumeric() || matches!(c, '_' | '.' | '[' | ']' | '-'));
        if looks_like_path {
            return (head.to_string(), rest.to_string());
        }
    }
    (String::new(), message.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_value_in_a_flow_mapping_is_pointed_at_itself() {
        let text = "armbench: 1\nstudy: { id: x, title: y }\nsubjects:\n  - { id: a, sex: male, body_mass_kg: -5 }\n";
        let err = load_str(Path::new("p.yaml"), text).expect_err("must fail");
        let p = &err.problems[0];
        let line4 = text.lines().nth(3).expect("line 4");
        assert_eq!(
            (p.line, p.column),
            (Some(4), Some(line4.find("-5").expect("value") + 1)),
            "{p:?}"
        );
        assert_eq!(
            &text[p.offset.expect("offset")..p.offset.expect("offset") + 2],
            "-5"
        );
        assert_eq!(p.path, "subjects[0].body_mass_kg");
        assert!(
            p.message.contains("expected a positive number, found -5"),
            "{}",
            p.message
        );
    }

    #[test]
    fn a_bad_value_in_a_block_mapping_gets_its_own_line_and_field() {
        let text = "armbench: 1\nsubjects:\n  - id: a\n    segments:\n      forearm:\n        length_m: 0.3\n        mass_kg: -1.25\n";
        let err = load_str(Path::new("p.yaml"), text).expect_err("must fail");
        let p = &err.problems[0];
        assert_eq!((p.line, p.column), (Some(7), Some(18)), "{p:?}");
        assert_eq!(p.path, "subjects[0].segments.forearm.mass_kg");
        assert!(
            p.message
                .contains("expected a positive number, found -1.25"),
            "{}",
            p.message
        );
    }
}

#[cfg(test)]
mod suggestion_tests {
    use super::*;

    #[test]
    fn a_near_miss_gets_the_nearest_field_and_a_far_one_nothing() {
        assert_eq!(
            suggest("unknown field `titel`, expected one of `id`, `title`, `description`"),
            "unknown field `titel`, expected one of `id`, `title`, `description`; did you mean `title`?"
        );
        assert_eq!(
            suggest("unknown field `cutof_hz`, expected `order` or `cutoff_hz`"),
            "unknown field `cutof_hz`, expected `order` or `cutoff_hz`; did you mean `cutoff_hz`?"
        );
        let far = "unknown field `colour`, expected one of `id`, `title`";
        assert_eq!(suggest(far), far);
        assert_eq!(distance("kitten", "sitting"), 3);
    }
}
