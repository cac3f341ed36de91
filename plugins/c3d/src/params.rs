//! The parameter section: a 4-byte header, then a chain of group and parameter records, each pointing at the next.
//!
//! A record: name length (signed byte, negative when locked), id (negative for a group, the owning group's id for
//! a parameter), the name, a 16-bit offset from the offset word itself to the next record (0 on the last one).
//! A group then has its description; a parameter has its type (-1 char, 1 byte, 2 int16, 4 float), the number of
//! dimensions, the dimensions, the values (first dimension fastest), and its description.
//!
//! Real writers leave stale records after the terminator and write records of zero size, so a record that does
//! not add up is skipped with a warning, and the chain stops at the first record with a zero name length or id.

use std::collections::HashMap;

use crate::floats::Processor;

/// Every group and parameter of the file, in file order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parameters {
    pub groups: Vec<Group>,
    pub parameters: Vec<Parameter>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    pub id: u8,
    pub name: String,
    pub description: String,
    pub locked: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub group: String,
    pub name: String,
    pub description: String,
    pub locked: bool,
    /// Byte offset of the record in the file.
    pub offset: usize,
    /// As stored, first dimension fastest; empty for a scalar.
    pub dimensions: Vec<usize>,
    pub value: Value,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Char(Vec<u8>),
    Byte(Vec<u8>),
    Int(Vec<i16>),
    Float(Vec<f32>),
}

impl Value {
    pub fn len(&self) -> usize {
        match self {
            Value::Char(v) | Value::Byte(v) => v.len(),
            Value::Int(v) => v.len(),
            Value::Float(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl Parameters {
    /// Looks a parameter up by group and name, ignoring case: Motion Analysis writes `MANUFACTURER:Company`.
    pub fn get(&self, group: &str, name: &str) -> Option<&Parameter> {
        self.parameters
            .iter()
            .find(|p| p.group.eq_ignore_ascii_case(group) && p.name.eq_ignore_ascii_case(name))
    }

    /// The values of `GROUP:NAME`, `GROUP:NAME2`, `GROUP:NAME3` ... joined: C3D splits arrays of more than 255
    /// entries this way (`POINT:LABELS2` holds labels 256 to 510).
    pub fn continued<T>(
        &self,
        group: &str,
        name: &str,
        values: impl Fn(&Parameter) -> Vec<T>,
    ) -> Vec<T> {
        let mut all = Vec::new();
        let Some(first) = self.get(group, name) else {
            return all;
        };
        all.extend(values(first));
        for n in 2.. {
            match self.get(group, &format!("{name}{n}")) {
                Some(p) => all.extend(values(p)),
                None => break,
            }
        }
        all
    }

    pub fn number(&self, group: &str, name: &str) -> Option<f64> {
        self.get(group, name).and_then(Parameter::first_number)
    }

    pub fn string(&self, group: &str, name: &str) -> Option<String> {
        self.get(group, name)
            .and_then(|p| p.strings().into_iter().next())
    }

    pub fn strings(&self, group: &str, name: &str) -> Vec<String> {
        self.get(group, name)
            .map(Parameter::strings)
            .unwrap_or_default()
    }
}

impl Parameter {
    /// `GROUP:NAME`, as messages name it.
    pub fn key(&self) -> String {
        format!("{}:{}", self.group, self.name)
    }

    /// Numbers as stored; integers signed.
    pub fn numbers(&self) -> Vec<f64> {
        match &self.value {
            Value::Int(v) => v.iter().map(|&x| f64::from(x)).collect(),
            Value::Float(v) => v.iter().map(|&x| f64::from(x)).collect(),
            Value::Byte(v) => v.iter().map(|&x| f64::from(x)).collect(),
            Value::Char(_) => Vec::new(),
        }
    }

    /// Numbers with integers read unsigned: counts and frame numbers above 32767 are written as int16 with the
    /// sign bit set.
    pub fn counts(&self) -> Vec<f64> {
        match &self.value {
            Value::Int(v) => v.iter().map(|&x| f64::from(x as u16)).collect(),
            _ => self.numbers(),
        }
    }

    pub fn first_number(&self) -> Option<f64> {
        self.numbers().into_iter().next()
    }

    pub fn first_count(&self) -> Option<f64> {
        self.counts().into_iter().next()
    }

    /// The text of a character parameter, one string per row of the first dimension, trimmed of the spaces and
    /// NULs writers pad with. A one-dimensional parameter is one string.
    pub fn strings(&self) -> Vec<String> {
        let Value::Char(bytes) = &self.value else {
            return Vec::new();
        };
        let width = match self.dimensions.first() {
            Some(&w) if self.dimensions.len() > 1 => w,
            _ => bytes.len(),
        };
        if width == 0 {
            // Strings of no characters: as many empty ones as the other dimensions say, within reason, since a
            // damaged record can claim 255^n of them at no cost in bytes.
            let n = self.dimensions[1.min(self.dimensions.len())..]
                .iter()
                .try_fold(1usize, |n, &d| n.checked_mul(d))
                .unwrap_or(0);
            return vec![String::new(); n.min(usize::from(u16::MAX))];
        }
        bytes.chunks(width).map(text).collect()
    }
}

/// C3D text is ASCII by the standard and UTF-8 by its newer revisions; anything else is shown, not refused.
fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes)
        .trim_matches(|c: char| c == '\0' || c.is_whitespace())
        .to_string()
}

/// Where the chain may run and how to read numbers in it.
pub struct Section<'a> {
    pub bytes: &'a [u8],
    /// Byte offset of the section header.
    pub start: usize,
    /// No record may reach past this byte (the data section, or the end of the file).
    pub bound: usize,
    pub processor: Processor,
}

/// Reads the records after the 4-byte section header. Never fails: what cannot be read is skipped or ends the
/// chain, with a warning that names the record's byte offset.
pub fn parse(section: &Section<'_>, warnings: &mut Vec<String>) -> Parameters {
    let Section {
        bytes,
        start,
        bound,
        processor,
    } = *section;
    let bound = bound.min(bytes.len());
    let at = |offset: usize| format!("parameter block at {start}: record at byte {offset}");
    let mut groups: Vec<Group> = Vec::new();
    let mut raw: Vec<(u8, Parameter)> = Vec::new();
    let mut skipped: Vec<(u8, String, usize, String)> = Vec::new();
    let mut p = start + 4;
    loop {
        if p + 2 > bound {
            warnings.push(format!(
                "parameter block at {start}: the records run to byte {p} without a terminating record; \
                 reading stopped there"
            ));
            break;
        }
        let name_len = bytes[p] as i8;
        let id = bytes[p + 1] as i8;
        if name_len == 0 || id == 0 {
            // The terminator. What follows it may be a stale copy of older records (OptiTrack Motive leaves
            // them), so nothing past it is read.
            break;
        }
        let locked = name_len < 0;
        let name_end = p + 2 + usize::from(name_len.unsigned_abs());
        let offset_at = name_end;
        let Some(step) = processor
            .u16_at(bytes, offset_at)
            .filter(|_| offset_at + 2 <= bound)
        else {
            warnings.push(format!(
                "{}: the record's name runs past byte {bound}; reading stopped there",
                at(p)
            ));
            break;
        };
        let name = text(&bytes[p + 2..name_end]);
        let next = (step != 0).then(|| offset_at + usize::from(step));
        // The record's own bytes end where the next begins; the last record may use the rest of the section.
        let end = next.unwrap_or(bound).min(bound);
        if id < 0 {
            let description = description(bytes, offset_at + 2, end);
            let id = id.unsigned_abs();
            if let Some(dup) = groups.iter().find(|g| g.id == id) {
                warnings.push(format!(
                    "{}: group {name} has id {id}, already used by group {}; its parameters go to the first",
                    at(p),
                    dup.name
                ));
            } else {
                groups.push(Group {
                    id,
                    name,
                    description,
                    locked,
                });
            }
        } else {
            match parameter(bytes, processor, &name, offset_at, end) {
                Ok((dimensions, value, description)) => raw.push((
                    id.unsigned_abs(),
                    Parameter {
                        group: String::new(),
                        name,
                        description,
                        locked,
                        offset: p,
                        dimensions,
                        value,
                    },
                )),
                Err(problem) => skipped.push((id.unsigned_abs(), name, p, problem)),
            }
        }
        match next {
            None => break,
            Some(n) if n <= p => {
                warnings.push(format!(
                    "{}: the offset to the next record points back to byte {n}; reading stopped there",
                    at(p)
                ));
                break;
            }
            Some(n) if n > bound => {
                warnings.push(format!(
                    "{}: the offset to the next record points at byte {n}, past byte {bound} where the \
                     parameters must end; reading stopped there",
                    at(p)
                ));
                break;
            }
            Some(n) => p = n,
        }
    }

    // Parameters may come before their group's record (Motive interleaves them), so ids are resolved last.
    for (id, name, offset, problem) in skipped {
        warnings.push(format!(
            "parameter block at {start}: {}:{name} at byte {offset} {problem}; skipped",
            group_name(&groups, id)
        ));
    }
    let mut parameters: Vec<Parameter> = Vec::with_capacity(raw.len());
    let mut first_at: HashMap<(String, String), usize> = HashMap::new();
    for (id, mut parameter) in raw {
        if !groups.iter().any(|g| g.id == id) {
            warnings.push(format!(
                "parameter block at {start}: parameter {} at byte {} belongs to group id {id}, which no group \
                 record defines; kept as group {}",
                parameter.name,
                parameter.offset,
                group_name(&groups, id)
            ));
        }
        parameter.group = group_name(&groups, id);
        let key = (
            parameter.group.to_ascii_uppercase(),
            parameter.name.to_ascii_uppercase(),
        );
        if let Some(first) = first_at.get(&key) {
            warnings.push(format!(
                "parameter block at {start}: {} appears again at byte {} (first at byte {first}); the first is used",
                parameter.key(),
                parameter.offset,
            ));
            continue;
        }
        first_at.insert(key, parameter.offset);
        parameters.push(parameter);
    }
    Parameters { groups, parameters }
}

fn group_name(groups: &[Group], id: u8) -> String {
    groups
        .iter()
        .find(|g| g.id == id)
        .map(|g| g.name.clone())
        .unwrap_or_else(|| format!("GROUP{id}"))
}

/// The description after a record's fixed part; cut at the record's end rather than refused, since nothing
/// depends on it.
fn description(bytes: &[u8], at: usize, end: usize) -> String {
    let Some(&len) = bytes.get(at).filter(|_| at < end) else {
        return String::new();
    };
    let from = at + 1;
    let to = (from + usize::from(len)).min(end).min(bytes.len());
    if from >= to {
        return String::new();
    }
    text(&bytes[from..to])
}

type Decoded = (Vec<usize>, Value, String);

/// The typed part of a parameter record, from the type byte after the offset word to `end`.
fn parameter(
    bytes: &[u8],
    processor: Processor,
    name: &str,
    offset_at: usize,
    end: usize,
) -> Result<Decoded, String> {
    let type_at = offset_at + 2;
    if type_at + 2 > end {
        return Err(format!(
            "ends at byte {end}, before its type and dimension count"
        ));
    }
    let kind = bytes[type_at] as i8;
    let element = match kind {
        -1 | 1 => 1,
        2 => 2,
        4 => 4,
        other => {
            return Err(format!(
                "has data type {other}, expected -1 (char), 1 (byte), 2 (int16) or 4 (float)"
            ));
        }
    };
    let rank = usize::from(bytes[type_at + 1]);
    let dims_at = type_at + 2;
    let data_at = dims_at + rank;
    if data_at > end {
        return Err(format!(
            "has {rank} dimensions, which run to byte {data_at}, past the record's end at byte {end}"
        ));
    }
    let dimensions: Vec<usize> = bytes[dims_at..data_at]
        .iter()
        .map(|&d| usize::from(d))
        .collect();
    // A zero dimension is an empty array (Vicon writes `ANALYSIS:DESCRIPTIONS` as 80×0), not a dimension to drop.
    let Some((count, size)) = dimensions
        .iter()
        .try_fold(1usize, |n, &d| n.checked_mul(d))
        .and_then(|n| Some((n, n.checked_mul(element)?)))
    else {
        return Err(format!(
            "has dimensions {} too large to count",
            shape(&dimensions)
        ));
    };
    let holds = end.saturating_sub(data_at);
    if size > holds {
        let what = match (kind, dimensions.as_slice()) {
            (-1, [width, rest @ ..]) if !rest.is_empty() => {
                let noun = if name.to_ascii_uppercase().starts_with("LABELS") {
                    "labels"
                } else {
                    "strings"
                };
                format!(
                    "has {} {noun} of {width} bytes",
                    rest.iter().product::<usize>()
                )
            }
            _ => format!(
                "has {} {} values ({}, {size} bytes)",
                count,
                type_name(kind),
                shape(&dimensions)
            ),
        };
        return Err(format!(
            "{what} but the parameter holds {holds} bytes before byte {end}"
        ));
    }
    let data = &bytes[data_at..data_at + size];
    let value = match kind {
        -1 => Value::Char(data.to_vec()),
        1 => Value::Byte(data.to_vec()),
        2 => Value::Int(
            data.chunks_exact(2)
                .map(|c| processor.i16([c[0], c[1]]))
                .collect(),
        ),
        _ => Value::Float(
            data.chunks_exact(4)
                .map(|c| processor.f32([c[0], c[1], c[2], c[3]]))
                .collect(),
        ),
    };
    let description = description(bytes, data_at + size, end);
    Ok((dimensions, value, description))
}

fn type_name(kind: i8) -> &'static str {
    match kind {
        -1 => "char",
        1 => "byte",
        2 => "int16",
        _ => "float",
    }
}

fn shape(dimensions: &[usize]) -> String {
    if dimensions.is_empty() {
        return "a scalar".into();
    }
    dimensions
        .iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join("×")
}
