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
        let message = tidy(&e.to_string());
        let (field, message) = split_path(&message);
        ProtocolError {
            file: path.to_path_buf(),
            text: text.to_string(),
            problems: vec![Problem {
                path: field,
                message,
                line: location.as_ref().map(|l| l.line()),
                column: location.as_ref().map(|l| l.column()),
                offset: location.as_ref().map(|l| l.index()),
            }],
        }
    })
}

/// serde_yaml appends " at line L column C"; the diagnostic shows the place itself.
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
