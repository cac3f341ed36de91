use super::*;
use armbench_plugin_api::{SegmentParams, SubjectParams};

fn request(movement: &str) -> CaptureRequest {
    let seg = |l, m, c, k| SegmentParams {
        length_m: l,
        mass_kg: m,
        com_ratio: c,
        gyration_ratio: k,
    };
    CaptureRequest {
        trial_id: "male/lateral-raise/dumbbell/1kg".into(),
        subject: SubjectParams {
            id: "male".into(),
            sex: "male".into(),
            body_mass_kg: 77.0,
            upper_arm: seg(0.280, 2.09, 0.5772, 0.285),
            forearm: seg(0.352, 1.25, 0.4574, 0.276),
        },
        exercise_id: "lateral-raise".into(),
        movement: movement.into(),
        device_id: "dumbbell".into(),
        load_kg: 1.0,
        range_deg: [0.0, 90.0],
        lift_s: 1.0,
        lower_s: 1.0,
        repetitions: 5,
        rate_hz: 100.0,
        markers: ["C7", "CLAV", "RSHO", "RLEL", "RMEL", "RMWR", "RLWR", "RFIN"]
            .map(String::from)
            .to_vec(),
        seed: 7,
        file: None,
        inspect: false,
    }
}

fn quiet() -> serde_json::Value {
    serde_json::json!({"noise_mm": 0.0, "range_variability": 0.0, "tempo_variability": 0.0, "gaps": 0})
}

#[test]
fn noise_free_capture_has_the_requested_timeline() {
    let mut sim = SimulatedCapture::new(&quiet()).expect("config");
    let t = sim.capture(&request("lateral_raise")).expect("capture");
    // 0.8 lead + 5 × 2 s + 4 × 0.5 rest + 0.8 lead = 13.6 s at 100 Hz, both ends included.
    assert_eq!(t.rows().expect("rows"), 1361);
    let theta = t.get("truth.theta_u").expect("truth");
    let peak = theta.iter().cloned().fold(f64::MIN, f64::max);
    assert!((peak - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // Elbow 280 mm below RSHO at rest, beside it by the epicondyle half-width.
    let (z_sho, z_lel) = (
        t.get("RSHO.z").expect("z")[0],
        t.get("RLEL.z").expect("z")[0],
    );
    assert!((z_sho - z_lel - 0.280).abs() < 1e-12);
}

#[test]
fn same_seed_same_capture_and_noise_has_the_configured_size() {
    let config = serde_json::json!({"gaps": 0});
    let a = SimulatedCapture::new(&config)
        .expect("config")
        .capture(&request("curl"))
        .expect("capture");
    let b = SimulatedCapture::new(&config)
        .expect("config")
        .capture(&request("curl"))
        .expect("capture");
    assert_eq!(a, b);
    // RSHO never moves, so its spread is the noise alone: 0.5 mm.
    let x = a.get("RSHO.x").expect("x");
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt();
    assert!((sd * 1000.0 - 0.5).abs() < 0.05, "{sd}");
}

#[test]
fn failing_reps_and_gaps_are_where_configured() {
    let config = serde_json::json!({"failing_reps": [{"rep": 2, "kind": "short_range"}, {"rep": 3, "kind": "long_gap"}],
        "range_variability": 0.0});
    let t = SimulatedCapture::new(&config)
        .expect("config")
        .capture(&request("front_raise"))
        .expect("capture");
    let reps = t.meta["reps"].as_array().expect("reps");
    assert!((reps[1]["range_deg"].as_f64().expect("range") - 45.0).abs() < 1e-9);
    let peak3 = (reps[2]["peak_s"].as_f64().expect("peak") * 100.0).round() as usize;
    assert!(t.get("RLEL.x").expect("x")[peak3].is_nan());
    let nans = t
        .get("RMEL.y")
        .expect("y")
        .iter()
        .filter(|v| v.is_nan())
        .count();
    assert!(nans >= 30, "{nans}");
}

/// A minimum-jerk move of amplitude A over T peaks at 1.875 A / T halfway: 1.875 × 90° / 0.75 s = 225 deg/s
/// for the jerky rep against 168.75 deg/s for the others, with the tempo variability left on.
#[test]
fn jerky_rep_is_three_quarters_as_long_and_peaks_at_the_closed_form_velocity() {
    let mut config = quiet();
    config["failing_reps"] = serde_json::json!([{"rep": 2, "kind": "jerky"}]);
    config["tempo_variability"] = serde_json::json!(0.04);
    let t = SimulatedCapture::new(&config)
        .expect("config")
        .capture(&request("lateral_raise"))
        .expect("capture");
    let reps = t.meta["reps"].as_array().expect("reps");
    let lift = |r: &serde_json::Value| {
        r["peak_s"].as_f64().expect("peak") - r["start_s"].as_f64().expect("start")
    };
    assert!((lift(&reps[1]) - 0.75).abs() < 1e-9, "{}", lift(&reps[1]));
    let velocity = t.get("truth.dtheta_u").expect("truth");
    let onset = (reps[1]["start_s"].as_f64().expect("start") * 100.0).round() as usize;
    let peak = velocity[onset..onset + 75]
        .iter()
        .fold(0.0f64, |m, v| m.max(*v))
        .to_degrees();
    // Sampled at 100 Hz, the peak at 0.375 s falls between samples: within 0.2 %.
    assert!((peak / 225.0 - 1.0).abs() < 2e-3, "{peak}");
}

#[test]
fn bad_configuration_is_refused() {
    for bad in [
        serde_json::json!({"noise_mm": -1.0}),
        serde_json::json!({"noise": 0.5}),
        serde_json::json!({"gap_frames": [5, 2]}),
        serde_json::json!({"failing_reps": [{"rep": 0, "kind": "too_fast"}]}),
    ] {
        assert!(SimulatedCapture::new(&bad).is_err(), "{bad}");
    }
    let mut sim = SimulatedCapture::new(
        &serde_json::json!({"failing_reps": [{"rep": 9, "kind": "too_fast"}]}),
    )
    .expect("c");
    assert!(sim.capture(&request("curl")).is_err());
}

#[test]
fn a_raise_can_hold_the_elbow_bent_for_an_exercise_with_its_own_movement_name() {
    let mut config = quiet();
    config["simulate_as"] = "front_raise".into();
    config["elbow_deg"] = 90.0.into();
    let t = SimulatedCapture::new(&config)
        .expect("config")
        .capture(&request("bent_arm_front_raise"))
        .expect("capture");
    let (u, f) = (
        t.get("truth.theta_u").expect("u"),
        t.get("truth.theta_f").expect("f"),
    );
    assert!(
        u.iter()
            .zip(f)
            .all(|(u, f)| (f - u - 90f64.to_radians()).abs() < 1e-12)
    );
    assert_eq!(
        t.get("truth.dtheta_u").expect("u"),
        t.get("truth.dtheta_f").expect("f")
    );
    // At the top of a rep (θ_u = 90°) the upper arm points forward and the forearm straight up: the wrist lies
    // 280 mm in front of RSHO and 352 − 40 = 312 mm above the elbow, in the sagittal plane (x unchanged).
    let top = u
        .iter()
        .position(|v| (v - std::f64::consts::FRAC_PI_2).abs() < 1e-12)
        .expect("a frame at the top");
    let at = |name: &str, axis: &str| t.get(&format!("{name}.{axis}")).expect("marker")[top];
    let wrist = |axis: &str| (at("RMWR", axis) + at("RLWR", axis)) / 2.0;
    let elbow = |axis: &str| (at("RLEL", axis) + at("RMEL", axis)) / 2.0;
    assert!((elbow("y") - at("RSHO", "y") - 0.280).abs() < 1e-12);
    assert!((elbow("z") - at("RSHO", "z")).abs() < 1e-12);
    assert!((wrist("z") - elbow("z") - 0.312).abs() < 1e-12);
    assert!((wrist("y") - elbow("y")).abs() < 1e-12);
    assert!((wrist("x") - at("RSHO", "x")).abs() < 1e-12);
}

#[test]
fn a_movement_it_does_not_know_and_a_bent_elbow_in_a_curl_are_refused() {
    let err = SimulatedCapture::new(&quiet())
        .expect("config")
        .capture(&request("bent_arm_front_raise"))
        .expect_err("unknown");
    assert!(
        err.0.contains("found `bent_arm_front_raise`") && err.0.contains("simulate_as"),
        "{}",
        err.0
    );
    let mut config = quiet();
    config["elbow_deg"] = 30.0.into();
    let err = SimulatedCapture::new(&config)
        .expect("config")
        .capture(&request("curl"))
        .expect_err("curl");
    assert!(
        err.0.starts_with("elbow_deg: holds the elbow in a raise"),
        "{}",
        err.0
    );
    for (bad, needle) in [
        (
            serde_json::json!({"simulate_as": "squat"}),
            "simulate_as: expected one of",
        ),
        (
            serde_json::json!({"elbow_deg": 170}),
            "elbow_deg: expected 0 to 150",
        ),
        (
            serde_json::json!({"elbow_deg": -5}),
            "elbow_deg: expected 0 to 150",
        ),
    ] {
        match SimulatedCapture::new(&bad) {
            Ok(_) => panic!("{bad} was accepted"),
            Err(e) => assert!(e.0.contains(needle), "{bad}: {}", e.0),
        }
    }
}
