//! Finds where a field path such as `subjects[1].segments.forearm.mass_kg` is written in block-style YAML, for
//! problems found after parsing (references, cross-field checks), where the parser's locations are gone.

use std::collections::HashMap;

/// Line, column (1-based) and byte offset of the deepest part of `path` found in `text`.
pub fn locate(text: &str, path: &str) -> Option<(usize, usize, usize)> {
    let index = index(text);
    let mut wanted = path.to_string();
    loop {
        if let Some(found) = index.get(&wanted) {
            return Some(*found);
        }
        // Fall back to the nearest enclosing field.
        let cut = wanted.rfind(['.', '['])?;
        wanted.truncate(cut);
        if wanted.is_empty() {
            return None;
        }
    }
}

fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '#') if i == 0 || line[..i].ends_with(' ') => return &line[..i],
            _ => {}
        }
    }
    line
}

fn key_of(content: &str) -> Option<(&str, &str)> {
    let (key, rest) = content.split_once(':')?;
    let key = key.trim().trim_matches(['"', '\'']);
    if key.is_empty() || key.contains(' ') && !key.starts_with(['"', '\'']) {
        return None;
    }
    if !(rest.is_empty() || rest.starts_with(' ')) {
        return None;
    }
    Some((key, rest))
}

fn join(stack: &[(usize, String)]) -> String {
    let mut out = String::new();
    for (_, part) in stack {
        if part.starts_with('[') || out.is_empty() {
            out.push_str(part);
        } else {
            out.push('.');
            out.push_str(part);
        }
    }
    out
}

fn index(text: &str) -> HashMap<String, (usize, usize, usize)> {
    let mut found = HashMap::new();
    let mut stack: Vec<(usize, String)> = Vec::new();
    let mut counters: HashMap<String, usize> = HashMap::new();
    let mut offset = 0;
    for (number, raw_line) in text.split_inclusive('\n').enumerate() {
        let line_start = offset;
        offset += raw_line.len();
        let line = strip_comment(raw_line.trim_end_matches(['\n', '\r']));
        let content = line.trim_start();
        if content.is_empty() || content.starts_with("---") {
            continue;
        }
        let mut indent = line.len() - content.len();
        let mut content = content;
        let is_item = content == "-" || content.starts_with("- ");
        // A key at the same indent as a sequence item's dash belongs above it only for the compact style.
        while let Some((top_indent, part)) = stack.last() {
            let compact_parent = is_item && *top_indent == indent && !part.starts_with('[');
            if *top_indent > indent || (*top_indent == indent && !compact_parent) {
                stack.pop();
            } else {
                break;
            }
        }
        if is_item {
            let parent = join(&stack);
            let n = counters.entry(parent).or_insert(0);
            stack.push((indent, format!("[{n}]")));
            *n += 1;
            found
                .entry(join(&stack))
                .or_insert((number + 1, indent + 1, line_start + indent));
            content = content[1..].trim_start();
            indent = line.len() - content.len();
            if content.is_empty() {
                continue;
            }
        }
        if let Some((key, rest)) = key_of(content) {
            stack.push((indent, key.to_string()));
            let value_col = if rest.trim().is_empty() {
                indent
            } else {
                indent + key.len() + 1 + (rest.len() - rest.trim_start().len())
            };
            found.insert(
                join(&stack),
                (number + 1, value_col + 1, line_start + value_col),
            );
            let rest = rest.trim();
            // A scalar or flow value closes the field at once; a block scalar's lines are not fields.
            if !rest.is_empty() && !rest.starts_with('|') && !rest.starts_with('>') {
                stack.pop();
            }
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::locate;

    const DOC: &str = "armbench: 1\nsubjects:\n  - id: male\n    segments:\n      forearm:\n        mass_kg: -0.6  # bad\n  - id: female\n    segments:\n      upper_arm:\n        length_m: 0.263\nloads_kg: [1, 3]\nlist:\n- a: 1\n- a: 2\n";

    fn check(path: &str, expected: Option<(usize, usize)>) {
        assert_eq!(
            locate(DOC, path).map(|(l, c, _)| (l, c)),
            expected,
            "{path}"
        );
    }

    #[test]
    fn finds_fields_items_and_falls_back_to_the_parent() {
        check("armbench", Some((1, 11)));
        check("subjects[0].segments.forearm.mass_kg", Some((6, 18)));
        check("subjects[1].id", Some((7, 9)));
        check("subjects[1].segments.upper_arm.length_m", Some((10, 19)));
        check("subjects[1].segments.upper_arm.com_ratio", Some((9, 7)));
        check("loads_kg[1]", Some((11, 11)));
        check("list[1].a", Some((14, 6)));
        check("nowhere", None);
    }
}
