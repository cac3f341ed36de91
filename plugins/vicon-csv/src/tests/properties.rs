//! Property tests: random bytes and random mutations of the real files read to Ok or a clean error, never a panic.

use proptest::prelude::*;

use super::fixture;
use crate::read_from;

fn cases() -> u32 {
    std::env::var("ARMBENCH_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(500)
}

fn real_file(which: bool) -> &'static [u8] {
    use std::sync::OnceLock;
    static FILES: OnceLock<[Vec<u8>; 2]> = OnceLock::new();
    let files = FILES.get_or_init(|| {
        [
            std::fs::read(fixture("pyomeca-upper-limb-markers.csv")).expect("pyomeca"),
            std::fs::read(fixture("tennis-serve-plugin-gait-multisection.csv")).expect("tennis"),
        ]
    });
    &files[usize::from(which)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn random_bytes_read_or_refuse(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
        let _ = read_from(bytes.as_slice(), "random.csv");
    }

    #[test]
    fn mutated_real_files_read_or_refuse(
        which in any::<bool>(),
        edits in proptest::collection::vec((any::<usize>(), 0usize..16, any::<u8>()), 1..6),
        cut in proptest::option::of(any::<usize>()),
    ) {
        let mut bytes = real_file(which).to_vec();
        for (at, len, byte) in edits {
            let at = at % bytes.len();
            let end = (at + len).min(bytes.len());
            // Overwrite a run with one byte from the grammar's alphabet, or any byte.
            let b = match byte % 8 { 0 => b',', 1 => b'\n', 2 => b';', 3 => b'-', 4 => b'e', 5 => b'\r', _ => byte };
            bytes.splice(at..end, std::iter::once(b));
        }
        if let Some(cut) = cut {
            bytes.truncate(cut % (bytes.len() + 1));
        }
        let _ = read_from(bytes.as_slice(), "mutated.csv");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases().max(2000)))]

    /// Every decimal the fast path accepts reads as the very double the standard library's parser gives.
    #[test]
    fn numbers_read_as_the_standard_parser_reads_them(
        negative in any::<bool>(),
        whole in 0u64..10_000_000,
        fraction in proptest::collection::vec(0u8..10, 0..12),
        point in any::<bool>(),
    ) {
        let mut text = format!("{}{whole}", if negative { "-" } else { "" });
        if point || !fraction.is_empty() {
            text.push('.');
            text.extend(fraction.iter().map(|d| char::from(b'0' + d)));
        }
        let expected = text.parse::<f64>().expect("a decimal");
        let read = crate::grammar::value(&text, false).expect("a number").expect("not a gap");
        prop_assert_eq!(read.to_bits(), expected.to_bits(), "{}", text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases().max(2000)))]

    /// Rows read in one pass have the cells and values that splitting them and reading each cell gives.
    #[test]
    fn rows_read_in_one_pass_as_cell_by_cell(
        cells in proptest::collection::vec("[-+]?[0-9]{0,9}[.]?[0-9]{0,9}|[0-9.,;e +-]{0,6}", 0..12),
        semicolon in any::<bool>(),
    ) {
        use crate::grammar::{Delimiter, plain_path_agrees};
        let delimiter = if semicolon { Delimiter::Semicolon } else { Delimiter::Comma };
        let line = cells.join(&delimiter.as_char().to_string());
        prop_assert_eq!(plain_path_agrees(&line, delimiter), Ok(()));
    }
}
