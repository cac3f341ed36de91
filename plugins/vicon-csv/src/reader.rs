//! The streaming reader: one line in memory at a time, each data row parsed straight into its columns.

use std::fs::File;
use std::io::{self, BufRead, BufReader, Read};
use std::path::Path;

use crate::capture::{Capture, Component, Label, Section, SectionKind};
use crate::error::{Problem, ReadError, quote};
use crate::grammar::{self, Decimal, Delimiter, is_blank, lone_cell, whole};
use crate::header::{self, Header, Rows};

/// No header or data row comes near this; a longer "line" is a binary file without newlines, which must not
/// be read into memory whole.
const MAX_LINE: u64 = 16 << 20;

/// How to read. The default detects the delimiter.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// `None`: the first separator on the first components row (`Frame,` or `Frame;`).
    pub delimiter: Option<Delimiter>,
}

impl ReadOptions {
    pub fn read(&self, path: impl AsRef<Path>) -> Result<Capture, ReadError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let file = File::open(path).map_err(|e| ReadError {
            file: name.clone(),
            line: None,
            problem: Problem::Io(e.to_string()),
        })?;
        self.read_from(BufReader::with_capacity(1 << 16, file), &name)
    }

    /// Reads from any buffered input; `name` stands for the file in messages.
    pub fn read_from(&self, input: impl BufRead, name: &str) -> Result<Capture, ReadError> {
        Parser {
            lines: Lines {
                input,
                text: String::new(),
                number: 0,
                newline: false,
            },
            file: name,
            delimiter: self.delimiter,
            sections: Vec::new(),
            warnings: Vec::new(),
        }
        .run()
    }
}

/// Reads a Nexus CSV file, detecting the delimiter.
pub fn read(path: impl AsRef<Path>) -> Result<Capture, ReadError> {
    ReadOptions::default().read(path)
}

/// Reads Nexus CSV text from any buffered input; `name` stands for the file in messages.
pub fn read_from(input: impl BufRead, name: &str) -> Result<Capture, ReadError> {
    ReadOptions::default().read_from(input, name)
}

struct Lines<R> {
    input: R,
    /// The current line without its line ending; reused, so reading allocates only when a line is longer
    /// than any before.
    text: String,
    number: usize,
    /// Whether the current line ended with a newline: a short last row without one is a truncated file.
    newline: bool,
}

impl<R: BufRead> Lines<R> {
    fn advance(&mut self) -> Result<bool, (usize, Problem)> {
        self.text.clear();
        let next = self.number + 1;
        let read = match (&mut self.input)
            .take(MAX_LINE + 1)
            .read_line(&mut self.text)
        {
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::InvalidData => {
                return Err((next, Problem::NotText));
            }
            Err(e) => return Err((next, Problem::Io(e.to_string()))),
        };
        if read == 0 {
            return Ok(false);
        }
        self.number = next;
        self.newline = self.text.ends_with('\n');
        if !self.newline && read as u64 > MAX_LINE {
            return Err((next, Problem::LineTooLong { limit: MAX_LINE }));
        }
        let end = self.text.trim_end_matches(['\n', '\r']).len();
        self.text.truncate(end);
        if self.number == 1 && self.text.starts_with('\u{feff}') {
            self.text.drain(..'\u{feff}'.len_utf8());
        }
        Ok(true)
    }

    fn text(&self) -> &str {
        &self.text
    }
}

struct Parser<'a, R> {
    lines: Lines<R>,
    file: &'a str,
    delimiter: Option<Delimiter>,
    sections: Vec<Section>,
    warnings: Vec<String>,
}

/// What one section's data rows accumulate.
struct Columns {
    frame: Vec<u64>,
    sub_frame: Vec<u32>,
    values: Vec<Vec<f64>>,
    empty_cells: usize,
}

impl<R: BufRead> Parser<'_, R> {
    fn error(&self, line: usize, problem: Problem) -> ReadError {
        ReadError {
            file: self.file.to_string(),
            line: Some(line),
            problem,
        }
    }

    fn here(&self, problem: Problem) -> ReadError {
        self.error(self.lines.number, problem)
    }

    fn advance(&mut self) -> Result<bool, ReadError> {
        self.lines
            .advance()
            .map_err(|(line, problem)| self.error(line, problem))
    }

    /// The next line of a section's header, which must be there.
    fn expect(&mut self, expected: &'static str, section: &str) -> Result<(), ReadError> {
        if self.advance()? {
            Ok(())
        } else {
            Err(self.error(
                self.lines.number + 1,
                Problem::EndOfFile {
                    expected,
                    section: section.to_string(),
                },
            ))
        }
    }

    fn run(mut self) -> Result<Capture, ReadError> {
        'sections: loop {
            loop {
                if !self.advance()? {
                    break 'sections;
                }
                if !is_blank(self.lines.text(), self.delimiter) {
                    break;
                }
            }
            self.section()?;
        }

        let whole_file = |problem| ReadError {
            file: self.file.to_string(),
            line: None,
            problem,
        };
        if self.sections.is_empty() {
            return Err(whole_file(Problem::Empty));
        }
        let Some(trajectories) = self
            .sections
            .iter()
            .position(|s| s.kind == SectionKind::Trajectories)
        else {
            let found = self
                .sections
                .iter()
                .map(|s| (s.name.clone(), s.line))
                .collect();
            return Err(whole_file(Problem::NoTrajectories { found }));
        };

        let rate = self.sections[trajectories].rate_hz;
        for s in &self.sections {
            let per_frame = s.sub_frame.iter().max().map_or(1, |&m| u64::from(m) + 1);
            if per_frame > 1 && (s.rate_hz - per_frame as f64 * rate).abs() > 1e-6 * s.rate_hz {
                self.warnings.push(format!(
                    "{}: {per_frame} sub-frames per frame at {} Hz do not match the trajectory rate of {rate} Hz",
                    s.name, s.rate_hz
                ));
            }
        }

        Ok(Capture {
            file: self.file.to_string(),
            sections: self.sections,
            trajectories,
            warnings: self.warnings,
        })
    }

    /// Reads one section; the current line is its name. Consumes the blank line that ends it, if any.
    fn section(&mut self) -> Result<(), ReadError> {
        let name_line = self.lines.number;
        let name = self.section_name()?;
        if let Some(first) = self.sections.iter().find(|s| s.name == name) {
            return Err(self.here(Problem::DuplicateSection {
                name,
                first_line: first.line,
            }));
        }
        let kind = SectionKind::from_name(&name);

        self.expect("the rate line", &name)?;
        let rate_hz = self.rate(&name)?;

        self.expect("the names row", &name)?;
        let names_line = self.lines.number;
        let names = self.lines.text().to_string();
        if lone_cell(&names, self.delimiter)
            .0
            .eq_ignore_ascii_case("Frame")
        {
            return Err(self.here(Problem::ExpectedNames {
                section: name,
                found: quote(&names),
            }));
        }

        self.expect("the components row", &name)?;
        let components = self.lines.text().to_string();
        let delimiter = match self.delimiter {
            Some(d) => d,
            None => {
                let d = Delimiter::detect(&components)
                    .or_else(|| Delimiter::detect(&names))
                    .unwrap_or(Delimiter::Comma);
                self.delimiter = Some(d);
                d
            }
        };

        self.expect("the units row", &name)?;
        let header = header::parse(&Rows {
            section: &name,
            kind,
            names_line,
            names: &names,
            components: &components,
            units: self.lines.text(),
            delimiter,
        })
        .map_err(|(line, problem)| self.error(line, problem))?;

        let columns = self.rows(&name, &header, delimiter)?;
        if kind == SectionKind::Trajectories && columns.frame.is_empty() {
            return Err(self.error(name_line, Problem::NoTrajectoryRows));
        }

        let mut values = columns.values.into_iter();
        let labels = header
            .groups
            .into_iter()
            .map(|g| Label {
                name: g.label,
                components: g
                    .components
                    .into_iter()
                    .zip(g.file_units)
                    .map(|(component, file_units)| Component {
                        name: component,
                        units: if kind == SectionKind::Trajectories {
                            "m".to_string()
                        } else {
                            file_units.clone()
                        },
                        file_units,
                        values: values.next().unwrap_or_default(),
                    })
                    .collect(),
            })
            .collect();
        self.warnings.extend(header.warnings);
        self.sections.push(Section {
            name,
            kind,
            line: name_line,
            rate_hz,
            frame: columns.frame,
            sub_frame: columns.sub_frame,
            labels,
            empty_cells: columns.empty_cells,
        });
        Ok(())
    }

    fn section_name(&self) -> Result<String, ReadError> {
        let text = self.lines.text();
        let (name, alone) = lone_cell(text, self.delimiter);
        if alone && !name.is_empty() && grammar::value(name, false).is_err() {
            return Ok(name.to_string());
        }
        let previous = self.sections.last().map(|s| s.name.clone());
        Err(self.here(match previous {
            Some(previous) if whole(name).is_some() => Problem::RowAfterBlank {
                previous,
                found: quote(text),
            },
            _ => Problem::ExpectedSectionName { found: quote(text) },
        }))
    }

    fn rate(&self, section: &str) -> Result<f64, ReadError> {
        let text = self.lines.text();
        let (cell, alone) = lone_cell(text, self.delimiter);
        match grammar::value(cell, false) {
            Ok(Some(rate)) if alone && rate > 0.0 => Ok(rate),
            _ => Err(self.here(Problem::BadRate {
                section: section.to_string(),
                found: quote(if alone { cell } else { text }),
            })),
        }
    }

    fn rows(
        &mut self,
        section: &str,
        header: &Header,
        delimiter: Delimiter,
    ) -> Result<Columns, ReadError> {
        let mut columns = Columns {
            frame: Vec::new(),
            sub_frame: Vec::new(),
            values: (2..header.width)
                .map(|_| Vec::with_capacity(1024))
                .collect(),
            empty_cells: 0,
        };
        let mut jump_reported = false;
        while self.advance()? {
            let text = self.lines.text();
            if is_blank(text, Some(delimiter)) {
                break;
            }
            row(
                section,
                text,
                delimiter,
                header,
                !self.lines.newline,
                &mut columns,
            )
            .map_err(|p| self.here(p))?;
            let n = columns.frame.len();
            if n >= 2 && !jump_reported {
                let (f0, s0) = (columns.frame[n - 2], columns.sub_frame[n - 2]);
                let (f1, s1) = (columns.frame[n - 1], columns.sub_frame[n - 1]);
                let next = (f1 == f0 && s0.checked_add(1) == Some(s1))
                    || (f0.checked_add(1) == Some(f1) && s1 == 0);
                if !next {
                    jump_reported = true;
                    self.warnings.push(format!(
                        "{section}: line {}: frame {f1}.{s1} follows frame {f0}.{s0}; the frames are not consecutive",
                        self.lines.number
                    ));
                }
            }
        }
        Ok(columns)
    }
}

/// One data row into the columns. `last` tells a short row at the very end (a truncated file) from one in the
/// middle.
fn row(
    section: &str,
    text: &str,
    delimiter: Delimiter,
    header: &Header,
    last: bool,
    columns: &mut Columns,
) -> Result<(), Problem> {
    let decimal_comma = delimiter == Delimiter::Semicolon;
    let mut it = grammar::data_cells(text, delimiter);
    let frame_cell = it.next().unwrap_or("");
    let Some(frame) = whole(frame_cell) else {
        let (alone_name, alone) = lone_cell(text, Some(delimiter));
        return Err(if alone && !alone_name.is_empty() {
            Problem::MissingBlank {
                section: section.to_string(),
                found: quote(alone_name),
            }
        } else {
            Problem::BadFrame {
                found: quote(frame_cell),
            }
        });
    };
    let short = |found| {
        if last {
            Problem::Truncated {
                expected: header.width,
                found,
            }
        } else {
            Problem::RowWidth {
                expected: header.width,
                found,
            }
        }
    };
    let sub_cell = it.next().ok_or_else(|| short(1))?;
    let sub_frame = whole(sub_cell)
        .and_then(|s| u32::try_from(s).ok())
        .ok_or_else(|| Problem::BadSubFrame {
            found: quote(sub_cell),
        })?;

    let mut found = 2;
    // Nearly every cell of a row is a plain decimal; the general loop below takes over from the first that is
    // not, and is where every odd cell gets its message.
    let scaled = |d: Decimal, i: usize| match header.divisor_exponents[i] {
        Some(e) => d.over_power_of_ten(e),
        None => d.value() / header.divisors[i],
    };
    for (i, values) in columns.values.iter_mut().enumerate() {
        let Some(d) = it.next_plain() else {
            break;
        };
        values.push(scaled(d, i));
        found += 1;
    }
    loop {
        let column = found;
        let i = column - 2;
        if column < header.width
            && let Some(d) = it.next_plain()
        {
            columns.values[i].push(scaled(d, i));
            found += 1;
            continue;
        }
        let Some(cell) = it.next() else {
            break;
        };
        found += 1;
        if column >= header.width {
            if !cell.trim().is_empty() {
                return Err(Problem::ExtraCell {
                    width: header.width,
                    column: column + 1,
                    found: quote(cell),
                });
            }
            continue;
        }
        match grammar::value(cell, decimal_comma) {
            Ok(Some(v)) => columns.values[i].push(v / header.divisors[i]),
            Ok(None) => {
                columns.values[i].push(f64::NAN);
                columns.empty_cells += 1;
            }
            Err(()) => {
                let (label, component) = header.describe(column);
                return Err(Problem::BadNumber {
                    column: column + 1,
                    label: label.to_string(),
                    component: component.to_string(),
                    found: quote(cell),
                });
            }
        }
    }
    if found < header.width {
        return Err(short(found));
    }
    columns.frame.push(frame);
    columns.sub_frame.push(sub_frame);
    Ok(())
}
