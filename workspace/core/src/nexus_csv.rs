//! Writing a Vicon Nexus CSV Trajectories section, as Nexus exports it, so simulated captures can be opened in
//! other tools and read back through the `vicon-csv` source.

use std::io::{self, Write};

/// Markers to write: labels with their x, y, z columns in metres (NaN for a gap).
pub struct Trajectories<'a> {
    pub rate_hz: f64,
    /// Written before every label as `Subject:Label`, as Nexus does.
    pub subject: Option<&'a str>,
    pub markers: Vec<(&'a str, [&'a [f64]; 3])>,
}

/// Millimetres to 4 decimals: 0.1 µm, far below any marker noise, so a round trip changes nothing measurable.
fn cell(out: &mut impl Write, metres: f64) -> io::Result<()> {
    if metres.is_finite() {
        write!(out, ",{:.4}", metres * 1000.0)
    } else {
        write!(out, ",")
    }
}

pub fn write(out: &mut impl Write, t: &Trajectories) -> io::Result<()> {
    let frames = t.markers.first().map_or(0, |(_, c)| c[0].len());
    writeln!(out, "Trajectories")?;
    writeln!(out, "{}", t.rate_hz)?;
    write!(out, ",")?;
    for (label, _) in &t.markers {
        match t.subject {
            Some(s) => write!(out, ",{s}:{label},,")?,
            None => write!(out, ",{label},,")?,
        }
    }
    writeln!(out)?;
    write!(out, "Frame,Sub Frame")?;
    for _ in &t.markers {
        write!(out, ",X,Y,Z")?;
    }
    writeln!(out)?;
    write!(out, ",")?;
    for _ in &t.markers {
        write!(out, ",mm,mm,mm")?;
    }
    writeln!(out)?;
    for i in 0..frames {
        write!(out, "{},0", i + 1)?;
        for (_, c) in &t.markers {
            for axis in c {
                cell(out, axis.get(i).copied().unwrap_or(f64::NAN))?;
            }
        }
        writeln!(out)?;
    }
    writeln!(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layout_is_nexus_with_gaps_as_empty_cells() {
        let (x, y, z) = ([0.1, f64::NAN], [0.2, f64::NAN], [1.234_567_89, f64::NAN]);
        let t = Trajectories {
            rate_hz: 100.0,
            subject: Some("male"),
            markers: vec![("RSHO", [&x[..], &y[..], &z[..]])],
        };
        let mut out = Vec::new();
        write(&mut out, &t).expect("write");
        assert_eq!(
            String::from_utf8(out).expect("utf-8"),
            "Trajectories\n100\n,,male:RSHO,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,100.0000,200.0000,1234.5679\n2,0,,,\n\n"
        );
    }
}
