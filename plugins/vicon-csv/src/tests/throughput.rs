//! Measurements, not checks: run with
//! `cargo test --release -p armbench-plugin-vicon-csv -- --ignored --nocapture throughput`.

use std::time::Instant;

use super::{TENNIS, fixture};
use crate::{read, read_from};

/// Peak resident memory of this process so far, from Linux's `/proc`; `None` elsewhere.
fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

#[test]
#[ignore = "a measurement"]
fn throughput_on_the_tennis_file() {
    let path = fixture(TENNIS);
    let bytes = std::fs::read(&path).expect("fixture");
    let mb = bytes.len() as f64 / 1e6;
    let runs = 40;
    let start = Instant::now();
    for _ in 0..runs {
        read(&path).expect("reads");
    }
    let from_file = runs as f64 * mb / start.elapsed().as_secs_f64();
    let start = Instant::now();
    for _ in 0..runs {
        read_from(bytes.as_slice(), "tennis").expect("reads");
    }
    let from_memory = runs as f64 * mb / start.elapsed().as_secs_f64();
    eprintln!(
        "tennis file, {mb:.2} MB: {from_file:.0} MB/s from the file, {from_memory:.0} MB/s from memory"
    );
}

#[test]
#[ignore = "a measurement"]
fn memory_on_a_large_file() {
    // Written row by row, so that the measurement starts with nothing big in memory.
    let (markers, frames) = (40, 60_000);
    let path =
        std::env::temp_dir().join(format!("armbench-vicon-large-{}.csv", std::process::id()));
    {
        use std::io::Write;
        let mut out = std::io::BufWriter::new(std::fs::File::create(&path).expect("temp file"));
        let labels: Vec<String> = (0..markers).map(|i| format!("S:M{i},,")).collect();
        writeln!(out, "Trajectories\n100\n,,{}", labels.join(",")).expect("write");
        writeln!(out, "Frame,Sub Frame{}", ",X,Y,Z".repeat(markers)).expect("write");
        writeln!(out, ",{}", ",mm,mm,mm".repeat(markers)).expect("write");
        for f in 0..frames {
            write!(out, "{},0", f + 1).expect("write");
            for m in 0..markers {
                let t = (f * markers + m) as f64;
                write!(
                    out,
                    ",{:.5},{:.4},{:.3}",
                    1000.0 * (t * 1e-3).sin(),
                    500.0 + t * 1e-4,
                    -250.0 * (t * 7e-4).cos()
                )
                .expect("write");
            }
            writeln!(out).expect("write");
        }
    }
    let size = std::fs::metadata(&path).expect("size").len() as f64 / 1e6;
    let before = peak_rss_mb();
    let start = Instant::now();
    let capture = read(&path).expect("reads");
    let seconds = start.elapsed().as_secs_f64();
    let after = peak_rss_mb();
    assert_eq!(capture.trajectories().rows(), frames);
    let labels = capture.trajectories().labels.len();
    let _ = std::fs::remove_file(&path);
    eprintln!(
        "{size:.0} MB file: {:.0} MB/s; peak RSS {before:?} MB before, {after:?} MB after (values alone: {:.0} MB)",
        size / seconds,
        (frames * labels * 3 * 8) as f64 / 1e6
    );
}
