//! Any text through the protocol loader and the plan's checks: a study or a located error, never a panic.
#![no_main]

use std::path::Path;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.yaml");
    if let Ok(raw) = armbench_core::protocol::load_str(path, text) {
        let _ = armbench_core::plan::resolve(path, text, raw);
    }
});
