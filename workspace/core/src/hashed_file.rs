//! Output files hashed as they are written. The manifest lists every output with its SHA-256, and the samples
//! table alone is several MB: reading it back to hash it, after the report, put that hashing on the run's
//! critical path. Hashed on the way out, the bytes are hashed while they are still in cache, on the thread
//! that encodes them, which works while the report is typeset.

use std::collections::HashMap;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

use crate::fingerprint::Sha256;

/// The digests of the files written through [`HashedFile`]s, by path, once each file is closed.
#[derive(Debug, Default)]
pub struct Digests {
    closed: Mutex<HashMap<PathBuf, (String, u64)>>,
}

impl Digests {
    pub fn new() -> Arc<Digests> {
        Arc::new(Digests::default())
    }

    /// The SHA-256 and size of the file at `path`, if it was written and closed through this registry.
    pub fn get(&self, path: &Path) -> Option<(String, u64)> {
        self.lock().get(path).cloned()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<PathBuf, (String, u64)>> {
        // A panic elsewhere cannot leave a map entry half-inserted, so a poisoned map is still sound.
        self.closed.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// A new file whose bytes are hashed as they are written; its digest reaches the registry when it is dropped.
pub struct HashedFile {
    file: File,
    hasher: Sha256,
    size: u64,
    path: PathBuf,
    digests: Arc<Digests>,
}

impl HashedFile {
    pub fn create(path: &Path, digests: &Arc<Digests>) -> std::io::Result<HashedFile> {
        Ok(HashedFile {
            file: File::create(path)?,
            hasher: Sha256::new(),
            size: 0,
            path: path.to_path_buf(),
            digests: Arc::clone(digests),
        })
    }
}

impl Write for HashedFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        // Only what the file took: a short write leaves the rest for the caller to offer again.
        self.hasher.update(&buf[..n]);
        self.size += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Drop for HashedFile {
    fn drop(&mut self) {
        let digest = std::mem::take(&mut self.hasher).finish_hex();
        let path = std::mem::take(&mut self.path);
        self.digests.lock().insert(path, (digest, self.size));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_digest_is_the_written_bytes_sha256() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("t.csv");
        let digests = Digests::new();
        {
            let mut f = HashedFile::create(&path, &digests).expect("create");
            f.write_all(b"a").expect("write");
            f.write_all(b"bc").expect("write");
            assert_eq!(digests.get(&path), None, "not closed yet");
        }
        // The SHA-256 of "abc" (FIPS 180-2, appendix B.1).
        let abc = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
        assert_eq!(digests.get(&path), Some((abc.to_string(), 3)));
        assert_eq!(std::fs::read(&path).expect("read"), b"abc");
    }
}
