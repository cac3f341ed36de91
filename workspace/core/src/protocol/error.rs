//! Errors that point into the protocol file.

use std::fmt;
use std::path::PathBuf;

/// One thing wrong with a protocol, with its place in the file when known.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Field path such as `subjects[1].segments.forearm.mass_kg`; empty for the document itself.
    pub path: String,
    pub message: String,
    /// 1-based line and column.
    pub line: Option<usize>,
    pub column: Option<usize>,
    /// Byte offset of the place, for diagnostics that show the line.
    pub offset: Option<usize>,
}

/// Everything wrong with a protocol file.
#[derive(Clone, Debug, PartialEq)]
pub struct ProtocolError {
    pub file: PathBuf,
    /// The file's text, so a diagnostic can show the offending line. Empty when the file could not be read.
    pub text: String,
    pub problems: Vec<Problem>,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl fmt::Display for ProtocolError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            match (p.line, p.column) {
                (Some(l), Some(c)) => write!(f, "{}:{l}:{c}: {p}", self.file.display())?,
                _ => write!(f, "{}: {p}", self.file.display())?,
            }
        }
        Ok(())
    }
}

impl std::error::Error for ProtocolError {}
