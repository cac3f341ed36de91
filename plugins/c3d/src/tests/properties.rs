//! Property tests: random bytes and random mutations of the real files read to Ok or a clean error, never a panic.

use proptest::prelude::*;

use crate::read_bytes;

fn cases() -> u32 {
    std::env::var("ARMBENCH_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(500)
}

fn real_file(k: usize) -> &'static [u8] {
    use std::sync::OnceLock;
    static FILES: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    let files = FILES.get_or_init(|| {
        [
            "pyomeca-upper-limb-markers-analogs.c3d",
            "tennis-serve-plugin-gait.c3d",
            "motion-analysis-walk.c3d",
        ]
        .iter()
        .map(|n| {
            std::fs::read(format!("{}/tests/data/{n}", env!("CARGO_MANIFEST_DIR"))).expect("c3d")
        })
        .collect()
    });
    &files[k % files.len()]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn random_bytes_read_or_refuse(bytes in proptest::collection::vec(any::<u8>(), 0..4096)) {
        let _ = read_bytes(&bytes, "random.c3d");
    }

    #[test]
    fn mutated_real_files_read_or_refuse(
        which in 0usize..3,
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..12),
        header_edits in proptest::collection::vec((0usize..1536, any::<u8>()), 0..6),
        cut in proptest::option::of(any::<usize>()),
    ) {
        let mut bytes = real_file(which).to_vec();
        // The header and the parameter section are where a reader is most easily led astray.
        for (at, byte) in header_edits {
            if at < bytes.len() {
                bytes[at] = byte;
            }
        }
        for (at, byte) in edits {
            let at = at % bytes.len();
            bytes[at] = byte;
        }
        if let Some(cut) = cut {
            bytes.truncate(cut % (bytes.len() + 1));
        }
        let _ = read_bytes(&bytes, "mutated.c3d");
    }
}
