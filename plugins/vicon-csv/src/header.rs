//! The three header rows of a section (names, components, units) and the column layout they give.

use crate::capture::SectionKind;
use crate::error::{Problem, quote};
use crate::grammar::{Delimiter, POW10, header_cells};
use crate::units;

/// A label and the columns under it.
#[derive(Debug)]
pub(crate) struct Group {
    pub label: String,
    /// 0-based column of the label on the names row.
    pub start: usize,
    pub components: Vec<String>,
    pub file_units: Vec<String>,
}

/// The layout of a section's data rows.
#[derive(Debug)]
pub(crate) struct Header {
    /// Cells a data row must have: Frame, Sub Frame and every component.
    pub width: usize,
    pub groups: Vec<Group>,
    /// Per value column (from column 3 on): what a cell is divided by to get the stored value.
    pub divisors: Vec<f64>,
    /// Each divisor as a power of ten, when it is one (every length unit is): a plain decimal is then divided
    /// once, and becomes the double nearest to its value in metres.
    pub divisor_exponents: Vec<Option<usize>>,
    /// The exponent every column shares, when they all share one (a trajectory section in one unit).
    pub uniform_exponent: Option<usize>,
    pub warnings: Vec<String>,
}

/// The three rows as read, with the line of the first.
pub(crate) struct Rows<'a> {
    pub section: &'a str,
    pub kind: SectionKind,
    pub names_line: usize,
    pub names: &'a str,
    pub components: &'a str,
    pub units: &'a str,
    pub delimiter: Delimiter,
}

impl Header {
    /// The label and component of a value column (0-based file column), for messages.
    pub fn describe(&self, column: usize) -> (&str, &str) {
        self.groups
            .iter()
            .rev()
            .find(|g| g.start <= column)
            .and_then(|g| {
                g.components
                    .get(column - g.start)
                    .map(|c| (g.label.as_str(), c.as_str()))
            })
            .unwrap_or(("?", "?"))
    }
}

pub(crate) fn parse(rows: &Rows) -> Result<Header, (usize, Problem)> {
    let section = || rows.section.to_string();
    let (names_line, components_line, units_line) =
        (rows.names_line, rows.names_line + 1, rows.names_line + 2);

    let components = header_cells(rows.components, rows.delimiter);
    let frame_first = components
        .first()
        .is_some_and(|c| c.eq_ignore_ascii_case("Frame"))
        && components
            .get(1)
            .is_some_and(|c| c.eq_ignore_ascii_case("Sub Frame"));
    if !frame_first {
        let other = match rows.delimiter {
            Delimiter::Comma => ';',
            Delimiter::Semicolon => ',',
        };
        let hint = if components.len() <= 1 && rows.components.contains(other) {
            " (the configured delimiter does not match the file's)"
        } else {
            ""
        };
        return Err((
            components_line,
            Problem::ExpectedComponents {
                section: section(),
                found: quote(rows.components),
                hint,
            },
        ));
    }
    let width = components.len();
    if width <= 2 {
        return Err((components_line, Problem::NoColumns { section: section() }));
    }

    let names = header_cells(rows.names, rows.delimiter);
    if names.iter().take(2).any(|c| !c.is_empty()) {
        return Err((
            names_line,
            Problem::ExpectedNames {
                section: section(),
                found: quote(rows.names),
            },
        ));
    }
    if names.len() > width {
        return Err((
            names_line,
            Problem::LabelWithoutComponents {
                section: section(),
                label: names[width..]
                    .iter()
                    .find(|c| !c.is_empty())
                    .cloned()
                    .unwrap_or_default(),
                column: width
                    + 1
                    + names[width..]
                        .iter()
                        .position(|c| !c.is_empty())
                        .unwrap_or(0),
                width,
            },
        ));
    }

    let mut groups: Vec<Group> = Vec::new();
    for (column, component) in components.iter().enumerate().skip(2) {
        let name = names.get(column).map_or("", String::as_str);
        if !name.is_empty() {
            groups.push(Group {
                label: name.to_string(),
                start: column,
                components: Vec::new(),
                file_units: Vec::new(),
            });
        }
        let Some(group) = groups.last_mut() else {
            return Err((
                names_line,
                Problem::UnnamedColumn {
                    section: section(),
                    column: column + 1,
                    component: component.clone(),
                },
            ));
        };
        if component.is_empty() {
            return Err((
                components_line,
                Problem::EmptyComponent {
                    section: section(),
                    label: group.label.clone(),
                    column: column + 1,
                },
            ));
        }
        if group.components.contains(component) {
            return Err((
                components_line,
                Problem::DuplicateComponent {
                    section: section(),
                    label: group.label.clone(),
                    component: component.clone(),
                },
            ));
        }
        group.components.push(component.clone());
    }

    let mut warnings = Vec::new();
    for i in 0..groups.len() {
        let Some(first) = groups[..i].iter().find(|g| g.label == groups[i].label) else {
            continue;
        };
        if rows.kind == SectionKind::Trajectories {
            return Err((
                names_line,
                Problem::DuplicateLabel {
                    section: section(),
                    label: groups[i].label.clone(),
                    first_column: first.start + 1,
                    column: groups[i].start + 1,
                },
            ));
        }
        // Real exports repeat a device's name for a second force plate; numbering keeps both readable.
        let original = groups[i].label.clone();
        let renamed = (2..)
            .map(|n| format!("{original} #{n}"))
            .find(|candidate| groups.iter().all(|g| &g.label != candidate))
            .unwrap_or_default();
        warnings.push(format!(
            "{}: label {original:?} appears again at column {}; that group is called {renamed:?}",
            rows.section,
            groups[i].start + 1
        ));
        groups[i].label = renamed;
    }

    if rows.kind == SectionKind::Trajectories {
        for g in &groups {
            let xyz = g.components.len() == 3
                && g.components
                    .iter()
                    .zip(["X", "Y", "Z"])
                    .all(|(c, e)| c.eq_ignore_ascii_case(e));
            if !xyz {
                return Err((
                    components_line,
                    Problem::TrajectoryComponents {
                        label: g.label.clone(),
                        column: g.start + 1,
                        found: g.components.join(", "),
                    },
                ));
            }
        }
    }

    let unit_cells = header_cells(rows.units, rows.delimiter);
    if unit_cells.iter().take(2).any(|c| !c.is_empty()) {
        let first = unit_cells.first().map_or("", String::as_str);
        let problem = if crate::grammar::whole(first).is_some() {
            Problem::MissingUnits { section: section() }
        } else {
            Problem::ExpectedUnits {
                section: section(),
                found: quote(rows.units),
            }
        };
        return Err((units_line, problem));
    }
    if unit_cells.len() > width {
        return Err((
            units_line,
            Problem::UnitWithoutColumn {
                found: unit_cells[width].clone(),
                column: width + 1,
                width,
            },
        ));
    }
    let mut divisors = Vec::with_capacity(width - 2);
    for g in &mut groups {
        for column in g.start..g.start + g.components.len() {
            let unit = unit_cells.get(column).cloned().unwrap_or_default();
            let divisor = if rows.kind == SectionKind::Trajectories {
                units::per_metre(&unit).ok_or_else(|| {
                    (
                        units_line,
                        Problem::LengthUnit {
                            label: g.label.clone(),
                            column: column + 1,
                            found: unit.clone(),
                        },
                    )
                })?
            } else {
                1.0
            };
            divisors.push(divisor);
            g.file_units.push(unit);
        }
    }

    let divisor_exponents: Vec<Option<usize>> = divisors
        .iter()
        .map(|d| POW10.iter().take(4).position(|p| p == d))
        .collect();
    let uniform_exponent = match divisor_exponents.split_first() {
        Some((&first, rest)) if rest.iter().all(|&e| e == first) => first,
        _ => None,
    };
    Ok(Header {
        width,
        groups,
        divisors,
        divisor_exponents,
        uniform_exponent,
        warnings,
    })
}
