//! The report's uncertainty and overload sections, and the uncertainty figure. Every sentence is built from
//! the tables' numbers.

use std::collections::BTreeMap;

use armbench_core::plan::Study;
use armbench_core::tables::{Condition, StudyTables};
use armbench_report::*;

use crate::report_design::exercise_name;

type Figure = (String, String, FigureEntry);

/// Subject, exercise, load (bits), session, device and measure: one condition's value of one rule.
type ConditionMeasure = (usize, usize, u64, String, usize, String);

/// The subjects the uncertainty figure draws: all of a small study, else the lightest and the heaviest.
fn shown_subjects(study: &Study) -> Vec<usize> {
    if study.subjects.len() <= 2 {
        return (0..study.subjects.len()).collect();
    }
    let by_mass = |a: &usize, b: &usize| {
        study.subjects[*a]
            .params
            .body_mass_kg
            .total_cmp(&study.subjects[*b].params.body_mass_kg)
    };
    let all = 0..study.subjects.len();
    let (Some(light), Some(heavy)) = (all.clone().min_by(by_mass), all.max_by(by_mass)) else {
        return Vec::new();
    };
    vec![light, heavy]
}

pub fn uncertainty(
    study: &Study,
    tables: &StudyTables,
) -> Result<Option<(UncertaintySection, Vec<Figure>)>, String> {
    let Some(u) = &study.statistics.uncertainty else {
        return Ok(None);
    };
    let reference = &study.devices[study.reference_device];
    let rows: Vec<UncertaintyEntry> = tables
        .uncertainty
        .iter()
        .map(|r| UncertaintyEntry {
            subject: r.subject.clone(),
            exercise: exercise_name(study, &r.exercise),
            // The id, as the comparison table has it: the table has nine columns to fit.
            device: r.device.clone(),
            load_kg: r.load_kg,
            peak: r.peak_difference,
            peak_survives: r.peak_survives(),
            inertial: r.peak_inertial_difference,
            inertial_survives: r.inertial_survives(),
            curve_beyond_pct: r.curve_beyond_pct,
        })
        .collect();
    let n = rows.len();
    let peak = rows.iter().filter(|r| r.peak_survives).count();
    let inertial = rows.iter().filter(|r| r.inertial_survives).count();
    let pct = 100.0 * u.interval;
    let mut findings = vec![format!(
        "The peak-torque difference from the {} survives the {pct:.0} % anthropometric interval in {peak} of {n} comparisons; the peak inertial difference in {inertial} of {n}.",
        reference.name.to_lowercase()
    )];
    let widest_band = study
        .trials
        .iter()
        .filter_map(|t| {
            let c = tables.curve(&Condition::new(
                &study.trial_subject(t).params.id,
                &study.trial_exercise(t).id,
                &study.trial_device(t).id,
                t.load_kg,
                t.session.as_deref().unwrap_or_default(),
            ));
            c.band_low
                .iter()
                .zip(&c.band_high)
                .map(|(lo, hi)| hi - lo)
                .reduce(f64::max)
        })
        .fold(0.0f64, f64::max);
    let widest_difference = rows
        .iter()
        .map(|r| r.peak[2] - r.peak[1])
        .fold(0.0f64, f64::max);
    if n > 0 {
        findings.push(format!(
            "Each curve alone is uncertain by up to {widest_band:.2} N·m (the widest band of any trial and point); the widest interval of a peak difference is {widest_difference:.2} N·m, because a draw changes the arm of both trials of a comparison alike."
        ));
    } else {
        findings.push(
            "No comparison had used reps with both devices, so no difference was drawn.".into(),
        );
    }
    if let Some(widest) = rows
        .iter()
        .max_by(|a, b| (a.peak[2] - a.peak[1]).total_cmp(&(b.peak[2] - b.peak[1])))
    {
        findings.push(format!(
            "The widest ({:.2} N·m) is that of {}'s {} with the {} at {} kg: the segment parameters alone leave that much of the comparison open.",
            widest.peak[2] - widest.peak[1],
            widest.subject,
            widest.exercise.to_lowercase(),
            widest.device.to_lowercase(),
            widest.load_kg
        ));
    }
    let mut loads: Vec<f64> = reference.loads_kg.clone();
    loads.sort_by(f64::total_cmp);
    let sessions = study.sessions();
    let session = sessions.first().cloned().unwrap_or_default();
    let mut panels = Vec::new();
    let shown = shown_subjects(study);
    for exercise in &study.exercises {
        for &si in &shown {
            let subject = &study.subjects[si].params;
            for &load in &loads {
                let mut series = Vec::new();
                for (di, device) in std::iter::once((0usize, reference)).chain(
                    study
                        .devices
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| *i != study.reference_device)
                        .map(|(i, d)| (i + 1, d)),
                ) {
                    let c = tables.curve(&Condition::new(
                        &subject.id,
                        &exercise.id,
                        &device.id,
                        load,
                        &session,
                    ));
                    if c.percent.is_empty() || c.band_low.is_empty() {
                        continue;
                    }
                    series.push(CurveSeries {
                        label: device.name.clone(),
                        percent: c.percent.clone(),
                        mean: c.torque_mean.clone(),
                        sd: Vec::new(),
                        // Colour tells the devices apart: over a dozen panels, with their bands, dashes
                        // would be harder to read than colours.
                        colour: di,
                        style: 0,
                        band: Some(Band {
                            low: c.band_low.clone(),
                            high: c.band_high.clone(),
                            name: format!("{pct:.0} % MC band"),
                        }),
                    });
                }
                if !series.is_empty() {
                    panels.push(TorquePanel {
                        title: format!(
                            "{}, {}, {load} kg",
                            subject.id,
                            exercise.name.to_lowercase()
                        ),
                        y_label: "Driven-joint torque (N·m)".into(),
                        series,
                    });
                }
            }
        }
    }
    let mut figures = Vec::new();
    if !panels.is_empty() {
        // A row per exercise: the shown subjects' loads side by side.
        let columns = (loads.len() * shown.len()).max(1);
        let svg =
            torque_figure(&panels, columns).map_err(|e| format!("figure fig-uncertainty: {e}"))?;
        let who = if shown.len() < study.subjects.len() {
            format!(
                " Shown: the lightest and the heaviest of the {} subjects ({} and {}); every subject's bands are in tables/uncertainty.csv.",
                study.subjects.len(),
                shown
                    .first()
                    .map_or("", |&i| study.subjects[i].params.id.as_str()),
                shown
                    .last()
                    .map_or("", |&i| study.subjects[i].params.id.as_str()),
            )
        } else {
            String::new()
        };
        let who = if sessions.len() > 1 {
            format!(
                "{who} Session {session} only; the others' bands are in tables/uncertainty.csv."
            )
        } else {
            who
        };
        figures.push((
            "fig-uncertainty".to_string(),
            svg,
            FigureEntry {
                section: "uncertainty".into(),
                file: armbench_report::figure_file("fig-uncertainty"),
                width_pct: (50 * columns as u32).clamp(50, 100),
                caption: format!(
                    "Mean driven-joint torque curve of the used reps with the central {pct:.0} % of {} Monte Carlo draws of the segment parameters (CV: mass {:.0} %, centre of mass {:.0} %, radius of gyration {:.0} %).{who}",
                    u.draws,
                    100.0 * u.cv.mass,
                    100.0 * u.cv.com_ratio,
                    100.0 * u.cv.gyration_ratio
                ),
            },
        ));
    }
    let mut counts: Vec<CountEntry> = Vec::new();
    for r in &rows {
        let at = match counts.iter().position(|c| {
            c.exercise == r.exercise && c.device == r.device && c.load_kg == r.load_kg
        }) {
            Some(at) => at,
            None => {
                counts.push(CountEntry {
                    exercise: r.exercise.clone(),
                    device: r.device.clone(),
                    load_kg: r.load_kg,
                    of: 0,
                    first: 0,
                    second: 0,
                });
                counts.len() - 1
            }
        };
        counts[at].of += 1;
        counts[at].first += usize::from(r.peak_survives);
        counts[at].second += usize::from(r.inertial_survives);
    }
    Ok(Some((
        UncertaintySection {
            listed: study.subjects.len() <= crate::report_spm::FEW_SUBJECTS,
            counts,
            draws: u.draws,
            seed: u.seed,
            interval_pct: pct,
            cv_mass_pct: 100.0 * u.cv.mass,
            cv_com_pct: 100.0 * u.cv.com_ratio,
            cv_gyration_pct: 100.0 * u.cv.gyration_ratio,
            method: {
                let (trials, affine) = tables.draw_trials;
                if trials == 0 {
                    "No trial had used reps, so no draws were made.".to_string()
                } else if affine == trials {
                    format!(
                        "In all {trials} trials the model's torques were affine in the segments' masses, first moments and moments of inertia (checked on each trial's first draw against a full model call, to 1e-9), so each trial's draws come from eight model calls: the nominal arm, each of the six parameters moved, and the check."
                    )
                } else {
                    format!(
                        "In {affine} of {trials} trials the model's torques were affine in the segment parameters (checked on each trial's first draw), so their draws come from eight model calls; in the other {} every draw was a model call of its own.",
                        trials - affine
                    )
                }
            },
            rows,
            findings,
        },
        figures,
    )))
}

/// At most this many flagged reps are listed; the rest are counted and left to tables/overload.csv.
pub const LISTED_FLAGS: usize = 40;

pub fn overload(study: &Study, tables: &StudyTables) -> Option<OverloadSection> {
    let overload = study.overload.as_ref()?;
    // A study-wide rule is said once; a limit in % of strength gives the range it comes to.
    let mut rules: Vec<String> = Vec::new();
    let mut shared: BTreeMap<String, (f64, f64)> = BTreeMap::new();
    for (si, subject_rules) in overload.rules.iter().enumerate() {
        for r in subject_rules {
            use armbench_core::analysis::settings::Measure;
            let (measure, unit) = match r.measure {
                Measure::PeakTorque(j) => (format!("peak {} torque", j.name()), " N·m"),
                Measure::InertialShare => (
                    "inertial share of the driven joint's peak torque".into(),
                    "",
                ),
                Measure::PeakVelocity => ("peak angular velocity".into(), " deg/s"),
            };
            let line = match (r.own, r.pct_strength) {
                (false, None) => format!("{measure} ≤ {}{unit}", trim(r.limit)),
                (false, Some(pct)) => {
                    let key = format!("{measure} ≤ {} % of the subject's strength", trim(pct));
                    let range = shared.entry(key).or_insert((f64::INFINITY, 0.0));
                    *range = (range.0.min(r.limit), range.1.max(r.limit));
                    continue;
                }
                (true, _) => format!(
                    "for {}, {measure} ≤ {}{unit} ({})",
                    study.subjects[si].params.id,
                    trim(r.limit),
                    r.basis
                ),
            };
            if !rules.contains(&line) {
                rules.push(line);
            }
        }
    }
    for (line, (lo, hi)) in shared {
        rules.push(format!("{line} ({}–{} N·m)", trim(lo), trim(hi)));
    }
    let checks = &tables.overload;
    let reps_checked = {
        let mut seen: Vec<(u32, u32)> = checks.iter().map(|c| (c.trial, c.rep)).collect();
        seen.sort_unstable();
        seen.dedup();
        seen.len()
    };
    let mut flagged: Vec<FlagEntry> = checks
        .iter()
        .filter(|c| c.flagged)
        .map(|c| FlagEntry {
            trial: study.trials[c.trial as usize].id.clone(),
            rep: c.rep,
            status: if c.used {
                "used".into()
            } else if c.valid {
                "valid, not used".into()
            } else {
                "invalid".into()
            },
            measure: c.measure.clone(),
            value: c.value,
            limit: c.limit,
            unit: c.unit.into(),
            basis: c.basis.clone(),
        })
        .collect();
    let mut findings = Vec::new();
    // Flagged reps per device, then per rule the devices' used-rep means condition by condition.
    let mut per_device: BTreeMap<usize, (usize, usize)> = BTreeMap::new();
    let mut seen_rep: std::collections::HashSet<(u32, u32)> = Default::default();
    let mut flagged_rep: std::collections::HashSet<(u32, u32)> = Default::default();
    for c in checks {
        let d = study.trials[c.trial as usize].device;
        let entry = per_device.entry(d).or_default();
        if seen_rep.insert((c.trial, c.rep)) {
            entry.0 += 1;
        }
        if c.flagged && flagged_rep.insert((c.trial, c.rep)) {
            entry.1 += 1;
        }
    }
    let counts: Vec<String> = per_device
        .iter()
        .map(|(d, (n, f))| format!("{} {f} of {n}", study.devices[*d].name.to_lowercase()))
        .collect();
    if !counts.is_empty() {
        findings.push(format!(
            "Reps flagged by at least one rule: {}.",
            counts.join(", ")
        ));
    }
    // mean of the used reps per (subject, exercise, load, session, device, measure)
    let mut means: BTreeMap<ConditionMeasure, (f64, usize)> = BTreeMap::new();
    for c in checks.iter().filter(|c| c.used && c.value.is_finite()) {
        let t = &study.trials[c.trial as usize];
        let key = (
            t.subject,
            t.exercise,
            t.load_kg.to_bits(),
            t.session.clone().unwrap_or_default(),
            t.device,
            c.measure.clone(),
        );
        let e = means.entry(key).or_insert((0.0, 0));
        e.0 += c.value;
        e.1 += 1;
    }
    let reference = study.reference_device;
    let mut by_measure: BTreeMap<(String, usize), (usize, usize, Vec<f64>)> = BTreeMap::new();
    for ((s, e, l, session, d, measure), (sum, n)) in &means {
        if *d == reference {
            continue;
        }
        let Some((rsum, rn)) =
            means.get(&(*s, *e, *l, session.clone(), reference, measure.clone()))
        else {
            continue;
        };
        let (mine, theirs) = (sum / *n as f64, rsum / *rn as f64);
        if theirs == 0.0 {
            continue;
        }
        let entry = by_measure.entry((measure.clone(), *d)).or_default();
        entry.1 += 1;
        if mine < theirs {
            entry.0 += 1;
        }
        entry.2.push(100.0 * (mine - theirs) / theirs.abs());
    }
    for ((measure, d), (lower, total, mut change)) in by_measure {
        let (median, _) = armbench_core::analysis::uncertainty::central_interval(&mut change, 0.0);
        findings.push(format!(
            "{}: the {} is lower than the {} in {lower} of {total} conditions (median change {median:+.1} %).",
            capitalise(&measure),
            study.devices[d].name.to_lowercase(),
            study.devices[reference].name.to_lowercase()
        ));
    }
    let flagged_total = flagged.len();
    flagged.truncate(LISTED_FLAGS);
    Some(OverloadSection {
        rules,
        reps_checked,
        flagged_total,
        flagged,
        findings,
    })
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
