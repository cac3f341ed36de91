//! The data section: frame after frame, each the 3D points (X, Y, Z and a residual word) followed by the frame's
//! analog samples (all channels of sample 1, then all of sample 2, ...). Int16 storage when `POINT:SCALE` is
//! positive (coordinates multiplied by the scale), float storage when it is negative (coordinates as they are).

use crate::error::ErrorKind;
use crate::floats::Processor;
use crate::header::{BLOCK, Header};
use crate::params::Parameters;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    Int16,
    Float,
}

impl Storage {
    pub fn name(self) -> &'static str {
        match self {
            Storage::Int16 => "int16",
            Storage::Float => "float",
        }
    }

    fn word(self) -> usize {
        match self {
            Storage::Int16 => 2,
            Storage::Float => 4,
        }
    }
}

/// How one frame is laid out, and where the frames start.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// First block of the data section, 1-based.
    pub block: usize,
    pub points: usize,
    pub analog_channels: usize,
    pub analog_samples_per_frame: usize,
    pub storage: Storage,
    /// `POINT:SCALE`: multiplies int16 coordinates; its magnitude scales residuals in both storages.
    pub scale: f32,
}

impl Layout {
    pub fn offset(&self) -> usize {
        self.block.saturating_sub(1) * BLOCK
    }

    pub fn frame_bytes(&self) -> usize {
        self.storage.word()
            * (4 * self.points + self.analog_channels * self.analog_samples_per_frame)
    }

    fn error(&self, message: String) -> ErrorKind {
        ErrorKind::Data {
            block: self.block,
            offset: self.offset(),
            message,
        }
    }
}

/// One count of frames the file states, and where it says so.
#[derive(Clone, Debug, PartialEq)]
pub struct Declared {
    pub source: String,
    pub frames: usize,
}

/// The frame counts the file states, most trustworthy first: the parameters that can count past 65535 before
/// the 16-bit ones.
pub fn declared_counts(header: &Header, parameters: &Parameters) -> Vec<Declared> {
    let mut counts = Vec::new();
    let whole = |x: f64| (x.is_finite() && x >= 0.0 && x.fract() == 0.0).then_some(x as usize);
    if let Some(n) = parameters.number("POINT", "LONG_FRAMES").and_then(whole) {
        counts.push(Declared {
            source: "POINT:LONG_FRAMES".into(),
            frames: n,
        });
    }
    if let Some((first, last)) = trial_range(parameters)
        && last >= first
    {
        counts.push(Declared {
            source: format!("TRIAL:ACTUAL_START_FIELD..ACTUAL_END_FIELD ({first}..{last})"),
            frames: (last - first + 1) as usize,
        });
    }
    if let Some(p) = parameters.get("POINT", "FRAMES")
        && let Some(n) = p.first_count().and_then(whole)
    {
        counts.push(Declared {
            source: "POINT:FRAMES".into(),
            frames: n,
        });
    }
    if let Some(n) = header.frames() {
        counts.push(Declared {
            source: format!(
                "the header's frame range ({}..{})",
                header.first_frame, header.last_frame
            ),
            frames: n,
        });
    }
    counts
}

/// Vicon's 32-bit first and last frame numbers: each two unsigned words, the low one first.
pub fn trial_range(parameters: &Parameters) -> Option<(u64, u64)> {
    let field = |name: &str| {
        let words = parameters.get("TRIAL", name)?.counts();
        match words.as_slice() {
            [low, high, ..] => Some(*low as u64 + ((*high as u64) << 16)),
            [low] => Some(*low as u64),
            [] => None,
        }
    };
    Some((field("ACTUAL_START_FIELD")?, field("ACTUAL_END_FIELD")?))
}

/// The number of frames to read: the best stated count, unless the data holds fewer whole frames (a truncated
/// file) or more than the last block's padding could explain (a 16-bit count that saturated). The data wins
/// either way, with a warning.
pub fn count_frames(
    bytes: &[u8],
    layout: &Layout,
    declared: &[Declared],
    warnings: &mut Vec<String>,
) -> Result<usize, ErrorKind> {
    let file_len = bytes.len();
    let frame_bytes = layout.frame_bytes();
    let offset = layout.offset();
    let stated = declared.first();
    if frame_bytes == 0 {
        // Nothing per frame to read: the count can only come from the file's word.
        return Ok(stated.map_or(0, |d| d.frames));
    }
    let available = file_len.saturating_sub(offset);
    let capacity = available / frame_bytes;
    let frames = match stated {
        None => {
            warnings.push(format!(
                "no frame count in the header or the parameters; {capacity} frames of {frame_bytes} bytes \
                 read from the data section"
            ));
            capacity
        }
        Some(d) if d.frames > capacity => {
            if capacity == 0 {
                let what = if offset >= file_len {
                    format!("the section starts beyond the end of the file ({file_len} bytes)")
                } else {
                    format!(
                        "the file ends {available} bytes after the section's start, short of one frame \
                         of {frame_bytes} bytes"
                    )
                };
                return Err(
                    layout.error(format!("{} says {} frames, but {what}", d.source, d.frames))
                );
            }
            warnings.push(format!(
                "{} says {} frames, but the data section holds only {capacity} whole frames of {frame_bytes} \
                 bytes (file truncated?); {capacity} frames read",
                d.source, d.frames
            ));
            capacity
        }
        Some(d) => {
            let surplus = available - d.frames * frame_bytes;
            // Writers pad the last block to 512 bytes; more than that is frames the count left out.
            if surplus >= BLOCK && capacity > d.frames {
                let frames = without_padding(bytes, offset, frame_bytes, capacity);
                warnings.push(format!(
                    "{} says {} frames, but the data section holds {frames} whole frames of {frame_bytes} \
                     bytes; {frames} frames read",
                    d.source, d.frames
                ));
                frames
            } else {
                d.frames
            }
        }
    };
    // Each other statement that disagrees is worth a sentence: it is what another reader may go by.
    for d in declared.iter().skip(1) {
        if d.frames != frames && stated.is_none_or(|s| s.frames != d.frames) {
            warnings.push(format!(
                "{} says {} frames; {frames} were read",
                d.source, d.frames
            ));
        }
    }
    Ok(frames)
}

/// `frames` less the trailing all-zero frames that lie in the last block's padding.
fn without_padding(bytes: &[u8], offset: usize, frame_bytes: usize, mut frames: usize) -> usize {
    let end = bytes.len();
    while frames > 0 {
        let start = offset + (frames - 1) * frame_bytes;
        if end - start >= BLOCK || bytes[start..start + frame_bytes].iter().any(|&b| b != 0) {
            break;
        }
        frames -= 1;
    }
    frames
}

/// One point's samples as stored, before labels and units give them meaning.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Samples {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    /// Residual in the file's units; -1 where the sample is invalid (its coordinates are NaN).
    pub residual: Vec<f32>,
}

/// Decodes `frames` frames, which the caller has checked the bytes hold.
pub fn points(bytes: &[u8], layout: &Layout, frames: usize, processor: Processor) -> Vec<Samples> {
    let mut out: Vec<Samples> = (0..layout.points)
        .map(|_| Samples {
            x: Vec::with_capacity(frames),
            y: Vec::with_capacity(frames),
            z: Vec::with_capacity(frames),
            residual: Vec::with_capacity(frames),
        })
        .collect();
    let frame_bytes = layout.frame_bytes();
    if layout.points == 0 || frame_bytes == 0 {
        return out;
    }
    let scale = f64::from(layout.scale);
    let residual_scale = layout.scale.abs();
    let start = layout.offset();
    for f in 0..frames {
        let frame = &bytes[start + f * frame_bytes..start + (f + 1) * frame_bytes];
        for (p, series) in out.iter_mut().enumerate() {
            let (xyz, word) = match layout.storage {
                Storage::Int16 => {
                    let at = p * 8;
                    let v = |k: usize| processor.i16([frame[at + 2 * k], frame[at + 2 * k + 1]]);
                    let xyz = [v(0), v(1), v(2)].map(|c| f64::from(c) * scale);
                    (xyz, i32::from(v(3)))
                }
                Storage::Float => {
                    let at = p * 16;
                    let v = |k: usize| {
                        let i = at + 4 * k;
                        processor.f32([frame[i], frame[i + 1], frame[i + 2], frame[i + 3]])
                    };
                    let r = v(3);
                    // The fourth float holds the integer residual word; NaN or below zero means invalid.
                    let word = if r.is_nan() || r < 0.0 { -1 } else { r as i32 };
                    ([v(0), v(1), v(2)].map(f64::from), word)
                }
            };
            if word < 0 || xyz.iter().any(|c| !c.is_finite()) {
                series.x.push(f64::NAN);
                series.y.push(f64::NAN);
                series.z.push(f64::NAN);
                series.residual.push(-1.0);
            } else {
                series.x.push(xyz[0]);
                series.y.push(xyz[1]);
                series.z.push(xyz[2]);
                // The high byte is the camera mask; the low byte the residual in units of |POINT:SCALE|.
                series.residual.push((word & 0xff) as f32 * residual_scale);
            }
        }
    }
    out
}

/// The raw analog samples per channel (unsigned when `unsigned`, int16 storage only), before offset and scale.
pub fn analog(
    bytes: &[u8],
    layout: &Layout,
    frames: usize,
    processor: Processor,
    unsigned: bool,
) -> Vec<Vec<f64>> {
    let channels = layout.analog_channels;
    let per_frame = layout.analog_samples_per_frame;
    let mut out: Vec<Vec<f64>> = (0..channels)
        .map(|_| Vec::with_capacity(frames * per_frame))
        .collect();
    let word = layout.storage.word();
    let frame_bytes = layout.frame_bytes();
    if channels == 0 || per_frame == 0 {
        return out;
    }
    let start = layout.offset() + layout.points * 4 * word;
    for f in 0..frames {
        let base = start + f * frame_bytes;
        let block = &bytes[base..base + channels * per_frame * word];
        for s in 0..per_frame {
            for (c, channel) in out.iter_mut().enumerate() {
                let i = (s * channels + c) * word;
                let value = match layout.storage {
                    Storage::Int16 if unsigned => {
                        f64::from(processor.u16([block[i], block[i + 1]]))
                    }
                    Storage::Int16 => f64::from(processor.i16([block[i], block[i + 1]])),
                    Storage::Float => f64::from(processor.f32([
                        block[i],
                        block[i + 1],
                        block[i + 2],
                        block[i + 3],
                    ])),
                };
                channel.push(value);
            }
        }
    }
    out
}
