//! Any bytes through the Nexus CSV reader: a capture or a located error, never a panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = armbench_plugin_vicon_csv::read_from(data, "fuzz.csv");
});
