//! Writing a Trajectories section the way Nexus exports one, so simulated trials can be read back as files.

use std::io::{self, Write};

/// Markers to write. Positions are frame-major: `positions_mm[frame * labels.len() + marker]`, NaN for a gap.
#[derive(Clone, Copy, Debug)]
pub struct TrajectoryExport<'a> {
    pub rate_hz: f64,
    /// Written as `Subject:Label` on the names row when given.
    pub subject: Option<&'a str>,
    /// Frame number of the first row; Nexus starts at 1, a cropped trial above.
    pub first_frame: u64,
    pub labels: &'a [String],
    pub positions_mm: &'a [[f64; 3]],
}

#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("expected a positive rate in Hz, found {0}")]
    Rate(f64),
    #[error("expected {labels} labels × frames positions, found {positions} positions")]
    Shape { labels: usize, positions: usize },
    #[error(
        "label {0:?} cannot be written: a label must be non-empty, without `,`, `;`, `:` or a line break"
    )]
    Label(String),
    #[error(
        "subject {0:?} cannot be written: a subject must be non-empty, without `,`, `;`, `:` or a line break"
    )]
    Subject(String),
    #[error(transparent)]
    Io(#[from] io::Error),
}

fn writable(name: &str) -> bool {
    !name.trim().is_empty() && !name.contains([',', ';', ':', '\n', '\r'])
}

/// Writes one Trajectories section with LF line endings and a blank line after the last row. Values are
/// printed with six decimals of a millimetre, so reading the file back gives every finite position within
/// 0.5e-6 mm.
pub fn write_trajectories(out: impl Write, data: &TrajectoryExport) -> Result<(), WriteError> {
    if !(data.rate_hz.is_finite() && data.rate_hz > 0.0) {
        return Err(WriteError::Rate(data.rate_hz));
    }
    let markers = data.labels.len();
    if markers == 0 || !data.positions_mm.len().is_multiple_of(markers) {
        return Err(WriteError::Shape {
            labels: markers,
            positions: data.positions_mm.len(),
        });
    }
    if let Some(bad) = data.labels.iter().find(|l| !writable(l)) {
        return Err(WriteError::Label(bad.clone()));
    }
    if let Some(subject) = data.subject.filter(|s| !writable(s)) {
        return Err(WriteError::Subject(subject.to_string()));
    }

    let mut out = io::BufWriter::new(out);
    writeln!(out, "Trajectories")?;
    writeln!(out, "{}", data.rate_hz)?;
    write!(out, ",")?;
    for label in data.labels {
        match data.subject {
            Some(subject) => write!(out, ",{subject}:{label},,")?,
            None => write!(out, ",{label},,")?,
        }
    }
    writeln!(out)?;
    write!(out, "Frame,Sub Frame")?;
    for _ in 0..markers {
        write!(out, ",X,Y,Z")?;
    }
    writeln!(out)?;
    write!(out, ",")?;
    for _ in 0..markers {
        write!(out, ",mm,mm,mm")?;
    }
    writeln!(out)?;
    for (i, frame) in data.positions_mm.chunks(markers).enumerate() {
        write!(out, "{},0", data.first_frame.saturating_add(i as u64))?;
        for position in frame {
            for v in position {
                if v.is_finite() {
                    write!(out, ",{v:.6}")?;
                } else {
                    write!(out, ",")?;
                }
            }
        }
        writeln!(out)?;
    }
    writeln!(out)?;
    out.flush()?;
    Ok(())
}
