//! The tables written as the trials come in, a batch at a time: samples and curves go to disk as row groups
//! and leave memory, so a study of tens of thousands of trials holds only what the summary and the report
//! need (a few reps and one mean curve per trial).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use polars::io::csv::write::BatchedWriter as CsvBatches;
use polars::io::parquet::write::BatchedWriter as ParquetBatches;
use polars::prelude::*;

use super::analysis;
use super::frames::{self, Reps, Trials};
use super::lookup::{Curve, Curves, numbers};
use super::{StudyTables, comparison_table, summary_table};
use crate::analysis::overload::{self, Check};
use crate::analysis::uncertainty::TrialDraws;
use crate::hashed_file::{Digests, HashedFile};
use crate::plan::Study;
use crate::trial::TrialOutcome;

/// What the tables hold beyond the statistics.
#[derive(Clone, Copy, Debug)]
pub struct TableOptions {
    /// Write the `samples` table: every sample of every rep (large: about 0.4 MB of CSV per trial).
    pub samples: bool,
    /// Keep each curve's SD in memory for the report's bands (the curves table always has them).
    pub curve_sds: bool,
}

/// One table as Parquet and CSV, written a batch at a time.
struct Writers {
    parquet: ParquetBatches<HashedFile>,
    csv: CsvBatches<HashedFile>,
}

impl Writers {
    fn create(
        dir: &Path,
        name: &str,
        schema: &Schema,
        digests: &Arc<Digests>,
    ) -> PolarsResult<Writers> {
        let file = |ext: &str| HashedFile::create(&dir.join(format!("{name}.{ext}")), digests);
        let parquet = ParquetWriter::new(file("parquet")?).batched(schema)?;
        let csv = CsvWriter::new(file("csv")?)
            .include_header(true)
            .batched(schema)?;
        Ok(Writers { parquet, csv })
    }

    fn write(
        slot: &mut Option<Writers>,
        dir: &Path,
        name: &str,
        df: &DataFrame,
        digests: &Arc<Digests>,
    ) -> PolarsResult<()> {
        let writers = match slot {
            Some(w) => w,
            None => slot.insert(Writers::create(dir, name, df.schema(), digests)?),
        };
        // The two encodings are independent, and encoding is most of a batch's cost in the tables.
        let Writers { parquet, csv } = writers;
        let (parquet, csv) = rayon::join(|| parquet.write_batch(df), || csv.write_batch(df));
        parquet.and(csv)
    }

    fn finish(self) -> PolarsResult<()> {
        let Writers { parquet, mut csv } = self;
        parquet.finish()?;
        csv.finish()
    }
}

/// Writes a whole table at once.
pub fn write_whole(
    dir: &Path,
    name: &str,
    df: &mut DataFrame,
    digests: &Arc<Digests>,
) -> PolarsResult<()> {
    let file = |ext: &str| HashedFile::create(&dir.join(format!("{name}.{ext}")), digests);
    ParquetWriter::new(file("parquet")?).finish(df)?;
    CsvWriter::new(file("csv")?).include_header(true).finish(df)
}

pub struct Sink<'a> {
    study: &'a Study,
    dir: PathBuf,
    options: TableOptions,
    samples: Option<Writers>,
    curves_out: Option<Writers>,
    reps: Reps,
    trials: Trials,
    curves: Curves,
    checks: Vec<Check>,
    /// By trial index.
    draws: Vec<Option<TrialDraws>>,
    digests: Arc<Digests>,
}

impl<'a> Sink<'a> {
    /// Tables for `study` into `dir`, which must exist.
    pub fn new(study: &'a Study, dir: &Path, options: TableOptions) -> Sink<'a> {
        Sink {
            study,
            dir: dir.to_path_buf(),
            options,
            samples: None,
            curves_out: None,
            reps: Reps::default(),
            trials: Trials::default(),
            curves: Curves::new(study),
            checks: Vec::new(),
            draws: vec![None; study.trials.len()],
            digests: Digests::new(),
        }
    }

    /// The digests of the table files, each there once its file is closed.
    pub fn digests(&self) -> Arc<Digests> {
        Arc::clone(&self.digests)
    }

    /// Adds a batch of trials, in plan order; the rows of each table follow the order they were added in.
    pub fn add(&mut self, batch: &[TrialOutcome]) -> PolarsResult<()> {
        let study = self.study;
        for o in batch {
            self.reps.add(o);
            self.trials.add(o);
            self.checks.extend(overload::check(study, o));
            if study.statistics.spm.within_subject {
                let reps = o.curves.iter().map(|c| c.torque.clone()).collect();
                self.curves.set_reps(o.trial, reps);
            }
            if let Some(d) = &o.draws {
                self.draws[o.trial] = Some(d.clone());
            }
        }
        if self.options.samples {
            let df = frames::samples(study, batch)?;
            Writers::write(&mut self.samples, &self.dir, "samples", &df, &self.digests)?;
        }
        let mut curves = frames::curves(study, batch)?;
        self.remember(&curves)?;
        let curves = curves.drop_in_place("trial").map(|_| curves)?;
        Writers::write(
            &mut self.curves_out,
            &self.dir,
            "curves",
            &curves,
            &self.digests,
        )
    }

    /// Keeps each trial's mean curve (rows arrive sorted by trial, then percent).
    fn remember(&mut self, df: &DataFrame) -> PolarsResult<()> {
        let trial = df.column("trial")?.u32()?;
        let torque = numbers(df, "torque_mean_nm")?;
        let inertial = numbers(df, "inertial_mean_nm")?;
        let (torque_sd, inertial_sd) = if self.options.curve_sds {
            (numbers(df, "torque_sd_nm")?, numbers(df, "inertial_sd_nm")?)
        } else {
            (Vec::new(), Vec::new())
        };
        let slice = |v: &[f64], r: std::ops::Range<usize>| {
            v.get(r).map(<[f64]>::to_vec).unwrap_or_default()
        };
        let mut start = 0;
        while start < df.height() {
            let t = trial.get(start).unwrap_or_default();
            let mut end = start + 1;
            while end < df.height() && trial.get(end) == Some(t) {
                end += 1;
            }
            self.curves.set(
                t as usize,
                Curve {
                    percent: Vec::new(),
                    torque_mean: torque[start..end].to_vec(),
                    torque_sd: slice(&torque_sd, start..end),
                    inertial_mean: inertial[start..end].to_vec(),
                    inertial_sd: slice(&inertial_sd, start..end),
                    band_low: Vec::new(),
                    band_high: Vec::new(),
                },
            );
            start = end;
        }
        Ok(())
    }

    /// Closes the batched tables and computes the whole-study ones (reps, summary, comparison and the
    /// analyses), which the returned [`PendingTables`] writes.
    pub fn finish(mut self) -> PolarsResult<(StudyTables, PendingTables)> {
        let study = self.study;
        if self.options.samples && self.samples.is_none() {
            let df = frames::samples(study, &[])?;
            Writers::write(&mut self.samples, &self.dir, "samples", &df, &self.digests)?;
        }
        if self.curves_out.is_none() {
            let mut df = frames::curves(study, &[])?;
            df.drop_in_place("trial")?;
            Writers::write(
                &mut self.curves_out,
                &self.dir,
                "curves",
                &df,
                &self.digests,
            )?;
        }
        for w in [self.samples.take(), self.curves_out.take()]
            .into_iter()
            .flatten()
        {
            w.finish()?;
        }
        let reps = std::mem::take(&mut self.reps).frame(study)?;
        let trials = std::mem::take(&mut self.trials).frame(study)?;
        let summary = summary_table(&reps, &trials)?;
        let mut tables = StudyTables {
            reps: DataFrame::empty(),
            summary: DataFrame::empty(),
            comparison: DataFrame::empty(),
            curves: self.curves,
            spm: Vec::new(),
            uncertainty: Vec::new(),
            draw_trials: (
                self.draws.iter().flatten().count(),
                self.draws.iter().flatten().filter(|d| d.affine).count(),
            ),
            overload: std::mem::take(&mut self.checks),
        };
        tables.comparison = comparison_table(study, &summary, &tables.curves)?;
        tables.spm = crate::analysis::spm::tests(study, &tables.curves);
        let [tests, clusters, field] = analysis::spm(study, &tables.spm)?;
        let mut whole: Vec<(&str, DataFrame)> = vec![
            ("spm", tests),
            ("spm_clusters", clusters),
            ("spm_field", field),
        ];
        if let Some(u) = &study.statistics.uncertainty {
            let bands = analysis::bands(study, &mut tables.curves, &self.draws, u.interval)?;
            let (compared, rows) =
                analysis::uncertainty_comparison(study, &tables.curves, &self.draws, u.interval)?;
            whole.push(("uncertainty", bands));
            whole.push(("uncertainty_comparison", compared));
            tables.uncertainty = rows;
        }
        if study.overload.is_some() {
            whole.push(("overload", analysis::overload(study, &tables.overload)?));
        }
        // The tables are in memory now; encoding them to files is left to the caller, to run beside the report.
        let mut kept = vec![
            ("reps", reps.clone()),
            ("summary", summary.clone()),
            ("comparison", tables.comparison.clone()),
        ];
        kept.append(&mut whole);
        tables.reps = reps;
        tables.summary = summary;
        Ok((
            tables,
            PendingTables {
                dir: self.dir.clone(),
                tables: kept,
                digests: Arc::clone(&self.digests),
            },
        ))
    }
}

/// The whole-study tables computed but not yet written. Dropping it writes nothing.
#[must_use = "the tables are only written by `write`"]
pub struct PendingTables {
    dir: PathBuf,
    tables: Vec<(&'static str, DataFrame)>,
    digests: Arc<Digests>,
}

impl PendingTables {
    /// Writes every table, Parquet and CSV, each table on a worker of its own: encoding them is most of the cost.
    pub fn write(mut self) -> PolarsResult<()> {
        use rayon::prelude::*;
        let (dir, digests) = (&self.dir, &self.digests);
        self.tables
            .par_iter_mut()
            .try_for_each(|(name, df)| write_whole(dir, name, df, digests))
    }
}
