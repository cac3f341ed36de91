//! The SPM{t} figure as the field's papers draw it: the t curve over the repetition, the critical threshold ±t*
//! dashed, and the supra-threshold clusters shaded between the curve and the threshold.

use plotters::prelude::*;

use crate::dashes::Dashes;
use crate::figures::{FONT, Labels, colour, err, percent_mesh};
use crate::paint_opacity::paint_opacity;

/// One test's t field.
#[derive(Clone, Debug)]
pub struct SpmPanel {
    pub title: String,
    pub percent: Vec<f64>,
    /// Empty when the test could not run; `note` says why.
    pub t: Vec<f64>,
    pub threshold: f64,
    /// (start, end) of each cluster, % of the rep, and its p value.
    pub clusters: Vec<(f64, f64, f64)>,
    pub note: Option<String>,
}

/// The t value at `p` % by linear interpolation of the nodes.
fn t_at(panel: &SpmPanel, p: f64) -> f64 {
    let k = panel.percent.partition_point(|&x| x < p);
    if k == 0 {
        return panel.t[0];
    }
    if k >= panel.percent.len() {
        return panel.t[panel.t.len() - 1];
    }
    let (x0, x1) = (panel.percent[k - 1], panel.percent[k]);
    let w = if x1 > x0 { (p - x0) / (x1 - x0) } else { 0.0 };
    panel.t[k - 1] + w * (panel.t[k] - panel.t[k - 1])
}

/// The panels in a grid of `columns`. Each panel has its own y range, symmetric about 0: a field of very
/// repeatable reps reaches t of 100 and more, and on a shared range the threshold of every other panel would
/// vanish into its axis.
pub fn spm_figure(panels: &[SpmPanel], columns: usize) -> Result<String, String> {
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let (width, height) = (400 * columns as u32 + 20, 300 * rows as u32);
    let mut svg = String::new();
    let mut dashes = Dashes::default();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.margin(6, 24, 6, 6);
        for (i, (panel, area)) in panels
            .iter()
            .zip(root.split_evenly((rows, columns)))
            .enumerate()
        {
            // Axis titles on the outer panels only: Typst shapes every text of the SVG.
            // "Last row" is the lowest panel of each column: a short last row leaves the panels above it at the bottom.
            let (first_column, last_row) = (i % columns == 0, i + columns >= panels.len());
            let top = panel
                .t
                .iter()
                .map(|v| v.abs())
                .chain([panel.threshold])
                .filter(|v| v.is_finite())
                .fold(1.0f64, f64::max)
                * 1.15;
            let mut chart = ChartBuilder::on(&area)
                .caption(&panel.title, (FONT, 19))
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(0f64..100f64, -top..top)
                .map_err(err)?;
            // Each panel has its own t range, so every panel keeps its y numbers.
            percent_mesh(
                &mut chart,
                Labels {
                    x_title: last_row.then_some("Repetition (%)"),
                    y_title: first_column.then_some("SPM{t}"),
                    x_numbers: last_row,
                    y_numbers: true,
                },
                (14, 16),
            )?;
            if panel.t.is_empty() {
                let note = panel.note.clone().unwrap_or_else(|| "not run".into());
                chart
                    .draw_series(std::iter::once(Text::new(
                        note,
                        (4.0, top * 0.6),
                        (FONT, 15),
                    )))
                    .map_err(err)?;
                continue;
            }
            let shade = colour(1);
            for &(start, end, _) in &panel.clusters {
                let sign = t_at(panel, 0.5 * (start + end)).signum();
                let edge = sign * panel.threshold;
                let mut inside: Vec<(f64, f64)> = vec![(start, edge)];
                inside.extend(
                    panel
                        .percent
                        .iter()
                        .zip(&panel.t)
                        .filter(|(p, _)| **p > start && **p < end)
                        .map(|(p, t)| (*p, *t)),
                );
                inside.push((end, edge));
                chart
                    .draw_series(std::iter::once(Polygon::new(inside, shade.mix(0.45))))
                    .map_err(err)?;
            }
            let threshold = dashes.stand_in(RGBColor(200, 40, 40), (6, 4));
            for level in [panel.threshold, -panel.threshold] {
                chart
                    .draw_series(LineSeries::new(
                        vec![(0.0, level), (100.0, level)],
                        threshold.stroke_width(1),
                    ))
                    .map_err(err)?;
            }
            chart
                .draw_series(LineSeries::new(
                    vec![(0.0, 0.0), (100.0, 0.0)],
                    RGBColor(160, 160, 160).stroke_width(1),
                ))
                .map_err(err)?;
            chart
                .draw_series(LineSeries::new(
                    panel.percent.iter().copied().zip(panel.t.iter().copied()),
                    BLACK.stroke_width(2),
                ))
                .map_err(err)?;
            let label = format!("t* = {:.2}", panel.threshold);
            chart
                .draw_series(std::iter::once(Text::new(
                    label,
                    (62.0, top * 0.93),
                    (FONT, 15).into_font().color(&RGBColor(200, 40, 40)),
                )))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(paint_opacity(&dashes.apply(svg)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(t: Vec<f64>, clusters: Vec<(f64, f64, f64)>) -> SpmPanel {
        SpmPanel {
            title: "curl, 1 kg".into(),
            percent: (0..t.len())
                .map(|k| 100.0 * k as f64 / (t.len() - 1) as f64)
                .collect(),
            t,
            threshold: 3.0,
            clusters,
            note: None,
        }
    }

    #[test]
    fn clusters_are_shaded_and_thresholds_labelled() {
        let t: Vec<f64> = (0..101)
            .map(|k| 6.0 * (k as f64 / 100.0 * std::f64::consts::PI).sin())
            .collect();
        let svg = spm_figure(&[panel(t, vec![(10.0, 90.0, 0.01)])], 1).expect("svg");
        assert!(svg.contains("t* = 3.00"));
        // One shaded cluster in the palette's second colour, its fill at 45 % opacity.
        assert_eq!(
            svg.matches(" fill-opacity=\"0.45\" fill=\"#D66027\"")
                .count(),
            1,
            "{svg}"
        );
    }

    #[test]
    fn a_test_that_did_not_run_says_why() {
        let mut p = panel(vec![], vec![]);
        p.percent.clear();
        p.note = Some("2 subjects; needs 6".into());
        let svg = spm_figure(&[p], 1).expect("svg");
        assert!(svg.contains("2 subjects; needs 6"));
    }

    #[test]
    fn t_between_nodes_is_interpolated() {
        let p = panel(vec![0.0, 2.0, 4.0], vec![]);
        assert!((t_at(&p, 25.0) - 1.0).abs() < 1e-12);
        assert!((t_at(&p, 100.0) - 4.0).abs() < 1e-12);
    }
}
