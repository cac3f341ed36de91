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

/// The Typst source of the report; it reads `data.json` and the figures beside it.
pub const TEMPLATE: &str = include_str!("../../../reports/templates/study-report.typ");

/// Wraps one figure as a standalone page the width of a journal's double column.
const FIGURE_PAGE: &str =
    "#set page(width: 17.4cm, height: auto, margin: 2mm)\n#image(sys.inputs.figure, width: 100%)\n";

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

/// Writes `report.typ`, `data.json`, `figures/*.svg`, `figures/*.pdf` and `report.pdf` into `dir`.
///
/// Each figure's SVG is compiled once, to its own PDF, and the report embeds those PDFs.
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
/// `today` (year, month, day).
pub fn render_json(
    dir: &Path,
    json: &str,
    today: (i32, u8, u8),
    figures: &[(String, String)],
) -> Result<(), ReportError> {
    let figure_dir = dir.join("figures");
    std::fs::create_dir_all(&figure_dir).map_err(io(&figure_dir))?;
    let mut pdf_paths = Vec::new();
    for (name, svg) in figures {
        let rel = format!("figures/{name}.svg");
        std::fs::write(dir.join(&rel), svg).map_err(io(&dir.join(&rel)))?;
        pdf_paths.push(format!("figures/{name}.pdf"));
    }
    // The figures are compiled at once, and the report after them: it embeds their PDFs rather than
    // converting each SVG a second time.
    use rayon::prelude::*;
    let singles: Vec<Result<Vec<u8>, ReportError>> = figures
        .par_iter()
        .map(|(name, svg)| {
            let rel = format!("figures/{name}.svg");
            let files = [(rel.clone(), svg.clone().into_bytes())];
            world::compile(FIGURE_PAGE, None, &files, &[("figure", &rel)], today)
        })
        .collect();
    let mut files = vec![("data.json".to_string(), json.as_bytes().to_vec())];
    for ((path, single), (name, _)) in pdf_paths.into_iter().zip(singles).zip(figures) {
        // Said as the figure's error: the report was not compiled yet.
        let pdf = single.map_err(|e| ReportError::Figure {
            name: name.clone(),
            message: match e {
                ReportError::Typst(m) => m,
                other => other.to_string(),
            },
        })?;
        std::fs::write(dir.join(&path), &pdf).map_err(io(&dir.join(&path)))?;
        files.push((path, pdf));
    }
    let report = world::compile(TEMPLATE, Some("report.typ"), &files, &[], today);
    std::fs::write(dir.join("data.json"), json).map_err(io(&dir.join("data.json")))?;
    std::fs::write(dir.join("report.typ"), TEMPLATE).map_err(io(&dir.join("report.typ")))?;
    std::fs::write(dir.join("report.pdf"), report?).map_err(io(&dir.join("report.pdf")))?;
    Ok(())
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
