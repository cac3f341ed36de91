//! What a source plugin reads from one capture file, without a protocol: the first thing a researcher asks of a
//! file from another lab.

use std::path::Path;

use armbench_plugin_api::host::LoadedPlugin;
use armbench_plugin_api::requests::source_meta;
use armbench_plugin_api::{CaptureRequest, SegmentParams, SubjectParams, Table};

/// The source plugin a file's extension suggests: `.csv` → `vicon-csv`, `.c3d` → `c3d`.
pub fn plugin_for(file: &Path) -> Option<&'static str> {
    match file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("csv") => Some("vicon-csv"),
        Some("c3d") => Some("c3d"),
        _ => None,
    }
}

/// Asks the plugin to describe the file. The request's subject and movement are placeholders: a reader ignores them.
pub fn inspect(plugin: &LoadedPlugin, file: &Path) -> Result<serde_json::Value, String> {
    let segment = SegmentParams {
        length_m: 0.3,
        mass_kg: 1.0,
        com_ratio: 0.5,
        gyration_ratio: 0.3,
    };
    let request = CaptureRequest {
        trial_id: format!("inspect {}", file.display()),
        subject: SubjectParams {
            id: String::new(),
            sex: String::new(),
            body_mass_kg: 70.0,
            upper_arm: segment.clone(),
            forearm: segment,
        },
        exercise_id: String::new(),
        movement: String::new(),
        device_id: String::new(),
        load_kg: 0.0,
        range_deg: [0.0, 90.0],
        lift_s: 1.0,
        lower_s: 1.0,
        repetitions: 0,
        rate_hz: 0.0,
        markers: Vec::new(),
        seed: 0,
        file: Some(file.display().to_string()),
        inspect: true,
    };
    let reply = plugin
        .instantiate(&serde_json::json!({}))
        .and_then(|mut p| p.call(&request, &Table::new()))
        .map_err(|e| e.to_string())?;
    if reply.meta.get(source_meta::SECTIONS).is_none() {
        return Err(format!(
            "plugin `{}` did not describe the file (no `{}` in its reply)",
            plugin.name,
            source_meta::SECTIONS
        ));
    }
    let mut meta = reply.meta;
    if let serde_json::Value::Object(m) = &mut meta {
        m.insert("file".into(), file.display().to_string().into());
        m.insert("plugin".into(), plugin.name.clone().into());
    }
    Ok(meta)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_picks_the_reader() {
        assert_eq!(plugin_for(Path::new("a/trial.CSV")), Some("vicon-csv"));
        assert_eq!(plugin_for(Path::new("trial.c3d")), Some("c3d"));
        assert_eq!(plugin_for(Path::new("trial.trc")), None);
    }
}
