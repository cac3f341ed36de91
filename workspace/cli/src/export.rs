//! Trials written for other tools.

use std::path::Path;

use armbench_core::plan::Study;
use armbench_core::trial::TrialOutcome;

/// One `.mot` and one `.sto` per trial under `opensim/`, named by the trial id with `/` as `_`.
pub fn opensim(study: &Study, outcomes: &[TrialOutcome], dir: &Path) -> Result<(), String> {
    use std::io::Write;
    let dir = dir.join("opensim");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for o in outcomes {
        let Some(series) = &o.series else { continue };
        let name = study.trials[o.trial].id.replace('/', "_");
        for (ext, write) in [
            (
                "mot",
                armbench_core::opensim::write_mot as fn(&mut _, &str, &_) -> _,
            ),
            ("sto", armbench_core::opensim::write_sto),
        ] {
            let path = armbench_core::output::inside(&dir, Path::new(&format!("{name}.{ext}")))
                .map_err(|e| e.to_string())?;
            let fail = |e: std::io::Error| format!("{}: {e}", path.display());
            let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(fail)?);
            write(&mut out, &name, series)
                .and_then(|()| out.flush())
                .map_err(fail)?;
        }
    }
    Ok(())
}
