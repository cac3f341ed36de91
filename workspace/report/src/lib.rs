//! The report: figures drawn with plotters as SVG, and the embedded Typst compiler that turns the study's data
//! into a PDF. It knows nothing of polars or plugins: it renders the plain [`ReportData`] it is given.

mod analysis_data;
mod dashes;
mod data;
mod figures;
mod paint_opacity;
mod spm_figure;
mod world;

pub use analysis_data::*;
pub use data::*;
pub use figures::{
    Band, CurveSeries, DASHES, InertiaGroup, TorquePanel, inertia_figure, style_name, thousands,
    torque_figure,
};
pub use spm_figure::{SpmPanel, spm_figure};

use std::path::Path;

use typst::foundations::{Array, IntoValue};

/// The Typst source of the report; it reads `data.json` and the figures beside it.
pub const TEMPLATE: &str = include_str!("../../../reports/templates/study-report.typ");

/// Wraps one figure as a standalone page the width of a journal's double column.
const FIGURE_PAGE: &str =
    "#set page(width: 17.4cm, height: auto, margin: 2mm)\n#image(sys.inputs.figure, width: 100%)\n";

/// After the report, each figure on a page as [`FIGURE_PAGE`] sets it, so that the report and the figures'
/// own PDFs come from one compilation, where each figure's SVG is read once. `sys.inputs.figure-pages` is the
/// array of their paths, rather than this text: a path then needs no quoting, whatever it holds.
const FIGURE_PAGES: &str = "\n#set page(width: 17.4cm, height: auto, margin: 2mm, numbering: none, header: none, footer: none)\n\
     #for (i, f) in sys.inputs.at(\"figure-pages\").enumerate() { if i > 0 { pagebreak() }; image(f, width: 100%) }\n";

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("the report could not be compiled:\n{0}")]
    Typst(String),
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    #[error("figure `{name}`: {message}")]
    Figure { name: String, message: String },
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> ReportError + '_ {
    move |e| ReportError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Where the report's data says figure `name` is, relative to the output folder: its SVG, which the report
/// embeds (a user who compiles `report.typ` again reads the same file).
pub fn figure_file(name: &str) -> String {
    format!("figures/{name}.svg")
}

/// Where figure `name`'s own PDF is written, beside its SVG.
fn figure_pdf(name: &str) -> String {
    format!("figures/{name}.pdf")
}

/// Writes `report.typ`, `data.json`, `figures/*.svg`, `figures/*.pdf` and `report.pdf` into `dir`.
///
/// The report and the figures' own PDFs are one compilation, in which each figure's SVG is read once.
pub fn render(
    dir: &Path,
    data: &ReportData,
    figures: &[(String, String)],
) -> Result<(), ReportError> {
    let json = serde_json::to_string_pretty(data).map_err(|e| ReportError::Io {
        path: "data.json".into(),
        message: e.to_string(),
    })?;
    render_json(dir, &json, data.generated_date(), figures)
}

/// Forgets what Typst memoised in this process, so that the next render costs what it costs a fresh `armbench`
/// process (the benchmarks time it so; a run renders once and never needs it).
pub fn forget_memoised() {
    typst::comemo::evict(0);
}

/// [`render`] from the report's data as JSON (`data.json` of an earlier run, for the benchmarks), dated
/// `today` (year, month, day). Nothing is written unless the report and every figure compile; a failed write
/// can leave some files, which is why the CLI renders into a staging folder that it swaps in only whole.
pub fn render_json(
    dir: &Path,
    json: &str,
    today: (i32, u8, u8),
    figures: &[(String, String)],
) -> Result<(), ReportError> {
    let mut files = vec![("data.json".to_string(), json.as_bytes().to_vec())];
    files.extend(
        figures
            .iter()
            .map(|(name, svg)| (figure_file(name), svg.as_bytes().to_vec())),
    );
    let paths: Array = figures
        .iter()
        .map(|(name, _)| figure_file(name).into_value())
        .collect();
    let main = if figures.is_empty() {
        TEMPLATE.to_string()
    } else {
        format!("{TEMPLATE}{FIGURE_PAGES}")
    };
    let inputs = [("figure-pages", paths.into_value())];
    let (report, singles) = match world::compile_split(
        &main,
        Some("report.typ"),
        &files,
        &inputs,
        today,
        figures.len(),
    ) {
        Ok(pdfs) => pdfs,
        Err(e) => return Err(broken_figure(figures, today).unwrap_or(e)),
    };
    let figure_dir = dir.join("figures");
    std::fs::create_dir_all(&figure_dir).map_err(io(&figure_dir))?;
    for ((name, svg), pdf) in figures.iter().zip(&singles) {
        for (path, bytes) in [
            (figure_file(name), svg.as_bytes()),
            (figure_pdf(name), pdf.as_slice()),
        ] {
            std::fs::write(dir.join(&path), bytes).map_err(io(&dir.join(&path)))?;
        }
    }
    std::fs::write(dir.join("data.json"), json).map_err(io(&dir.join("data.json")))?;
    std::fs::write(dir.join("report.typ"), TEMPLATE).map_err(io(&dir.join("report.typ")))?;
    std::fs::write(dir.join("report.pdf"), report).map_err(io(&dir.join("report.pdf")))?;
    Ok(())
}

/// The first figure that does not compile on a page of its own, as its error: asked only once the report has
/// failed, whose message would point into the pages that hold the figures rather than name the one at fault.
fn broken_figure(figures: &[(String, String)], today: (i32, u8, u8)) -> Option<ReportError> {
    figures.iter().find_map(|(name, svg)| {
        let rel = figure_file(name);
        let files = [(rel.clone(), svg.as_bytes().to_vec())];
        world::compile(
            FIGURE_PAGE,
            None,
            &files,
            &[("figure", rel.as_str().into_value())],
            today,
        )
        .err()
        .map(|e| ReportError::Figure {
            name: name.clone(),
            message: match e {
                ReportError::Typst(m) => m,
                other => other.to_string(),
            },
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The template's table rules and `sized-table`, as a document of their own with `cases` after them.
    fn sized_table_document(cases: &str) -> String {
        let start = TEMPLATE.find("// Cells are short").expect("table rules");
        let end = TEMPLATE
            .find("#show figure.caption: set text(size: 9pt)")
            .expect("end of sized-table");
        format!(
            "#set page(paper: \"a4\", margin: (x: 2cm, top: 2.2cm, bottom: 2cm))\n\
             #set text(font: \"Libertinus Serif\", size: 10.5pt, lang: \"en\")\n\
             #set par(justify: true)\n{}\n\
             #let same(header, cells, other: none, case: 0) = context {{\n\
               let plain = measure(width: 17cm, table(columns: header.len(), table.header(..header), ..cells))\n\
               let sized = measure(width: 17cm, sized-table(header: header, cells: if other == none {{ cells }} else {{ other }}))\n\
               assert(plain == sized, message: repr((case, plain, sized)))\n\
             }}\n{cases}",
            &TEMPLATE[start..end]
        )
    }

    /// `sized-table` gives each table the size Typst's `auto` tracks give it: every column as wide and every row
    /// as high, in the cases it sizes itself and in those it leaves to `auto`.
    #[test]
    fn a_sized_table_is_the_size_of_the_auto_one() {
        let cases = r#"
#same(case: 1, ([Subject], [Peak torque (N·m)], [$n$]), ("male", "12.34 ± 0.56", "3", "female", "−3.10 ± 10.00", "11"))
#same(case: 2, range(11).map(i => [Mean torque over the rep (N·m) #i]), range(33).map(i => str(i * 1.7) + " ± 0.2"))
#same(case: 3, range(8).map(i => [Column #i]), range(24).map(i => if calc.rem(i, 8) == 1 { "a subject name long enough to wrap in its column" } else { str(i) }))
#same(case: 4, ([Trial], [Note]), ("t1", "two
lines", "t2", "one"))
#same(case: 5, ([Clusters], [Trial], [Flag]), ([higher 13–85 % ($p$ < 0.001)], raw("male/curl/1kg"), [*no*], [], text(size: 7pt, raw("x")), [yes]))
#same(case: 6, ([Error],), ("a sentence long enough to be wider than the whole page on its own, which Typst must wrap even while it measures the column of the table, and then some more words to be sure of it",))
"#;
        let doc = sized_table_document(cases);
        if let Err(e) = world::compile(&doc, None, &[], &[], (2026, 12, 17)) {
            panic!("{e}");
        }
        // The comparison can fail: a table with a wider cell is not the size of the auto one.
        let wider = sized_table_document(r#"#same(([A], [B]), ("1", "2"), other: ("1", "22"))"#);
        let err = world::compile(&wider, None, &[], &[], (2026, 12, 17)).expect_err("differ");
        assert!(err.to_string().contains("assertion failed"), "{err}");
    }

    const SQUARE: &str = "<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'><rect width='5' height='5'/></svg>";

    /// Good figures and data the template cannot read: the error is the report's, located in `report.typ`,
    /// not pinned on a figure, and nothing is written.
    #[test]
    fn a_report_error_with_good_figures_is_the_report_s() {
        let dir = tempfile::tempdir().expect("tempdir");
        let figures = vec![("fig-square".to_string(), SQUARE.to_string())];
        match render_json(dir.path(), "{}", (2026, 12, 21), &figures).expect_err("no data") {
            ReportError::Typst(message) => {
                assert!(message.contains("report.typ, line"), "{message}")
            }
            other => panic!("expected the report's error, got {other}"),
        }
        assert!(!dir.path().join("figures").exists());
    }

    /// The figures' paths reach their pages as values, not as source text: a name with quotes or a line
    /// break compiles like any other. (Typst's virtual paths refuse a backslash whatever the quoting.)
    #[test]
    fn a_figure_name_needs_no_quoting() {
        let figures: Vec<(String, String)> = ["plain", "a \"quoted\" name", "two\nlines"]
            .iter()
            .map(|n| (n.to_string(), SQUARE.to_string()))
            .collect();
        let files: Vec<(String, Vec<u8>)> = figures
            .iter()
            .map(|(n, svg)| (figure_file(n), svg.as_bytes().to_vec()))
            .collect();
        let paths: Array = figures
            .iter()
            .map(|(n, _)| figure_file(n).into_value())
            .collect();
        let main = format!("First page{FIGURE_PAGES}");
        let (whole, apart) = world::compile_split(
            &main,
            None,
            &files,
            &[("figure-pages", paths.into_value())],
            (2026, 12, 21),
            figures.len(),
        )
        .expect("compiles");
        assert!(whole.starts_with(b"%PDF-"));
        assert_eq!(apart.len(), 3);
    }

    /// A figure Typst cannot read fails as that figure, before any report is written.
    #[test]
    fn a_broken_figure_is_named_and_no_report_is_written() {
        let dir = tempfile::tempdir().expect("tempdir");
        let figures = vec![("fig-broken".to_string(), "<svg not closed".to_string())];
        let err = render_json(dir.path(), "{}", (2026, 12, 13), &figures).expect_err("broken");
        match err {
            ReportError::Figure { name, message } => {
                assert_eq!(name, "fig-broken");
                assert!(!message.is_empty());
                assert!(!message.contains("report.typ"), "{message}");
            }
            other => panic!("expected a figure error, got {other}"),
        }
        assert!(!dir.path().join("report.pdf").exists());
        assert!(!dir.path().join("figures/fig-broken.pdf").exists());
    }
}
