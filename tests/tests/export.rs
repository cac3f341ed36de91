//! `--export opensim`: a .mot and a .sto per trial, whose values are the run's own.

use armbench_e2e::{armbench, bundled, stderr};
use polars::prelude::*;

#[test]
fn opensim_files_hold_every_frame_and_the_runs_torques() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let o = armbench(&[
        "run",
        bundled().to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
        "--export",
        "opensim",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let files: Vec<_> = std::fs::read_dir(out.join("opensim"))
        .expect("opensim folder")
        .flatten()
        .collect();
    assert_eq!(files.len(), 2 * 24);

    let sto = std::fs::read_to_string(out.join("opensim/male_lateral-raise_dumbbell_1kg.sto"))
        .expect("sto");
    let lines: Vec<&str> = sto.lines().collect();
    let rows: usize = lines[2]
        .strip_prefix("nRows=")
        .and_then(|n| n.parse().ok())
        .expect("nRows");
    let end = lines
        .iter()
        .position(|l| *l == "endheader")
        .expect("endheader");
    assert_eq!(
        lines.len(),
        end + 2 + rows,
        "header, column names, then nRows rows"
    );
    assert!(lines[end + 1].starts_with("time\tshoulder_moment\t"));

    // A sample of the samples table, found in the .sto by its time.
    let file = std::fs::File::open(out.join("tables/samples.parquet")).expect("samples");
    let df = ParquetReader::new(file)
        .finish()
        .expect("parquet")
        .lazy()
        .filter(
            col("subject")
                .eq(lit("male"))
                .and(col("exercise").eq(lit("lateral-raise")))
                .and(col("device").eq(lit("dumbbell")))
                .and(col("load_kg").eq(lit(1.0))),
        )
        .collect()
        .expect("filter");
    let at = df.height() / 2;
    let time = df
        .column("time_s")
        .expect("time")
        .f64()
        .expect("f64")
        .get(at)
        .expect("t");
    let tau = df
        .column("tau_shoulder")
        .expect("tau")
        .f64()
        .expect("f64")
        .get(at)
        .expect("tau");
    let row = lines[end + 2..]
        .iter()
        .find(|l| l.starts_with(&format!("{time:.6}\t")))
        .expect("row at that time");
    let value: f64 = row
        .split('\t')
        .nth(1)
        .and_then(|v| v.parse().ok())
        .expect("value");
    assert!((value - tau).abs() < 1e-7, "{value} vs {tau}");
}
