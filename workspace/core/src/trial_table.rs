//! Where each trial's capture file is: a CSV table of the trials as captured, or a path pattern over the
//! protocol's conditions.

use std::path::{Path, PathBuf};

/// One row of a trials table.
#[derive(Clone, Debug, PartialEq)]
pub struct TableRow {
    /// 1-based line in the table, for messages.
    pub line: usize,
    pub file: PathBuf,
    pub subject: String,
    pub exercise: String,
    pub device: String,
    pub load_kg: f64,
    /// The session or repeat, when the study captured a condition more than once.
    pub session: Option<String>,
}

/// Splits one CSV line; quotes may hold the delimiter. Trials tables are small and hand-written, so this stays
/// simple: no multi-line fields.
fn cells(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cell).trim().to_string()),
            _ => cell.push(c),
        }
    }
    out.push(cell.trim().to_string());
    out
}

/// Reads a trials table. Paths in it are relative to the table's folder.
pub fn read(path: &Path) -> Result<Vec<TableRow>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read the trials table {}: {e}", path.display()))?;
    let at = |line: usize, message: String| format!("{}:{line}: {message}", path.display());
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_start_matches('\u{feff}')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(format!(
            "{}: the trials table is empty; expected a header `file,subject,exercise,device,load_kg`",
            path.display()
        ));
    };
    let names = cells(header);
    let column = |name: &str| names.iter().position(|n| n == name);
    let required = ["file", "subject", "exercise", "device", "load_kg"];
    let missing: Vec<&str> = required
        .iter()
        .copied()
        .filter(|n| column(n).is_none())
        .collect();
    if !missing.is_empty() {
        return Err(at(
            header_line,
            format!(
                "expected the columns {}, found {}; missing {}",
                required.join(", "),
                names.join(", "),
                missing.join(", ")
            ),
        ));
    }
    let index = |n: &str| column(n).unwrap_or(0);
    let (file, subject, exercise, device, load) = (
        index("file"),
        index("subject"),
        index("exercise"),
        index("device"),
        index("load_kg"),
    );
    let session = column("session").or_else(|| column("repeat"));
    let base = path.parent().unwrap_or(Path::new("."));
    let mut rows = Vec::new();
    for (line, text) in lines {
        let c = cells(text);
        if c.len() != names.len() {
            return Err(at(
                line,
                format!(
                    "expected {} cells as in the header, found {}",
                    names.len(),
                    c.len()
                ),
            ));
        }
        let load_kg = c[load]
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| {
                at(
                    line,
                    format!(
                        "load_kg: expected a number of kg, 0 or more, found `{}`",
                        c[load]
                    ),
                )
            })?;
        for (name, i) in [
            ("file", file),
            ("subject", subject),
            ("exercise", exercise),
            ("device", device),
        ] {
            if c[i].is_empty() {
                return Err(at(line, format!("{name}: expected a value, found none")));
            }
        }
        if let Some(i) = session
            && !c[i].is_empty()
            && !c[i]
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_')
        {
            // The session names files and folders of the outputs: nothing that could climb out of them.
            return Err(at(
                line,
                format!(
                    "session: expected letters, digits, `-` or `_`, found `{}`",
                    c[i]
                ),
            ));
        }
        rows.push(TableRow {
            line,
            file: base.join(&c[file]),
            subject: c[subject].clone(),
            exercise: c[exercise].clone(),
            device: c[device].clone(),
            load_kg,
            session: session.map(|i| c[i].clone()).filter(|s| !s.is_empty()),
        });
    }
    Ok(rows)
}

/// Fills a path pattern for one condition. Unknown placeholders are an error, so a typo cannot silently name a
/// file that never exists.
pub fn fill(
    pattern: &str,
    subject: &str,
    exercise: &str,
    device: &str,
    load: &str,
) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = pattern;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let after = &rest[open + 1..];
        let close = after
            .find('}')
            .ok_or_else(|| format!("`{pattern}`: a `{{` is not closed"))?;
        out.push_str(match &after[..close] {
            "subject" => subject,
            "exercise" => exercise,
            "device" => device,
            "load" => load,
            other => {
                return Err(format!(
                    "`{pattern}`: unknown placeholder `{{{other}}}`; expected {{subject}}, {{exercise}}, {{device}} or {{load}}"
                ));
            }
        });
        rest = &after[close + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pattern_names_one_file_per_condition() {
        assert_eq!(
            fill(
                "data/{subject}/{exercise}-{device}-{load}kg.csv",
                "p01",
                "curl",
                "band",
                "2.5"
            ),
            Ok("data/p01/curl-band-2.5kg.csv".to_string())
        );
        assert!(fill("{subjet}.csv", "a", "b", "c", "1").is_err());
        assert!(fill("{subject.csv", "a", "b", "c", "1").is_err());
    }

    #[test]
    fn a_table_gives_rows_with_sessions_and_names_bad_lines() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("trials.csv");
        std::fs::write(
            &path,
            "\u{feff}file,subject,exercise,device,load_kg,session\n# week 1\nw1/a.csv,male,curl,dumbbell,1,w1\n\"w2/b,c.csv\",male,curl,dumbbell,1,w2\n",
        )
        .expect("write");
        let rows = read(&path).expect("rows");
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].line, 3);
        assert_eq!(rows[1].file, dir.path().join("w2/b,c.csv"));
        assert_eq!(rows[1].session.as_deref(), Some("w2"));

        std::fs::write(
            &path,
            "file,subject,exercise,device,load_kg\na.csv,male,curl,dumbbell,heavy\n",
        )
        .expect("write");
        let e = read(&path).expect_err("bad load");
        assert!(
            e.ends_with("trials.csv:2: load_kg: expected a number of kg, 0 or more, found `heavy`"),
            "{e}"
        );
        std::fs::write(&path, "file,subject,exercise\n").expect("write");
        let e = read(&path).expect_err("missing columns");
        assert!(
            e.contains(":1: ") && e.contains("missing device, load_kg"),
            "{e}"
        );
    }
}
