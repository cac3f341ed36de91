//! Fig. 6-style torque curves: mean ± SD of the driven-joint torque over the used reps, one panel per subject,
//! one colour per load, with the inertial part dashed. Drawn as SVG with text in a font Typst embeds.

use plotters::prelude::*;

/// The font family named in the SVG; Typst resolves it from its embedded fonts.
const FONT: &str = "Libertinus Serif";
const COLOURS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 96, 39),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

#[derive(Clone, Debug)]
pub struct CurveSeries {
    pub label: String,
    pub percent: Vec<f64>,
    pub mean: Vec<f64>,
    pub sd: Vec<f64>,
    pub inertial: Vec<f64>,
}

#[derive(Clone, Debug)]
pub struct TorquePanel {
    pub title: String,
    pub y_label: String,
    pub series: Vec<CurveSeries>,
}

fn range_of(panels: &[TorquePanel]) -> (f64, f64) {
    let mut lo: f64 = 0.0;
    let mut hi: f64 = 0.0;
    for s in panels.iter().flat_map(|p| &p.series) {
        for i in 0..s.mean.len() {
            let sd =
                s.sd.get(i)
                    .copied()
                    .filter(|v| v.is_finite())
                    .unwrap_or(0.0);
            for v in [
                s.mean[i] + sd,
                s.mean[i] - sd,
                s.inertial.get(i).copied().unwrap_or(0.0),
            ] {
                if v.is_finite() {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
    }
    let span = (hi - lo).max(1.0);
    // Headroom above the curves keeps the legend clear of them.
    (lo - 0.06 * span, hi + 0.42 * span)
}

/// One SVG with the panels side by side and a shared y range, so loads and subjects compare at a glance.
pub fn torque_figure(panels: &[TorquePanel]) -> Result<String, String> {
    let (width, height) = (460 * panels.len().max(1) as u32 + 20, 400);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        // The right margin keeps the last tick label inside the picture.
        let root = root.margin(6, 24, 6, 6);
        let areas = root.split_evenly((1, panels.len().max(1)));
        let (y0, y1) = range_of(panels);
        for (panel, area) in panels.iter().zip(areas) {
            let mut chart = ChartBuilder::on(&area)
                .caption(&panel.title, (FONT, 22))
                .margin(8)
                .x_label_area_size(44)
                .y_label_area_size(58)
                .build_cartesian_2d(0f64..100f64, y0..y1)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc("Repetition (%)")
                .y_desc(&panel.y_label)
                .label_style((FONT, 15))
                .axis_desc_style((FONT, 17))
                .light_line_style(RGBColor(235, 235, 235))
                .x_labels(6)
                .y_labels(7)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_label_formatter(&|v| format!("{v:.0}"))
                .draw()
                .map_err(|e| e.to_string())?;
            for (k, s) in panel.series.iter().enumerate() {
                let colour = COLOURS[k % COLOURS.len()];
                let band: Vec<(f64, f64)> = s
                    .percent
                    .iter()
                    .zip(s.mean.iter().zip(&s.sd))
                    .map(|(p, (m, sd))| (*p, m + sd.max(0.0)))
                    .chain(
                        s.percent
                            .iter()
                            .zip(s.mean.iter().zip(&s.sd))
                            .rev()
                            .map(|(p, (m, sd))| (*p, m - sd.max(0.0))),
                    )
                    .filter(|(_, v)| v.is_finite())
                    .collect();
                chart
                    .draw_series(std::iter::once(Polygon::new(band, colour.mix(0.22))))
                    .map_err(|e| e.to_string())?;
                let mean: Vec<(f64, f64)> = s
                    .percent
                    .iter()
                    .copied()
                    .zip(s.mean.iter().copied())
                    .collect();
                chart
                    .draw_series(LineSeries::new(mean, colour.stroke_width(2)))
                    .map_err(|e| e.to_string())?
                    .label(format!("{}: mean ± SD", s.label))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                let inertial: Vec<(f64, f64)> = s
                    .percent
                    .iter()
                    .copied()
                    .zip(s.inertial.iter().copied())
                    .collect();
                chart
                    .draw_series(DashedLineSeries::new(
                        inertial,
                        6,
                        4,
                        colour.stroke_width(1),
                    ))
                    .map_err(|e| e.to_string())?
                    .label(format!("{}: inertial part", s.label))
                    .legend(move |(x, y)| {
                        PathElement::new(
                            vec![(x, y), (x + 8, y), (x + 12, y), (x + 20, y)],
                            colour.stroke_width(1),
                        )
                    });
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperMiddle)
                .label_font((FONT, 14))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(190, 190, 190))
                .draw()
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}
