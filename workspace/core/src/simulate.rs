//! `armbench simulate`: every trial's capture written as a Nexus CSV file, with a trials table that a protocol
//! can name (`source.plugin: vicon-csv`, `source.trials_table: trials.csv`) to run the same study from files.

use std::io::Write;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::nexus_csv::{self, Trajectories};
use crate::plan::Study;
use crate::study::StudyPlugins;
use crate::trial;

/// The file of one trial, relative to the output folder.
pub fn trial_file(study: &Study, index: usize) -> PathBuf {
    let t = &study.trials[index];
    let mut name = format!(
        "{}-{}-{}",
        study.trial_exercise(t).id,
        study.trial_device(t).id,
        crate::plan::format_load(t.load_kg)
    );
    if let Some(s) = &t.session {
        name = format!("{name}-{s}");
    }
    Path::new(&study.trial_subject(t).params.id).join(format!("{name}.csv"))
}

/// Writes every trial's capture and `trials.csv` into `dir` (which must exist). Returns the number of files.
pub fn write(study: &Study, plugins: &StudyPlugins, dir: &Path) -> Result<usize, String> {
    (0..study.trials.len())
        .into_par_iter()
        .map(|i| {
            let captured = trial::capture(study, i, plugins.source).map_err(|e| e.to_string())?;
            let markers: Vec<(&str, [&[f64]; 3])> = captured
                .columns
                .iter()
                .filter_map(|(name, _)| name.strip_suffix(".x"))
                .filter(|label| !label.starts_with("truth") && !label.contains('/'))
                .filter_map(|label| {
                    let axis = |a: &str| captured.get(&format!("{label}.{a}"));
                    Some((label, [axis("x")?, axis("y")?, axis("z")?]))
                })
                .collect();
            let t = &study.trials[i];
            let path =
                crate::output::inside(dir, &trial_file(study, i)).map_err(|e| e.to_string())?;
            let fail = |e: std::io::Error| format!("{}: {e}", path.display());
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).map_err(fail)?;
            }
            let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(fail)?);
            nexus_csv::write(
                &mut out,
                &Trajectories {
                    rate_hz: study.rate_hz,
                    subject: Some(&study.trial_subject(t).params.id),
                    markers,
                },
            )
            .and_then(|()| out.flush())
            .map_err(fail)
        })
        .collect::<Result<Vec<()>, String>>()?;
    let table = dir.join("trials.csv");
    let mut text = String::from("file,subject,exercise,device,load_kg,session\n");
    for (i, t) in study.trials.iter().enumerate() {
        text.push_str(&format!(
            "{},{},{},{},{},{}\n",
            trial_file(study, i).display(),
            study.trial_subject(t).params.id,
            study.trial_exercise(t).id,
            study.trial_device(t).id,
            t.load_kg,
            t.session.as_deref().unwrap_or_default()
        ));
    }
    std::fs::write(&table, text).map_err(|e| format!("{}: {e}", table.display()))?;
    Ok(study.trials.len())
}
