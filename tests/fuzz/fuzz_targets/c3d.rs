//! Any bytes through the C3D reader: a capture or an error, never a panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = armbench_plugin_c3d::read_bytes(data, "fuzz.c3d");
});
