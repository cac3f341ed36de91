//! Data rows read sixteen bytes at a time with the x86-64 vector instructions (SSE4.1 and AVX2): every
//! delimiter of a row found first, then each cell's digits turned into an integer in a few vector steps,
//! without a loop over its bytes.

use std::arch::x86_64::*;

use super::{Row, Scale};
use crate::grammar::Decimal;

/// `TAIL[n]` selects the last `n` lanes: a cell of `n` bytes in a window that ends where it ends.
pub(super) const TAIL: [[u8; 16]; 17] = {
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
pub(super) const AHEAD: [[u8; 16]; 17] = {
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
    for column in from..to {
        // SAFETY: the caller's contract, which is `one`'s for every column of the run.
        let Some(v) = (unsafe { one(row, column, scale) }) else {
            return column;
        };
        // SAFETY: `column - 2 < to - 2`, within `values`.
        unsafe { values.get_unchecked_mut(column - 2) }.push(v);
    }
    to
}

/// The value of one cell, or `None` when it is not a plain decimal of 16 bytes and 15 digits at most or
/// its bounds make no sense.
///
/// # Safety
/// SSE4.1; `2 <= column < row.ends.len()`, `16 <= row.at <= row.buffer.len()`, and
/// `scale.exponents` and `scale.divisors` hold more than `column - 2` entries.
#[target_feature(enable = "sse4.1")]
#[inline]
pub(super) unsafe fn one(row: &Row, column: usize, scale: &Scale) -> Option<f64> {
    let base = row.buffer.as_ptr();
    let span = row.buffer.len() - row.at;
    // SAFETY: `column < ends.len()` and `column >= 1`.
    let (previous, end) = unsafe {
        (
            *row.ends.get_unchecked(column - 1),
            *row.ends.get_unchecked(column),
        )
    };
    if end > span {
        return None;
    }
    let end = row.at + end;
    let len = end.wrapping_sub(row.at.wrapping_add(previous).wrapping_add(1));
    if len.wrapping_sub(1) >= 16 {
        return None;
    }
    // SAFETY: `16 <= row.at <= end <= buffer.len()` and `1 <= len <= 16`, so the 16 bytes before
    // `end`, the cell's among them, are inside `buffer`.
    let d = unsafe { decimal(base.add(end - 16), *base.add(end - len), len) }?;
    let i = column - 2;
    // SAFETY: `i` is within both (the caller's contract).
    Some(unsafe {
        match *scale.exponents.get_unchecked(i) {
            Some(e) => d.over_power_of_ten(e),
            None => d.value() / *scale.divisors.get_unchecked(i),
        }
    })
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
    let points = _mm_movemask_epi8(_mm_cmpeq_epi8(text, _mm_set1_epi8(b'.' as i8))) as u32 & inside;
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
