//! Gathers what the report shows from the plan, the plugins and the polars tables.

use armbench_core::design::Design;
use armbench_core::plan::Study;
use armbench_core::protocol::Cutoff;
use armbench_core::study::StudyPlugins;
use armbench_core::tables::{Condition, StudyTables};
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

/// Point by point, the mean of the rows and their sample SD (NaN for a single row).
fn mean_and_sd_across(rows: &[&Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let points = rows.iter().map(|r| r.len()).min().unwrap_or(0);
    let n = rows.len() as f64;
    (0..points)
        .map(|q| {
            let m = rows.iter().map(|r| r[q]).sum::<f64>() / n;
            let v = rows.iter().map(|r| (r[q] - m).powi(2)).sum::<f64>() / (n - 1.0);
            (m, v.sqrt())
        })
        .unzip()
}

/// Fig. 6: one figure per exercise; the total torque above and its inertial part below, a column per subject (or
/// one across them all above four subjects),
/// colour per load and a line style per device, the reference solid.
fn torque_figures(
    study: &Study,
    outcomes: &[TrialOutcome],
    tables: &StudyTables,
) -> Result<(Figures, Vec<FigureEntry>), String> {
    let mut loads: Vec<f64> = study
        .devices
        .iter()
        .flat_map(|d| d.loads_kg.iter().copied())
        .collect();
    loads.sort_by(f64::total_cmp);
    loads.dedup();
    let reference = &study.devices[study.reference_device];
    let mut devices: Vec<&armbench_core::plan::Device> = vec![reference];
    devices.extend(
        study
            .devices
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != study.reference_device)
            .map(|(_, d)| d),
    );
    let sessions = study.sessions();
    let mut figures = Vec::new();
    let mut entries = Vec::new();
    for (ei, exercise) in study.exercises.iter().enumerate() {
        let joint = outcomes
            .iter()
            .find(|o| study.trials[o.trial].exercise == ei)
            .map_or("shoulder".to_string(), |o| o.driven_joint.clone());
        let joint_title = format!("{}{}", joint[..1].to_uppercase(), &joint[1..]);
        let mut totals = Vec::new();
        let mut inertials = Vec::new();
        // A column per subject, or for a cohort one column of all subjects: mean ± SD across the subjects'
        // mean curves (a column each would be unreadable).
        let cohort = study.subjects.len() > crate::report_spm::FEW_SUBJECTS;
        let mut averaged = (usize::MAX, 0usize);
        let groups: Vec<Vec<&armbench_core::plan::Subject>> = if cohort {
            vec![study.subjects.iter().collect()]
        } else {
            study.subjects.iter().map(|s| vec![s]).collect()
        };
        for group in &groups {
            let (mut total, mut inertial) = (Vec::new(), Vec::new());
            for (di, device) in devices.iter().enumerate() {
                for (&load, session) in device
                    .loads_kg
                    .iter()
                    .flat_map(|l| sessions.iter().map(move |s| (l, s)))
                {
                    let curves: Vec<_> = group
                        .iter()
                        .map(|subject| {
                            tables.curve(&Condition::new(
                                &subject.params.id,
                                &exercise.id,
                                &device.id,
                                load,
                                session,
                            ))
                        })
                        .filter(|c| !c.percent.is_empty())
                        .collect();
                    let Some(first) = curves.first() else {
                        continue;
                    };
                    averaged = (averaged.0.min(curves.len()), averaged.1.max(curves.len()));
                    let when = if session.is_empty() {
                        String::new()
                    } else {
                        format!(", {session}")
                    };
                    let series = |mean: Vec<f64>, sd: Vec<f64>| CurveSeries {
                        label: format!("{} {load} kg{when}", device.name),
                        percent: first.percent.clone(),
                        mean,
                        sd,
                        colour: loads.iter().position(|l| *l == load).unwrap_or(0)
                            + loads.len() * sessions.iter().position(|x| x == session).unwrap_or(0),
                        style: di,
                        band: None,
                    };
                    if cohort {
                        let across = |pick: &dyn Fn(&armbench_core::tables::Curve) -> &Vec<f64>| {
                            let rows: Vec<&Vec<f64>> = curves.iter().map(pick).collect();
                            mean_and_sd_across(&rows)
                        };
                        let (m, sd) = across(&|c| &c.torque_mean);
                        total.push(series(m, sd));
                        let (m, sd) = across(&|c| &c.inertial_mean);
                        inertial.push(series(m, sd));
                    } else {
                        total.push(series(first.torque_mean.clone(), first.torque_sd.clone()));
                        inertial.push(series(
                            first.inertial_mean.clone(),
                            first.inertial_sd.clone(),
                        ));
                    }
                }
            }
            let who = if cohort {
                format!("all {} subjects", group.len())
            } else {
                let p = &group[0].params;
                if p.id == p.sex {
                    p.id.clone()
                } else {
                    format!("{} ({})", p.id, p.sex)
                }
            };
            totals.push(TorquePanel {
                title: format!("{who}: total"),
                y_label: format!("{joint_title} torque (N·m)"),
                series: total,
            });
            inertials.push(TorquePanel {
                title: format!("{who}: inertial part"),
                y_label: format!("Inertial {joint} torque (N·m)"),
                series: inertial,
            });
        }
        let columns = totals.len();
        totals.extend(inertials);
        let name = format!("fig6-torque-{}", exercise.id);
        let svg = torque_figure(&totals, columns).map_err(|e| format!("figure {name}: {e}"))?;
        let styles = if devices.len() > 1 {
            format!(
                "; {}; colour per load",
                devices
                    .iter()
                    .enumerate()
                    .map(|(i, d)| format!("{} {}", d.name, style_name(i)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        } else {
            String::new()
        };
        entries.push(FigureEntry {
            section: "results".into(),
            file: armbench_report::figure_file(&name),
            width_pct: (50 * columns as u32).clamp(50, 100),
            caption: format!(
                "{}: {joint} torque over the repetition (top) and its inertial part (bottom), {}{styles} (the paper's Fig. 6).",
                exercise.name,
                if cohort {
                    let n = if averaged.0 == averaged.1 {
                        averaged.1.to_string()
                    } else {
                        format!("{}–{}", averaged.0, averaged.1)
                    };
                    format!("mean ± SD across the subjects' mean curves of their used reps (n = {n} subjects)")
                } else {
                    "mean ± SD of the used reps".into()
                }
            ),
        });
        figures.push((name, svg));
    }
    Ok((figures, entries))
}

pub fn build(
    study: &Study,
    plugins: &StudyPlugins,
    outcomes: &[TrialOutcome],
    tables: &StudyTables,
    design: &Design,
    failures: Vec<FailureEntry>,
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
                session: r.session.clone(),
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

    let (figures, figure_entries) = torque_figures(study, outcomes, tables)?;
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
            "The peak inertial torque reaches {:.1} % of the peak total torque ({}, {}, {}, {} kg): {verdict}.",
            100.0 * m.inertial_share,
            m.subject,
            m.exercise.to_lowercase(),
            m.device,
            m.load_kg
        ));
    }
    for subject in &study.subjects {
        for exercise in &study.exercises {
            let mut parts = Vec::new();
            let mut joint = "";
            for device in &study.devices {
                let at: Vec<String> = summary
                    .iter()
                    .filter(|s| {
                        s.subject == subject.params.id
                            && s.exercise == exercise.name
                            && s.device == device.id
                    })
                    .map(|s| {
                        joint = &s.joint;
                        format!("{:.2} N·m at {} kg", s.peak_torque.mean, s.load_kg)
                    })
                    .collect();
                if !at.is_empty() {
                    parts.push(format!("{} {}", device.name.to_lowercase(), at.join(", ")));
                }
            }
            if !parts.is_empty() {
                findings.push(format!(
                    "{} {}: peak {joint} torque with the {}.",
                    subject.params.id,
                    exercise.name.to_lowercase(),
                    parts.join("; with the ")
                ));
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
                sha256: String::new(),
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
            manifest: None,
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
                    own_validity: own_validity(&study.validity, &e.validity),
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
        comparison: crate::report_design::comparison(study, tables)?,
        design: crate::report_design::design(study, design),
        spm: SpmSection::default(),
        uncertainty: None,
        overload: crate::report_checks::overload(study, tables),
        failures,
    };
    let mut figures = figures;
    let mut data = data;
    let (spm, spm_figures) = crate::report_spm::section(study, tables)?;
    data.spm = spm;
    let mut extra = spm_figures;
    if let Some((section, uncertainty_figures)) = crate::report_checks::uncertainty(study, tables)?
    {
        data.uncertainty = Some(section);
        extra.extend(uncertainty_figures);
    }
    for (name, svg, entry) in extra {
        data.figures.push(entry);
        figures.push((name, svg));
    }
    let (name, svg) = crate::report_design::inertia_figure(study, design)?;
    data.figures.push(FigureEntry {
        section: "design".into(),
        width_pct: 100,
        file: armbench_report::figure_file(&name),
        caption: format!(
            "Mass moment of inertia about the driven joint added by each device and by dumbbells of {} kg held at the hand, computed by the model plugins (the paper's Fig. 7).",
            study
                .inertia_loads_kg
                .iter()
                .map(|l| l.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    });
    figures.push((name, svg));
    Ok((data, figures))
}

/// How an exercise's validity rules differ from the study's, in the methods' words.
fn own_validity(
    study: &armbench_core::plan::Validity,
    own: &armbench_core::plan::Validity,
) -> Option<String> {
    let mut parts = Vec::new();
    if own.min_range_fraction != study.min_range_fraction {
        parts.push(format!(
            "at least {:.0} % of the target range",
            100.0 * own.min_range_fraction
        ));
    }
    for (what, s, o) in [
        ("lifts in", study.lift_s, own.lift_s),
        ("lowers in", study.lower_s, own.lower_s),
    ] {
        if o != s {
            parts.push(format!("{what} {:.1}–{:.1} s", o[0], o[1]));
        }
    }
    if own.max_gap_s != study.max_gap_s {
        parts.push(format!("gaps filled up to {} s", own.max_gap_s));
    }
    (!parts.is_empty()).then(|| parts.join(", "))
}
