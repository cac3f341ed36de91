//! Dashed lines as one SVG element each. plotters draws a dashed series dash by dash, a polyline per dash: a
//! curve of a hundred points became a few hundred elements, each of which Typst parses, lays out and converts
//! to PDF. So a dashed line is drawn solid in a stand-in colour, and [`Dashes::apply`] then gives every element
//! of that colour its real one and an SVG dash pattern.

use plotters::style::RGBColor;

#[derive(Default)]
pub(crate) struct Dashes {
    /// (stand-in, real colour, dash and gap in pixels).
    marks: Vec<(RGBColor, RGBColor, (u32, u32))>,
}

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

impl Dashes {
    /// The colour to draw a line of `real` colour in, to be dashed `pattern` by [`Dashes::apply`].
    ///
    /// A stand-in differs from its real colour by a few units of blue, and from every colour registered here,
    /// stand-in or real. It must not be a colour the figure also draws solid: this crate's figures draw the
    /// palette's colours, black and a few greys, none of them within a few units of blue of another.
    pub(crate) fn stand_in(&mut self, real: RGBColor, pattern: (u32, u32)) -> RGBColor {
        if let Some((s, ..)) = self.marks.iter().find(|m| m.1 == real && m.2 == pattern) {
            return *s;
        }
        let taken = |c: RGBColor, marks: &[(RGBColor, RGBColor, (u32, u32))]| {
            c == real || marks.iter().any(|m| m.0 == c || m.1 == c)
        };
        let stand_in = (1u8..=255)
            .map(|k| RGBColor(real.0, real.1, real.2 ^ k))
            .find(|c| !taken(*c, &self.marks))
            .unwrap_or(real);
        self.marks.push((stand_in, real, pattern));
        stand_in
    }

    /// `svg` with each stand-in stroke replaced by its real colour and dash pattern.
    pub(crate) fn apply(&self, svg: String) -> String {
        self.marks
            .iter()
            .fold(svg, |svg, (stand_in, real, (on, off))| {
                svg.replace(
                    &format!("stroke=\"{}\"", hex(*stand_in)),
                    &format!("stroke=\"{}\" stroke-dasharray=\"{on} {off}\"", hex(*real)),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stand_in_becomes_its_colour_with_the_pattern_and_nothing_else_changes() {
        let mut dashes = Dashes::default();
        let real = RGBColor(214, 96, 39);
        let s = dashes.stand_in(real, (7, 4));
        assert_ne!(s, real);
        assert_eq!(
            dashes.stand_in(real, (7, 4)),
            s,
            "one stand-in per colour and pattern"
        );
        let other = dashes.stand_in(real, (2, 3));
        assert!(other != s && other != real);
        let svg = format!(
            "<polyline stroke=\"{}\" points=\"0,0 1,1\"/><polyline stroke=\"#D66027\"/><polyline stroke=\"{}\"/>",
            hex(s),
            hex(other)
        );
        assert_eq!(
            dashes.apply(svg),
            "<polyline stroke=\"#D66027\" stroke-dasharray=\"7 4\" points=\"0,0 1,1\"/>\
             <polyline stroke=\"#D66027\"/>\
             <polyline stroke=\"#D66027\" stroke-dasharray=\"2 3\"/>"
        );
    }
}
