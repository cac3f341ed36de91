//! The paper's figures, drawn as SVG with text in a font Typst embeds.
//! Fig. 6: torque curves, mean ± SD over the used reps, colour per load and line style per device, in a grid
//! whose rows share a y range (total torque above, its inertial part below). Fig. 7: the inertia a device adds
//! about the driven joint against dumbbells, as grouped bars.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::dashes::Dashes;
use crate::paint_opacity::paint_opacity;

/// The font family named in the SVG; Typst resolves it from its embedded fonts.
pub(crate) const FONT: &str = "Libertinus Serif";
const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 96, 39),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(127, 127, 127),
];

pub(crate) fn colour(k: usize) -> RGBColor {
    COLOURS[k % COLOURS.len()]
}

#[derive(Clone, Debug)]
pub struct CurveSeries {
    pub label: String,
    pub percent: Vec<f64>,
    pub mean: Vec<f64>,
    pub sd: Vec<f64>,
    /// Index into the palette: one per load.
    pub colour: usize,
    /// Line style, one per device: 0 solid (the reference), then dashed, dotted, long-dashed, … (see [`DASHES`]).
    pub style: usize,
    /// A band other than mean ± SD, e.g. a Monte Carlo interval; `sd` is then not drawn.
    pub band: Option<Band>,
}

/// The two edges of a band around a curve, and what the legend calls it.
#[derive(Clone, Debug)]
pub struct Band {
    pub low: Vec<f64>,
    pub high: Vec<f64>,
    pub name: String,
}

impl CurveSeries {
    /// The band's edges: the series' own band, or mean ± SD.
    fn edges(&self) -> (Vec<f64>, Vec<f64>) {
        match &self.band {
            Some(b) => (b.low.clone(), b.high.clone()),
            None => {
                let sd = |k: usize| {
                    self.sd
                        .get(k)
                        .copied()
                        .filter(|v| v.is_finite())
                        .unwrap_or(0.0)
                        .max(0.0)
                };
                (
                    self.mean
                        .iter()
                        .enumerate()
                        .map(|(k, m)| m - sd(k))
                        .collect(),
                    self.mean
                        .iter()
                        .enumerate()
                        .map(|(k, m)| m + sd(k))
                        .collect(),
                )
            }
        }
    }
}

/// The (dash, gap) lengths of styles 1, 2, … in pixels; style 0 is solid. With more devices than this the
/// patterns repeat.
pub const DASHES: [(u32, u32); 3] = [(7, 4), (2, 3), (14, 4)];

fn dash(style: usize) -> Option<(u32, u32)> {
    style.checked_sub(1).map(|k| DASHES[k % DASHES.len()])
}

/// The name of a style, for captions.
pub fn style_name(style: usize) -> &'static str {
    match dash(style) {
        None => "solid",
        Some((7, _)) => "dashed",
        Some((2, _)) => "dotted",
        Some(_) => "long-dashed",
    }
}

#[derive(Clone, Debug)]
pub struct TorquePanel {
    pub title: String,
    pub y_label: String,
    pub series: Vec<CurveSeries>,
}

fn range_of<'a>(panels: impl Iterator<Item = &'a TorquePanel>) -> (f64, f64) {
    let mut lo: f64 = 0.0;
    let mut hi: f64 = 0.0;
    for s in panels.flat_map(|p| &p.series) {
        let (low, high) = s.edges();
        for &v in s.mean.iter().chain(&low).chain(&high) {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    let span = (hi - lo).max(1.0);
    // Headroom above the curves keeps the legend clear of them.
    (lo - 0.06 * span, hi + 0.5 * span)
}

pub(crate) fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

fn draw_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    s: &CurveSeries,
    dashes: &mut Dashes,
) -> Result<(), String> {
    let c = colour(s.colour);
    let (low, high) = s.edges();
    let band: Vec<(f64, f64)> = s
        .percent
        .iter()
        .copied()
        .zip(high)
        .chain(s.percent.iter().copied().zip(low).rev())
        .filter(|(_, v)| v.is_finite())
        .collect();
    chart
        .draw_series(std::iter::once(Polygon::new(
            band,
            c.mix(if s.style > 0 { 0.12 } else { 0.2 }),
        )))
        .map_err(err)?;
    let mean: Vec<(f64, f64)> = s
        .percent
        .iter()
        .copied()
        .zip(s.mean.iter().copied())
        .filter(|(_, v)| v.is_finite())
        .collect();
    let label = match &s.band {
        Some(b) => format!("{}: mean, {}", s.label, b.name),
        None => format!("{}: mean ± SD", s.label),
    };
    let stroke = match dash(s.style) {
        Some(pattern) => dashes.stand_in(c, pattern),
        None => c,
    };
    chart
        .draw_series(LineSeries::new(mean, stroke.stroke_width(2)))
        .map_err(err)?
        .label(label)
        // The swatch is 20 px of the line, dashed as it is.
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], stroke.stroke_width(2)));
    Ok(())
}

/// The colour of the grid lines.
const GRID: RGBColor = RGBColor(215, 215, 215);

/// What a panel of a grid labels: axis titles on the outer panels only, and tick numbers only where they are not
/// the same as the neighbouring panel's (the bottom row's x axis, the first column's y axis when a row shares
/// its y range). Every text is an element that Typst shapes and converts, and a grid repeats them panel by panel.
pub(crate) struct Labels<'s> {
    pub x_title: Option<&'s str>,
    pub y_title: Option<&'s str>,
    pub x_numbers: bool,
    pub y_numbers: bool,
}

/// The grid, ticks and axis labels of a panel over 0-100 % of the repetition, with (tick number, axis title)
/// font sizes. plotters' light grid is turned off: at one light line per tick it drew every grid line twice.
/// Numbers left out are drawn transparent, which the SVG backend skips, so the ticks stay.
pub(crate) fn percent_mesh<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    labels: Labels<'_>,
    (number, title): (u32, u32),
) -> Result<(), String> {
    let style = |shown: bool| {
        (FONT, number)
            .into_font()
            .color(&if shown { BLACK.to_rgba() } else { TRANSPARENT })
    };
    let mut mesh = chart.configure_mesh();
    if let Some(d) = labels.x_title {
        mesh.x_desc(d);
    }
    if let Some(d) = labels.y_title {
        mesh.y_desc(d);
    }
    mesh.x_label_style(style(labels.x_numbers))
        .y_label_style(style(labels.y_numbers))
        .axis_desc_style((FONT, title))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .x_labels(6)
        .y_labels(7)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()
        .map_err(err)
}

/// The panels in a grid of `columns`, filled row by row. Each row has its own y range.
pub fn torque_figure(panels: &[TorquePanel], columns: usize) -> Result<String, String> {
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let (width, height) = (460 * columns as u32 + 20, 400 * rows as u32);
    let mut svg = String::new();
    let mut dashes = Dashes::default();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        // The right margin keeps the last tick label inside the picture.
        let root = root.margin(6, 24, 6, 6);
        let areas = root.split_evenly((rows, columns));
        let ranges: Vec<(f64, f64)> = panels
            .chunks(columns)
            .map(|row| range_of(row.iter()))
            .collect();
        for (i, (panel, area)) in panels.iter().zip(areas).enumerate() {
            let (y0, y1) = ranges[i / columns];
            let mut chart = ChartBuilder::on(&area)
                .caption(&panel.title, (FONT, 22))
                .margin(8)
                .x_label_area_size(44)
                .y_label_area_size(58)
                .build_cartesian_2d(0f64..100f64, y0..y1)
                .map_err(err)?;
            // "Last row" is the lowest panel of each column: a short last row leaves the panels above it at the bottom.
            let (first_column, last_row) = (i % columns == 0, i + columns >= panels.len());
            percent_mesh(
                &mut chart,
                Labels {
                    x_title: last_row.then_some("Repetition (%)"),
                    y_title: first_column.then_some(panel.y_label.as_str()),
                    x_numbers: last_row,
                    y_numbers: first_column,
                },
                (15, 17),
            )?;
            for s in &panel.series {
                draw_series(&mut chart, s, &mut dashes)?;
            }
            if first_column {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperMiddle)
                    .label_font((FONT, 14))
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(190, 190, 190))
                    .draw()
                    .map_err(err)?;
            }
        }
        root.present().map_err(err)?;
    }
    Ok(paint_opacity(&dashes.apply(svg)))
}

/// An integer with thousands separators, as the paper prints kg·mm².
pub fn thousands(v: f64) -> String {
    let digits = format!("{:.0}", v.abs());
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    if v < -0.5 { format!("−{out}") } else { out }
}

/// One group of Fig. 7: a subject and movement, with a bar per device or dumbbell mass.
#[derive(Clone, Debug)]
pub struct InertiaGroup {
    pub label: String,
    /// (bar label, kg·m²); bars with the same label share a colour across groups.
    pub bars: Vec<(String, f64)>,
}

/// Grouped bars in kg·mm² (the paper's unit), a legend naming each bar.
pub fn inertia_figure(groups: &[InertiaGroup]) -> Result<String, String> {
    let mut names: Vec<String> = Vec::new();
    for g in groups {
        for (name, _) in &g.bars {
            if !names.contains(name) {
                names.push(name.clone());
            }
        }
    }
    let top = groups
        .iter()
        .flat_map(|g| g.bars.iter().map(|b| b.1 * 1e6))
        .fold(0.0f64, f64::max)
        .max(1.0);
    let n = groups.len().max(1);
    let per = names.len().max(1) as f64;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (940, 460)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.margin(6, 24, 6, 6);
        let mut chart = ChartBuilder::on(&root)
            .margin(8)
            .x_label_area_size(50)
            .y_label_area_size(78)
            // Headroom keeps the legend above the tallest bars.
            .build_cartesian_2d(0f64..n as f64, 0f64..top * 1.5)
            .map_err(err)?;
        let labels: Vec<String> = groups.iter().map(|g| g.label.clone()).collect();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n * 2 + 1)
            .x_label_formatter(&|x| {
                // Labels sit at the group centres (k + 0.5); other ticks stay blank.
                let k = (x - 0.5).round();
                if (x - 0.5 - k).abs() < 1e-6 && k >= 0.0 {
                    labels.get(k as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_desc("Mass moment of inertia (kg·mm²)")
            .y_label_formatter(&|v| thousands(*v))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        let width = 0.8 / per;
        for (k, name) in names.iter().enumerate() {
            let c = colour(k);
            let bars: Vec<Rectangle<(f64, f64)>> = groups
                .iter()
                .enumerate()
                .filter_map(|(gi, g)| {
                    g.bars.iter().find(|b| &b.0 == name).map(|b| {
                        let x0 = gi as f64 + 0.1 + k as f64 * width;
                        Rectangle::new([(x0, 0.0), (x0 + width * 0.92, b.1 * 1e6)], c.filled())
                    })
                })
                .collect();
            chart
                .draw_series(bars)
                .map_err(err)?
                .label(name.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], c.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(190, 190, 190))
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(paint_opacity(&svg))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_device_after_the_first_is_one_dashed_line_and_its_swatch() {
        let series = |style: usize| CurveSeries {
            label: format!("device {style}"),
            percent: (0..=100).map(f64::from).collect(),
            mean: (0..=100).map(|k| f64::from(k).sin()).collect(),
            sd: vec![0.1; 101],
            colour: 1,
            style,
            band: None,
        };
        let panel = TorquePanel {
            title: "panel".into(),
            y_label: "Torque (N·m)".into(),
            series: vec![series(0), series(1)],
        };
        let svg = torque_figure(&[panel], 1).expect("svg");
        // The curve and its legend swatch, each one element; plotters' own dashes were a polyline per dash.
        assert_eq!(svg.matches("stroke-dasharray=\"7 4\"").count(), 2);
        assert!(svg.contains("stroke=\"#D66027\" stroke-dasharray=\"7 4\""));
        assert!(
            !svg.contains("#D66026") && !svg.contains("#D66025"),
            "no stand-in colour is left"
        );
        assert!(
            svg.matches("<polyline").count() < 30,
            "{}",
            svg.matches("<polyline").count()
        );
    }

    #[test]
    fn every_bar_and_legend_entry_is_drawn() {
        let groups = vec![
            InertiaGroup {
                label: "male abd-add".into(),
                bars: vec![("exoskeleton".into(), 0.51), ("1 kg".into(), 0.40)],
            },
            InertiaGroup {
                label: "male elbow".into(),
                bars: vec![("exoskeleton".into(), 0.036), ("1 kg".into(), 0.124)],
            },
        ];
        let svg = inertia_figure(&groups).expect("svg");
        // Each bar name has one colour: two bars of it plus its legend swatch.
        for hex in ["#1F77B4", "#D66027"] {
            assert_eq!(svg.matches(&format!("fill=\"{hex}\"")).count(), 3, "{hex}");
        }
        assert!(svg.contains("male abd-add") && svg.contains("exoskeleton"));
    }
}
