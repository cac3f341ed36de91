//! The tables read back as plain values for the report: summary and comparison rows, and each condition's
//! mean curve found by its key in constant time (the report and the comparison look up every condition).

use std::collections::HashMap;

use polars::prelude::*;

use crate::plan::Study;

/// `values` in the order: load_kg, n_used, peak torque mean/sd, mean torque mean/sd, range mean/sd, peak
/// velocity mean/sd, inertial share, effective inertia, cutoff Hz, recovery RMS %.
#[derive(Clone, Debug)]
pub struct SummaryRow {
    pub subject: String,
    pub exercise: String,
    pub device: String,
    pub joint: String,
    /// Empty unless the study names sessions.
    pub session: String,
    pub values: [f64; 14],
}

/// One row of the comparison table; `values` in the order of [`super::COMPARISON`].
#[derive(Clone, Debug)]
pub struct ComparisonRow {
    pub subject: String,
    pub exercise: String,
    pub device: String,
    pub reference: String,
    pub load_kg: f64,
    pub values: [f64; 9],
}

/// A condition's mean curve on the normalisation points; the SDs are kept only when a report will draw them.
#[derive(Clone, Debug, Default)]
pub struct Curve {
    pub percent: Vec<f64>,
    pub torque_mean: Vec<f64>,
    pub torque_sd: Vec<f64>,
    pub inertial_mean: Vec<f64>,
    pub inertial_sd: Vec<f64>,
    /// The Monte Carlo band of `torque_mean` (`statistics.uncertainty`); empty without one.
    pub band_low: Vec<f64>,
    pub band_high: Vec<f64>,
}

/// A condition as the protocol names it: subject, exercise and device ids, load and session.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Condition {
    subject: String,
    exercise: String,
    device: String,
    load_bits: u64,
    session: String,
}

impl Condition {
    pub fn new(subject: &str, exercise: &str, device: &str, load_kg: f64, session: &str) -> Self {
        Condition {
            subject: subject.into(),
            exercise: exercise.into(),
            device: device.into(),
            // 1 and 1.0 are one load; -0.0 is not a load a protocol accepts.
            load_bits: (load_kg + 0.0).to_bits(),
            session: session.into(),
        }
    }
}

/// Each trial's mean curve, by the condition it ran. The normalisation points are the same for every curve
/// and kept once.
pub struct Curves {
    by_condition: HashMap<Condition, usize>,
    percent: Vec<f64>,
    curves: Vec<Option<Curve>>,
    /// Each used rep's driven-joint torque curve, kept for the within-subject SPM.
    reps: Vec<Vec<Vec<f64>>>,
}

impl Curves {
    pub fn new(study: &Study) -> Self {
        let by_condition = study
            .trials
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let c = Condition::new(
                    &study.trial_subject(t).params.id,
                    &study.trial_exercise(t).id,
                    &study.trial_device(t).id,
                    t.load_kg,
                    t.session.as_deref().unwrap_or_default(),
                );
                (c, i)
            })
            .collect();
        let points = study.processing.normalise_points;
        Curves {
            by_condition,
            percent: (0..points)
                .map(|k| 100.0 * k as f64 / (points - 1) as f64)
                .collect(),
            curves: vec![None; study.trials.len()],
            reps: vec![Vec::new(); study.trials.len()],
        }
    }

    /// The trial that ran `condition`.
    pub fn trial(&self, condition: &Condition) -> Option<usize> {
        self.by_condition.get(condition).copied()
    }

    /// Keeps a trial's used reps' torque curves.
    pub fn set_reps(&mut self, trial: usize, reps: Vec<Vec<f64>>) {
        self.reps[trial] = reps;
    }

    /// The used reps' torque curves of `condition`; empty when it has none.
    pub fn reps(&self, condition: &Condition) -> &[Vec<f64>] {
        self.trial(condition)
            .map_or(&[], |i| self.reps[i].as_slice())
    }

    /// Sets the Monte Carlo band of a trial's curve, once the curve is in.
    pub fn set_band(&mut self, trial: usize, low: Vec<f64>, high: Vec<f64>) {
        if let Some(Some(c)) = self.curves.get_mut(trial) {
            c.band_low = low;
            c.band_high = high;
        }
    }

    /// Keeps a trial's curve; its `percent` is dropped for the one shared copy.
    pub fn set(&mut self, trial: usize, curve: Curve) {
        self.curves[trial] = Some(Curve {
            percent: Vec::new(),
            ..curve
        });
    }

    /// The condition's mean torque and mean inertial torque curves where they lie; `None` where [`Curves::get`]
    /// gives an empty curve. The study-wide tables read two curves of every comparison, and `get` copies all
    /// seven vectors of each.
    pub fn means(&self, condition: &Condition) -> Option<(&[f64], &[f64])> {
        if self.percent.is_empty() {
            return None;
        }
        self.trial(condition)
            .and_then(|i| self.curves[i].as_ref())
            .map(|c| (c.torque_mean.as_slice(), c.inertial_mean.as_slice()))
    }

    /// The condition's curve; empty when it has none (no such trial, or no used rep).
    pub fn get(&self, condition: &Condition) -> Curve {
        self.by_condition
            .get(condition)
            .and_then(|&i| self.curves[i].clone())
            .map(|c| Curve {
                percent: self.percent.clone(),
                ..c
            })
            .unwrap_or_default()
    }
}

fn texts(df: &DataFrame, name: &str) -> PolarsResult<Vec<String>> {
    Ok(df
        .column(name)?
        .str()?
        .iter()
        .map(|v| v.unwrap_or_default().to_string())
        .collect())
}

pub fn numbers(df: &DataFrame, name: &str) -> PolarsResult<Vec<f64>> {
    Ok(df
        .column(name)?
        .cast(&DataType::Float64)?
        .f64()?
        .iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect())
}

const SUMMARY_VALUES: [&str; 14] = [
    "load_kg",
    "n_used",
    "peak_torque_nm_mean",
    "peak_torque_nm_sd",
    "mean_torque_nm_mean",
    "mean_torque_nm_sd",
    "range_deg_mean",
    "range_deg_sd",
    "peak_velocity_deg_s_mean",
    "peak_velocity_deg_s_sd",
    "inertial_share",
    "inertia_eff_kg_m2",
    "cutoff_hz",
    "recovery_rms_pct",
];

pub fn summary_rows(s: &DataFrame) -> PolarsResult<Vec<SummaryRow>> {
    let (subject, exercise, device, joint, session) = (
        texts(s, "subject")?,
        texts(s, "exercise")?,
        texts(s, "device")?,
        texts(s, "joint")?,
        texts(s, "session")?,
    );
    let cols: Vec<Vec<f64>> = SUMMARY_VALUES
        .iter()
        .map(|n| numbers(s, n))
        .collect::<PolarsResult<_>>()?;
    Ok((0..s.height())
        .map(|i| SummaryRow {
            subject: subject[i].clone(),
            exercise: exercise[i].clone(),
            device: device[i].clone(),
            joint: joint[i].clone(),
            session: session[i].clone(),
            values: std::array::from_fn(|k| cols[k][i]),
        })
        .collect())
}

/// The mean peak torque of each condition, from the summary rows.
pub struct PeakTorques(HashMap<Condition, f64>);

impl PeakTorques {
    pub fn new(rows: &[SummaryRow]) -> Self {
        PeakTorques(
            rows.iter()
                .map(|r| {
                    let c =
                        Condition::new(&r.subject, &r.exercise, &r.device, r.values[0], &r.session);
                    (c, r.values[2])
                })
                .collect(),
        )
    }

    pub fn get(&self, condition: &Condition) -> f64 {
        self.0.get(condition).copied().unwrap_or(f64::NAN)
    }
}

pub fn comparison_rows(df: &DataFrame) -> PolarsResult<Vec<ComparisonRow>> {
    let (subject, exercise, device, reference) = (
        texts(df, "subject")?,
        texts(df, "exercise")?,
        texts(df, "device")?,
        texts(df, "reference")?,
    );
    let load = numbers(df, "load_kg")?;
    let cols: Vec<Vec<f64>> = super::COMPARISON
        .iter()
        .map(|n| numbers(df, n))
        .collect::<PolarsResult<_>>()?;
    Ok((0..df.height())
        .map(|i| ComparisonRow {
            subject: subject[i].clone(),
            exercise: exercise[i].clone(),
            device: device[i].clone(),
            reference: reference[i].clone(),
            load_kg: load[i],
            values: std::array::from_fn(|k| cols[k][i]),
        })
        .collect())
}
