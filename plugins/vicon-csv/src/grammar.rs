//! The lexical level of a Nexus CSV line: cells, blank lines and numbers, without allocating.

/// The cell separator. Nexus writes `,`; some locales and Vicon Tracker write `;`, often with a decimal comma.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Delimiter {
    Comma,
    Semicolon,
}

impl Delimiter {
    pub fn as_char(self) -> char {
        match self {
            Delimiter::Comma => ',',
            Delimiter::Semicolon => ';',
        }
    }

    pub fn from_text(text: &str) -> Option<Delimiter> {
        match text {
            "," => Some(Delimiter::Comma),
            ";" => Some(Delimiter::Semicolon),
            _ => None,
        }
    }

    /// The separator that comes first in `line`, if any.
    pub(crate) fn detect(line: &str) -> Option<Delimiter> {
        line.bytes().find_map(|b| match b {
            b',' => Some(Delimiter::Comma),
            b';' => Some(Delimiter::Semicolon),
            _ => None,
        })
    }
}

/// Splits on the delimiter once it is known, and on either before: the section name and rate lines come before
/// the first row that tells which one the file uses.
pub(crate) fn cells(line: &str, delimiter: Option<Delimiter>) -> impl Iterator<Item = &str> {
    line.split(move |c: char| match delimiter {
        Some(d) => c == d.as_char(),
        None => c == ',' || c == ';',
    })
}

/// The first cell, trimmed, and whether every other cell is empty (a padded line).
pub(crate) fn lone_cell(line: &str, delimiter: Option<Delimiter>) -> (&str, bool) {
    let mut it = cells(line, delimiter);
    let first = it.next().unwrap_or("").trim();
    (first, it.all(|c| c.trim().is_empty()))
}

/// A blank line ends a section; a spreadsheet writes it as a row of delimiters.
pub(crate) fn is_blank(line: &str, delimiter: Option<Delimiter>) -> bool {
    cells(line, delimiter).all(|c| c.trim().is_empty())
}

/// The header rows are few and short, so they are kept as trimmed cells with trailing empties dropped.
pub(crate) fn header_cells(line: &str, delimiter: Delimiter) -> Vec<String> {
    let mut out: Vec<String> = cells(line, Some(delimiter))
        .map(|c| c.trim().to_string())
        .collect();
    while out.last().is_some_and(|c| c.is_empty()) {
        out.pop();
    }
    out
}

/// A value cell: `Ok(None)` for a gap (empty cell), `Err(())` for anything that is not a finite number.
pub(crate) fn value(cell: &str, decimal_comma: bool) -> Result<Option<f64>, ()> {
    let cell = cell.trim_ascii();
    if cell.is_empty() {
        return Ok(None);
    }
    let parsed = if decimal_comma && cell.contains(',') {
        // A copy on the stack, so that a decimal comma costs no allocation; no real number is this long.
        let mut buf = [0u8; 64];
        let bytes = cell.as_bytes();
        if bytes.len() > buf.len() {
            return Err(());
        }
        for (slot, &b) in buf.iter_mut().zip(bytes) {
            *slot = if b == b',' { b'.' } else { b };
        }
        std::str::from_utf8(&buf[..bytes.len()])
            .map_err(|_| ())?
            .parse::<f64>()
    } else {
        cell.parse::<f64>()
    };
    match parsed {
        // Rust also parses `inf` and `NaN`; Nexus writes a gap as an empty cell, never as text.
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(()),
    }
}

/// Frame and sub-frame numbers. Some re-saved files write `12.0`, so an integral float is accepted too.
pub(crate) fn whole(cell: &str) -> Option<u64> {
    let cell = cell.trim_ascii();
    if let Ok(n) = cell.parse::<u64>() {
        return Some(n);
    }
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v < 9.0e15 => Some(v as u64),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_in_the_notations_nexus_writes() {
        type Case = (&'static str, bool, Result<Option<f64>, ()>);
        let cases: [Case; 11] = [
            ("44.1628", false, Ok(Some(44.1628))),
            ("1.56077e-015", false, Ok(Some(1.56077e-15))),
            ("-2.61E-05", false, Ok(Some(-2.61e-5))),
            (" 12 ", false, Ok(Some(12.0))),
            ("", false, Ok(None)),
            ("  ", false, Ok(None)),
            ("44,16", true, Ok(Some(44.16))),
            ("44,16", false, Err(())),
            ("abc", false, Err(())),
            ("NaN", false, Err(())),
            ("inf", false, Err(())),
        ];
        for (cell, comma, expected) in cases {
            assert_eq!(value(cell, comma), expected, "{cell:?}");
        }
    }

    #[test]
    fn whole_numbers() {
        assert_eq!(whole("12"), Some(12));
        assert_eq!(whole("12.0"), Some(12));
        assert_eq!(whole("12.5"), None);
        assert_eq!(whole("-1"), None);
        assert_eq!(whole(""), None);
    }

    #[test]
    fn blank_and_lone_cells() {
        assert!(is_blank(",,,;", None));
        assert!(is_blank("", Some(Delimiter::Comma)));
        assert!(!is_blank(",,,;", Some(Delimiter::Comma)));
        assert_eq!(lone_cell("Trajectories,,,", None), ("Trajectories", true));
        assert_eq!(lone_cell("100;;", None), ("100", true));
        assert_eq!(lone_cell("a,b", None), ("a", false));
    }
}
