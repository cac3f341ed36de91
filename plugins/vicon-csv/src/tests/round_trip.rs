//! `write_trajectories` then `read` gives the positions back within the printed precision.

use crate::{Problem, TrajectoryExport, WriteError, read_from, write_trajectories};

/// Half of the last printed digit (1e-6 mm), in metres, plus the rounding of the mm → m division.
const PRINTED: f64 = 0.5e-9 + 1e-15;

fn positions(frames: usize, markers: usize) -> Vec<[f64; 3]> {
    (0..frames * markers)
        .map(|i| {
            let t = i as f64;
            if i % 17 == 5 {
                [f64::NAN; 3]
            } else {
                [
                    1_234.567_891_234 * (t * 0.37).sin(),
                    -0.000_4 * t,
                    1.0e-7 + 98_765.432_1 * (t * 0.11).cos(),
                ]
            }
        })
        .collect()
}

fn round_trip(subject: Option<&str>, first_frame: u64) {
    let labels: Vec<String> = ["C7", "CLAV", "RSHO", "RLEL"].map(String::from).to_vec();
    let data = positions(50, labels.len());
    let export = TrajectoryExport {
        rate_hz: 200.0,
        subject,
        first_frame,
        labels: &labels,
        positions_mm: &data,
    };
    let mut text = Vec::new();
    write_trajectories(&mut text, &export).expect("writes");
    assert!(!text.contains(&b'\r'), "LF line endings");

    let c = read_from(text.as_slice(), "written.csv").expect("reads back");
    let t = c.trajectories();
    assert_eq!(t.rate_hz, 200.0);
    assert_eq!(t.rows(), 50);
    assert_eq!(t.first_frame(), Some(first_frame));
    let names: Vec<&str> = t.labels.iter().map(|l| l.name.as_str()).collect();
    let expected: Vec<String> = match subject {
        Some(s) => labels.iter().map(|l| format!("{s}:{l}")).collect(),
        None => labels.clone(),
    };
    assert_eq!(names, expected);
    for (frame, row) in data.chunks(labels.len()).enumerate() {
        for (marker, mm) in row.iter().enumerate() {
            let found = t.labels[marker].xyz(frame).expect("row");
            for (f, e) in found.iter().zip(mm) {
                if e.is_nan() {
                    assert!(f.is_nan(), "gap at frame {frame}");
                } else {
                    assert!((f - e / 1000.0).abs() <= PRINTED, "{f} m vs {e} mm");
                }
            }
        }
    }
    assert_eq!(
        t.empty_cells,
        3 * data.iter().filter(|p| p[0].is_nan()).count()
    );
}

#[test]
fn written_trajectories_read_back_within_the_printed_precision() {
    round_trip(None, 1);
    round_trip(Some("Daphnee"), 100);
}

#[test]
fn what_cannot_be_written_is_refused() {
    let labels = vec!["A".to_string(), "B".to_string()];
    let data = positions(3, 2);
    let export = |rate_hz, labels: &'static [&str]| {
        let labels: Vec<String> = labels.iter().map(|l| l.to_string()).collect();
        let mut out = Vec::new();
        let data = positions(3, 2);
        write_trajectories(
            &mut out,
            &TrajectoryExport {
                rate_hz,
                subject: None,
                first_frame: 1,
                labels: &labels,
                positions_mm: &data,
            },
        )
    };
    assert!(matches!(export(0.0, &["A", "B"]), Err(WriteError::Rate(_))));
    assert!(matches!(
        export(f64::NAN, &["A", "B"]),
        Err(WriteError::Rate(_))
    ));
    assert!(matches!(
        export(100.0, &["A", "B", "C", "D"]),
        Err(WriteError::Shape { .. })
    ));
    assert!(matches!(
        export(100.0, &["A", "B,C"]),
        Err(WriteError::Label(_))
    ));
    assert!(matches!(
        export(100.0, &["A", ""]),
        Err(WriteError::Label(_))
    ));
    let mut out = Vec::new();
    let bad_subject = TrajectoryExport {
        rate_hz: 100.0,
        subject: Some("a:b"),
        first_frame: 1,
        labels: &labels,
        positions_mm: &data,
    };
    assert!(matches!(
        write_trajectories(&mut out, &bad_subject),
        Err(WriteError::Subject(_))
    ));
    // Nothing was written for a refused export, and an empty output is not a capture.
    let e = read_from(out.as_slice(), "x.csv").expect_err("empty");
    assert_eq!(e.problem, Problem::Empty);
}
