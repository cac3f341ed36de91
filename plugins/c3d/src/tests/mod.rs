mod formats;
mod malformed;
mod plugin;
mod properties;
mod real_files;
mod writer;

use crate::{C3d, read};

/// The real files copied beside the crate's tests (licences in `tests/data/README.md`).
fn real(name: &str) -> C3d {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    read(&path).unwrap_or_else(|e| panic!("{e}"))
}

const PYOMECA: &str = "pyomeca-upper-limb-markers-analogs.c3d";
const TENNIS: &str = "tennis-serve-plugin-gait.c3d";
const WALK: &str = "motion-analysis-walk.c3d";
