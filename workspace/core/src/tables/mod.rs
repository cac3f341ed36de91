//! The study tables (polars): `samples`, `reps`, `summary`, `curves` and `comparison`, and the tables of the
//! study's questions (`analysis`: SPM, uncertainty, overload), written as Parquet and CSV. Column names and units are documented in `protocols/README.md` ("Tables"); changing them is a
//! versioned event.
//!
//! The tables are built as the trials come in ([`Sink`]): the per-sample and per-point tables are written in
//! row groups a batch of trials at a time, and only the per-rep rows and one mean curve per trial stay in
//! memory for the summary, the comparison and the report.

mod analysis;
mod frames;
mod lookup;
mod sink;

use polars::prelude::*;

use crate::comparison;
use crate::plan::Study;

pub use analysis::UncertaintyRow;
pub use frames::KEYS;
pub use lookup::{ComparisonRow, Condition, Curve, Curves, SummaryRow};
pub use sink::{PendingTables, Sink, TableOptions};

/// The whole-study tables, once every trial is in.
pub struct StudyTables {
    pub reps: DataFrame,
    pub summary: DataFrame,
    /// Every device against the reference device, per subject, exercise and load.
    pub comparison: DataFrame,
    /// Each condition's mean curve, by its key.
    pub curves: Curves,
    /// Every SPM{t} test, across subjects first.
    pub spm: Vec<crate::analysis::spm::SpmTest>,
    /// Each comparison under the Monte Carlo draws; empty without `statistics.uncertainty`.
    pub uncertainty: Vec<UncertaintyRow>,
    /// Trials with draws, and how many of them the affine shortcut served.
    pub draw_trials: (usize, usize),
    /// Every rep against every overload rule; empty without `overload`.
    pub overload: Vec<crate::analysis::overload::Check>,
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

/// Peak torque from the summary (mean over the used reps of each rep's peak); the curve measures from the
/// mean curves, which are what Fig. 6 draws.
fn comparison_table(
    study: &Study,
    summary: &DataFrame,
    curves: &Curves,
) -> PolarsResult<DataFrame> {
    let peaks = lookup::PeakTorques::new(&lookup::summary_rows(summary)?);
    let mut keys = frames::Keys::default();
    let mut reference_id = Vec::new();
    let mut values: [Vec<f64>; 9] = Default::default();
    let comparisons = study.comparisons();
    for subject in &study.subjects {
        let sid = &subject.params.id;
        for c in &comparisons {
            let (exercise, device, reference) = (c.exercise, c.device, c.reference);
            let (load, session) = (c.load_kg, &c.session);
            let with_reference = Condition::new(sid, &exercise.id, &reference.id, load, session);
            let with_device = Condition::new(sid, &exercise.id, &device.id, load, session);
            let (Some((a_torque, a_inertial)), Some((b_torque, b_inertial))) =
                (curves.means(&with_reference), curves.means(&with_device))
            else {
                continue;
            };
            let peak_a = peaks.get(&with_reference);
            let peak_b = peaks.get(&with_device);
            let row = [
                peak_a,
                peak_b,
                peak_b - peak_a,
                100.0 * (peak_b - peak_a) / peak_a.abs(),
                comparison::rms_difference(a_torque, b_torque),
                comparison::pearson(a_torque, b_torque),
                comparison::cmc(&[a_torque, b_torque]),
                comparison::signed_peak(a_inertial),
                comparison::signed_peak(b_inertial),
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
    let mut columns = keys.columns();
    columns.push(Column::new("reference".into(), reference_id));
    for (name, v) in COMPARISON.iter().zip(values) {
        columns.push(Column::new((*name).into(), v));
    }
    frames::frame(columns)
}

impl StudyTables {
    /// One row of `summary` as plain values, for the report.
    pub fn summary_rows(&self) -> PolarsResult<Vec<SummaryRow>> {
        lookup::summary_rows(&self.summary)
    }

    /// The comparison table as rows: keys and the values of [`COMPARISON`].
    pub fn comparison_rows(&self) -> PolarsResult<Vec<ComparisonRow>> {
        lookup::comparison_rows(&self.comparison)
    }

    /// The mean curve of one condition; empty when it has none.
    pub fn curve(&self, condition: &Condition) -> Curve {
        self.curves.get(condition)
    }
}
