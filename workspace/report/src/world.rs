//! A Typst `World` that serves the report from memory: the main source, the data and the figures, with the
//! fonts embedded in typst-kit. Nothing is read from disk or the network.

use std::collections::HashMap;

use typst::diag::{FileError, FileResult, Severity, SourceDiagnostic, Warned};
use typst::foundations::{Bytes, Datetime, Dict, Duration, Smart, Str, Value};
use typst::model::Document;
use typst::syntax::{FileId, RootedPath, Source, VirtualPath, VirtualRoot};
use typst::text::{Font, FontBook};
use typst::utils::LazyHash;
use typst::{Library, LibraryExt, World, WorldExt};
use typst_kit::fonts::FontStore;
use typst_layout::PagedDocument;
use typst_pdf::{PdfOptions, Timestamp};

use crate::ReportError;

struct MemoryWorld {
    library: LazyHash<Library>,
    fonts: &'static FontStore,
    main: Source,
    /// The main file's name in error messages, or `None` for a source the user never sees (a figure's page).
    main_name: Option<&'static str>,
    files: HashMap<FileId, Bytes>,
    today: Datetime,
}

fn fonts() -> &'static FontStore {
    static FONTS: std::sync::OnceLock<FontStore> = std::sync::OnceLock::new();
    FONTS.get_or_init(|| {
        let mut store = FontStore::new();
        store.extend(typst_kit::fonts::embedded());
        store
    })
}

fn file_id(path: &str) -> Result<FileId, ReportError> {
    let vpath = VirtualPath::new(path)
        .map_err(|e| ReportError::Typst(format!("bad virtual path {path}: {e:?}")))?;
    Ok(RootedPath::new(VirtualRoot::Project, vpath).intern())
}

impl World for MemoryWorld {
    fn library(&self) -> &LazyHash<Library> {
        &self.library
    }
    fn book(&self) -> &LazyHash<FontBook> {
        self.fonts.book()
    }
    fn main(&self) -> FileId {
        self.main.id()
    }
    fn source(&self, id: FileId) -> FileResult<Source> {
        if id == self.main.id() {
            return Ok(self.main.clone());
        }
        let bytes = self.file(id)?;
        let text = bytes.as_str().map_err(|_| FileError::InvalidUtf8)?;
        Ok(Source::new(id, text.to_string()))
    }
    fn file(&self, id: FileId) -> FileResult<Bytes> {
        if id == self.main.id() {
            return Ok(Bytes::from_string(self.main.text().to_string()));
        }
        self.files
            .get(&id)
            .cloned()
            .ok_or_else(|| FileError::NotFound(id.vpath().get_with_slash().into()))
    }
    fn font(&self, index: usize) -> Option<Font> {
        self.fonts.font(index)
    }
    fn today(&self, _offset: Option<Duration>) -> Option<Datetime> {
        Some(self.today)
    }
}

fn describe(world: &MemoryWorld, diagnostics: &[SourceDiagnostic]) -> String {
    diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .map(|d| {
            let place = world
                .range(d.span)
                .zip(world.main_name)
                .map(|(r, name)| {
                    let text = world.main.text();
                    let start = r.start.min(text.len());
                    let line = text[..start].matches('\n').count() + 1;
                    format!(" ({name}, line {line})")
                })
                .unwrap_or_default();
            format!("  {}{place}", d.message)
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Compiles `main` (named `main_name` in its errors, or not located in them) with the given in-memory files and
/// `sys.inputs`, to PDF bytes. A panic in the compiler is an error here, not the end of the run.
pub(crate) fn compile(
    main: &str,
    main_name: Option<&'static str>,
    files: &[(String, Vec<u8>)],
    inputs: &[(&str, Value)],
    today: (i32, u8, u8),
) -> Result<Vec<u8>, ReportError> {
    compile_split(main, main_name, files, inputs, today, 0).map(|(whole, _)| whole)
}

/// As [`compile`], but the last `apart` pages each become a PDF of their own, and the first PDF holds the
/// pages before them. The pages share one compilation: what they have in common, such as an image that is
/// also on an earlier page, is read and laid out once. The caller makes sure that each of the last `apart`
/// pieces of content is one page: the report's figure pages are each one image on a page of `auto` height,
/// which Typst never breaks.
pub(crate) fn compile_split(
    main: &str,
    main_name: Option<&'static str>,
    files: &[(String, Vec<u8>)],
    inputs: &[(&str, Value)],
    today: (i32, u8, u8),
    apart: usize,
) -> Result<(Vec<u8>, Vec<Vec<u8>>), ReportError> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        compile_unguarded(main, main_name, files, inputs, today, apart)
    }))
    .unwrap_or_else(|_| {
        Err(ReportError::Typst(
            "the Typst compiler stopped unexpectedly (a panic)".into(),
        ))
    })
}

fn compile_unguarded(
    main: &str,
    main_name: Option<&'static str>,
    files: &[(String, Vec<u8>)],
    inputs: &[(&str, Value)],
    today: (i32, u8, u8),
    apart: usize,
) -> Result<(Vec<u8>, Vec<Vec<u8>>), ReportError> {
    let dict: Dict = inputs
        .iter()
        .map(|(k, v)| (Str::from(*k), v.clone()))
        .collect();
    let mut map = HashMap::new();
    for (path, bytes) in files {
        map.insert(file_id(&format!("/{path}"))?, Bytes::new(bytes.clone()));
    }
    let today = Datetime::from_ymd(today.0, today.1, today.2)
        .ok_or_else(|| ReportError::Typst(format!("bad report date {today:?}")))?;
    let world = MemoryWorld {
        library: LazyHash::new(Library::builder().with_inputs(dict).build()),
        fonts: fonts(),
        main: Source::new(
            file_id(&format!("/{}", main_name.unwrap_or("page.typ")))?,
            main.to_string(),
        ),
        main_name,
        files: map,
        today,
    };
    let Warned { output, .. } = typst::compile::<PagedDocument>(&world);
    let document = output.map_err(|errors| ReportError::Typst(describe(&world, &errors)))?;
    let pages = document.pages();
    let Some(kept) = pages.len().checked_sub(apart) else {
        return Err(ReportError::Typst(format!(
            "expected at least {apart} pages, the document has {}",
            pages.len()
        )));
    };
    let options = PdfOptions {
        ident: Smart::Custom("armbench-report".into()),
        timestamp: Datetime::from_ymd_hms(
            today.year().unwrap_or(2000),
            today.month().unwrap_or(1),
            today.day().unwrap_or(1),
            0,
            0,
            0,
        )
        .map(Timestamp::new_utc),
        ..PdfOptions::default()
    };
    let export = |document: &PagedDocument| {
        typst_pdf::pdf(document, &options)
            .map_err(|errors| ReportError::Typst(describe(&world, &errors)))
    };
    if apart == 0 {
        return Ok((export(&document)?, Vec::new()));
    }
    // Documents of their own rather than page ranges of one: a range cannot be exported as tagged PDF. Each
    // is a new introspector over its pages, so links, outline and tags see only those.
    let whole = PagedDocument::new(
        pages[..kept].iter().cloned().collect(),
        document.info().clone(),
    );
    use rayon::prelude::*;
    let (whole, each) = rayon::join(
        || export(&whole),
        || {
            pages[kept..]
                .par_iter()
                .map(|page| {
                    export(&PagedDocument::new(
                        [page.clone()].into_iter().collect(),
                        Default::default(),
                    ))
                })
                .collect::<Result<Vec<_>, _>>()
        },
    );
    Ok((whole?, each?))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn media_boxes(pdf: &[u8]) -> Vec<String> {
        String::from_utf8_lossy(pdf)
            .split("MediaBox[")
            .skip(1)
            .filter_map(|rest| rest.split(']').next().map(str::to_string))
            .collect()
    }

    /// Two pages of 10 cm (283.4646 pt) and, apart, one of 5 × 3 cm and one of 5 × 4 cm: the first PDF
    /// holds the two, each other PDF its one page, and the tagged structure stays with the first.
    #[test]
    fn the_last_pages_become_pdfs_of_their_own() {
        let main = "#set page(width: 10cm, height: 10cm)\nFirst\n#pagebreak()\nSecond\n\
                    #set page(width: 5cm, height: 3cm)\nApart\n#set page(width: 5cm, height: 4cm)\nAlso apart\n";
        let (whole, apart) =
            compile_split(main, None, &[], &[], (2026, 12, 21), 2).expect("compiles");
        assert_eq!(
            media_boxes(&whole),
            ["0 0 283.46457 283.46457", "0 0 283.46457 283.46457"]
        );
        assert!(String::from_utf8_lossy(&whole).contains("StructTreeRoot"));
        let sizes: Vec<Vec<String>> = apart.iter().map(|pdf| media_boxes(pdf)).collect();
        assert_eq!(
            sizes,
            [["0 0 141.73228 85.03937"], ["0 0 141.73228 113.385826"]]
        );
    }

    #[test]
    fn more_pages_apart_than_the_document_has_is_an_error() {
        let err = compile_split("One page", None, &[], &[], (2026, 12, 21), 2).expect_err("short");
        assert!(
            err.to_string()
                .contains("at least 2 pages, the document has 1"),
            "{err}"
        );
    }
}
