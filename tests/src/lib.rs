//! Helpers for the end-to-end tests: the real `armbench` binary and plugins, built by
//! `cargo build --workspace` before `cargo test --workspace`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    // Cargo sets the variable when it runs a test, too. Read at run time it stays right when a build shared
    // between two clones of the repository compiled this crate in the other one.
    let manifest = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    manifest.parent().map(Path::to_path_buf).unwrap_or_default()
}

/// The bundled protocol.
pub fn bundled() -> PathBuf {
    root().join("protocols").join("wu-chen-2014.yaml")
}

/// A folder for the output that one test binary's tests share from a static: `tmp/name`, emptied first. A
/// temporary folder held by a static is never dropped, so each run would leave one behind (58 MB for the
/// bundled study); this one is reused by the next run instead. `tmp` is the binary's `CARGO_TARGET_TMPDIR`.
pub fn shared_dir(tmp: &str, name: &str) -> PathBuf {
    let dir = Path::new(tmp).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("shared test folder");
    dir
}

/// The folder holding the test binary's `armbench` and plugin libraries (target/debug).
pub fn build_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .expect("target folder")
}

pub fn armbench(args: &[&str]) -> Output {
    let bin = build_dir().join(format!("armbench{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.exists(),
        "{} is missing: run `cargo build --workspace` before the tests",
        bin.display()
    );
    Command::new(bin)
        .args(args)
        .current_dir(root())
        .env_remove("ARMBENCH_PLUGIN_PATH")
        .output()
        .expect("armbench runs")
}

/// The bundled protocol with each `(from, to)` replaced once, written to `dir/name`.
pub fn variant(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(bundled()).expect("bundled protocol");
    for (from, to) in edits {
        assert!(
            text.contains(from),
            "the bundled protocol no longer contains {from:?}"
        );
        text = text.replacen(from, to, 1);
    }
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write variant");
    // Device files are named relative to the protocol: bring them along.
    let devices = root().join("protocols").join("devices");
    if let Ok(entries) = std::fs::read_dir(&devices) {
        std::fs::create_dir_all(dir.join("devices")).expect("devices folder");
        for entry in entries.flatten() {
            std::fs::copy(entry.path(), dir.join("devices").join(entry.file_name()))
                .expect("copy device file");
        }
    }
    path
}

/// 1-based line of the first occurrence of `needle` in the file.
pub fn line_of(path: &Path, needle: &str) -> usize {
    let text = std::fs::read_to_string(path).expect("read");
    let at = text.find(needle).expect("needle present");
    text[..at].matches('\n').count() + 1
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Reading a run's tables, for the tests that check them.
pub mod tables {
    use std::path::Path;

    use polars::prelude::*;

    /// `tables/NAME.parquet` of an output folder.
    pub fn read(out: &Path, table: &str) -> DataFrame {
        let file = std::fs::File::open(out.join("tables").join(format!("{table}.parquet")))
            .expect("table");
        ParquetReader::new(file).finish().expect("parquet")
    }

    /// A numeric column as f64, NaN where it is null.
    pub fn f64s(df: &DataFrame, name: &str) -> Vec<f64> {
        df.column(name)
            .expect(name)
            .cast(&DataType::Float64)
            .expect("f64")
            .f64()
            .expect("f64")
            .iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect()
    }

    pub fn strs(df: &DataFrame, name: &str) -> Vec<String> {
        df.column(name)
            .expect(name)
            .str()
            .expect("str")
            .iter()
            .map(|v| v.unwrap_or_default().to_string())
            .collect()
    }
}
