//! The rows of each table, built as polars frames from a batch of trials.

use armbench_plugin_api::requests::{kinematic_columns, torque_columns};
use polars::prelude::*;

use crate::plan::Study;
use crate::trial::TrialOutcome;

/// A condition's key; `session` is empty unless the protocol's trials table names sessions or repeats.
pub const KEYS: [&str; 5] = ["subject", "exercise", "device", "load_kg", "session"];

/// A condition's identifying columns, for rows that are not one trial's (the comparison's pairs).
#[derive(Default)]
pub struct Keys {
    pub subject: Vec<String>,
    pub exercise: Vec<String>,
    pub device: Vec<String>,
    pub load_kg: Vec<f64>,
    pub session: Vec<String>,
}

impl Keys {
    pub fn columns(self) -> Vec<Column> {
        vec![
            Column::new("subject".into(), self.subject),
            Column::new("exercise".into(), self.exercise),
            Column::new("device".into(), self.device),
            Column::new("load_kg".into(), self.load_kg),
            Column::new("session".into(), self.session),
        ]
    }
}

/// The key columns of rows that belong to the trials `trials` (one entry per row), borrowed from the study: a
/// row keeps a trial index until its frame is built, not four strings of its own.
pub fn key_columns(study: &Study, trials: &[u32]) -> Vec<Column> {
    let ts: Vec<&crate::plan::Trial> = trials.iter().map(|&i| &study.trials[i as usize]).collect();
    let subject: Vec<&str> = ts
        .iter()
        .map(|t| study.trial_subject(t).params.id.as_str())
        .collect();
    let exercise: Vec<&str> = ts
        .iter()
        .map(|t| study.trial_exercise(t).id.as_str())
        .collect();
    let device: Vec<&str> = ts
        .iter()
        .map(|t| study.trial_device(t).id.as_str())
        .collect();
    let load: Vec<f64> = ts.iter().map(|t| t.load_kg).collect();
    let session: Vec<&str> = ts
        .iter()
        .map(|t| t.session.as_deref().unwrap_or_default())
        .collect();
    vec![
        Column::new("subject".into(), subject),
        Column::new("exercise".into(), exercise),
        Column::new("device".into(), device),
        Column::new("load_kg".into(), load),
        Column::new("session".into(), session),
    ]
}

pub fn frame(columns: Vec<Column>) -> PolarsResult<DataFrame> {
    DataFrame::new_infer_height(columns)
}

/// Every sample of every detected rep of the trials that kept them.
pub fn samples(study: &Study, outcomes: &[TrialOutcome]) -> PolarsResult<DataFrame> {
    let mut trial: Vec<u32> = Vec::new();
    let mut rep = Vec::new();
    let mut sample = Vec::new();
    let mut time = Vec::new();
    let mut percent = Vec::new();
    let mut kin: [Vec<f64>; 6] = Default::default();
    let mut tau: [Vec<f64>; 10] = Default::default();
    let mut truth = Vec::new();
    let mut used = Vec::new();
    for o in outcomes {
        let Some(s) = &o.samples else { continue };
        trial.extend(std::iter::repeat_n(o.trial as u32, s.rep.len()));
        rep.extend_from_slice(&s.rep);
        sample.extend_from_slice(&s.sample);
        time.extend_from_slice(&s.time_s);
        percent.extend_from_slice(&s.percent);
        for (all, one) in kin.iter_mut().zip(&s.kinematics) {
            all.extend_from_slice(one);
        }
        for (all, one) in tau.iter_mut().zip(&s.torques) {
            all.extend_from_slice(one);
        }
        truth.extend_from_slice(&s.driven_truth);
        used.extend_from_slice(&s.used);
    }
    let mut columns = key_columns(study, &trial);
    columns.push(Column::new("rep".into(), rep));
    columns.push(Column::new("sample".into(), sample));
    columns.push(Column::new("time_s".into(), time));
    columns.push(Column::new("percent".into(), percent));
    for (name, values) in kinematic_columns::ALL.iter().zip(kin) {
        columns.push(Column::new((*name).into(), values));
    }
    for (name, values) in torque_columns::ALL.iter().zip(tau) {
        columns.push(Column::new((*name).into(), values));
    }
    columns.push(Column::new("tau_driven_truth".into(), truth));
    columns.push(Column::new("used".into(), used));
    frame(columns)
}

const REP_MEASURES: [&str; 15] = [
    "onset_s",
    "peak_s",
    "offset_s",
    "lift_s",
    "lower_s",
    "range_deg",
    "peak_velocity_deg_s",
    "peak_torque_nm",
    "mean_torque_nm",
    "peak_inertial_nm",
    "peak_shoulder_nm",
    "peak_elbow_nm",
    "inertia_eff_kg_m2",
    "inertia_device_kg_m2",
    "inertial_share",
];

/// The `reps` table's columns, grown a batch at a time: a few rows per trial, so a whole study's fit in memory.
#[derive(Default)]
pub struct Reps {
    trial: Vec<u32>,
    joint: Vec<String>,
    rep: Vec<u32>,
    measures: [Vec<f64>; 15],
    valid: Vec<bool>,
    reason: Vec<String>,
    used: Vec<bool>,
}

impl Reps {
    pub fn add(&mut self, o: &TrialOutcome) {
        self.trial
            .extend(std::iter::repeat_n(o.trial as u32, o.reps.len()));
        for r in &o.reps {
            self.joint.push(o.driven_joint.clone());
            self.rep.push(r.number);
            let j = &r.judged;
            let values = [
                r.onset_s,
                r.peak_s,
                r.offset_s,
                j.lift_s,
                j.lower_s,
                j.range_deg,
                r.peak_velocity_deg_s,
                r.peak_torque,
                r.mean_torque,
                r.peak_inertial,
                r.peak_shoulder_nm,
                r.peak_elbow_nm,
                r.inertia_eff,
                r.inertia_device,
                (r.peak_inertial / r.peak_torque).abs(),
            ];
            for (c, v) in self.measures.iter_mut().zip(values) {
                c.push(v);
            }
            self.valid.push(j.valid());
            self.used.push(j.used);
            self.reason.push(j.reasons.join("; "));
        }
    }

    pub fn frame(self, study: &Study) -> PolarsResult<DataFrame> {
        let mut columns = key_columns(study, &self.trial);
        columns.push(Column::new("joint".into(), self.joint));
        columns.push(Column::new("rep".into(), self.rep));
        for (name, values) in REP_MEASURES.iter().zip(self.measures) {
            columns.push(Column::new((*name).into(), values));
        }
        columns.push(Column::new("valid".into(), self.valid));
        columns.push(Column::new("reason".into(), self.reason));
        columns.push(Column::new("used".into(), self.used));
        frame(columns)
    }
}

/// One row per trial: what the summary joins in beside the reps' statistics.
#[derive(Default)]
pub struct Trials {
    trial: Vec<u32>,
    cutoff: Vec<f64>,
    recovery: Vec<Option<f64>>,
    filled: Vec<u32>,
    left: Vec<u32>,
}

impl Trials {
    pub fn add(&mut self, o: &TrialOutcome) {
        self.trial.push(o.trial as u32);
        self.cutoff.push(o.cutoff_hz);
        self.recovery.push(o.recovery_error.map(|e| 100.0 * e));
        self.filled.push(o.gaps.filled_samples as u32);
        self.left.push(o.gaps.left_samples as u32);
    }

    pub fn frame(self, study: &Study) -> PolarsResult<DataFrame> {
        let mut columns = key_columns(study, &self.trial);
        columns.push(Column::new("cutoff_hz".into(), self.cutoff));
        columns.push(Column::new("recovery_rms_pct".into(), self.recovery));
        columns.push(Column::new("gap_samples_filled".into(), self.filled));
        columns.push(Column::new("gap_samples_left".into(), self.left));
        frame(columns)
    }
}

/// The measured quantities of the curves table, with the stem and unit of their mean and SD columns.
pub const CURVE_MEASURES: [(&str, &str, &str); 5] = [
    ("angle_deg", "angle", "deg"),
    ("torque_nm", "torque", "nm"),
    ("inertial_nm", "inertial", "nm"),
    ("gravity_nm", "gravity", "nm"),
    ("spring_nm", "spring", "nm"),
];

/// The mean ± SD curve of each trial of the batch over its used reps, in trial order, with the trial's index
/// in a leading `trial` column (dropped before writing). A condition is one trial, so a batch of whole trials
/// aggregates exactly what the whole study would.
///
/// The rows are grouped on one integer per trial and point, and the trial's keys are put back after: grouping
/// on the text keys themselves cost most of the time a batch spent in the tables. The rows are laid out point
/// by point, each point's reps together, so that the integer counts up and polars, told so, groups by slicing
/// where it would otherwise hash every row, which then took most of that time.
pub fn curves(study: &Study, outcomes: &[TrialOutcome]) -> PolarsResult<DataFrame> {
    let points = study.processing.normalise_points;
    let mut point = Vec::new();
    let mut measures: [Vec<f64>; 5] = Default::default();
    for o in outcomes {
        for k in 0..points {
            point.extend(std::iter::repeat_n(
                (o.trial * points + k) as u64,
                o.curves.len(),
            ));
            for c in &o.curves {
                for (all, one) in measures.iter_mut().zip([
                    &c.angle_deg,
                    &c.torque,
                    &c.inertial,
                    &c.gravity,
                    &c.spring,
                ]) {
                    all.push(one.get(k).copied().unwrap_or(f64::NAN));
                }
            }
        }
    }
    let ascending = point.is_sorted();
    let mut point = Column::new("point".into(), point);
    if ascending {
        point.set_sorted_flag(polars::series::IsSorted::Ascending);
    }
    let mut columns = vec![point];
    for ((name, _, _), values) in CURVE_MEASURES.iter().zip(measures) {
        columns.push(Column::new((*name).into(), values));
    }
    let mut aggs: Vec<Expr> = Vec::new();
    for (name, stem, unit) in CURVE_MEASURES {
        aggs.push(col(name).mean().alias(format!("{stem}_mean_{unit}")));
        aggs.push(col(name).std(1).alias(format!("{stem}_sd_{unit}")));
    }
    let stats = frame(columns)?
        .lazy()
        .group_by([col("point")])
        .agg(aggs)
        .sort(["point"], SortMultipleOptions::default())
        .collect()?;
    let point = stats.column("point")?.u64()?;
    let mut trial: Vec<u32> = Vec::with_capacity(stats.height());
    let mut percent: Vec<f64> = Vec::with_capacity(stats.height());
    for p in point.into_no_null_iter() {
        let (t, k) = ((p as usize) / points, (p as usize) % points);
        trial.push(t as u32);
        percent.push(100.0 * k as f64 / (points - 1) as f64);
    }
    let mut out = key_columns(study, &trial);
    out.insert(0, Column::new("trial".into(), trial));
    out.push(Column::new("percent".into(), percent));
    for (_, stem, unit) in CURVE_MEASURES {
        for what in ["mean", "sd"] {
            out.push(stats.column(&format!("{stem}_{what}_{unit}"))?.clone());
        }
    }
    frame(out)
}
