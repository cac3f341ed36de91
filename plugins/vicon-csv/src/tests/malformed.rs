//! The bad-input corpus: each file must give an error naming the line and what was expected, never a panic.

use std::panic::{AssertUnwindSafe, catch_unwind};

use super::{PYOMECA, fixture};
use crate::{Problem, ReadError, read_from};

const HEADER: &str =
    "Trajectories\n100\n,,S:A,,,S:B,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,mm,mm,mm,mm,mm,mm\n";
const ROW: &str = "1,0,1,2,3,4,5,6\n";

fn read_guarded(input: &[u8]) -> Result<crate::Capture, ReadError> {
    catch_unwind(AssertUnwindSafe(|| read_from(input, "trial.csv"))).unwrap_or_else(|_| {
        panic!(
            "the reader panicked on {:?}",
            String::from_utf8_lossy(input)
        )
    })
}

fn check(name: &str, input: &[u8], line: Option<usize>, message: &str) {
    let e = match read_guarded(input) {
        Ok(_) => panic!("{name}: read without error"),
        Err(e) => e,
    };
    let text = e.to_string();
    assert_eq!(e.line, line, "{name}: {text}");
    let prefix = match line {
        Some(l) => format!("trial.csv:{l}: "),
        None => "trial.csv: ".to_string(),
    };
    assert!(text.starts_with(&prefix), "{name}: {text}");
    assert!(
        text.contains(message),
        "{name}: {text}\n  expected it to contain: {message}"
    );
}

fn with_header(rest: &str) -> Vec<u8> {
    format!("{HEADER}{rest}").into_bytes()
}

#[test]
fn malformed_files_are_refused_with_the_line() {
    let cases: Vec<(&str, Vec<u8>, Option<usize>, &str)> = vec![
        ("empty file", b"".to_vec(), None, "the file is empty"),
        ("only blank lines", b"\n\r\n,,,\n".to_vec(), None, "the file is empty"),
        (
            "one line",
            b"Trajectories\n".to_vec(),
            Some(2),
            "expected the rate line of section \"Trajectories\", found the end of the file",
        ),
        ("one line, no newline", b"Trajectories".to_vec(), Some(2), "found the end of the file"),
        (
            "rate not a number",
            b"Trajectories\nabc\n".to_vec(),
            Some(2),
            "expected a rate in Hz after the section name \"Trajectories\", found \"abc\"",
        ),
        ("rate zero", b"Trajectories\n0\n".to_vec(), Some(2), "found \"0\""),
        ("rate negative", b"Trajectories\n-100\n".to_vec(), Some(2), "found \"-100\""),
        ("rate NaN", b"Trajectories\nNaN\n".to_vec(), Some(2), "found \"NaN\""),
        (
            "rate missing",
            b"Trajectories\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n".to_vec(),
            Some(2),
            "expected a rate in Hz",
        ),
        (
            "names row missing",
            b"Trajectories\n100\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3\n".to_vec(),
            Some(3),
            "expected the names row of section \"Trajectories\"",
        ),
        (
            "components row wrong",
            b"Trajectories\n100\n,,S:A,,\nTime,X,Y,Z\n,,mm,mm,mm\n".to_vec(),
            Some(4),
            "expected the components row of section \"Trajectories\" (Frame, Sub Frame",
        ),
        (
            "no value columns",
            b"Trajectories\n100\n,,\nFrame,Sub Frame\n,,\n".to_vec(),
            Some(4),
            "has no data columns",
        ),
        (
            "empty component",
            b"Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,,Z\n,,mm,mm,mm\n".to_vec(),
            Some(4),
            "expected a component name at column 4 (under \"S:A\")",
        ),
        (
            "units row missing",
            b"Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n1,0,1,2,3\n".to_vec(),
            Some(5),
            "the units row is missing",
        ),
        (
            "units row wrong",
            b"Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\nunits,,mm,mm,mm\n".to_vec(),
            Some(5),
            "expected the units row",
        ),
        (
            "header ends before the units row",
            b"Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n".to_vec(),
            Some(5),
            "expected the units row of section \"Trajectories\", found the end of the file",
        ),
        (
            "trajectory unit not a length",
            b"Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,deg,mm\n1,0,1,2,3\n".to_vec(),
            Some(5),
            "expected a length unit (mm, cm or m) for trajectory \"S:A\" at column 4, found \"deg\"",
        ),
        (
            "trajectory group of two",
            b"Trajectories\n100\n,,S:A,,S:B,,,\nFrame,Sub Frame,X,Y,X,Y,Z\n,,mm,mm,mm,mm,mm\n".to_vec(),
            Some(4),
            "expected the components X, Y, Z under trajectory \"S:A\" (column 3), found X, Y",
        ),
        (
            "unit beyond the columns",
            b"Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm,mm\n".to_vec(),
            Some(5),
            "unit \"mm\" at column 6 is beyond the 5 columns",
        ),
        (
            "label beyond the columns",
            b"Trajectories\n100\n,,S:A,,,S:B\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n".to_vec(),
            Some(3),
            "label \"S:B\" at column 6 of section \"Trajectories\" has no components below it",
        ),
        (
            "column without a label",
            b"Trajectories\n100\n,,,S:A,,\nFrame,Sub Frame,X,X,Y,Z\n,,mm,mm,mm,mm\n".to_vec(),
            Some(3),
            "column 3 (\"X\") of section \"Trajectories\" has no label",
        ),
        (
            "duplicate trajectory label",
            b"Trajectories\n100\n,,S:A,,,S:A,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,mm,mm,mm,mm,mm,mm\n".to_vec(),
            Some(3),
            "label \"S:A\" appears twice in section \"Trajectories\", at columns 3 and 6",
        ),
        (
            "duplicate component",
            b"Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3\n\nDevices\n1000\n,,EMG,\nFrame,Sub Frame,V,V\n,,V,V\n".to_vec(),
            Some(11),
            "component \"V\" appears twice under \"EMG\"",
        ),
        (
            "short row in the middle",
            with_header(&format!("{ROW}2,0,1,2,3\n{ROW}")),
            Some(7),
            "expected 8 cells (Frame, Sub Frame and one per column of the header), found 5",
        ),
        (
            "long row",
            with_header("1,0,1,2,3,4,5,6,7\n"),
            Some(6),
            "expected nothing beyond the 8 columns of the header, found \"7\" in column 9",
        ),
        (
            "non-numeric cell",
            with_header(&format!("{ROW}2,0,1,2,x1,4,5,6\n")),
            Some(7),
            "expected a number or an empty cell in column 5 (S:A.Z), found \"x1\"",
        ),
        (
            "infinite value",
            with_header("1,0,1,inf,3,4,5,6\n"),
            Some(6),
            "column 4 (S:A.Y), found \"inf\"",
        ),
        (
            "non-numeric cell in another section",
            b"Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3\n\nModel Outputs\n100\n,,S:RElbowAngles,,\nFrame,Sub Frame,X,Y,Z\n,,deg,deg,deg\n1,0,1,?,3\n".to_vec(),
            Some(13),
            "column 4 (S:RElbowAngles.Y), found \"?\"",
        ),
        ("bad frame", with_header("a,0,1,2,3,4,5,6\n"), Some(6), "expected a frame number (a whole number) in column 1, found \"a\""),
        ("negative frame", with_header("-1,0,1,2,3,4,5,6\n"), Some(6), "found \"-1\""),
        ("bad sub-frame", with_header("1,x,1,2,3,4,5,6\n"), Some(6), "expected a sub-frame number"),
        (
            "truncated last row",
            with_header(&format!("{ROW}2,0,1,2,")),
            Some(7),
            "the file ends in the middle of a row: expected 8 cells, found 5",
        ),
        ("truncated after the frame", with_header(&format!("{ROW}2")), Some(7), "the file ends in the middle of a row"),
        ("binary garbage", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe".to_vec(), Some(1), "not UTF-8"),
        ("UTF-16 text", b"\xff\xfeT\x00r\x00a\x00\n\x00".to_vec(), Some(1), "not UTF-8"),
        (
            "binary after a valid start",
            [with_header(ROW), b"2,0,\xff\xfe\x00\x01\n".to_vec()].concat(),
            Some(7),
            "not UTF-8",
        ),
        (
            "bytes that are not UTF-8 at the end of a data row",
            [with_header(ROW), b"2,0,1,2,3,4,5,6\xc3\n".to_vec()].concat(),
            Some(7),
            "not UTF-8",
        ),
        (
            "a row that is not UTF-8 and does not start with a frame",
            [with_header(ROW), b"\xff,0,1,2,3,4,5,6\n".to_vec()].concat(),
            Some(7),
            "not UTF-8",
        ),
        (
            "a data cell of text that is not ASCII",
            with_header(&format!("{ROW}2,0,1,2,3,4,5,\u{e9}\n")),
            Some(7),
            "found \"\u{e9}\"",
        ),
        (
            "no Trajectories section",
            b"Devices\n1000\n,,EMG\nFrame,Sub Frame,V\n,,V\n1,0,0.5\n\nModel Outputs\n100\n,,S:X,,\nFrame,Sub Frame,X,Y,Z\n,,deg,deg,deg\n1,0,1,2,3\n".to_vec(),
            None,
            "expected a Trajectories section; the file holds \"Devices\" (line 1), \"Model Outputs\" (line 8)",
        ),
        ("starts with data", b"1,0,1,2,3\n".to_vec(), Some(1), "expected a section name (Trajectories, Devices, Model Outputs, ...) alone on its line, found \"1,0,1,2,3\""),
        ("section name with cells", b"Trajectories,100\n".to_vec(), Some(1), "expected a section name"),
        (
            "data after a blank line",
            with_header(&format!("{ROW}\n{ROW}")),
            Some(8),
            "expected a section name after the blank line that ended section \"Trajectories\", found a data row",
        ),
        (
            "section without the blank line",
            with_header(&format!("{ROW}Devices\n1000\n")),
            Some(7),
            "expected a data row of section \"Trajectories\" or the blank line that ends it, found the section name \"Devices\"",
        ),
        (
            "duplicate section",
            with_header(&format!("{ROW}\n{HEADER}{ROW}")),
            Some(8),
            "a second \"Trajectories\" section; the first starts on line 1",
        ),
        ("no data rows", with_header(""), Some(1), "the Trajectories section has no data rows"),
    ];
    for (name, input, line, message) in &cases {
        check(name, input, *line, message);
    }
}

#[test]
fn a_binary_file_without_newlines_is_refused_without_reading_it_whole() {
    let huge = vec![b'a'; (17 << 20) as usize];
    let e = read_guarded(&huge).expect_err("not a CSV");
    assert_eq!(e.line, Some(1));
    assert!(matches!(e.problem, Problem::LineTooLong { .. }), "{e}");
}

#[test]
fn an_unreadable_path_names_the_file() {
    let e = crate::read("/nonexistent/trial.csv").expect_err("no such file");
    assert_eq!(e.line, None);
    assert!(
        e.to_string()
            .starts_with("/nonexistent/trial.csv: could not read the file"),
        "{e}"
    );
}

/// A small generator so the noise is the same on every run.
fn noise(seed: &mut u64) -> u64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    *seed >> 33
}

#[test]
fn cut_anywhere_or_scrambled_the_reader_never_panics() {
    let text = with_header(&format!("{ROW}2,0,1.5e-3,,,4,5,6\n3,0,1,2,3,4,5,6\n"));
    for cut in 0..=text.len() {
        let piece = &text[..cut];
        if let Err(e) = read_guarded(piece)
            && let Problem::Truncated { .. } = e.problem
        {
            let lines = piece.split(|&b| b == b'\n').count();
            assert_eq!(e.line, Some(lines), "cut at {cut}: {e}");
        }
    }
    let mut seed = 7;
    for _ in 0..2000 {
        let mut scrambled = text.clone();
        for _ in 0..1 + noise(&mut seed) % 4 {
            let at = (noise(&mut seed) as usize) % scrambled.len();
            scrambled[at] = (noise(&mut seed) % 256) as u8;
        }
        let _ = read_guarded(&scrambled);
    }
    // The largest frame and sub-frame numbers, repeated: read with warnings, and no overflow.
    let max = format!("{},{},1,2,3,4,5,6\n", u64::MAX, u32::MAX);
    let c = read_guarded(&with_header(&max.repeat(2))).expect("reads");
    let warnings = c.warnings();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        warnings[0].contains("not consecutive") && warnings[1].contains("4294967296 sub-frames")
    );
    let mut garbage = vec![0u8; 1 << 16];
    for b in &mut garbage {
        *b = (noise(&mut seed) % 256) as u8;
    }
    assert!(read_guarded(&garbage).is_err());
}

#[test]
fn the_real_file_cut_mid_row_names_the_last_line() {
    let bytes = std::fs::read(fixture(PYOMECA)).expect("fixture");
    // In a data row two thirds down, after its tenth cell: the row is left with fewer cells than the header.
    let mut cut = bytes.len() * 2 / 3;
    while bytes[cut - 1] != b'\n' {
        cut += 1;
    }
    for _ in 0..10 {
        cut += 1 + bytes[cut..]
            .iter()
            .position(|&b| b == b',')
            .expect("a comma");
    }
    let piece = &bytes[..cut];
    let lines = piece.split(|&b| b == b'\n').count();
    let e = read_guarded(piece).expect_err("truncated");
    assert_eq!(e.line, Some(lines), "{e}");
}
