//! The vector readers checked against the scalar ones, cell by cell and run by run.

use super::*;
use crate::grammar::{self, Decimal};

/// Runs both vector readers of runs, the one cell at a time and, where the processor has AVX2, the one two at a
/// time, over the cells of `line` from its third on, with `exponents` for every column (`uniform` when they
/// share one); checks that they stop at the same column with the same values, that those are the general
/// parser's, and that the first cell they stop at is one the single-cell reader declines. The message says
/// where they differ.
pub(crate) fn runs_agree(
    line: &str,
    delimiter: u8,
    exponents: &[Option<usize>],
) -> Result<(), String> {
    if !available() {
        return Ok(());
    }
    let mut buffer = vec![b'8'; FRONT];
    buffer.extend_from_slice(line.as_bytes());
    buffer.extend_from_slice(&[b'7'; SLACK]);
    let mut ends = Vec::new();
    cell_ends(&buffer[FRONT..], line.len(), delimiter, &mut ends).ok_or("not available")?;
    let to = ends.len();
    if to <= 2 {
        return Ok(());
    }
    let exponents: Vec<Option<usize>> = (0..to - 2)
        .map(|i| exponents[i % exponents.len()])
        .collect();
    let divisors: Vec<f64> = exponents
        .iter()
        .map(|e| e.map_or(2.54, |e| crate::grammar::POW10[e]))
        .collect();
    let uniform = match exponents.split_first() {
        Some((&first, rest)) if rest.iter().all(|&e| e == first) => first,
        _ => None,
    };
    let row = Row {
        buffer: &buffer,
        at: FRONT,
        ends: &ends,
    };
    let scale = Scale {
        exponents: &exponents,
        uniform,
        divisors: &divisors,
    };
    let mut single = vec![Vec::new(); to - 2];
    // SAFETY: SSE4.1 is present; `2 < to == ends.len()`, `row.at == FRONT` and every slice has `to - 2`
    // entries.
    let stop = unsafe { x86::plain_run(&row, (2, to), &scale, &mut single) };
    // Each cell as the plain scalar parser reads it, which shares no code with the vector readers.
    for (column, values) in single.iter().enumerate().map(|(i, v)| (i + 2, v)) {
        let cell = &line[ends[column - 1] + 1..ends[column]];
        let expected = reference(cell, exponents[column - 2], divisors[column - 2]);
        match (column < stop, values.as_slice(), expected) {
            (true, &[v], Some(x)) if v.to_bits() == x.to_bits() => {}
            // Declined: the general reader takes it. Only a cell of more than 16 bytes may be declined
            // among those the scalar parser reads.
            (false, &[], expected) if column > stop || expected.is_none() || cell.len() > 16 => {}
            (_, found, expected) => {
                return Err(format!(
                    "column {column} of {line:?}: {found:?} where the scalar parser has {expected:?}"
                ));
            }
        }
    }
    if std::arch::is_x86_feature_detected!("avx2") {
        let mut pairs = vec![Vec::new(); to - 2];
        // SAFETY: AVX2 is present; as above.
        let paired_stop = unsafe { pairs::plain_run_avx2(&row, (2, to), &scale, &mut pairs) };
        let bits = |c: &[Vec<f64>]| -> Vec<Vec<u64>> {
            c.iter()
                .map(|v| v.iter().map(|x| x.to_bits()).collect())
                .collect()
        };
        if (paired_stop, bits(&pairs)) != (stop, bits(&single)) {
            return Err(format!(
                "{line:?}: two at a time stops at {paired_stop} with {pairs:?}, one at a time at {stop} with {single:?}"
            ));
        }
        if quads::available() {
            let mut fours = vec![Vec::new(); to - 2];
            // SAFETY: AVX-512 F, BW, DQ and VL and POPCNT are present; as above.
            let four_stop = unsafe { quads::plain_run_avx512(&row, (2, to), &scale, &mut fours) };
            if (four_stop, bits(&fours)) != (stop, bits(&single)) {
                return Err(format!(
                    "{line:?}: four at a time stops at {four_stop} with {fours:?}, one at a time at {stop} with {single:?}"
                ));
            }
        }
    }
    Ok(())
}

/// A cell in metres as [`crate::grammar::plain_decimal`] accepts it: the decimal's digits over 10^(its places
/// + `exponent`), or its value over `divisor` without an exponent.
fn reference(cell: &str, exponent: Option<usize>, divisor: f64) -> Option<f64> {
    let value = crate::grammar::plain_decimal(cell.as_bytes())?;
    let Some(e) = exponent else {
        return Some(value / divisor);
    };
    let unsigned = cell.trim_start_matches(['-', '+']);
    let (whole, fraction) = unsigned.split_once('.').unwrap_or((unsigned, ""));
    let digits: f64 = format!("0{whole}{fraction}").parse().ok()?;
    let magnitude = digits / crate::grammar::POW10[fraction.len() + e];
    Some(if cell.starts_with('-') {
        -magnitude
    } else {
        magnitude
    })
}

/// The vector reading of `cell`, with whatever bytes before and after it.
fn read(before: &[u8], cell: &str, after: &[u8]) -> Option<Decimal> {
    let mut window = vec![b'8'; FRONT];
    window.extend_from_slice(before);
    window.extend_from_slice(cell.as_bytes());
    let end = window.len();
    window.extend_from_slice(after);
    decimal(&window, end, cell.len())
}

/// Cells a plain decimal reader must read or decline: signs, points and lengths at the edges, and bytes
/// that are no part of a number.
const ODD_CELLS: [&str; 36] = [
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
    "+-1",
    "-+1",
    "000000000000001",
    "99999999.999999",
];

#[test]
fn cells_read_as_the_general_parser_reads_them() {
    if !available() {
        return;
    }
    // What comes before a cell (another cell, a delimiter, digits, a point or a sign) must not be
    // read as part of it.
    let befores: [&[u8]; 5] = [b"", b",", b"12345678901234567", b"-.", b"+"];
    for (cell, before) in ODD_CELLS.into_iter().flat_map(|c| befores.map(|b| (c, b))) {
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
                    let plain = grammar::plain_decimal(cell.as_bytes()).is_some() && digits <= 15;
                    assert!(!plain || cell.len() > 16, "{cell:?} declined");
                }
            }
        }
    }
}

#[test]
fn two_cells_at_a_time_read_what_one_at_a_time_reads() {
    // Every ordered pair, either side of an even or odd number of cells before it, in each unit.
    for (a, b) in ODD_CELLS
        .iter()
        .flat_map(|a| ODD_CELLS.iter().map(move |b| (a, b)))
    {
        for line in [
            format!("1,0,{a},{b}"),
            format!("1,0,{a},{b},-7.25"),
            format!("1,0,3.5,{a},{b}"),
            format!("1,0,3.5,{a},{b},{a}"),
        ] {
            for exponents in [
                &[Some(0)][..],
                &[Some(3)],
                &[Some(3), Some(0)],
                &[Some(3), None],
                &[None],
            ] {
                if let Err(e) = runs_agree(&line, b',', exponents) {
                    panic!("{e} ({exponents:?})");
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
        uniform: None,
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
        // SAFETY: SSE4.1 is present; the slices are as long as the run.
        let single = unsafe { x86::plain_run(&row, (2, 4), &scale, &mut values) };
        assert_eq!(single, 2, "{hostile:?}");
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 is present; as above.
            let paired = unsafe { pairs::plain_run_avx2(&row, (2, 4), &scale, &mut values) };
            assert_eq!(paired, 2, "{hostile:?}");
        }
        assert!(values.iter().all(Vec::is_empty), "{hostile:?}");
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
fn every_width_stops_at_the_same_cell_when_the_bounds_make_no_sense() {
    if !available() {
        return;
    }
    let line = b"1,0,1.5,2.5,3.5,4.5,5.5,6.5";
    let mut buffer = vec![b'9'; FRONT];
    buffer.extend_from_slice(line);
    buffer.extend_from_slice(&[b'7'; SLACK]);
    let mut ends = Vec::new();
    cell_ends(&buffer[FRONT..], line.len(), b',', &mut ends).expect("available");
    let exponents = [Some(0); 6];
    let divisors = [1.0; 6];
    let scale = Scale {
        exponents: &exponents,
        uniform: Some(0),
        divisors: &divisors,
    };
    // One end at a time past the buffer, before the one ahead of it, or wrapped round.
    for at in 2..ends.len() {
        for bad in [usize::MAX, 900, 0, ends[at - 1]] {
            let mut hostile = ends.clone();
            hostile[at] = bad;
            let row = Row {
                buffer: &buffer,
                at: FRONT,
                ends: &hostile,
            };
            let run = |width: usize| {
                let mut values = vec![Vec::new(); 6];
                // SAFETY: each width runs only where the processor has it (checked below); the slices
                // are as long as the run.
                let stop = unsafe {
                    match width {
                        1 => x86::plain_run(&row, (2, 8), &scale, &mut values),
                        2 => pairs::plain_run_avx2(&row, (2, 8), &scale, &mut values),
                        _ => quads::plain_run_avx512(&row, (2, 8), &scale, &mut values),
                    }
                };
                (stop, values)
            };
            let single = run(1);
            assert!(single.0 <= at, "{hostile:?}: {single:?}");
            assert_eq!(
                single.1[..single.0 - 2].iter().map(Vec::len).sum::<usize>(),
                single.0 - 2
            );
            if std::arch::is_x86_feature_detected!("avx2") {
                assert_eq!(run(2), single, "{hostile:?}");
            }
            if quads::available() {
                assert_eq!(run(4), single, "{hostile:?}");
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
                let ascii = unsafe { x86::cell_ends_avx2(&padded, line.len(), b',', &mut ends) };
                assert_eq!((ends, ascii), (expected, line.is_ascii()), "{line:?}");
            }
        }
    }
}
