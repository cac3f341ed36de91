//! The safe form of the data that crosses the boundary: named `f64` columns plus JSON metadata.

use std::any::Any;
use std::ops::{Deref, DerefMut};
use std::sync::Arc;

use serde_json::Value;

/// Named columns of equal length, with free-form metadata (rates, units, which coordinate drives the reps).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    pub meta: Value,
    pub columns: Vec<(String, Column)>,
}

/// One column's samples. It reads as a slice, `Vec<f64>` converts into it, and it is either owned or lent by
/// the other side of the plugin boundary: a plugin reads the host's columns where they lie, and the host keeps
/// a plugin's reply instead of copying it out. Writing to a lent column ([`Column::to_mut`]) copies it first.
pub struct Column(Repr);

enum Repr {
    Owned(Vec<f64>),
    /// `len` samples at `ptr`, unchanged for as long as `keep` lives. Without a keeper, valid for the plugin
    /// call that made the column: only `export::run`'s input table has such columns, it never leaves the call,
    /// and a clone of one is an owned copy.
    Lent {
        ptr: *const f64,
        len: usize,
        keep: Option<Arc<dyn Any + Send + Sync>>,
    },
}

// SAFETY: a lent column's samples are not written by anyone while it lives (see `Repr::Lent`), and a `Column`
// hands out only shared slices of them; an owned one is a `Vec`.
unsafe impl Send for Column {}
// SAFETY: as above.
unsafe impl Sync for Column {}

impl Column {
    /// # Safety
    /// `ptr` points at `len` readable `f64`s (or `len` is 0) that nobody writes while `keep` lives; with no
    /// keeper, for as long as the column lives, which the caller bounds.
    pub(crate) unsafe fn lent(
        ptr: *const f64,
        len: usize,
        keep: Option<Arc<dyn Any + Send + Sync>>,
    ) -> Column {
        Column(Repr::Lent { ptr, len, keep })
    }

    pub fn as_slice(&self) -> &[f64] {
        match &self.0 {
            Repr::Owned(v) => v,
            Repr::Lent { len: 0, .. } => &[],
            // SAFETY: `Column::lent`'s contract.
            Repr::Lent { ptr, len, .. } => unsafe { std::slice::from_raw_parts(*ptr, *len) },
        }
    }

    /// The samples as a vector: moved when owned, copied when lent.
    pub fn into_vec(self) -> Vec<f64> {
        match self.0 {
            Repr::Owned(v) => v,
            Repr::Lent { .. } => self.as_slice().to_vec(),
        }
    }

    /// The samples to write to, copied out first when lent.
    pub fn to_mut(&mut self) -> &mut Vec<f64> {
        if let Repr::Lent { .. } = self.0 {
            self.0 = Repr::Owned(self.as_slice().to_vec());
        }
        match &mut self.0 {
            Repr::Owned(v) => v,
            Repr::Lent { .. } => unreachable!("made owned just above"),
        }
    }

    /// Whether the samples are lent rather than owned: only for the tests of who copies what.
    pub fn is_lent(&self) -> bool {
        matches!(self.0, Repr::Lent { .. })
    }
}

impl Deref for Column {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        self.as_slice()
    }
}

/// Writing through a lent column copies it first ([`Column::to_mut`]).
impl DerefMut for Column {
    fn deref_mut(&mut self) -> &mut [f64] {
        self.to_mut()
    }
}

impl From<Vec<f64>> for Column {
    fn from(v: Vec<f64>) -> Self {
        Column(Repr::Owned(v))
    }
}

impl Default for Column {
    fn default() -> Self {
        Column(Repr::Owned(Vec::new()))
    }
}

impl Clone for Column {
    /// A lent column with a keeper shares it; one lent for a call only is copied, so it cannot outlive the call.
    fn clone(&self) -> Self {
        match &self.0 {
            Repr::Lent {
                ptr,
                len,
                keep: Some(keep),
            } => Column(Repr::Lent {
                ptr: *ptr,
                len: *len,
                keep: Some(Arc::clone(keep)),
            }),
            _ => Column(Repr::Owned(self.as_slice().to_vec())),
        }
    }
}

impl std::fmt::Debug for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.as_slice().fmt(f)
    }
}

impl PartialEq for Column {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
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
        self.push_column(name, values.into());
    }

    /// [`Table::push`] for a column that may be lent.
    pub fn push_column(&mut self, name: impl Into<String>, values: Column) {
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

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicBool, Ordering};

    use super::*;

    /// Stands for a plugin's reply: holds the samples and says when it is released.
    struct Reply {
        samples: Vec<f64>,
        released: Arc<AtomicBool>,
    }

    impl Drop for Reply {
        fn drop(&mut self) {
            self.released.store(true, Ordering::SeqCst);
        }
    }

    #[test]
    fn a_lent_column_keeps_its_keeper_until_the_last_clone_and_copies_only_to_be_written() {
        let released = Arc::new(AtomicBool::new(false));
        let reply = Arc::new(Reply {
            samples: vec![1.0, 2.0, 3.0],
            released: Arc::clone(&released),
        });
        let (ptr, len) = (reply.samples.as_ptr(), reply.samples.len());
        let keep: Arc<dyn Any + Send + Sync> = reply;
        // SAFETY: the samples live in the reply, which the column keeps, and nobody writes them.
        let lent = unsafe { Column::lent(ptr, len, Some(keep)) };
        let shared = lent.clone();
        let mut written = lent.clone();
        assert!(
            shared.is_lent() && written.is_lent(),
            "a clone shares the keeper"
        );
        written[1] = 20.0;
        assert!(!written.is_lent(), "written to, it is a copy");
        assert_eq!(
            (&lent[..], &written[..]),
            (&[1.0, 2.0, 3.0][..], &[1.0, 20.0, 3.0][..])
        );
        assert_eq!(shared.clone().into_vec(), [1.0, 2.0, 3.0]);
        drop(lent);
        assert!(
            !released.load(Ordering::SeqCst),
            "a lent clone is still alive"
        );
        let mut table = Table::new();
        table.push_column("x", shared);
        assert_eq!(table.get("x"), Some(&[1.0, 2.0, 3.0][..]));
        drop(table);
        assert!(
            released.load(Ordering::SeqCst),
            "released with the last lent column"
        );
        assert_eq!(written.into_vec(), [1.0, 20.0, 3.0]);
    }

    #[test]
    fn a_column_lent_for_a_call_is_copied_by_clone() {
        let samples = [4.0, 5.0];
        // SAFETY: `samples` outlives the column, and nobody writes them.
        let lent = unsafe { Column::lent(samples.as_ptr(), samples.len(), None) };
        let copy = lent.clone();
        assert!(lent.is_lent() && !copy.is_lent());
        assert_eq!(copy, lent);
        // SAFETY: a zero length never reads the pointer.
        let empty = unsafe { Column::lent(std::ptr::null(), 0, None) };
        assert!(empty.is_empty());
        assert_eq!(Table::new().rows(), Ok(0));
    }
}
