//! The reader on the two real exports, on small variants of the grammar, on a corpus of broken files; the
//! plugin's reply; and the writer's round trip.

use std::path::PathBuf;

use crate::{Capture, ReadError, read_from};

mod malformed;
mod plugin;
mod properties;
mod real_files;
mod round_trip;
mod throughput;
mod variants;

/// The copies in `tests/data` (byte for byte those of the shared data folder), so the tests need nothing
/// outside the repository.
fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

const PYOMECA: &str = "pyomeca-upper-limb-markers.csv";
const TENNIS: &str = "tennis-serve-plugin-gait-multisection.csv";

fn parse(text: &str) -> Result<Capture, ReadError> {
    read_from(text.as_bytes(), "trial.csv")
}

fn close(found: f64, expected: f64) -> bool {
    (found - expected).abs() <= 1e-12 * expected.abs().max(1.0)
}
