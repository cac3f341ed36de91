//! Gives the host's processing code an identity, `ARMBENCH_SOURCE_ID`: a hash of this crate's and the plugin
//! API's sources. Cached trial results carry it, so a rebuilt armbench whose gap filling, filter or rep rules
//! changed never reuses numbers computed by the old code, while identical builds on every node of a cluster agree.

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// FNV-1a, 64 bits: stable across toolchains and machines, which std's hashers do not promise.
fn fnv(hash: &mut u64, bytes: &[u8]) {
    for b in bytes {
        *hash ^= u64::from(*b);
        *hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
}

fn main() {
    let mut paths = Vec::new();
    for dir in ["src", "../plugin-api/src"] {
        println!("cargo:rerun-if-changed={dir}");
        files(Path::new(dir), &mut paths);
    }
    paths.sort();
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    for path in &paths {
        fnv(&mut hash, path.to_string_lossy().as_bytes());
        fnv(&mut hash, &std::fs::read(path).unwrap_or_default());
    }
    println!("cargo:rustc-env=ARMBENCH_SOURCE_ID={hash:016x}");
}
