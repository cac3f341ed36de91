//! Data rows read sixteen bytes at a time with the x86-64 vector instructions (SSE4.1), where the processor
//! has them: every delimiter of a row found first, then each cell's digits turned into an integer in a few
//! vector steps, without a loop over its bytes. Reading numbers was most of the time spent on a file.
//!
//! A cell is loaded as the sixteen bytes that end where it ends, so that its last digit is always in the last
//! lane: the digits need no shuffle into place, only the point taken out. That needs sixteen readable bytes
//! before every cell's end, which the reader keeps in front of each line ([`FRONT`]).
//!
//! Everything here reads exactly what [`grammar::plain_cell`] and [`grammar::value`] read; the tests check it
//! cell by cell, and [`crate::reader`] uses the portable code where this is not available.

use crate::grammar::Decimal;

/// Bytes that may be read past a line's end by [`cell_ends`]: 32, as it reads 32 at a time with AVX2.
pub(crate) const SLACK: usize = 32;

/// Bytes that must be readable before a line's first byte, for [`plain_run`].
pub(crate) const FRONT: usize = 16;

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

/// The offset of every `delimiter` in `padded[..len]`, then `len`, into `ends`, and whether those `len` bytes
/// are all ASCII (then they are text, and need no other check). `padded` holds at least [`SLACK`] bytes after
/// `len`. `None` when [`available`] is false.
pub(crate) fn cell_ends(
    padded: &[u8],
    len: usize,
    delimiter: u8,
    ends: &mut Vec<usize>,
) -> Option<bool> {
    if padded.len() < len + SLACK || !available() {
        return None;
    }
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE4.1 is present (checked above), SSE2 is part of x86-64, and AVX2 is used only where
        // present; the loads stay inside `padded`, which holds `SLACK` (32) bytes past `len`.
        Some(if std::arch::is_x86_feature_detected!("avx2") {
            unsafe { x86::cell_ends_avx2(padded, len, delimiter, ends) }
        } else {
            unsafe { x86::cell_ends(padded, len, delimiter, ends) }
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (delimiter, ends);
        None
    }
}

/// The cell `window[end - len..end]` when it is a plain decimal of at most 15 digits: an optional sign,
/// digits and at most one point, with at least one digit. `window` holds at least 16 bytes up to `end`;
/// those before the cell are ignored. `None` also when [`available`] is false.
#[cfg(test)]
pub(crate) fn decimal(window: &[u8], end: usize, len: usize) -> Option<Decimal> {
    if len == 0 || len > 16 || end < 16 || window.len() < end || !available() {
        return None;
    }
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE4.1 is present; the 16 bytes before `end` are inside `window`, and the cell's first
        // byte is one of them.
        unsafe { x86::decimal(window.as_ptr().add(end - 16), window[end - len], len) }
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

/// A row as [`plain_run`] reads it: the line is `buffer[at..]`, with [`FRONT`] readable bytes before it, and
/// `ends` are its cell ends ([`cell_ends`]), relative to `at`.
pub(crate) struct Row<'a> {
    pub buffer: &'a [u8],
    pub at: usize,
    pub ends: &'a [usize],
}

/// Reads the cells of columns `from..to` of a row (0-based, Frame and Sub Frame first) for as long as each is
/// a plain decimal of at most 16 bytes and 15 digits, pushing its value onto `values[column - 2]`; returns the
/// first column it left for the general reader, or `to`. Reads nothing when [`available`] is false.
pub(crate) fn plain_run(
    row: &Row,
    (from, to): (usize, usize),
    scale: &Scale,
    values: &mut [Vec<f64>],
) -> usize {
    let columns = to.saturating_sub(2);
    let fits = to <= row.ends.len()
        && row.at >= FRONT
        && row.at <= row.buffer.len()
        && values.len() >= columns
        && scale.exponents.len() >= columns
        && scale.divisors.len() >= columns;
    if from < 2 || from >= to || !fits || !available() {
        return from;
    }
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE4.1 is present, and the slices are as long as `x86::plain_run` needs (checked above).
        unsafe { x86::plain_run(row, (from, to), scale, values) }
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

    use super::{Row, Scale};
    use crate::grammar::Decimal;

    /// `TAIL[n]` selects the last `n` lanes: a cell of `n` bytes in a window that ends where it ends.
    const TAIL: [[u8; 16]; 17] = {
        let mut table = [[0u8; 16]; 17];
        let mut n = 0;
        while n <= 16 {
            let mut lane = 16 - n;
            while lane < 16 {
                table[n][lane] = 0xFF;
                lane += 1;
            }
            n += 1;
        }
        table
    };

    /// `AHEAD[q]` selects the lanes before a point in lane `q`: the digits that move up one place into the
    /// point's. Without a point (`q` = 16) nothing moves.
    const AHEAD: [[u8; 16]; 17] = {
        let mut table = [[0u8; 16]; 17];
        let mut q = 0;
        while q < 16 {
            let mut lane = 0;
            while lane < q {
                table[q][lane] = 0xFF;
                lane += 1;
            }
            q += 1;
        }
        table
    };

    /// Returns whether the `len` bytes are all ASCII.
    ///
    /// # Safety
    /// SSE2 (always on x86-64); `padded` holds at least 16 bytes past `len`.
    #[target_feature(enable = "sse2")]
    pub(super) unsafe fn cell_ends(
        padded: &[u8],
        len: usize,
        delimiter: u8,
        ends: &mut Vec<usize>,
    ) -> bool {
        let spread = _mm_set1_epi8(delimiter as i8);
        // SAFETY: the caller's contract; `find_ends` loads only at offsets below `len`.
        unsafe {
            find_ends::<16>(len, ends, |at| {
                let chunk = _mm_loadu_si128(padded.as_ptr().add(at).cast());
                let hits = _mm_movemask_epi8(_mm_cmpeq_epi8(chunk, spread)) as u32;
                (u64::from(hits), u64::from(_mm_movemask_epi8(chunk) as u32))
            })
        }
    }

    /// [`cell_ends`] 32 bytes at a time.
    ///
    /// # Safety
    /// AVX2; `padded` holds at least 32 bytes past `len`.
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn cell_ends_avx2(
        padded: &[u8],
        len: usize,
        delimiter: u8,
        ends: &mut Vec<usize>,
    ) -> bool {
        let spread = _mm256_set1_epi8(delimiter as i8);
        // SAFETY: as in `cell_ends`, with 32 bytes.
        unsafe {
            find_ends::<32>(len, ends, |at| {
                let chunk = _mm256_loadu_si256(padded.as_ptr().add(at).cast());
                let hits = _mm256_movemask_epi8(_mm256_cmpeq_epi8(chunk, spread)) as u32;
                (
                    u64::from(hits),
                    u64::from(_mm256_movemask_epi8(chunk) as u32),
                )
            })
        }
    }

    /// The loop of both: `masks(at)` gives, for the `W` bytes from `at`, which are the delimiter and which have
    /// their top bit set; every delimiter below `len` goes into `ends`, then `len`. Whether all `len` bytes are
    /// ASCII.
    ///
    /// # Safety
    /// `masks` may be called at every multiple of `W` below `len`.
    #[inline(always)]
    unsafe fn find_ends<const W: usize>(
        len: usize,
        ends: &mut Vec<usize>,
        mut masks: impl FnMut(usize) -> (u64, u64),
    ) -> bool {
        ends.clear();
        // Room for a delimiter in every byte, so that the loop below needs no check per delimiter.
        ends.reserve(len + 1);
        let out = ends.as_mut_ptr();
        let mut found = 0;
        let mut high = 0u64;
        let mut at = 0;
        while at < len {
            let (mut hits, mut top) = masks(at);
            if len - at < W {
                let inside = (1 << (len - at)) - 1;
                hits &= inside;
                top &= inside;
            }
            high |= top;
            while hits != 0 {
                // SAFETY: at most one delimiter per byte of `len`, and `len + 1` places were reserved.
                unsafe { out.add(found).write(at + hits.trailing_zeros() as usize) };
                found += 1;
                hits &= hits - 1;
            }
            at += W;
        }
        // SAFETY: as above; the `found` places before it are written.
        unsafe {
            out.add(found).write(len);
            ends.set_len(found + 1);
        }
        high == 0
    }

    /// # Safety
    /// SSE4.1; `2 <= from < to <= row.ends.len()`, `16 <= row.at <= row.buffer.len()`, and `values`,
    /// `scale.exponents` and `scale.divisors` hold at least `to - 2` entries. `row.ends` may hold anything:
    /// each cell's bounds are checked before it is read.
    #[target_feature(enable = "sse4.1")]
    pub(super) unsafe fn plain_run(
        row: &Row,
        (from, to): (usize, usize),
        scale: &Scale,
        values: &mut [Vec<f64>],
    ) -> usize {
        let base = row.buffer.as_ptr();
        let span = row.buffer.len() - row.at;
        for column in from..to {
            // SAFETY: `column < to <= ends.len()` and `column >= 2`.
            let (previous, end) = unsafe {
                (
                    *row.ends.get_unchecked(column - 1),
                    *row.ends.get_unchecked(column),
                )
            };
            if end > span {
                return column;
            }
            let end = row.at + end;
            let len = end.wrapping_sub(row.at.wrapping_add(previous).wrapping_add(1));
            if len.wrapping_sub(1) >= 16 {
                return column;
            }
            // SAFETY: `16 <= row.at <= end <= buffer.len()` and `1 <= len <= 16`, so the 16 bytes before
            // `end`, the cell's among them, are inside `buffer`.
            let Some(d) = (unsafe { decimal(base.add(end - 16), *base.add(end - len), len) })
            else {
                return column;
            };
            let i = column - 2;
            // SAFETY: `i < to - 2`, within all three (the caller's contract).
            let v = unsafe {
                match *scale.exponents.get_unchecked(i) {
                    Some(e) => d.over_power_of_ten(e),
                    None => d.value() / *scale.divisors.get_unchecked(i),
                }
            };
            unsafe { values.get_unchecked_mut(i) }.push(v);
        }
        to
    }

    /// The cell of `len` bytes that ends at `window + 16`; `first` is its first byte.
    ///
    /// # Safety
    /// SSE4.1; 16 bytes are readable at `window`; `1 <= len <= 16`.
    #[target_feature(enable = "sse4.1")]
    #[inline]
    pub(super) unsafe fn decimal(window: *const u8, first: u8, len: usize) -> Option<Decimal> {
        // SAFETY: 16 readable bytes (the caller's contract); the tables are 16 bytes a row, and `len` and
        // the point's lane are at most 16.
        let (text, tail) = unsafe {
            (
                _mm_loadu_si128(window.cast()),
                _mm_loadu_si128(TAIL.as_ptr().add(len).cast()),
            )
        };
        let values = _mm_sub_epi8(text, _mm_set1_epi8(b'0' as i8));
        // A digit's value is at most 9 as an unsigned byte; every other byte is more.
        let is_digit = _mm_cmpeq_epi8(_mm_min_epu8(values, _mm_set1_epi8(9)), values);
        let inside = 0xFFFF & (0xFFFF << (16 - len));
        let digits = _mm_movemask_epi8(is_digit) as u32 & inside;
        let points =
            _mm_movemask_epi8(_mm_cmpeq_epi8(text, _mm_set1_epi8(b'.' as i8))) as u32 & inside;
        let negative = first == b'-';
        let sign = u32::from(negative || first == b'+') << (16 - len);
        // Every byte a digit, the point or a leading sign; one point at most; one digit at least, and not
        // sixteen (15 fit a double exactly).
        if digits | points | sign != inside
            || points & points.wrapping_sub(1) != 0
            || digits == 0
            || digits == 0xFFFF
        {
            return None;
        }
        // The point's lane, 16 without one.
        let point = (points | 0x1_0000).trailing_zeros() as usize;
        // SAFETY: `point <= 16`.
        let ahead = unsafe { _mm_loadu_si128(AHEAD.as_ptr().add(point).cast()) };
        // The digits before the point move up one place, into the point's: the digits are then one run
        // that ends in the last lane, with zeros in front of it, which read as leading zeros.
        let digits_only = _mm_and_si128(_mm_and_si128(values, is_digit), tail);
        let run = _mm_or_si128(
            _mm_slli_si128::<1>(_mm_and_si128(digits_only, ahead)),
            _mm_andnot_si128(ahead, digits_only),
        );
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
        Some(Decimal::new(
            if negative { -magnitude } else { magnitude },
            15 - point.min(15),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grammar::{self, Decimal};

    /// The vector reading of `cell`, with whatever bytes before and after it.
    fn read(before: &[u8], cell: &str, after: &[u8]) -> Option<Decimal> {
        let mut window = vec![b'8'; FRONT];
        window.extend_from_slice(before);
        window.extend_from_slice(cell.as_bytes());
        let end = window.len();
        window.extend_from_slice(after);
        decimal(&window, end, cell.len())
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
        // What comes before a cell (another cell, a delimiter, digits, a point or a sign) must not be
        // read as part of it.
        let befores: [&[u8]; 5] = [b"", b",", b"12345678901234567", b"-.", b"+"];
        for (cell, before) in cells.into_iter().flat_map(|c| befores.map(|b| (c, b))) {
            for after in [&b","[..], b"\n", b"99999999", b"........"] {
                let fast = read(before, cell, after).map(Decimal::value);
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
    fn a_run_stops_at_the_first_cell_it_cannot_read_and_at_bounds_that_make_no_sense() {
        if !available() {
            return;
        }
        let line = b"1,0,12.5,-3,x,4";
        let mut buffer = vec![b'9'; FRONT];
        buffer.extend_from_slice(line);
        buffer.extend_from_slice(&[b'7'; SLACK]);
        let mut ends = Vec::new();
        cell_ends(&buffer[FRONT..], line.len(), b',', &mut ends).expect("available");
        let exponents = [Some(3), Some(0), Some(0), Some(0)];
        let divisors = [1000.0, 1.0, 1.0, 1.0];
        let scale = Scale {
            exponents: &exponents,
            divisors: &divisors,
        };
        let mut values = vec![Vec::new(); 4];
        let row = Row {
            buffer: &buffer,
            at: FRONT,
            ends: &ends,
        };
        assert_eq!(plain_run(&row, (2, 6), &scale, &mut values), 4);
        assert_eq!(values[0], [0.0125]);
        assert_eq!(values[1], [-3.0]);
        assert!(values[2].is_empty());
        // Ends past the buffer, running backwards or wrapping round are declined, not read.
        for hostile in [
            vec![0, 2, usize::MAX, 9],
            vec![0, 2, 900, 9],
            vec![0, 8, 3, 9],
            vec![0, usize::MAX, 5, 9],
        ] {
            let row = Row {
                buffer: &buffer,
                at: FRONT,
                ends: &hostile,
            };
            let mut values = vec![Vec::new(); 4];
            assert_eq!(
                plain_run(&row, (2, 4), &scale, &mut values),
                2,
                "{hostile:?}"
            );
        }
        // A row without room in front of it is left to the general reader.
        let row = Row {
            buffer: &buffer[FRONT - 1..],
            at: 1,
            ends: &ends,
        };
        assert_eq!(plain_run(&row, (2, 6), &scale, &mut values), 2);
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
            "1,2,3,4,5,6,7,8,9,10,11,12,13,é",
            "0123456789abcdeé",
            // Delimiters either side of the 32-byte chunks' edges, and a byte that is not ASCII past them.
            "0123456789012345678901234567890,,234567890123456789012345678901,,é,",
        ] {
            // Delimiters and bytes that are not ASCII after the line must not count.
            for after in [b',', 0xC3] {
                let mut padded = line.as_bytes().to_vec();
                padded.extend_from_slice(&[after; SLACK + 4]);
                let mut expected: Vec<usize> = line.match_indices(',').map(|(i, _)| i).collect();
                expected.push(line.len());
                let mut ends = Vec::new();
                let ascii = cell_ends(&padded, line.len(), b',', &mut ends).expect("available");
                assert_eq!(
                    (ends, ascii),
                    (expected.clone(), line.is_ascii()),
                    "{line:?}"
                );
                // Both widths, whichever `cell_ends` chose.
                let mut ends = Vec::new();
                // SAFETY: SSE2 is part of x86-64; `padded` holds `SLACK` bytes past the line.
                let ascii = unsafe { x86::cell_ends(&padded, line.len(), b',', &mut ends) };
                assert_eq!(
                    (ends, ascii),
                    (expected.clone(), line.is_ascii()),
                    "{line:?}"
                );
                if std::arch::is_x86_feature_detected!("avx2") {
                    let mut ends = Vec::new();
                    // SAFETY: AVX2 is present; as above.
                    let ascii =
                        unsafe { x86::cell_ends_avx2(&padded, line.len(), b',', &mut ends) };
                    assert_eq!((ends, ascii), (expected, line.is_ascii()), "{line:?}");
                }
            }
        }
    }
}
