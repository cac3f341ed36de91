//! The provenance manifest every output folder holds (`manifest.json`), and its verification.
//!
//! It names everything the outputs were computed from, each file with its SHA-256 and size: the protocol (and
//! its resolved form), the device files, every capture file, every plugin library, and the host. It also
//! lists the outputs themselves, so `armbench verify` can say both whether the inputs are still what the report
//! was made from and whether the report is still the one that was made.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use crate::plan::Study;

use crate::fingerprint::{PluginPrint, sha256_file};
use crate::hashed_file::Digests;

pub const FILE: &str = "manifest.json";
/// Bumped when the manifest's fields change meaning.
pub const FORMAT: u32 = 1;

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileEntry {
    /// Absolute, so the manifest can be checked from anywhere; outputs are relative to the output folder.
    pub path: String,
    pub sha256: String,
    pub size: u64,
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputEntry {
    pub trial: String,
    pub path: String,
    pub sha256: String,
    pub size: u64,
}

#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TrialCounts {
    pub total: usize,
    pub recomputed: usize,
    pub from_cache: usize,
    pub failed: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: u32,
    pub armbench: String,
    /// The host's code identity, as the cache keys carry it.
    pub host: String,
    /// UTC, RFC 3339.
    pub created: String,
    pub command: Vec<String>,
    pub working_dir: String,
    pub protocol: FileEntry,
    pub device_files: Vec<FileEntry>,
    /// The protocol with every default filled in and every device file merged, as the run used it.
    pub resolved_protocol: Value,
    pub plugins: Vec<PluginPrint>,
    pub inputs: Vec<InputEntry>,
    pub trials: TrialCounts,
    /// A hash of everything the outputs depend on; a run that finds the same one has nothing to redo.
    pub outputs_key: String,
    pub outputs: Vec<FileEntry>,
}

#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct ManifestError {
    pub path: PathBuf,
    pub message: String,
}

/// The study as the run used it: every default filled in and every device file merged. Per-trial values are
/// in each trial's key; the capture files are in `inputs`.
pub fn resolved(study: &Study) -> Value {
    json!({
        "study": { "id": study.id, "title": study.title, "reference": study.reference },
        "subjects": study.subjects.iter().map(|s| json!({ "params": s.params, "defaulted": s.defaulted })).collect::<Vec<_>>(),
        "exercises": study.exercises.iter().map(|e| json!({
            "id": e.id, "name": e.name, "plugin": e.plugin, "movement": e.movement, "range_deg": e.range_deg,
            "lift_s": e.lift_s, "lower_s": e.lower_s, "config": e.config, "validity": e.validity,
        })).collect::<Vec<_>>(),
        "devices": study.devices.iter().map(|d| json!({
            "id": d.id, "name": d.name, "model": d.model, "config": d.config, "loads_kg": d.loads_kg,
            "file": d.file.as_ref().map(|(p, _)| absolute(p)),
        })).collect::<Vec<_>>(),
        "repetitions": { "performed": study.performed, "analysed": study.analysed },
        "validity": study.validity,
        "processing": crate::fingerprint::processing(study),
        "capture": crate::fingerprint::capture(study),
        "source": { "plugin": study.source_plugin },
        "report": {
            "title": study.report_title, "authors": study.authors,
            "reference_device": study.devices[study.reference_device].id,
            "inertia_loads_kg": study.inertia_loads_kg,
            "pdf": study.report_pdf, "samples_table": study.samples_table,
        },
        "trials": study.trials.len(),
    })
}

pub fn absolute(path: &Path) -> String {
    std::path::absolute(path)
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string()
}

pub fn file_entry(path: &Path) -> std::io::Result<FileEntry> {
    let (sha256, size) = sha256_file(path)?;
    Ok(FileEntry {
        path: absolute(path),
        sha256,
        size,
    })
}

/// Every file under `dir` but the manifest, relative to `dir`, sorted, with its hash.
pub fn list_outputs(dir: &Path) -> std::io::Result<Vec<FileEntry>> {
    list_outputs_known(dir, &Digests::default())
}

/// [`list_outputs`], taking the digest of a file hashed as it was written from `known` instead of reading it
/// again; a file whose size has changed since is read.
pub fn list_outputs_known(dir: &Path, known: &Digests) -> std::io::Result<Vec<FileEntry>> {
    fn walk(
        root: &Path,
        dir: &Path,
        known: &Digests,
        out: &mut Vec<FileEntry>,
    ) -> std::io::Result<()> {
        for entry in std::fs::read_dir(dir)? {
            let path = entry?.path();
            if path.is_dir() {
                walk(root, &path, known, out)?;
                continue;
            }
            let rel = path.strip_prefix(root).unwrap_or(&path);
            if rel == Path::new(FILE) {
                continue;
            }
            let on_disk = std::fs::metadata(&path)?.len();
            let (sha256, size) = match known.get(&path).transpose()? {
                Some((sha256, size)) if size == on_disk => (sha256, size),
                _ => sha256_file(&path)?,
            };
            out.push(FileEntry {
                path: rel.display().to_string(),
                sha256,
                size,
            });
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(dir, dir, known, &mut out)?;
    out.sort_by(|a, b| a.path.cmp(&b.path));
    Ok(out)
}

pub fn read(out_dir: &Path) -> Result<Manifest, ManifestError> {
    let path = out_dir.join(FILE);
    let fail = |message: String| ManifestError {
        path: path.clone(),
        message,
    };
    let bytes = std::fs::read(&path).map_err(|e| {
        fail(format!(
            "{e}; is this an armbench output folder (written by `armbench run`)?"
        ))
    })?;
    let manifest: Manifest = serde_json::from_slice(&bytes)
        .map_err(|e| fail(format!("not a manifest this armbench reads: {e}")))?;
    if manifest.format != FORMAT {
        return Err(fail(format!(
            "manifest format {}, this armbench reads {FORMAT}",
            manifest.format
        )));
    }
    Ok(manifest)
}

/// What became of one recorded file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum State {
    Same,
    Changed,
    Missing,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Check {
    /// `protocol`, `device file`, `input`, `plugin` or `output`.
    pub what: &'static str,
    pub path: String,
    pub state: State,
}

fn check(what: &'static str, path: &Path, shown: &str, sha256: &str) -> Check {
    let state = match sha256_file(path) {
        Ok((h, _)) if h == sha256 => State::Same,
        Ok(_) => State::Changed,
        Err(_) => State::Missing,
    };
    Check {
        what,
        path: shown.to_string(),
        state,
    }
}

/// Re-hashes everything the manifest names; outputs are looked for in `out_dir`. Output files that the
/// manifest does not list are reported as changed.
pub fn verify(manifest: &Manifest, out_dir: &Path) -> std::io::Result<Vec<Check>> {
    let mut checks = vec![check(
        "protocol",
        Path::new(&manifest.protocol.path),
        &manifest.protocol.path,
        &manifest.protocol.sha256,
    )];
    for f in &manifest.device_files {
        checks.push(check("device file", Path::new(&f.path), &f.path, &f.sha256));
    }
    for p in &manifest.plugins {
        checks.push(check("plugin", Path::new(&p.file), &p.file, &p.sha256));
    }
    for i in &manifest.inputs {
        checks.push(check("input", Path::new(&i.path), &i.path, &i.sha256));
    }
    for o in &manifest.outputs {
        checks.push(check("output", &out_dir.join(&o.path), &o.path, &o.sha256));
    }
    for extra in list_outputs(out_dir)? {
        if !manifest.outputs.iter().any(|o| o.path == extra.path) {
            checks.push(Check {
                what: "output",
                path: extra.path,
                state: State::Changed,
            });
        }
    }
    Ok(checks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verification_finds_changed_missing_and_extra_files() {
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("out");
        std::fs::create_dir_all(out.join("tables")).expect("mkdir");
        std::fs::write(out.join("report.pdf"), "pdf").expect("write");
        std::fs::write(out.join("tables/reps.csv"), "a,b\n").expect("write");
        let input = dir.path().join("trial.csv");
        std::fs::write(&input, "frames").expect("write");
        let protocol = dir.path().join("p.yaml");
        std::fs::write(&protocol, "armbench: 1").expect("write");
        let entry = |p: &Path| file_entry(p).expect("hash");
        let manifest = Manifest {
            format: FORMAT,
            armbench: "0".into(),
            host: "h".into(),
            created: "2026-12-12T00:00:00Z".into(),
            command: vec!["armbench".into()],
            working_dir: "/".into(),
            protocol: entry(&protocol),
            device_files: Vec::new(),
            resolved_protocol: Value::Null,
            plugins: Vec::new(),
            inputs: vec![InputEntry {
                trial: "s/e/d/1kg".into(),
                path: absolute(&input),
                sha256: entry(&input).sha256,
                size: 6,
            }],
            trials: TrialCounts::default(),
            outputs_key: String::new(),
            outputs: list_outputs(&out).expect("list"),
        };
        assert_eq!(
            manifest
                .outputs
                .iter()
                .map(|o| o.path.as_str())
                .collect::<Vec<_>>(),
            ["report.pdf", "tables/reps.csv"]
        );
        let all_same = verify(&manifest, &out).expect("verify");
        assert_eq!(all_same.len(), 4);
        assert!(all_same.iter().all(|c| c.state == State::Same));

        std::fs::write(&input, "frames, edited").expect("edit");
        std::fs::remove_file(out.join("tables/reps.csv")).expect("rm");
        std::fs::write(out.join("notes.txt"), "added").expect("add");
        let states: Vec<(&str, String, State)> = verify(&manifest, &out)
            .expect("verify")
            .into_iter()
            .map(|c| (c.what, c.path, c.state))
            .collect();
        assert!(states.contains(&("input", absolute(&input), State::Changed)));
        assert!(states.contains(&("output", "tables/reps.csv".into(), State::Missing)));
        assert!(states.contains(&("output", "notes.txt".into(), State::Changed)));
        assert!(states.contains(&("output", "report.pdf".into(), State::Same)));
    }
}
