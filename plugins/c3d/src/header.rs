//! The header: block 1 of every C3D file, 256 16-bit words. Only the first twelve matter to us; the rest hold
//! header events and reserved space.

use crate::error::ErrorKind;
use crate::floats::Processor;

pub const BLOCK: usize = 512;
/// Byte 2 of every C3D file: the ADTECH format's "this is a C3D file".
pub const MAGIC: u8 = 0x50;

/// The header's values as stored. Counts here are 16-bit, so the parameters override them where they can.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// Word 1, low byte: first block of the parameter section (1-based).
    pub parameter_block: u8,
    /// Word 2: 3D points per frame.
    pub points: u16,
    /// Word 3: analog samples per 3D frame, all channels together.
    pub analog_per_frame: u16,
    /// Word 4: number of the first frame.
    pub first_frame: u16,
    /// Word 5: number of the last frame; saturates at 65535 in long trials.
    pub last_frame: u16,
    /// Word 6: longest gap the writer interpolated, frames.
    pub max_gap: u16,
    /// Words 7-8: copy of `POINT:SCALE`; negative for float storage.
    pub scale: f32,
    /// Word 9: first block of the data section (1-based).
    pub data_block: u16,
    /// Word 10: analog samples per channel per 3D frame.
    pub analog_samples_per_frame: u16,
    /// Words 11-12: 3D frame rate, Hz.
    pub rate: f32,
}

/// The checks that need no processor format: the file is long enough for a header, is a C3D file, and points at
/// a parameter section that exists. Returns the parameter section's byte offset.
pub fn locate_parameters(bytes: &[u8]) -> Result<usize, ErrorKind> {
    if bytes.is_empty() {
        return Err(ErrorKind::Empty);
    }
    // A short file that is not C3D at all is better told as such than as truncated.
    if let Some(&found) = bytes.get(1)
        && found != MAGIC
    {
        return Err(ErrorKind::NotC3d { found });
    }
    if bytes.len() < BLOCK {
        return Err(ErrorKind::TruncatedHeader { len: bytes.len() });
    }
    let block = bytes[0];
    if block == 0 {
        return Err(ErrorKind::ParameterBlockZero);
    }
    let offset = (usize::from(block) - 1) * BLOCK;
    // The parameter section header is 4 bytes; without them there is no processor type to read anything by.
    if offset + 4 > bytes.len() {
        return Err(ErrorKind::ParameterPointer {
            block,
            offset,
            len: bytes.len(),
        });
    }
    Ok(offset)
}

impl Header {
    /// Decodes block 1; `bytes` has at least 512 bytes (`locate_parameters` checked that).
    pub fn decode(bytes: &[u8], processor: Processor) -> Header {
        let word = |n: usize| processor.u16_at(bytes, 2 * (n - 1)).unwrap_or(0);
        let float = |n: usize| processor.f32_at(bytes, 2 * (n - 1)).unwrap_or(0.0);
        Header {
            parameter_block: bytes[0],
            points: word(2),
            analog_per_frame: word(3),
            first_frame: word(4),
            last_frame: word(5),
            max_gap: word(6),
            scale: float(7),
            data_block: word(9),
            analog_samples_per_frame: word(10),
            rate: float(11),
        }
    }

    /// Frames by the header's range, when the range is not inverted.
    pub fn frames(&self) -> Option<usize> {
        (self.last_frame >= self.first_frame)
            .then(|| usize::from(self.last_frame - self.first_frame) + 1)
    }
}
