//! The design analysis the paper is for: how the inertia a device adds compares with dumbbells, and which
//! settings make it emulate a given load. Every number comes from the model plugins, asked about static
//! postures that the exercise plugins describe; nothing here knows a device.

use armbench_plugin_api::host::LoadedPlugin;
use armbench_plugin_api::requests::{SettingReport, kinematic_columns, torque_columns};
use armbench_plugin_api::{AnglesRequest, Table, TorqueRequest};
use serde::Serialize;

use crate::plan::{Device, Exercise, Study, Subject};
use crate::study::StudyPlugins;

/// Postures per exercise at which the settings are fitted and the inertia read.
const POSTURES: usize = 91;

/// The inertia constraint of the paper's Sec. 3 for one condition: a device set to emulate `load_kg` should add
/// less inertia about the driven joint than a dumbbell of that mass.
#[derive(Clone, Debug, Serialize)]
pub struct ConstraintRow {
    pub subject: String,
    pub exercise: String,
    pub movement: String,
    pub joint: String,
    pub device: String,
    pub load_kg: f64,
    /// What the device adds to the bare arm's inertia about the driven joint, kg·m².
    pub device_inertia_kg_m2: f64,
    /// The same for the reference device (the dumbbell) at `load_kg`.
    pub reference_inertia_kg_m2: f64,
    /// `device < reference`.
    pub passes: bool,
    /// The reference mass whose inertia equals the device's, kg.
    pub break_even_kg: Option<f64>,
}

/// The reference device's inertia at one of the report's dumbbell masses (Fig. 7).
#[derive(Clone, Debug, Serialize)]
pub struct InertiaBar {
    pub subject: String,
    pub exercise: String,
    pub movement: String,
    pub joint: String,
    pub device: String,
    pub load_kg: f64,
    pub inertia_kg_m2: f64,
}

/// One device setting for one condition, as the model plugin reported it.
#[derive(Clone, Debug, Serialize)]
pub struct SettingRow {
    pub subject: String,
    pub exercise: String,
    pub movement: String,
    pub device: String,
    pub load_kg: f64,
    #[serde(flatten)]
    pub report: SettingReport,
}

/// What the printed equations change, for one condition: the static driven-joint torque at the top of the range
/// and the inertia the device adds, as corrected and as printed.
#[derive(Clone, Debug, Serialize)]
pub struct ErrataRow {
    pub subject: String,
    pub exercise: String,
    pub device: String,
    pub load_kg: f64,
    pub top_deg: f64,
    pub corrected_top_nm: f64,
    pub printed_top_nm: f64,
    pub corrected_inertia_kg_m2: f64,
    pub printed_inertia_kg_m2: f64,
}

/// What a model plugin said about its own formulation and geometry.
#[derive(Clone, Debug, Serialize)]
pub struct DeviceNote {
    pub device: String,
    pub exercise: String,
    pub formulation: Option<String>,
    pub geometry: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Design {
    pub reference_device: String,
    /// Reference inertias at every `report.inertia_loads_kg` mass, and every other device at each of its loads.
    pub inertia: Vec<InertiaBar>,
    pub constraints: Vec<ConstraintRow>,
    pub settings: Vec<SettingRow>,
    pub devices: Vec<DeviceNote>,
    /// For every device whose plugin offers `formulation: printed`.
    pub errata: Vec<ErrataRow>,
}

impl Design {
    /// A design with nothing in it, for a report whose analysis could not run.
    pub fn empty(reference_device: &str) -> Self {
        Design {
            reference_device: reference_device.to_string(),
            inertia: Vec::new(),
            constraints: Vec::new(),
            settings: Vec::new(),
            devices: Vec::new(),
            errata: Vec::new(),
        }
    }

    /// Settings whose fitted value lies outside what the hardware allows.
    pub fn infeasible(&self) -> impl Iterator<Item = &SettingRow> {
        self.settings.iter().filter(|s| !s.report.feasible)
    }
}

/// The static posture an exercise plugin gives for its movement across the target range.
struct Posture {
    kinematics: Table,
    driven_joint: String,
}

fn posture(study: &Study, exercise: &Exercise, plugin: &LoadedPlugin) -> Result<Posture, String> {
    let [lo, hi] = exercise.range_deg;
    let driving: Vec<f64> = (0..POSTURES)
        .map(|i| lo + (hi - lo) * i as f64 / (POSTURES - 1) as f64)
        .collect();
    let request = AnglesRequest {
        trial_id: format!("design/{}", exercise.id),
        movement: exercise.movement.clone(),
        rate_hz: study.rate_hz,
        nominal_deg: Some(driving),
    };
    let fail = |e: String| {
        format!(
            "exercise `{}`: plugin `{}` gave no static posture for design: {e}",
            exercise.id, plugin.name
        )
    };
    let reply = plugin
        .instantiate(&exercise.config)
        .and_then(|mut p| p.call(&request, &Table::new()))
        .map_err(|e| fail(e.to_string()))?;
    let column = |name: &str| {
        reply
            .get(name)
            .filter(|v| v.len() == POSTURES && v.iter().all(|x| x.is_finite()))
            .map(<[f64]>::to_vec)
            .ok_or_else(|| fail(format!("expected {POSTURES} finite values of `{name}`")))
    };
    let (u, f) = (column("theta_u")?, column("theta_f")?);
    let driven_joint = reply
        .meta
        .get("driven_joint")
        .and_then(|v| v.as_str())
        .filter(|j| ["shoulder", "elbow"].contains(j))
        .ok_or_else(|| fail("meta must name `driven_joint` (shoulder or elbow)".into()))?
        .to_string();
    let zeros = vec![0.0; POSTURES];
    let mut kinematics = Table::new();
    for (name, values) in kinematic_columns::ALL.iter().zip([
        u,
        zeros.clone(),
        zeros.clone(),
        f,
        zeros.clone(),
        zeros,
    ]) {
        kinematics.push(*name, values);
    }
    Ok(Posture {
        kinematics,
        driven_joint,
    })
}

/// What one model plugin says about one condition.
struct Answer {
    inertia: f64,
    /// The driven joint's static torque at the last posture, the top of the range.
    top_torque: f64,
    settings: Vec<SettingReport>,
    formulation: Option<String>,
    geometry: Option<String>,
}

fn ask(
    study: &Study,
    subject: &Subject,
    exercise: &Exercise,
    device: &Device,
    plugin: &LoadedPlugin,
    posture: &Posture,
    load_kg: f64,
) -> Result<Answer, String> {
    let request = TorqueRequest {
        trial_id: format!(
            "design/{}/{}/{}/{}",
            subject.params.id,
            exercise.id,
            device.id,
            crate::plan::format_load(load_kg)
        ),
        subject: subject.params.clone(),
        exercise_id: exercise.id.clone(),
        movement: exercise.movement.clone(),
        device_id: device.id.clone(),
        load_kg,
        driven_joint: posture.driven_joint.clone(),
        range_deg: exercise.range_deg,
        gravity: study.processing.gravity,
    };
    let fail = |e: String| format!("{}: {e}", request.trial_id);
    let reply = plugin
        .instantiate(&device.config)
        .and_then(|mut p| p.call(&request, &posture.kinematics))
        .map_err(|e| fail(e.to_string()))?;
    let inertia = reply
        .get(torque_columns::INERTIA_DEVICE)
        .and_then(|v| v.get(POSTURES / 2).copied())
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            fail(format!(
                "plugin `{}` gave no finite `{}` column",
                plugin.name,
                torque_columns::INERTIA_DEVICE
            ))
        })?;
    let driven = if posture.driven_joint == "elbow" {
        torque_columns::ELBOW
    } else {
        torque_columns::SHOULDER
    };
    let top_torque = reply
        .get(driven)
        .and_then(|v| v.last().copied())
        .unwrap_or(f64::NAN);
    let settings = match reply.meta.get("settings") {
        None | Some(serde_json::Value::Null) => Vec::new(),
        Some(v) => serde_json::from_value(v.clone()).map_err(|e| {
            fail(format!(
                "plugin `{}` reported malformed `settings`: {e}",
                plugin.name
            ))
        })?,
    };
    let text = |key: &str| {
        reply
            .meta
            .get(key)
            .and_then(|v| v.as_str())
            .map(str::to_string)
    };
    Ok(Answer {
        inertia,
        top_torque,
        settings,
        formulation: text("formulation"),
        geometry: text("geometry"),
    })
}

/// The reference mass at which the reference inertia equals `target`, from a straight line through the
/// reference inertias (exact for a point-mass dumbbell, whose inertia grows linearly with its mass).
fn break_even(points: &[(f64, f64)], target: f64) -> Option<f64> {
    // A device that adds no inertia matches no dumbbell at all.
    if target <= 0.0 {
        return None;
    }
    let (first, last) = (points.first()?, points.last()?);
    let slope = if last.0 > first.0 {
        (last.1 - first.1) / (last.0 - first.0)
    } else if first.0 > 0.0 {
        first.1 / first.0
    } else {
        return None;
    };
    let intercept = first.1 - slope * first.0;
    (slope > 0.0).then(|| (target - intercept) / slope)
}

/// Asks every model plugin of the study about every subject × exercise at its loads, statically.
pub fn analyse(study: &Study, plugins: &StudyPlugins) -> Result<Design, String> {
    let reference = &study.devices[study.reference_device];
    let reference_plugin = plugins.models[study.reference_device];
    let mut mass_points: Vec<f64> = study.inertia_loads_kg.clone();
    mass_points.sort_by(f64::total_cmp);
    let mut design = Design {
        reference_device: reference.id.clone(),
        inertia: Vec::new(),
        constraints: Vec::new(),
        settings: Vec::new(),
        devices: Vec::new(),
        errata: Vec::new(),
    };
    // The same devices with the paper's equations as printed, where their plugins offer them.
    let printed: Vec<Option<Device>> = study
        .devices
        .iter()
        .zip(&plugins.models)
        .map(|(d, p)| {
            let mut device = d.clone();
            if let serde_json::Value::Object(config) = &mut device.config {
                config.insert("formulation".into(), "printed".into());
            }
            p.instantiate(&device.config).ok().map(|_| device)
        })
        .collect();
    for (ei, exercise) in study.exercises.iter().enumerate() {
        let posture = posture(study, exercise, plugins.exercises[ei])?;
        for subject in &study.subjects {
            let bar = |device: &Device, load_kg: f64, inertia_kg_m2: f64| InertiaBar {
                subject: subject.params.id.clone(),
                exercise: exercise.id.clone(),
                movement: exercise.movement.clone(),
                joint: posture.driven_joint.clone(),
                device: device.id.clone(),
                load_kg,
                inertia_kg_m2,
            };
            let mut reference_points = Vec::new();
            for &m in &mass_points {
                let a = ask(
                    study,
                    subject,
                    exercise,
                    reference,
                    reference_plugin,
                    &posture,
                    m,
                )?;
                reference_points.push((m, a.inertia));
                design.inertia.push(bar(reference, m, a.inertia));
            }
            for (di, device) in study.devices.iter().enumerate() {
                let is_reference = di == study.reference_device;
                for &load in &device.loads_kg {
                    let a = ask(
                        study,
                        subject,
                        exercise,
                        device,
                        plugins.models[di],
                        &posture,
                        load,
                    )?;
                    // A printed-only failure must not hide the corrected answers.
                    if let Some(b) = printed[di].as_ref().and_then(|p| {
                        ask(
                            study,
                            subject,
                            exercise,
                            p,
                            plugins.models[di],
                            &posture,
                            load,
                        )
                        .ok()
                    }) {
                        design.errata.push(ErrataRow {
                            subject: subject.params.id.clone(),
                            exercise: exercise.id.clone(),
                            device: device.id.clone(),
                            load_kg: load,
                            top_deg: exercise.range_deg[1],
                            corrected_top_nm: a.top_torque,
                            printed_top_nm: b.top_torque,
                            corrected_inertia_kg_m2: a.inertia,
                            printed_inertia_kg_m2: b.inertia,
                        });
                    }
                    if !design
                        .devices
                        .iter()
                        .any(|d| d.device == device.id && d.geometry == a.geometry)
                    {
                        design.devices.push(DeviceNote {
                            device: device.id.clone(),
                            exercise: exercise.id.clone(),
                            formulation: a.formulation.clone(),
                            geometry: a.geometry.clone(),
                        });
                    }
                    for report in a.settings {
                        design.settings.push(SettingRow {
                            subject: subject.params.id.clone(),
                            exercise: exercise.id.clone(),
                            movement: exercise.movement.clone(),
                            device: device.id.clone(),
                            load_kg: load,
                            report,
                        });
                    }
                    if is_reference {
                        continue;
                    }
                    design.inertia.push(bar(device, load, a.inertia));
                    let r = ask(
                        study,
                        subject,
                        exercise,
                        reference,
                        reference_plugin,
                        &posture,
                        load,
                    )?;
                    design.constraints.push(ConstraintRow {
                        subject: subject.params.id.clone(),
                        exercise: exercise.id.clone(),
                        movement: exercise.movement.clone(),
                        joint: posture.driven_joint.clone(),
                        device: device.id.clone(),
                        load_kg: load,
                        device_inertia_kg_m2: a.inertia,
                        reference_inertia_kg_m2: r.inertia,
                        passes: a.inertia < r.inertia,
                        break_even_kg: break_even(&reference_points, a.inertia),
                    });
                }
            }
        }
    }
    Ok(design)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn break_even_of_a_point_mass_is_the_inertia_ratio() {
        // Fig. 7, male abd-add: 510,275 kg·mm² against 399,424 kg·mm² per kg gives 1.2775 kg.
        let per_kg = 0.399_424;
        let points = [(1.0, per_kg), (3.0, 3.0 * per_kg), (5.0, 5.0 * per_kg)];
        let m = break_even(&points, 0.510_275).expect("slope");
        assert!((m - 1.2775).abs() < 1e-4, "{m}");
        assert!((break_even(&points[..1], 0.510_275).expect("slope") - m).abs() < 1e-12);
    }

    #[test]
    fn break_even_accounts_for_a_dumbbells_own_inertia() {
        // I(m) = 0.01 + 0.4 m: the exo's 0.21 is matched at 0.5 kg.
        let points = [(1.0, 0.41), (5.0, 2.01)];
        let m = break_even(&points, 0.21).expect("slope");
        assert!((m - 0.5).abs() < 1e-12, "{m}");
        assert_eq!(break_even(&[], 0.2), None);
        assert_eq!(break_even(&points, 0.0), None, "a massless band");
    }
}
