//! Translucent shapes as translucent paint. plotters makes a shape translucent with the element's `opacity`,
//! which SVG defines as the opacity of a group: Typst turns each such shape into a PDF transparency group, a form
//! XObject with a content stream of its own, once in the figure's PDF and again in the report. A shape that
//! paints only its fill, or only its stroke, looks the same with that paint's own opacity (`fill-opacity`,
//! `stroke-opacity`), which PDF gives as a graphics state: the bundled study's figures have 123 such shapes.

use std::borrow::Cow;

/// `svg` with the `opacity` of every shape that paints one thing moved onto that paint, and `opacity="1"` dropped.
pub(crate) fn paint_opacity(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let Some(end) = tail.find('>') else {
            out.push_str(tail);
            return out;
        };
        out.push_str(&rewrite_tag(&tail[..=end]));
        rest = &tail[end + 1..];
    }
    out.push_str(rest);
    out
}

/// The value of attribute `name` in the start tag `tag`.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    let len = tag[at..].find('"')?;
    Some(&tag[at..at + len])
}

fn rewrite_tag(tag: &str) -> Cow<'_, str> {
    // Elements that paint; a group's opacity applies to its children together, which paint opacity cannot say.
    const SHAPES: [&str; 8] = [
        "line", "polyline", "polygon", "rect", "circle", "ellipse", "path", "text",
    ];
    let name = tag[1..]
        .split(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .next()
        .unwrap_or("");
    if !SHAPES.contains(&name) {
        return tag.into();
    }
    let Some(value) = attr(tag, "opacity") else {
        return tag.into();
    };
    let whole = format!(" opacity=\"{value}\"");
    if value.parse::<f64>() == Ok(1.0) {
        return tag.replacen(&whole, "", 1).into();
    }
    if attr(tag, "fill-opacity").is_some() || attr(tag, "stroke-opacity").is_some() {
        return tag.into();
    }
    // SVG fills a shape black unless told otherwise; a line has no inside to fill.
    let fills = name != "line" && attr(tag, "fill") != Some("none");
    let strokes = attr(tag, "stroke").is_some_and(|s| s != "none");
    let paint = match (fills, strokes) {
        (true, false) => "fill-opacity",
        (false, true) => "stroke-opacity",
        _ => return tag.into(),
    };
    tag.replacen(&whole, &format!(" {paint}=\"{value}\""), 1)
        .into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shape_that_paints_one_thing_takes_the_opacity_on_that_paint() {
        assert_eq!(
            paint_opacity(r##"<polygon opacity="0.2" fill="#1F77B4" points="0,0 1,1 1,0"/>"##),
            r##"<polygon fill-opacity="0.2" fill="#1F77B4" points="0,0 1,1 1,0"/>"##
        );
        assert_eq!(
            paint_opacity(
                r##"<line opacity="0.2" stroke="#D7D7D7" x1="0" y1="0" x2="1" y2="1"/>"##
            ),
            r##"<line stroke-opacity="0.2" stroke="#D7D7D7" x1="0" y1="0" x2="1" y2="1"/>"##
        );
        assert_eq!(
            paint_opacity(r##"<rect x="9" opacity="0.85" fill="#FFFFFF" stroke="none"/>"##),
            r##"<rect x="9" fill-opacity="0.85" fill="#FFFFFF" stroke="none"/>"##
        );
        assert_eq!(
            paint_opacity(r##"<polyline opacity="0.5" fill="none" stroke="#000000"/>"##),
            r##"<polyline stroke-opacity="0.5" fill="none" stroke="#000000"/>"##
        );
    }

    #[test]
    fn what_paint_opacity_cannot_say_is_left_as_it_was() {
        for svg in [
            // Fill and stroke overlap at the edge: the group's opacity composites them once.
            r##"<rect opacity="0.5" fill="#FF0000" stroke="#0000FF"/>"##,
            // A group's children overlap each other.
            r##"<g opacity="0.5"><rect fill="#FF0000"/></g>"##,
            r##"<polygon opacity="0.5" fill-opacity="0.5" fill="#FF0000"/>"##,
            r##"<text x="1" y="2" fill="#000000">a &lt; b</text>"##,
        ] {
            assert_eq!(paint_opacity(svg), svg);
        }
    }

    #[test]
    fn a_full_opacity_is_dropped_and_text_between_tags_kept() {
        assert_eq!(
            paint_opacity(
                r##"<svg width="2"><text opacity="1" fill="#000000">t = 1</text><line opacity="1" stroke="#000"/></svg>"##
            ),
            r##"<svg width="2"><text fill="#000000">t = 1</text><line stroke="#000"/></svg>"##
        );
    }
}
