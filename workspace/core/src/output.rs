//! Atomic output folders: everything is written into a hidden staging folder beside the target, and the
//! target appears only when the whole run succeeded. A failed run leaves no folder behind.

use std::path::{Path, PathBuf};

/// File that marks a folder as armbench's own, so a rerun may replace it.
pub const MARKER: &str = ".armbench-output";

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path}: {message}")]
    Io { path: PathBuf, message: String },
    #[error(
        "{0}: exists and is not an armbench output folder (no {MARKER} file); choose another --out"
    )]
    Foreign(PathBuf),
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> OutputError + '_ {
    move |e| OutputError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// `dir` joined with `rel`, refused when `rel` could leave `dir`: an absolute path, `..`, or a root or prefix.
/// Output names are built from ids and sessions that are already checked; this keeps it so if one slips through.
pub fn inside(dir: &Path, rel: &Path) -> Result<PathBuf, OutputError> {
    use std::path::Component;
    if rel.as_os_str().is_empty() || !rel.components().all(|c| matches!(c, Component::Normal(_))) {
        return Err(OutputError::Io {
            path: rel.to_path_buf(),
            message: format!(
                "refused: an output file must stay inside {}, and this path would leave it",
                dir.display()
            ),
        });
    }
    Ok(dir.join(rel))
}

pub struct Staged {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl Staged {
    pub fn new(target: &Path) -> Result<Self, OutputError> {
        if target.exists() && !target.join(MARKER).exists() {
            let empty = std::fs::read_dir(target)
                .map_err(io(target))?
                .next()
                .is_none();
            if !empty {
                return Err(OutputError::Foreign(target.to_path_buf()));
            }
        }
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(parent).map_err(io(parent))?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(io(&staging))?;
        }
        std::fs::create_dir_all(&staging).map_err(io(&staging))?;
        std::fs::write(staging.join(MARKER), "written by armbench\n").map_err(io(&staging))?;
        Ok(Staged {
            target: target.to_path_buf(),
            staging,
            committed: false,
        })
    }

    pub fn dir(&self) -> &Path {
        &self.staging
    }

    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Replaces the target with the staged folder.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        if self.target.exists() {
            std::fs::remove_dir_all(&self.target).map_err(io(&self.target))?;
        }
        std::fs::rename(&self.staging, &self.target).map_err(io(&self.target))?;
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_names_cannot_leave_their_folder() {
        let dir = Path::new("/tmp/out");
        assert_eq!(
            inside(dir, Path::new("male/curl.csv")).ok(),
            Some(PathBuf::from("/tmp/out/male/curl.csv"))
        );
        for bad in ["../x.csv", "/etc/passwd", "a/../../b", ""] {
            assert!(inside(dir, Path::new(bad)).is_err(), "{bad}");
        }
    }

    #[test]
    fn nothing_appears_unless_committed_and_foreign_folders_are_kept() {
        let root = tempfile::tempdir().expect("tempdir");
        let target = root.path().join("out");
        {
            let staged = Staged::new(&target).expect("stage");
            std::fs::write(staged.dir().join("a.txt"), "x").expect("write");
        }
        assert!(!target.exists());
        assert_eq!(std::fs::read_dir(root.path()).expect("list").count(), 0);
        let staged = Staged::new(&target).expect("stage");
        std::fs::write(staged.dir().join("a.txt"), "x").expect("write");
        staged.commit().expect("commit");
        assert!(target.join("a.txt").exists());
        Staged::new(&target).expect("an armbench folder may be replaced");
        let foreign = root.path().join("mine");
        std::fs::create_dir(&foreign).expect("mkdir");
        std::fs::write(foreign.join("thesis.tex"), "precious").expect("write");
        assert!(matches!(
            Staged::new(&foreign),
            Err(OutputError::Foreign(_))
        ));
    }
}
