//! The streaming reader: one line in memory at a time, each data row parsed straight into its columns.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

use crate::capture::{Capture, Component, Label, Section, SectionKind};
use crate::error::{Problem, ReadError, quote};
use crate::grammar::{self, Delimiter, is_blank, lone_cell, whole};
use crate::header::{self, Header, Rows};
use crate::wide;

/// No header or data row comes near this; a longer "line" is a binary file without newlines, which must not
/// be read into memory whole.
const MAX_LINE: u64 = 16 << 20;

/// How much is read from the input at a time: a few hundred rows, so that finding lines and cells runs over
/// memory already in cache, and a read call costs little per row.
const CHUNK: usize = 1 << 16;

/// Bytes kept after the input in the buffer, so that a cell can be read sixteen bytes at a time up to the end
/// of the last line.
const SLACK: usize = wide::SLACK;

/// Bytes kept before the first line in the buffer, so that a cell can be read as the sixteen bytes that end
/// where it ends, even at the start of the buffer.
const FRONT: usize = wide::FRONT;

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
        // The reader keeps its own buffer, so the file goes in unbuffered. Its size tells the columns how long
        // to be from the first row on, where they would otherwise grow by doubling, a copy each time.
        let size = file.metadata().ok().map(|m| m.len());
        self.parser(file, &name, size).run()
    }

    /// Reads from any input; `name` stands for the file in messages.
    pub fn read_from(&self, input: impl Read, name: &str) -> Result<Capture, ReadError> {
        self.parser(input, name, None).run()
    }

    fn parser<'a, R: Read>(&self, input: R, name: &'a str, size: Option<u64>) -> Parser<'a, R> {
        Parser {
            lines: Lines::new(input),
            size,
            wide: wide::available(),
            file: name,
            delimiter: self.delimiter,
            sections: Vec::new(),
            warnings: Vec::new(),
        }
    }
}

/// Reads a Nexus CSV file, detecting the delimiter.
pub fn read(path: impl AsRef<Path>) -> Result<Capture, ReadError> {
    ReadOptions::default().read(path)
}

/// Reads Nexus CSV text from any input; `name` stands for the file in messages.
pub fn read_from(input: impl Read, name: &str) -> Result<Capture, ReadError> {
    ReadOptions::default().read_from(input, name)
}

/// The input's lines, found in a buffer of a few chunks and handed out where they lie, without a copy. Only
/// the current line and what follows it in the buffer are in memory.
struct Lines<R> {
    input: R,
    buffer: Vec<u8>,
    /// `buffer[..FRONT]` and `buffer[filled..]` are not input.
    filled: usize,
    /// The current line without its line ending, and where the next one starts.
    start: usize,
    end: usize,
    next: usize,
    at_end: bool,
    /// Bytes of input before `buffer[FRONT]`.
    before: u64,
    number: usize,
    /// Whether the current line ended with a newline: a short last row without one is a truncated file.
    newline: bool,
}

impl<R: Read> Lines<R> {
    fn new(input: R) -> Self {
        Lines {
            input,
            buffer: vec![0; FRONT + CHUNK + SLACK],
            filled: FRONT,
            start: FRONT,
            end: FRONT,
            next: FRONT,
            at_end: false,
            before: 0,
            number: 0,
            newline: false,
        }
    }

    /// Moves the unread rest to the front and reads more after it, growing the buffer when the rest fills it.
    fn refill(&mut self) -> io::Result<()> {
        if self.next > FRONT {
            let done = self.next - FRONT;
            self.before += done as u64;
            self.buffer.copy_within(self.next..self.filled, FRONT);
            self.filled -= done;
            self.next = FRONT;
        }
        // Doubling, so that a long line costs its length in copies, not its length squared.
        if self.buffer.len() - SLACK - self.filled < CHUNK / 2 {
            let grown = (2 * self.buffer.len()).max(self.filled + CHUNK + SLACK);
            self.buffer.resize(grown, 0);
        }
        let room = self.buffer.len() - SLACK;
        loop {
            match self.input.read(&mut self.buffer[self.filled..room]) {
                Ok(0) => {
                    self.at_end = true;
                    return Ok(());
                }
                Ok(n) => {
                    self.filled += n;
                    return Ok(());
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
    }

    /// The next line, checked to be text.
    fn advance(&mut self) -> Result<bool, (usize, Problem)> {
        let more = self.advance_unchecked()?;
        if more && !self.is_text() {
            return Err((self.number, Problem::NotText));
        }
        Ok(more)
    }

    /// Whether the current line is UTF-8.
    fn is_text(&self) -> bool {
        std::str::from_utf8(self.bytes()).is_ok()
    }

    /// The next line, which may not be text: a data row is checked as its cells are found, which is cheaper
    /// than a pass of its own.
    fn advance_unchecked(&mut self) -> Result<bool, (usize, Problem)> {
        let number = self.number + 1;
        let (start, end, newline) = loop {
            let rest = &self.buffer[self.next..self.filled];
            if let Some(at) = memchr::memchr(b'\n', rest) {
                break (self.next, self.next + at, true);
            }
            if rest.len() as u64 > MAX_LINE {
                return Err((number, Problem::LineTooLong { limit: MAX_LINE }));
            }
            if self.at_end {
                if rest.is_empty() {
                    return Ok(false);
                }
                break (self.next, self.filled, false);
            }
            self.refill()
                .map_err(|e| (number, Problem::Io(e.to_string())))?;
        };
        self.next = if newline { end + 1 } else { end };
        self.number = number;
        self.newline = newline;
        let line = &self.buffer[start..end];
        let trimmed = line.len() - line.iter().rev().take_while(|&&b| b == b'\r').count();
        let skip = if number == 1 && line.starts_with("\u{feff}".as_bytes()) {
            "\u{feff}".len()
        } else {
            0
        };
        // An empty line has nothing to skip, so `skip` never passes `trimmed`.
        self.start = start + skip.min(trimmed);
        self.end = start + trimmed;
        Ok(true)
    }

    /// The current line, which [`Lines::advance`] or [`Lines::is_text`] checked is text.
    fn text(&self) -> &str {
        std::str::from_utf8(self.bytes()).unwrap_or_default()
    }

    /// Bytes of input up to the end of the current line.
    fn consumed(&self) -> u64 {
        self.before + (self.next - FRONT) as u64
    }

    fn bytes(&self) -> &[u8] {
        &self.buffer[self.start..self.end]
    }

    /// The buffer and where the current line starts in it: [`FRONT`] bytes before the line and at least
    /// [`SLACK`] after it, whatever they are.
    fn window(&self) -> (&[u8], usize) {
        (&self.buffer, self.start)
    }
}

struct Parser<'a, R> {
    lines: Lines<R>,
    /// The input's length in bytes, when it is a file.
    size: Option<u64>,
    /// Whether [`wide`] can read the rows on this processor.
    wide: bool,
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
    /// Where each cell of the current row ends; kept between rows so that a row allocates nothing.
    ends: Vec<usize>,
}

impl<R: Read> Parser<'_, R> {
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
            values: (2..header.width).map(|_| Vec::new()).collect(),
            empty_cells: 0,
            ends: Vec::with_capacity(header.width + 1),
        };
        let mut jump_reported = false;
        while self
            .lines
            .advance_unchecked()
            .map_err(|(line, problem)| self.error(line, problem))?
        {
            let bytes = self.lines.bytes();
            // A data row starts with its frame number; only a row that does not can be blank.
            if !bytes.first().is_some_and(u8::is_ascii_digit) {
                if !self.lines.is_text() {
                    return Err(self.here(Problem::NotText));
                }
                if is_blank(self.lines.text(), Some(delimiter)) {
                    break;
                }
            }
            if columns.frame.is_empty() {
                // Rows of a section are about as long as its first, unless that one is mostly gaps: at least
                // eight bytes a cell are assumed, so that a file of short cells costs a doubling rather than a
                // file of long ones several times its size in memory. Reserved before the first row, so that
                // no column is allocated twice.
                let rows = match self.size {
                    Some(size) => {
                        let row = (bytes.len() as u64 + 1).max(8 * header.width as u64);
                        let rest = size.saturating_sub(self.lines.consumed() - bytes.len() as u64);
                        (rest / row + 1) as usize
                    }
                    None => 1024,
                };
                columns.frame.reserve(rows);
                columns.sub_frame.reserve(rows);
                for v in &mut columns.values {
                    v.reserve(rows);
                }
            }
            row(
                section,
                self.lines.window(),
                bytes.len(),
                self.wide,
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
        // A section followed by others was given room for the rest of the file.
        for v in &mut columns.values {
            if v.capacity() > v.len() + v.len() / 4 {
                v.shrink_to_fit();
            }
        }
        Ok(columns)
    }
}

/// Text of a line [`Lines::advance`] checked, cut at delimiters, which are ASCII.
fn text(bytes: &[u8]) -> &str {
    std::str::from_utf8(bytes).unwrap_or_default()
}

/// One data row, `buffer[at..at + len]`, into the columns, after a check that it is text. `last` tells a short
/// row at the very end (a truncated file) from one in the middle.
///
/// Every delimiter is found first, in one pass over the row, so that each cell is read from known bounds: the
/// cells' reads then do not wait on one another, and with `wide` each is a few vector steps ([`wide`]).
#[allow(clippy::too_many_arguments)]
fn row(
    section: &str,
    (buffer, at): (&[u8], usize),
    len: usize,
    wide: bool,
    delimiter: Delimiter,
    header: &Header,
    last: bool,
    columns: &mut Columns,
) -> Result<(), Problem> {
    let mut ends = std::mem::take(&mut columns.ends);
    let d = delimiter.as_char() as u8;
    let padded = &buffer[at..];
    let ascii = if wide {
        wide::cell_ends(padded, len, d, &mut ends)
    } else {
        None
    };
    if ascii != Some(true) && std::str::from_utf8(&padded[..len]).is_err() {
        columns.ends = ends;
        return Err(Problem::NotText);
    }
    if ascii.is_none() {
        ends.clear();
        ends.extend(
            padded[..len]
                .iter()
                .enumerate()
                .filter(|&(_, &b)| b == d)
                .map(|(i, _)| i),
        );
        ends.push(len);
    }
    let line = &padded[..len];
    let scale = wide::Scale {
        exponents: &header.divisor_exponents,
        uniform: header.uniform_exponent,
        divisors: &header.divisors,
    };
    // Reads plain decimals from a column on, for as long as there are; where the next column starts.
    let run = |(from, to): (usize, usize), ends: &[usize], values: &mut [Vec<f64>]| {
        if wide {
            let row = wide::Row { buffer, at, ends };
            return wide::plain_run(&row, (from, to), &scale, values);
        }
        for column in from..to {
            let start = ends[column - 1] + 1;
            match grammar::plain_cell(&line[start..], d) {
                Some((decimal, end)) if start + end == ends[column] => {
                    values[column - 2].push(scale.value(decimal, column - 2));
                }
                _ => return column,
            }
        }
        to
    };
    let result = row_cells(section, line, run, delimiter, header, last, columns, &ends);
    columns.ends = ends;
    result
}

#[allow(clippy::too_many_arguments)]
fn row_cells(
    section: &str,
    line: &[u8],
    run: impl Fn((usize, usize), &[usize], &mut [Vec<f64>]) -> usize,
    delimiter: Delimiter,
    header: &Header,
    last: bool,
    columns: &mut Columns,
    ends: &[usize],
) -> Result<(), Problem> {
    let decimal_comma = delimiter == Delimiter::Semicolon;
    let cell = |i: usize| {
        let start = if i == 0 { 0 } else { ends[i - 1] + 1 };
        &line[start..ends[i]]
    };
    let Some(frame) = grammar::digits(cell(0)).or_else(|| whole(text(cell(0)))) else {
        let frame_cell = text(cell(0));
        let (alone_name, alone) = lone_cell(text(line), Some(delimiter));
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
    let found = ends.len();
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
    if found < 2 {
        return Err(short(found));
    }
    let sub_frame = grammar::digits(cell(1))
        .or_else(|| whole(text(cell(1))))
        .and_then(|s| u32::try_from(s).ok())
        .ok_or_else(|| Problem::BadSubFrame {
            found: quote(text(cell(1))),
        })?;

    // Nearly every cell is a plain decimal, read in runs; the general reader takes the rest, one at a time,
    // and gives each odd cell its message.
    let values_end = found.min(header.width);
    let mut column = 2;
    while column < values_end {
        column = run((column, values_end), ends, &mut columns.values);
        if column == values_end {
            break;
        }
        let i = column - 2;
        let cell = text(cell(column));
        let v = match grammar::value(cell, decimal_comma) {
            Ok(Some(v)) => v / header.divisors[i],
            Ok(None) => {
                columns.empty_cells += 1;
                f64::NAN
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
        };
        columns.values[i].push(v);
        column += 1;
    }
    if found < header.width {
        // The columns of this row are left uneven, but the error ends the read.
        return Err(short(found));
    }
    for column in header.width..found {
        let extra = text(cell(column));
        if !extra.trim().is_empty() {
            return Err(Problem::ExtraCell {
                width: header.width,
                column: column + 1,
                found: quote(extra),
            });
        }
    }
    columns.frame.push(frame);
    columns.sub_frame.push(sub_frame);
    Ok(())
}
