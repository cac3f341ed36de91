//! The study tables (polars): `samples`, `reps`, `summary` and `curves`, written as Parquet and CSV. Column
//! names and units are documented in `protocols/README.md` ("Tables"); changing them is a versioned event.

use std::path::Path;

use armbench_plugin_api::requests::{kinematic_columns, torque_columns};
use polars::prelude::*;

use crate::comparison;
use crate::plan::Study;
use crate::trial::TrialOutcome;

pub struct StudyTables {
    pub samples: DataFrame,
    pub reps: DataFrame,
    pub summary: DataFrame,
    pub curves: DataFrame,
    /// Every device against the reference device, per subject, exercise and load.
    pub comparison: DataFrame,
}

/// The trial's identifying columns, repeated `n` times.
struct Keys {
    subject: Vec<String>,
    exercise: Vec<String>,
    device: Vec<String>,
    load_kg: Vec<f64>,
    session: Vec<String>,
}

impl Keys {
    fn new() -> Self {
        Keys {
            subject: Vec::new(),
            exercise: Vec::new(),
            device: Vec::new(),
            load_kg: Vec::new(),
            session: Vec::new(),
        }
    }
    fn extend(&mut self, study: &Study, outcome: &TrialOutcome, n: usize) {
        let t = &study.trials[outcome.trial];
        let subject = &study.trial_subject(t).params.id;
        let (exercise, device) = (&study.trial_exercise(t).id, &study.trial_device(t).id);
        self.subject.extend(std::iter::repeat_n(subject.clone(), n));
        self.exercise
            .extend(std::iter::repeat_n(exercise.clone(), n));
        self.device.extend(std::iter::repeat_n(device.clone(), n));
        self.load_kg.extend(std::iter::repeat_n(t.load_kg, n));
        self.session.extend(std::iter::repeat_n(
            t.session.clone().unwrap_or_default(),
            n,
        ));
    }
    fn columns(self) -> Vec<Column> {
        vec![
            Column::new("subject".into(), self.subject),
            Column::new("exercise".into(), self.exercise),
            Column::new("device".into(), self.device),
            Column::new("load_kg".into(), self.load_kg),
            Column::new("session".into(), self.session),
        ]
    }
}

/// A condition's key; `session` is empty unless the protocol's trials table names sessions or repeats.
const KEYS: [&str; 5] = ["subject", "exercise", "device", "load_kg", "session"];

fn frame(columns: Vec<Column>) -> PolarsResult<DataFrame> {
    DataFrame::new_infer_height(columns)
}

fn samples_table(study: &Study, outcomes: &[TrialOutcome]) -> PolarsResult<DataFrame> {
    let mut keys = Keys::new();
    let mut rep = Vec::new();
    let mut sample = Vec::new();
    let mut time = Vec::new();
    let mut percent = Vec::new();
    let mut kin: [Vec<f64>; 6] = Default::default();
    let mut tau: [Vec<f64>; 10] = Default::default();
    let mut truth = Vec::new();
    let mut used = Vec::new();
    for o in outcomes {
        let s = &o.samples;
        keys.extend(study, o, s.rep.len());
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
    let mut columns = keys.columns();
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

fn reps_table(study: &Study, outcomes: &[TrialOutcome]) -> PolarsResult<DataFrame> {
    let mut keys = Keys::new();
    let mut joint = Vec::new();
    let mut cols: [Vec<f64>; 13] = Default::default();
    let (mut rep, mut valid, mut used, mut reason) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for o in outcomes {
        keys.extend(study, o, o.reps.len());
        for r in &o.reps {
            joint.push(o.driven_joint.clone());
            rep.push(r.number);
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
                r.inertia_eff,
                r.inertia_device,
                (r.peak_inertial / r.peak_torque).abs(),
            ];
            for (c, v) in cols.iter_mut().zip(values) {
                c.push(v);
            }
            valid.push(j.valid());
            used.push(j.used);
            reason.push(j.reasons.join("; "));
        }
    }
    let names = [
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
        "inertia_eff_kg_m2",
        "inertia_device_kg_m2",
        "inertial_share",
    ];
    let mut columns = keys.columns();
    columns.push(Column::new("joint".into(), joint));
    columns.push(Column::new("rep".into(), rep));
    for (name, values) in names.iter().zip(cols) {
        columns.push(Column::new((*name).into(), values));
    }
    columns.push(Column::new("valid".into(), valid));
    columns.push(Column::new("reason".into(), reason));
    columns.push(Column::new("used".into(), used));
    frame(columns)
}

fn trials_table(study: &Study, outcomes: &[TrialOutcome]) -> PolarsResult<DataFrame> {
    let mut keys = Keys::new();
    let (mut cutoff, mut recovery, mut filled, mut left) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for o in outcomes {
        keys.extend(study, o, 1);
        cutoff.push(o.cutoff_hz);
        recovery.push(o.recovery_error.map(|e| 100.0 * e));
        filled.push(o.gaps.filled_samples as u32);
        left.push(o.gaps.left_samples as u32);
    }
    let mut columns = keys.columns();
    columns.push(Column::new("cutoff_hz".into(), cutoff));
    columns.push(Column::new("recovery_rms_pct".into(), recovery));
    columns.push(Column::new("gap_samples_filled".into(), filled));
    columns.push(Column::new("gap_samples_left".into(), left));
    frame(columns)
}

fn summary_table(reps: &DataFrame, trials: &DataFrame) -> PolarsResult<DataFrame> {
    let mean_sd = |name: &str, out: &str| {
        [
            col(name).mean().alias(format!("{out}_mean")),
            col(name).std(1).alias(format!("{out}_sd")),
        ]
    };
    let mut aggs = vec![len().alias("n_used"), col("joint").first().alias("joint")];
    aggs.extend(mean_sd("peak_torque_nm", "peak_torque_nm"));
    aggs.extend(mean_sd("mean_torque_nm", "mean_torque_nm"));
    aggs.extend(mean_sd("range_deg", "range_deg"));
    aggs.extend(mean_sd("peak_velocity_deg_s", "peak_velocity_deg_s"));
    aggs.push(col("inertial_share").mean().alias("inertial_share"));
    aggs.push(col("inertia_eff_kg_m2").mean().alias("inertia_eff_kg_m2"));
    aggs.push(
        col("inertia_device_kg_m2")
            .mean()
            .alias("inertia_device_kg_m2"),
    );
    let keys: Vec<Expr> = KEYS.iter().map(|k| col(*k)).collect();
    reps.clone()
        .lazy()
        .filter(col("used"))
        .group_by(keys.clone())
        .agg(aggs)
        .join(
            trials.clone().lazy(),
            keys.clone(),
            keys,
            JoinArgs {
                maintain_order: MaintainOrderJoin::Left,
                ..JoinArgs::new(JoinType::Left)
            },
        )
        .sort(KEYS, SortMultipleOptions::default())
        .collect()
}

fn curves_table(study: &Study, outcomes: &[TrialOutcome]) -> PolarsResult<DataFrame> {
    let mut keys = Keys::new();
    let (mut percent, mut angle, mut torque, mut inertial, mut gravity, mut spring) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    let points = study.processing.normalise_points;
    for o in outcomes {
        for c in o.curves.iter().filter(|c| c.used) {
            keys.extend(study, o, points);
            percent.extend((0..points).map(|k| 100.0 * k as f64 / (points - 1) as f64));
            angle.extend_from_slice(&c.angle_deg);
            torque.extend_from_slice(&c.torque);
            inertial.extend_from_slice(&c.inertial);
            gravity.extend_from_slice(&c.gravity);
            spring.extend_from_slice(&c.spring);
        }
    }
    let mut columns = keys.columns();
    columns.push(Column::new("percent".into(), percent));
    for (name, values) in [
        ("angle_deg", angle),
        ("torque_nm", torque),
        ("inertial_nm", inertial),
        ("gravity_nm", gravity),
        ("spring_nm", spring),
    ] {
        columns.push(Column::new(name.into(), values));
    }
    let long = frame(columns)?;
    let mut by: Vec<Expr> = KEYS.iter().map(|k| col(*k)).collect();
    by.push(col("percent"));
    let mut aggs = Vec::new();
    for name in [
        "angle_deg",
        "torque_nm",
        "inertial_nm",
        "gravity_nm",
        "spring_nm",
    ] {
        let stem = name.trim_end_matches("_nm").trim_end_matches("_deg");
        let unit = if name.ends_with("_deg") { "deg" } else { "nm" };
        aggs.push(col(name).mean().alias(format!("{stem}_mean_{unit}")));
        aggs.push(col(name).std(1).alias(format!("{stem}_sd_{unit}")));
    }
    let mut order: Vec<&str> = KEYS.to_vec();
    order.push("percent");
    long.lazy()
        .group_by(by)
        .agg(aggs)
        .sort(order, SortMultipleOptions::default())
        .collect()
}

pub fn build(study: &Study, outcomes: &[TrialOutcome]) -> PolarsResult<StudyTables> {
    let reps = reps_table(study, outcomes)?;
    let trials = trials_table(study, outcomes)?;
    let mut tables = StudyTables {
        samples: samples_table(study, outcomes)?,
        summary: summary_table(&reps, &trials)?,
        curves: curves_table(study, outcomes)?,
        comparison: DataFrame::empty(),
        reps,
    };
    tables.comparison = comparison_table(study, &tables)?;
    Ok(tables)
}

/// Peak torque from the summary (mean over the used reps of each rep's peak); the curve measures from the
/// mean curves, which are what Fig. 6 draws.
fn comparison_table(study: &Study, tables: &StudyTables) -> PolarsResult<DataFrame> {
    let reference = &study.devices[study.reference_device];
    let sessions = study.sessions();
    let mut keys = Keys::new();
    let mut reference_id = Vec::new();
    let mut values: [Vec<f64>; 9] = Default::default();
    for subject in &study.subjects {
        let sid = &subject.params.id;
        for exercise in &study.exercises {
            for (di, device) in study.devices.iter().enumerate() {
                if di == study.reference_device {
                    continue;
                }
                for (&load, session) in device
                    .loads_kg
                    .iter()
                    .filter(|l| reference.loads_kg.contains(l))
                    .flat_map(|l| sessions.iter().map(move |s| (l, s)))
                {
                    let a = tables.curve(sid, &exercise.id, &reference.id, load, session)?;
                    let b = tables.curve(sid, &exercise.id, &device.id, load, session)?;
                    if a.percent.is_empty() || b.percent.is_empty() {
                        continue;
                    }
                    let peak_a =
                        tables.summary_value(sid, &exercise.id, &reference.id, load, session)?;
                    let peak_b =
                        tables.summary_value(sid, &exercise.id, &device.id, load, session)?;
                    let row = [
                        peak_a,
                        peak_b,
                        peak_b - peak_a,
                        100.0 * (peak_b - peak_a) / peak_a.abs(),
                        comparison::rms_difference(&a.torque_mean, &b.torque_mean),
                        comparison::pearson(&a.torque_mean, &b.torque_mean),
                        comparison::cmc(&[&a.torque_mean, &b.torque_mean]),
                        comparison::signed_peak(&a.inertial_mean),
                        comparison::signed_peak(&b.inertial_mean),
                    ];
                    for (c, v) in values.iter_mut().zip(row) {
                        c.push(v);
                    }
                    keys.subject.push(sid.clone());
                    keys.exercise.push(exercise.id.clone());
                    keys.device.push(device.id.clone());
                    keys.load_kg.push(load);
                    keys.session.push(session.clone());
                    reference_id.push(reference.id.clone());
                }
            }
        }
    }
    let mut columns = keys.columns();
    columns.push(Column::new("reference".into(), reference_id));
    for (name, v) in COMPARISON.iter().zip(values) {
        columns.push(Column::new((*name).into(), v));
    }
    frame(columns)
}

/// The comparison table's measures, in order.
pub const COMPARISON: [&str; 9] = [
    "reference_peak_nm",
    "peak_nm",
    "peak_difference_nm",
    "peak_difference_pct",
    "rms_difference_nm",
    "pearson_r",
    "cmc",
    "reference_peak_inertial_nm",
    "peak_inertial_nm",
];

impl StudyTables {
    /// Writes each table as `NAME.parquet` and `NAME.csv` into `dir`.
    pub fn write(&mut self, dir: &Path) -> PolarsResult<()> {
        for (name, df) in [
            ("samples", &mut self.samples),
            ("reps", &mut self.reps),
            ("summary", &mut self.summary),
            ("curves", &mut self.curves),
            ("comparison", &mut self.comparison),
        ] {
            ParquetWriter::new(std::fs::File::create(dir.join(format!("{name}.parquet")))?)
                .finish(df)?;
            CsvWriter::new(std::fs::File::create(dir.join(format!("{name}.csv")))?)
                .include_header(true)
                .finish(df)?;
        }
        Ok(())
    }

    /// One row of `summary` as plain values, for the report.
    pub fn summary_rows(&self) -> PolarsResult<Vec<SummaryRow>> {
        let s = &self.summary;
        let text = |n: &str| -> PolarsResult<Vec<String>> {
            Ok(s.column(n)?
                .str()?
                .iter()
                .map(|v| v.unwrap_or_default().to_string())
                .collect())
        };
        let num = |n: &str| -> PolarsResult<Vec<f64>> {
            Ok(s.column(n)?
                .cast(&DataType::Float64)?
                .f64()?
                .iter()
                .map(|v| v.unwrap_or(f64::NAN))
                .collect())
        };
        let (subject, exercise, device, joint, session) = (
            text("subject")?,
            text("exercise")?,
            text("device")?,
            text("joint")?,
            text("session")?,
        );
        let cols: Vec<Vec<f64>> = [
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
        ]
        .iter()
        .map(|n| num(n))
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

    /// The mean ± SD torque curve of one condition: (percent, torque mean, torque sd, inertial mean, angle mean).
    /// The mean peak torque of one condition over its used reps.
    pub fn summary_value(
        &self,
        subject: &str,
        exercise: &str,
        device: &str,
        load_kg: f64,
        session: &str,
    ) -> PolarsResult<f64> {
        let df = self
            .summary
            .clone()
            .lazy()
            .filter(
                col("subject")
                    .eq(lit(subject))
                    .and(col("exercise").eq(lit(exercise)))
                    .and(col("device").eq(lit(device)))
                    .and(col("load_kg").eq(lit(load_kg)))
                    .and(col("session").eq(lit(session))),
            )
            .select([col("peak_torque_nm_mean")])
            .collect()?;
        Ok(df
            .column("peak_torque_nm_mean")?
            .f64()?
            .get(0)
            .unwrap_or(f64::NAN))
    }

    /// The comparison table as rows: keys and the values of [`COMPARISON`].
    pub fn comparison_rows(&self) -> PolarsResult<Vec<ComparisonRow>> {
        let df = &self.comparison;
        let text = |n: &str| -> PolarsResult<Vec<String>> {
            Ok(df
                .column(n)?
                .str()?
                .iter()
                .map(|v| v.unwrap_or_default().to_string())
                .collect())
        };
        let num = |n: &str| -> PolarsResult<Vec<f64>> {
            Ok(df
                .column(n)?
                .f64()?
                .iter()
                .map(|v| v.unwrap_or(f64::NAN))
                .collect())
        };
        let (subject, exercise, device, reference) = (
            text("subject")?,
            text("exercise")?,
            text("device")?,
            text("reference")?,
        );
        let load = num("load_kg")?;
        let cols: Vec<Vec<f64>> = COMPARISON
            .iter()
            .map(|n| num(n))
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

    pub fn curve(
        &self,
        subject: &str,
        exercise: &str,
        device: &str,
        load_kg: f64,
        session: &str,
    ) -> PolarsResult<Curve> {
        let df = self
            .curves
            .clone()
            .lazy()
            .filter(
                col("subject")
                    .eq(lit(subject))
                    .and(col("exercise").eq(lit(exercise)))
                    .and(col("device").eq(lit(device)))
                    .and(col("load_kg").eq(lit(load_kg)))
                    .and(col("session").eq(lit(session))),
            )
            .collect()?;
        let get = |n: &str| -> PolarsResult<Vec<f64>> {
            Ok(df
                .column(n)?
                .f64()?
                .iter()
                .map(|v| v.unwrap_or(f64::NAN))
                .collect())
        };
        Ok(Curve {
            percent: get("percent")?,
            torque_mean: get("torque_mean_nm")?,
            torque_sd: get("torque_sd_nm")?,
            inertial_mean: get("inertial_mean_nm")?,
            inertial_sd: get("inertial_sd_nm")?,
            gravity_mean: get("gravity_mean_nm")?,
            angle_mean: get("angle_mean_deg")?,
        })
    }
}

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

/// One row of the comparison table; `values` in the order of [`COMPARISON`].
#[derive(Clone, Debug)]
pub struct ComparisonRow {
    pub subject: String,
    pub exercise: String,
    pub device: String,
    pub reference: String,
    pub load_kg: f64,
    pub values: [f64; 9],
}

#[derive(Clone, Debug, Default)]
pub struct Curve {
    pub percent: Vec<f64>,
    pub torque_mean: Vec<f64>,
    pub torque_sd: Vec<f64>,
    pub inertial_mean: Vec<f64>,
    pub inertial_sd: Vec<f64>,
    pub gravity_mean: Vec<f64>,
    pub angle_mean: Vec<f64>,
}
