//! Why a file cannot be read: the file, the 1-based line, and what was expected there.

/// A file the reader refused, with where and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}{}: {problem}", .line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct ReadError {
    /// The file as it was named to the reader.
    pub file: String,
    /// 1-based; `None` when the problem is the file as a whole (it cannot be opened, it has no Trajectories).
    pub line: Option<usize>,
    pub problem: Problem,
}

/// What was wrong. Columns are 1-based, as a spreadsheet shows them.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Problem {
    #[error("could not read the file: {0}")]
    Io(String),
    #[error("the file is empty; expected a section name such as Trajectories")]
    Empty,
    #[error("the text is not UTF-8 (a binary file?); expected a Vicon Nexus CSV export")]
    NotText,
    #[error("the line is longer than {limit} bytes; expected a Vicon Nexus CSV export")]
    LineTooLong { limit: u64 },
    #[error(
        "expected a section name (Trajectories, Devices, Model Outputs, ...) alone on its line, found {found:?}"
    )]
    ExpectedSectionName { found: String },
    #[error(
        "expected a section name after the blank line that ended section {previous:?}, found a data row starting {found:?} (a blank line inside the data?)"
    )]
    RowAfterBlank { previous: String, found: String },
    #[error(
        "expected a data row of section {section:?} or the blank line that ends it, found the section name {found:?}"
    )]
    MissingBlank { section: String, found: String },
    #[error("a second {name:?} section; the first starts on line {first_line}")]
    DuplicateSection { name: String, first_line: usize },
    #[error("expected a rate in Hz after the section name {section:?}, found {found:?}")]
    BadRate { section: String, found: String },
    #[error("expected {expected} of section {section:?}, found the end of the file")]
    EndOfFile {
        expected: &'static str,
        section: String,
    },
    #[error(
        "expected the names row of section {section:?} (two empty cells, then each label at the first column of its group), found {found:?}"
    )]
    ExpectedNames { section: String, found: String },
    #[error(
        "expected the components row of section {section:?} (Frame, Sub Frame, then X, Y, Z ...), found {found:?}{hint}"
    )]
    ExpectedComponents {
        section: String,
        found: String,
        hint: &'static str,
    },
    #[error(
        "expected the units row of section {section:?} (two empty cells, then a unit per column such as mm), found a data row: the units row is missing"
    )]
    MissingUnits { section: String },
    #[error(
        "expected the units row of section {section:?} (two empty cells, then a unit per column such as mm), found {found:?}"
    )]
    ExpectedUnits { section: String, found: String },
    #[error("section {section:?} has no data columns after Frame and Sub Frame")]
    NoColumns { section: String },
    #[error(
        "column {column} ({component:?}) of section {section:?} has no label: expected a label on the names row at column 3"
    )]
    UnnamedColumn {
        section: String,
        column: usize,
        component: String,
    },
    #[error(
        "label {label:?} at column {column} of section {section:?} has no components below it: the components row ends at column {width}"
    )]
    LabelWithoutComponents {
        section: String,
        label: String,
        column: usize,
        width: usize,
    },
    #[error(
        "expected a component name at column {column} (under {label:?}) of section {section:?}, found an empty cell"
    )]
    EmptyComponent {
        section: String,
        label: String,
        column: usize,
    },
    #[error(
        "expected the components X, Y, Z under trajectory {label:?} (column {column}), found {found}"
    )]
    TrajectoryComponents {
        label: String,
        column: usize,
        found: String,
    },
    #[error(
        "expected a length unit (mm, cm or m) for trajectory {label:?} at column {column}, found {found:?}"
    )]
    LengthUnit {
        label: String,
        column: usize,
        found: String,
    },
    #[error(
        "unit {found:?} at column {column} is beyond the {width} columns of the components row"
    )]
    UnitWithoutColumn {
        found: String,
        column: usize,
        width: usize,
    },
    #[error(
        "label {label:?} appears twice in section {section:?}, at columns {first_column} and {column}"
    )]
    DuplicateLabel {
        section: String,
        label: String,
        first_column: usize,
        column: usize,
    },
    #[error("component {component:?} appears twice under {label:?} in section {section:?}")]
    DuplicateComponent {
        section: String,
        label: String,
        component: String,
    },
    #[error(
        "expected {expected} cells (Frame, Sub Frame and one per column of the header), found {found}"
    )]
    RowWidth { expected: usize, found: usize },
    #[error(
        "expected nothing beyond the {width} columns of the header, found {found:?} in column {column}"
    )]
    ExtraCell {
        width: usize,
        column: usize,
        found: String,
    },
    #[error(
        "the file ends in the middle of a row: expected {expected} cells, found {found} (a truncated file?)"
    )]
    Truncated { expected: usize, found: usize },
    #[error("expected a frame number (a whole number) in column 1, found {found:?}")]
    BadFrame { found: String },
    #[error("expected a sub-frame number (a whole number) in column 2, found {found:?}")]
    BadSubFrame { found: String },
    #[error(
        "expected a number or an empty cell in column {column} ({label}.{component}), found {found:?}"
    )]
    BadNumber {
        column: usize,
        label: String,
        component: String,
        found: String,
    },
    #[error("the Trajectories section has no data rows")]
    NoTrajectoryRows,
    #[error("expected a Trajectories section; the file holds {}", found_list(.found))]
    NoTrajectories { found: Vec<(String, usize)> },
}

fn found_list(found: &[(String, usize)]) -> String {
    if found.is_empty() {
        return "no section".into();
    }
    found
        .iter()
        .map(|(name, line)| format!("{name:?} (line {line})"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A piece of a line short enough to quote in a message.
pub(crate) fn quote(text: &str) -> String {
    const MAX: usize = 60;
    match text.char_indices().nth(MAX) {
        Some((end, _)) => format!("{}...", &text[..end]),
        None => text.to_string(),
    }
}
