//! Data rows read sixteen bytes at a time with the x86-64 vector instructions (SSE4.1), where the processor
//! has them: every delimiter of a row found first, then each cell's digits turned into an integer in a few
//! vector steps, without a loop over its bytes. Reading numbers was most of the time spent on a file.
//!
//! Everything here reads exactly what [`grammar::plain_cell`] and [`grammar::value`] read; the tests check it
//! cell by cell, and [`crate::reader`] uses the portable code where this is not available.

use crate::grammar::Decimal;

/// Bytes that may be read past a line's end: a cell's sixteen bytes from its first.
pub(crate) const SLACK: usize = 16;

/// Whether this processor can run the functions below. The standard library remembers the answer, so asking
/// again costs a load.
pub(crate) fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("sse4.1")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The offset of every `delimiter` in `padded[..len]`, then `len`, into `ends`. `padded` holds at least
/// [`SLACK`] bytes after `len`. `None` when [`available`] is false.
pub(crate) fn cell_ends(
    padded: &[u8],
    len: usize,
    delimiter: u8,
    ends: &mut Vec<usize>,
) -> Option<()> {
    if padded.len() < len + SLACK || !available() {
        return None;
    }
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE4.1 is present (checked above) and SSE2 is part of x86-64; the loads stay inside
        // `padded`, which holds 16 bytes past `len`.
        unsafe { x86::cell_ends(padded, len, delimiter, ends) };
        Some(())
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (delimiter, ends);
        None
    }
}

/// The cell `padded[..len]` when it is a plain decimal of at most 15 digits: an optional sign, digits and at
/// most one point, with at least one digit. `padded` holds at least [`SLACK`] bytes; those past `len` are
/// ignored. `None` also when [`available`] is false.
#[cfg(test)]
pub(crate) fn decimal(padded: &[u8], len: usize) -> Option<Decimal> {
    if len == 0 || len > 16 || padded.len() < SLACK || !available() {
        return None;
    }
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE4.1 is present; 16 bytes are readable at `padded`.
        unsafe { x86::decimal(padded, len) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        None
    }
}

/// How a plain decimal of one column becomes its value, from [`crate::header::Header`].
pub(crate) struct Scale<'a> {
    pub exponents: &'a [Option<usize>],
    pub divisors: &'a [f64],
}

impl Scale<'_> {
    #[inline(always)]
    pub(crate) fn value(&self, d: Decimal, i: usize) -> f64 {
        match self.exponents[i] {
            Some(e) => d.over_power_of_ten(e),
            None => d.value() / self.divisors[i],
        }
    }
}

/// Reads the cells of columns `from..to` of a row (0-based, Frame and Sub Frame first) for as long as each is
/// a plain decimal of at most 16 bytes and 15 digits, pushing its value onto `values[column - 2]`; returns the
/// first column it left for the general reader, or `to`. `ends` are the row's cell ends ([`cell_ends`]) and
/// `padded` holds [`SLACK`] bytes past the row. Reads nothing when [`available`] is false.
pub(crate) fn plain_run(
    padded: &[u8],
    ends: &[usize],
    (from, to): (usize, usize),
    scale: &Scale,
    values: &mut [Vec<f64>],
) -> usize {
    let bounded = to <= ends.len()
        && ends
            .get(to.saturating_sub(1))
            .is_none_or(|&e| padded.len() >= e + SLACK);
    if from < 2 || from >= to || !bounded || !available() {
        return from;
    }
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE4.1 is present; every cell read ends by `ends[to - 1]`, and `padded` holds 16 bytes
        // past it.
        unsafe { x86::plain_run(padded, ends, (from, to), scale, values) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (scale, values);
        from
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::*;

    use super::Scale;
    use crate::grammar::Decimal;

    /// `SHIFT_UP[k]` moves every byte of a vector up by `k` places and fills with zeros (`pshufb` makes a
    /// lane zero where its index has the top bit set).
    const SHIFT_UP: [[u8; 16]; 17] = {
        let mut table = [[0x80u8; 16]; 17];
        let mut k = 0;
        while k <= 16 {
            let mut i = k;
            while i < 16 {
                table[k][i] = (i - k) as u8;
                i += 1;
            }
            k += 1;
        }
        table
    };

    const LANES: [u8; 16] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];

    /// # Safety
    /// SSE2 (always on x86-64); `padded` holds at least 16 bytes past `len`.
    #[target_feature(enable = "sse2")]
    pub(super) unsafe fn cell_ends(
        padded: &[u8],
        len: usize,
        delimiter: u8,
        ends: &mut Vec<usize>,
    ) {
        ends.clear();
        let spread = _mm_set1_epi8(delimiter as i8);
        let mut at = 0;
        while at < len {
            // SAFETY: `at < len` and `padded` holds 16 bytes past `len`.
            let chunk = unsafe { _mm_loadu_si128(padded.as_ptr().add(at).cast()) };
            let mut hits = _mm_movemask_epi8(_mm_cmpeq_epi8(chunk, spread)) as u32;
            if len - at < 16 {
                hits &= (1 << (len - at)) - 1;
            }
            while hits != 0 {
                ends.push(at + hits.trailing_zeros() as usize);
                hits &= hits - 1;
            }
            at += 16;
        }
        ends.push(len);
    }

    /// # Safety
    /// SSE4.1; `padded` holds 16 bytes past `ends[to - 1]`, and `2 <= from < to <= ends.len()`.
    #[target_feature(enable = "sse4.1")]
    pub(super) unsafe fn plain_run(
        padded: &[u8],
        ends: &[usize],
        (from, to): (usize, usize),
        scale: &Scale,
        values: &mut [Vec<f64>],
    ) -> usize {
        for column in from..to {
            let start = ends[column - 1] + 1;
            let len = ends[column] - start;
            if len == 0 || len > 16 {
                return column;
            }
            // SAFETY: the cell starts before `ends[to - 1]`, so 16 bytes are readable from it.
            let Some(d) = (unsafe { decimal(&padded[start..], len) }) else {
                return column;
            };
            values[column - 2].push(scale.value(d, column - 2));
        }
        to
    }

    /// # Safety
    /// SSE4.1; `padded` holds at least 16 bytes; `1 <= len <= 16`.
    #[target_feature(enable = "sse4.1")]
    #[inline]
    pub(super) unsafe fn decimal(padded: &[u8], len: usize) -> Option<Decimal> {
        // SAFETY: 16 readable bytes (the caller's contract).
        let text = unsafe { _mm_loadu_si128(padded.as_ptr().cast()) };
        let values = _mm_sub_epi8(text, _mm_set1_epi8(b'0' as i8));
        // A digit's value is at most 9 as an unsigned byte; every other byte is more.
        let is_digit = _mm_cmpeq_epi8(_mm_min_epu8(values, _mm_set1_epi8(9)), values);
        let inside = (1u32 << len) - 1;
        let digits = _mm_movemask_epi8(is_digit) as u32 & inside;
        let points =
            _mm_movemask_epi8(_mm_cmpeq_epi8(text, _mm_set1_epi8(b'.' as i8))) as u32 & inside;
        let first = padded[0];
        let negative = first == b'-';
        let sign = u32::from(negative || first == b'+');
        // Every byte a digit, the point or a leading sign; one point at most; one digit at least, and not
        // sixteen (15 fit a double exactly).
        if digits | points | sign != inside
            || points & points.wrapping_sub(1) != 0
            || digits == 0
            || digits == 0xFFFF
        {
            return None;
        }
        let point = if points == 0 {
            len as u32
        } else {
            points.trailing_zeros()
        };
        // The digits before the point move up one place, into the point's: the digits are then one run
        // that ends at `end`, the point dropped. Without a point there is nothing to close, and the run ends
        // one place later.
        let end = len as u32 + u32::from(points == 0);
        if end > 16 {
            return None;
        }
        // SAFETY (both loads): constant tables of 16 bytes.
        let lanes = unsafe { _mm_loadu_si128(LANES.as_ptr().cast()) };
        let before = _mm_cmpgt_epi8(_mm_set1_epi8(point as i8), lanes);
        let values = _mm_and_si128(values, is_digit);
        let values = _mm_and_si128(values, _mm_cmpgt_epi8(_mm_set1_epi8(len as i8), lanes));
        let run = _mm_or_si128(
            _mm_slli_si128::<1>(_mm_and_si128(values, before)),
            _mm_andnot_si128(before, values),
        );
        // Moved up to the top lane, the run has zeros in front of it, which read as leading zeros.
        let shift = unsafe { _mm_loadu_si128(SHIFT_UP[16 - end as usize].as_ptr().cast()) };
        let run = _mm_shuffle_epi8(run, shift);
        // Pairs of digits, then pairs of pairs, then of quads: each lane's first digit is the more
        // significant, so its weight is the larger.
        let pairs = _mm_maddubs_epi16(run, _mm_set1_epi16(0x010A));
        let quads = _mm_madd_epi16(pairs, _mm_set1_epi32(0x0001_0064));
        let quads = _mm_packus_epi32(quads, quads);
        let eights = _mm_madd_epi16(quads, _mm_set1_epi32(0x0001_2710));
        let high = _mm_cvtsi128_si32(eights) as u32 as u64;
        let low = _mm_extract_epi32::<1>(eights) as u32 as u64;
        // At most 15 digits: below 2^53, exact as a double.
        let magnitude = (high * 100_000_000 + low) as i64 as f64;
        let after_point = if points == 0 {
            0
        } else {
            len as u32 - point - 1
        };
        Some(Decimal::new(
            if negative { -magnitude } else { magnitude },
            after_point as usize,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grammar::{self, Decimal};

    /// The vector reading of `cell`, with whatever bytes after it.
    fn read(cell: &str, after: &[u8]) -> Option<Decimal> {
        let mut padded = cell.as_bytes().to_vec();
        padded.extend_from_slice(after);
        padded.resize(padded.len().max(cell.len() + SLACK), b'7');
        decimal(&padded, cell.len())
    }

    #[test]
    fn cells_read_as_the_general_parser_reads_them() {
        if !available() {
            return;
        }
        let cells = [
            "0",
            "-0",
            "+1",
            "1.",
            ".5",
            "-.5",
            "123.4567",
            "-1234.5679",
            "0.0001",
            "12345678",
            "123456789012345",
            "1234567890123456",
            "-12345678901234",
            "1234567.12345678",
            "99999999.9999999",
            ".",
            "-",
            "+",
            "",
            "1.2.3",
            "1e5",
            " 2",
            "3 ",
            "--1",
            "1-",
            "12,5",
            "0000000000000012",
            "-00000000000012.5",
            "é",
            "1\u{0}",
            "9/",
            ":9",
        ];
        for cell in cells {
            for after in [&b","[..], b"\n", b"99999999", b"........"] {
                let fast = read(cell, after).map(Decimal::value);
                let general = grammar::value(cell, false);
                match fast {
                    Some(v) => assert_eq!(
                        general.map(|g| g.map(f64::to_bits)),
                        Ok(Some(v.to_bits())),
                        "{cell:?}"
                    ),
                    // Declined cells go to the general parser; only plain decimals of 15 digits or fewer
                    // must not be declined.
                    None => {
                        let digits = cell.bytes().filter(u8::is_ascii_digit).count();
                        let plain =
                            grammar::plain_decimal(cell.as_bytes()).is_some() && digits <= 15;
                        assert!(!plain || cell.len() > 16, "{cell:?} declined");
                    }
                }
            }
        }
    }

    #[test]
    fn cell_ends_find_every_delimiter_and_nothing_past_the_line() {
        if !available() {
            return;
        }
        for line in [
            "",
            ",",
            "1,2,,3,",
            "a",
            ",,",
            "1.5,-2.25,é,x",
            "12345678901234567,1,,,,,,,,,,,,,,,,,2",
        ] {
            let mut padded = line.as_bytes().to_vec();
            // Delimiters after the line must not be found.
            padded.extend_from_slice(&[b','; 20]);
            let mut ends = Vec::new();
            cell_ends(&padded, line.len(), b',', &mut ends).expect("available");
            let mut expected: Vec<usize> = line.match_indices(',').map(|(i, _)| i).collect();
            expected.push(line.len());
            assert_eq!(ends, expected, "{line:?}");
        }
    }
}
