//! The three processor formats a C3D file may be written in, and how each stores 16-bit integers and 32-bit floats.

use std::fmt;

/// The machine that wrote the file, from byte 4 of the parameter section (83 + 1, 2 or 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Processor {
    /// Little-endian integers, IEEE-754 little-endian floats.
    Intel,
    /// Little-endian integers, VAX F-floating floats (PDP-11/VAX).
    Dec,
    /// Big-endian integers, IEEE-754 big-endian floats (SGI/MIPS).
    Mips,
}

impl Processor {
    pub fn from_byte(byte: u8) -> Option<Processor> {
        match byte {
            84 => Some(Processor::Intel),
            85 => Some(Processor::Dec),
            86 => Some(Processor::Mips),
            _ => None,
        }
    }

    pub fn byte(self) -> u8 {
        match self {
            Processor::Intel => 84,
            Processor::Dec => 85,
            Processor::Mips => 86,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Processor::Intel => "Intel",
            Processor::Dec => "DEC",
            Processor::Mips => "SGI/MIPS",
        }
    }

    pub fn i16(self, b: [u8; 2]) -> i16 {
        match self {
            Processor::Intel | Processor::Dec => i16::from_le_bytes(b),
            Processor::Mips => i16::from_be_bytes(b),
        }
    }

    pub fn u16(self, b: [u8; 2]) -> u16 {
        match self {
            Processor::Intel | Processor::Dec => u16::from_le_bytes(b),
            Processor::Mips => u16::from_be_bytes(b),
        }
    }

    pub fn f32(self, b: [u8; 4]) -> f32 {
        match self {
            Processor::Intel => f32::from_le_bytes(b),
            Processor::Mips => f32::from_be_bytes(b),
            Processor::Dec => vax_f(b),
        }
    }

    /// Reads the value at `at`; `None` when the slice is too short, so callers never index out of bounds.
    pub fn i16_at(self, bytes: &[u8], at: usize) -> Option<i16> {
        Some(self.i16(bytes.get(at..at.checked_add(2)?)?.try_into().ok()?))
    }

    pub fn u16_at(self, bytes: &[u8], at: usize) -> Option<u16> {
        Some(self.u16(bytes.get(at..at.checked_add(2)?)?.try_into().ok()?))
    }

    pub fn f32_at(self, bytes: &[u8], at: usize) -> Option<f32> {
        Some(self.f32(bytes.get(at..at.checked_add(4)?)?.try_into().ok()?))
    }
}

impl fmt::Display for Processor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// VAX F-floating: two little-endian 16-bit words, the one with sign, exponent and the high mantissa bits first.
/// With the words swapped the bit layout is IEEE's, but VAX reads the mantissa as 0.1f (not 1.f) and biases the
/// exponent by 128 (not 127), so the same bits are worth 4 times the IEEE value.
fn vax_f(b: [u8; 4]) -> f32 {
    let high = u32::from(u16::from_le_bytes([b[0], b[1]]));
    let low = u32::from(u16::from_le_bytes([b[2], b[3]]));
    let bits = (high << 16) | low;
    let exponent = (bits >> 23) & 0xff;
    if exponent == 0 {
        // Exponent 0 is zero whatever the mantissa; with the sign set it is VAX's "reserved operand", a trap on
        // the machine itself, so no number.
        return if bits >> 31 == 1 { f32::NAN } else { 0.0 };
    }
    if exponent > 2 {
        // Dividing by 4 is taking 2 off the exponent: exact, and right for VAX exponent 255, which IEEE would read
        // as infinity or NaN.
        f32::from_bits(bits - (2 << 23))
    } else {
        // The result is an IEEE subnormal: let the FPU round it.
        f32::from_bits(bits) / 4.0
    }
}
