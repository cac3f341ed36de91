//! The pyomeca trial exists as a Nexus CSV and as a C3D: the C3D reader must see what the CSV says. The CSV is
//! split here by hand, independently of the vicon-csv plugin (whose own tests check it; two plugin libraries
//! cannot link into one test binary, as both export the entry symbol).

use armbench_e2e::root;

/// One unit of a value's sixth significant digit: the CSV prints about six.
fn printed_precision(v: f64) -> f64 {
    if v.abs() < 1e-3 {
        1e-8
    } else {
        10f64.powf(v.abs().log10().floor() - 5.0)
    }
}

#[test]
fn the_csv_and_the_c3d_of_the_pyomeca_trial_agree() {
    let text = std::fs::read_to_string(
        root().join("plugins/vicon-csv/tests/data/pyomeca-upper-limb-markers.csv"),
    )
    .expect("csv");
    let lines: Vec<Vec<&str>> = text
        .lines()
        .map(|l| l.trim_end_matches(',').split(',').collect())
        .collect();
    // Line 3 holds the names at the first column of each X, Y, Z group; data from line 6 to the blank line.
    let names: Vec<(usize, &str)> = lines[2]
        .iter()
        .enumerate()
        .filter(|(_, n)| !n.is_empty())
        .map(|(i, n)| (i, *n))
        .collect();
    let rows: Vec<&Vec<&str>> = lines[5..].iter().take_while(|r| r.len() > 1).collect();
    let c3d = armbench_plugin_c3d::read(
        root().join("plugins/c3d/tests/data/pyomeca-upper-limb-markers-analogs.c3d"),
    )
    .expect("c3d");
    let csv_labels: Vec<&str> = names.iter().map(|(_, n)| *n).collect();
    let c3d_labels: Vec<&str> = c3d.markers().map(|p| p.label.as_str()).collect();
    assert_eq!(csv_labels, c3d_labels);
    assert_eq!(rows.len(), 580);
    assert_eq!(c3d.frames, 580);
    let cell = |row: &Vec<&str>, i: usize| -> f64 {
        row.get(i)
            .filter(|v| !v.is_empty())
            .map_or(f64::NAN, |v| v.parse().expect("number"))
    };

    let (mut compared, mut worst) = (0usize, 0.0f64);
    for (column, label) in &names {
        let point = c3d.point(label).expect("same label");
        assert_eq!(point.units, "mm");
        for (frame, row) in rows.iter().enumerate() {
            let csv_mm = [
                cell(row, *column),
                cell(row, column + 1),
                cell(row, column + 2),
            ];
            let c3d_mm = [point.x[frame], point.y[frame], point.z[frame]];
            assert_eq!(
                csv_mm.iter().any(|v| v.is_nan()),
                c3d_mm.iter().any(|v| v.is_nan()),
                "{label} frame {}: gap in one file only",
                frame + 1
            );
            for (a, b) in csv_mm.iter().zip(c3d_mm) {
                if a.is_finite() {
                    let off = (a - b).abs() / printed_precision(*a);
                    worst = worst.max(off);
                    assert!(off <= 1.0, "{label} frame {}: {a} vs {b}", frame + 1);
                    compared += 1;
                }
            }
        }
    }
    // 580 frames × 51 markers × 3, less the 915 empty cells.
    assert_eq!(compared, 580 * 51 * 3 - 915, "worst {worst}");
}
