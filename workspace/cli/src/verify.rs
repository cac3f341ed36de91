//! `armbench verify OUT`: re-hashes what an output folder's manifest names and says whether the report still
//! matches its inputs.

use std::path::Path;
use std::process::ExitCode;

use armbench_core::manifest::{self, State};

use crate::commands::FAILED;
use crate::diagnostics;

pub fn verify(out: &Path) -> Result<(), ExitCode> {
    let manifest = manifest::read(out).map_err(|e| {
        diagnostics::plain(e);
        ExitCode::from(FAILED)
    })?;
    let checks = manifest::verify(&manifest, out).map_err(|e| {
        diagnostics::plain(format!("{}: {e}", out.display()));
        ExitCode::from(FAILED)
    })?;
    let kinds = ["protocol", "device file", "plugin", "input", "output"];
    let mut counted = Vec::new();
    for kind in kinds {
        let n = checks.iter().filter(|c| c.what == kind).count();
        if n > 0 {
            counted.push(format!("{n} {kind}{}", if n == 1 { "" } else { "s" }));
        }
    }
    let bad: Vec<_> = checks.iter().filter(|c| c.state != State::Same).collect();
    if manifest.host != armbench_core::fingerprint::host_id() {
        errln!(
            "note: the outputs were made by {}; this is {}",
            manifest.host,
            armbench_core::fingerprint::host_id()
        );
    }
    if bad.is_empty() {
        outln!(
            "{}: matches its manifest ({}): {} re-hashed, none changed",
            out.display(),
            manifest.created,
            counted.join(", ")
        );
        return Ok(());
    }
    for c in &bad {
        let word = match c.state {
            State::Changed
                if c.what == "output" && !manifest.outputs.iter().any(|o| o.path == c.path) =>
            {
                "not in the manifest"
            }
            State::Changed => "changed",
            State::Missing => "missing",
            State::Same => "same",
        };
        outln!("{:<11}  {:<19}  {}", c.what, word, c.path);
    }
    diagnostics::plain(format!(
        "{}: {} of {} files differ from the manifest of {}; rerun `armbench run` to bring the report up to date",
        out.display(),
        bad.len(),
        checks.len(),
        manifest.created
    ));
    Err(ExitCode::from(FAILED))
}
