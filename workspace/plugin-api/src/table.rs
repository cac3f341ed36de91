//! The owned, safe form of the data that crosses the boundary: named `f64` columns plus JSON metadata.

use serde_json::Value;

/// Named columns of equal length, with free-form metadata (rates, units, which coordinate drives the reps).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    pub meta: Value,
    pub columns: Vec<(String, Vec<f64>)>,
}

impl Table {
    pub fn new() -> Self {
        Table {
            meta: Value::Object(Default::default()),
            columns: Vec::new(),
        }
    }

    pub fn with_meta(mut self, meta: Value) -> Self {
        self.meta = meta;
        self
    }

    /// Adds or replaces a column.
    pub fn push(&mut self, name: impl Into<String>, values: Vec<f64>) {
        let name = name.into();
        match self.columns.iter_mut().find(|(n, _)| *n == name) {
            Some((_, v)) => *v = values,
            None => self.columns.push((name, values)),
        }
    }

    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// A column that must be there, as a plugin-friendly error message otherwise.
    pub fn require(&self, name: &str) -> Result<&[f64], String> {
        self.get(name).ok_or_else(|| {
            let have: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
            format!("missing column `{name}` (have: {})", have.join(", "))
        })
    }

    /// The common length of all columns, or a description of the mismatch.
    pub fn rows(&self) -> Result<usize, String> {
        let mut rows = None;
        for (name, values) in &self.columns {
            match rows {
                None => rows = Some(values.len()),
                Some(n) if n != values.len() => {
                    return Err(format!(
                        "column `{name}` has {} rows, the others {n}",
                        values.len()
                    ));
                }
                Some(_) => {}
            }
        }
        Ok(rows.unwrap_or(0))
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|(n, _)| n.as_str())
    }
}
