//! The example protocols of the plugins written from the template, run by the real binary: each writes its report,
//! and what their descriptions say of the numbers holds.

use armbench_e2e::tables::{f64s, read, strs};
use armbench_e2e::{armbench, root, stderr};

const G: f64 = 9.81;

/// The example's output folder, in a temporary folder removed when the caller drops it.
fn run(example: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let protocol = root().join("protocols/examples").join(example);
    let o = armbench(&[
        "run",
        protocol.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{example}: {}", stderr(&o));
    assert!(out.join("report.pdf").is_file(), "{example}: no report");
    (dir, out)
}

#[test]
fn the_elastic_band_matches_the_dumbbells_peak_but_not_its_shape() {
    let (_dir, out) = run("elastic-band.yaml");
    let c = read(&out, "comparison");
    let (subject, exercise, device) = (
        strs(&c, "subject"),
        strs(&c, "exercise"),
        strs(&c, "device"),
    );
    let (load, pct, r) = (
        f64s(&c, "load_kg"),
        f64s(&c, "peak_difference_pct"),
        f64s(&c, "pearson_r"),
    );
    let row = |s: &str, e: &str, d: &str, l: f64| {
        (0..c.height())
            .find(|&i| subject[i] == s && exercise[i] == e && device[i] == d && load[i] == l)
            .unwrap_or_else(|| panic!("no comparison row {s} {e} {d} {l}"))
    };
    let mut conditions = 0;
    for s in ["male", "female"] {
        for e in ["lateral-raise", "front-raise", "curl"] {
            for l in [1.0, 3.0] {
                let (band, exo) = (row(s, e, "band", l), row(s, e, "exoskeleton", l));
                // Matched statically at the peak, the band's peak in the run stays close to the dumbbell's.
                assert!(pct[band].abs() < 7.0, "{s} {e} {l} kg: {}", pct[band]);
                // Its curve follows the dumbbell's less than the exoskeleton's does, in every condition.
                assert!(
                    r[band] < r[exo],
                    "{s} {e} {l} kg: r {} vs {}",
                    r[band],
                    r[exo]
                );
                if e == "curl" {
                    assert!(r[band] < 0.1, "{s} curl {l} kg: r {}", r[band]);
                }
                conditions += 1;
            }
        }
    }
    assert_eq!(conditions, 12);
    // A band has no mass, so it adds no inertia.
    let summary = read(&out, "summary");
    let devices = strs(&summary, "device");
    let added = f64s(&summary, "inertia_device_kg_m2");
    let band: Vec<f64> = (0..summary.height())
        .filter(|&i| devices[i] == "band")
        .map(|i| added[i])
        .collect();
    assert_eq!(band.len(), 12);
    assert!(band.iter().all(|&v| v == 0.0), "{band:?}");
}

#[test]
fn the_bent_arm_front_raise_peaks_where_its_lever_arm_is_longest() {
    let (_dir, out) = run("bent-arm-front-raise.yaml");
    let curves = read(&out, "curves");
    let (subject, exercise, load) = (
        strs(&curves, "subject"),
        strs(&curves, "exercise"),
        f64s(&curves, "load_kg"),
    );
    let (angle, gravity) = (
        f64s(&curves, "angle_mean_deg"),
        f64s(&curves, "gravity_mean_nm"),
    );
    // (r_u, m_u, ζ, r_f, m_f, ξ) of Table 2.
    for (s, [ru, mu, z, rf, mf, x]) in [
        ("male", [0.280, 2.09, 0.5772, 0.352, 1.25, 0.4574]),
        ("female", [0.263, 1.53, 0.5754, 0.335, 0.63, 0.4559]),
    ] {
        for m in [1.0, 3.0] {
            // With the forearm 90° ahead of the upper arm, the weights' moment about the shoulder is
            // g (A sin θ + B cos θ): A = (m_u ζ + m_f + m) r_u, B = (m_f ξ + m) r_f. It peaks at
            // tan θ = A / B, at g √(A² + B²), where the straight arm's g (A + (m_f ξ + m) r_f) peaks at 90°.
            let a = (mu * z + mf + m) * ru;
            let b = (mf * x + m) * rf;
            let peak = |e: &str| {
                (0..curves.height())
                    .filter(|&i| subject[i] == s && exercise[i] == e && load[i] == m)
                    .max_by(|&i, &j| gravity[i].total_cmp(&gravity[j]))
                    .map(|i| (gravity[i], angle[i]))
                    .expect("a curve")
            };
            let (bent, at) = peak("bent-arm-front-raise");
            let expected = G * a.hypot(b);
            assert!(
                (bent - expected).abs() < 0.005 * expected,
                "{s} {m} kg: {bent} vs {expected}"
            );
            let top = (a / b).atan().to_degrees();
            assert!(
                (at - top).abs() < 3.0,
                "{s} {m} kg: peak at {at}°, expected {top}°"
            );
            let (straight, at) = peak("front-raise");
            let expected = G * (a + b);
            assert!(
                (straight - expected).abs() < 0.005 * expected,
                "{s} {m} kg: {straight} vs {expected}"
            );
            assert!((at - 90.0).abs() < 3.0, "{s} {m} kg: peak at {at}°");
        }
    }
}
