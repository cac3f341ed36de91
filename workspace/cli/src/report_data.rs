//! Gathers what the report shows from the plan, the plugins and the polars tables.

use armbench_core::plan::Study;
use armbench_core::protocol::Cutoff;
use armbench_core::study::StudyPlugins;
use armbench_core::tables::StudyTables;
use armbench_core::trial::TrialOutcome;
use armbench_plugin_api::SegmentParams;
use armbench_report::*;

fn segment(p: &SegmentParams) -> SegmentRow {
    SegmentRow {
        length_mm: p.length_m * 1000.0,
        mass_kg: p.mass_kg,
        com_ratio: p.com_ratio,
        gyration_ratio: p.gyration_ratio,
        inertia_kg_m2: p.inertia(),
    }
}

fn mean_sd(mean: f64, sd: f64) -> MeanSd {
    MeanSd {
        mean,
        sd: sd.is_finite().then_some(sd),
    }
}

fn cutoff_words(study: &Study, outcomes: &[TrialOutcome]) -> String {
    match study.processing.cutoff {
        Cutoff::Hz(fc) => format!("{fc} Hz, set in the protocol"),
        Cutoff::Auto => {
            let (lo, hi) = outcomes
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), o| {
                    (lo.min(o.cutoff_hz), hi.max(o.cutoff_hz))
                });
            format!(
                "chosen per trial by Winter's residual analysis, {lo:.2}–{hi:.2} Hz (see the summary table)"
            )
        }
    }
}

type Figures = Vec<(String, String)>;

pub fn build(
    study: &Study,
    plugins: &StudyPlugins,
    outcomes: &[TrialOutcome],
    tables: &StudyTables,
) -> Result<(ReportData, Figures), String> {
    let rows = tables.summary_rows().map_err(|e| e.to_string())?;
    let summary: Vec<SummaryEntry> = rows
        .iter()
        .map(|r| {
            let v = r.values;
            let exercise = study
                .exercises
                .iter()
                .find(|e| e.id == r.exercise)
                .map_or(r.exercise.clone(), |e| e.name.clone());
            SummaryEntry {
                subject: r.subject.clone(),
                exercise,
                device: r.device.clone(),
                load_kg: v[0],
                joint: r.joint.clone(),
                n_used: v[1] as usize,
                peak_torque: mean_sd(v[2], v[3]),
                mean_torque: mean_sd(v[4], v[5]),
                range_deg: mean_sd(v[6], v[7]),
                peak_velocity_deg_s: mean_sd(v[8], v[9]),
                inertial_share: v[10],
                inertia_eff_kg_m2: v[11],
                cutoff_hz: v[12],
                recovery_rms_pct: v[13].is_finite().then_some(v[13]),
            }
        })
        .collect();

    let mut figures = Vec::new();
    let mut figure_entries = Vec::new();
    for exercise in &study.exercises {
        for device in &study.devices {
            let mut panels = Vec::new();
            let mut joint = "shoulder".to_string();
            for subject in &study.subjects {
                let mut series = Vec::new();
                for &load in &device.loads_kg {
                    let c = tables
                        .curve(&subject.params.id, &exercise.id, &device.id, load)
                        .map_err(|e| e.to_string())?;
                    if c.percent.is_empty() {
                        continue;
                    }
                    series.push(CurveSeries {
                        label: format!("{load} kg"),
                        percent: c.percent,
                        mean: c.torque_mean,
                        sd: c.torque_sd,
                        inertial: c.inertial_mean,
                    });
                }
                if let Some(o) = outcomes.iter().find(|o| {
                    let t = &study.trials[o.trial];
                    t.exercise
                        == study
                            .exercises
                            .iter()
                            .position(|e| e.id == exercise.id)
                            .unwrap_or(usize::MAX)
                }) {
                    joint = o.driven_joint.clone();
                }
                panels.push(TorquePanel {
                    title: if subject.params.id == subject.params.sex {
                        format!("Subject: {}", subject.params.id)
                    } else {
                        format!("Subject: {} ({})", subject.params.id, subject.params.sex)
                    },
                    y_label: format!("{}{} torque (N·m)", joint[..1].to_uppercase(), &joint[1..]),
                    series,
                });
            }
            let name = format!("torque-{}-{}", exercise.id, device.id);
            let svg = torque_figure(&panels).map_err(|e| format!("figure {name}: {e}"))?;
            figure_entries.push(FigureEntry {
                file: format!("figures/{name}.svg"),
                caption: format!(
                    "{}, {}: {} torque over the repetition, mean ± SD of the used reps at each load; dashed, its inertial part.",
                    exercise.name, device.name, joint
                ),
            });
            figures.push((name, svg));
        }
    }

    let selection = outcomes
        .iter()
        .map(|o| SelectionEntry {
            trial: study.trials[o.trial].id.clone(),
            found: o.reps.len(),
            used: o
                .reps
                .iter()
                .filter(|r| r.judged.used)
                .map(|r| r.number)
                .collect(),
            rejected: o
                .reps
                .iter()
                .filter(|r| !r.judged.valid())
                .map(|r| format!("rep {}: {}", r.number, r.judged.reasons.join(", ")))
                .collect(),
        })
        .collect();

    let errors: Vec<(f64, &str)> = outcomes
        .iter()
        .filter_map(|o| {
            o.recovery_error
                .map(|e| (100.0 * e, study.trials[o.trial].id.as_str()))
        })
        .collect();
    let worst = errors.iter().copied().max_by(|a, b| a.0.total_cmp(&b.0));
    let recovery = Recovery {
        mean_pct: (!errors.is_empty())
            .then(|| errors.iter().map(|e| e.0).sum::<f64>() / errors.len() as f64),
        max_pct: worst.map(|w| w.0),
        worst_trial: worst.map(|w| w.1.to_string()),
    };

    let mut findings = Vec::new();
    if let Some(m) = summary
        .iter()
        .max_by(|a, b| a.inertial_share.total_cmp(&b.inertial_share))
    {
        let verdict = if m.inertial_share > 0.25 {
            "at this tempo the inertial part is far from negligible"
        } else {
            "at this tempo the torques are mostly gravitational"
        };
        findings.push(format!(
            "The peak inertial torque reaches {:.1} % of the peak total torque ({}, {}, {} kg): {verdict}.",
            100.0 * m.inertial_share,
            m.subject,
            m.exercise,
            m.load_kg
        ));
    }
    for subject in &study.subjects {
        for exercise in &study.exercises {
            let at: Vec<&SummaryEntry> = summary
                .iter()
                .filter(|s| s.subject == subject.params.id && s.exercise == exercise.name)
                .collect();
            if let (Some(lo), Some(hi)) = (at.first(), at.last())
                && at.len() > 1
            {
                {
                    findings.push(format!(
                        "{} {}: peak {} torque {:.2} N·m at {} kg and {:.2} N·m at {} kg.",
                        subject.params.id,
                        exercise.name,
                        lo.joint,
                        lo.peak_torque.mean,
                        lo.load_kg,
                        hi.peak_torque.mean,
                        hi.load_kg
                    ));
                }
            }
        }
    }

    let mut plugin_entries = Vec::new();
    for p in std::iter::once(plugins.source)
        .chain(plugins.exercises.iter().copied())
        .chain(plugins.models.iter().copied())
    {
        if !plugin_entries
            .iter()
            .any(|e: &PluginEntry| e.name == p.name && e.kind == p.kind.as_str())
        {
            plugin_entries.push(PluginEntry {
                kind: p.kind.as_str().into(),
                name: p.name.clone(),
                version: p.version.clone(),
                abi: p.abi_version,
                file: p
                    .path
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            });
        }
    }

    let data = ReportData {
        title: study.report_title.clone(),
        authors: study.authors.clone(),
        study: StudyInfo {
            id: study.id.clone(),
            title: study.title.clone(),
            description: study.description.clone(),
            reference: study.reference.clone(),
            trials: study.trials.len(),
        },
        provenance: Provenance {
            armbench_version: armbench_core::VERSION.into(),
            protocol_file: study.file.display().to_string(),
            protocol_sha256: study.protocol_sha256.clone(),
            date: crate::date::today(),
            plugins: plugin_entries,
        },
        subjects: study
            .subjects
            .iter()
            .map(|s| SubjectRow {
                id: s.params.id.clone(),
                sex: s.params.sex.clone(),
                body_mass_kg: s.params.body_mass_kg,
                upper_arm: segment(&s.params.upper_arm),
                forearm: segment(&s.params.forearm),
                defaulted: s.defaulted.clone(),
            })
            .collect(),
        methods: Methods {
            rate_hz: study.rate_hz,
            markers: study.markers.clone(),
            filter_order: study.processing.filter_order,
            cutoff: cutoff_words(study, outcomes),
            max_gap_s: study.validity.max_gap_s,
            min_range_fraction: study.validity.min_range_fraction,
            lift_s: study.validity.lift_s,
            lower_s: study.validity.lower_s,
            performed: study.performed,
            analysed: study.analysed,
            normalise_points: study.processing.normalise_points,
            gravity: study.processing.gravity,
            exercises: study
                .exercises
                .iter()
                .map(|e| ExerciseRow {
                    id: e.id.clone(),
                    name: e.name.clone(),
                    movement: e.movement.clone(),
                    range_deg: e.range_deg,
                    lift_s: e.lift_s,
                    lower_s: e.lower_s,
                })
                .collect(),
            devices: study
                .devices
                .iter()
                .map(|d| DeviceRow {
                    id: d.id.clone(),
                    name: d.name.clone(),
                    model: d.model.clone(),
                    loads_kg: d.loads_kg.clone(),
                })
                .collect(),
        },
        summary,
        selection,
        figures: figure_entries,
        recovery,
        findings,
    };
    Ok((data, figures))
}
