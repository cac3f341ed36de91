//! A Typst `World` that serves the report from memory: the main source, the data and the figures, with the
//! fonts embedded in typst-kit. Nothing is read from disk or the network.

use std::collections::HashMap;

use typst::diag::{FileError, FileResult, Severity, SourceDiagnostic, Warned};
use typst::foundations::{Bytes, Datetime, Dict, Duration, IntoValue, Smart, Str};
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
    inputs: &[(&str, &str)],
    today: (i32, u8, u8),
) -> Result<Vec<u8>, ReportError> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        compile_unguarded(main, main_name, files, inputs, today)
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
    inputs: &[(&str, &str)],
    today: (i32, u8, u8),
) -> Result<Vec<u8>, ReportError> {
    let dict: Dict = inputs
        .iter()
        .map(|(k, v)| (Str::from(*k), (*v).into_value()))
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
    typst_pdf::pdf(&document, &options)
        .map_err(|errors| ReportError::Typst(describe(&world, &errors)))
}
