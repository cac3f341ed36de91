//! Marker positions and expected angles worked out by hand: a shoulder at the origin, a 0.3 m upper arm and a
//! 0.25 m elbow-to-wrist.

use super::*;

fn request(nominal_deg: Option<Vec<f64>>) -> AnglesRequest {
    AnglesRequest {
        trial_id: "test".into(),
        movement: MOVEMENT.into(),
        rate_hz: 100.0,
        nominal_deg,
    }
}

fn plugin(config: serde_json::Value) -> Plugin {
    let mut config = config;
    config["movement"] = MOVEMENT.into();
    Plugin::new(&config).expect("config")
}

/// Frames of the five markers; each frame gives the elbow and the wrist centre, the epicondyles and the styloids
/// lying 30 and 20 mm to either side of them along x.
fn frames(at: &[([f64; 3], [f64; 3])]) -> Table {
    let place = |name: &str, (elbow, wrist): ([f64; 3], [f64; 3])| {
        let (centre, dx) = match name {
            "RSHO" => ([0.0, 0.0, 0.0], 0.0),
            "RLEL" => (elbow, 0.03),
            "RMEL" => (elbow, -0.03),
            "RMWR" => (wrist, 0.02),
            _ => (wrist, -0.02),
        };
        [centre[0] + dx, centre[1], centre[2]]
    };
    let mut t = Table::new();
    for name in ["RSHO", "RLEL", "RMEL", "RMWR", "RLWR"] {
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            t.push(
                format!("{name}.{axis}"),
                at.iter().map(|f| place(name, *f)[k]).collect(),
            );
        }
    }
    t
}

#[test]
fn at_the_top_the_upper_arm_is_level_and_the_forearm_upright() {
    // Hanging start: elbow 0.3 m below the shoulder, wrist 0.25 m in front of it (θ_u = 0, θ_f = 90°).
    // Top: elbow 0.3 m in front at shoulder height, wrist 0.25 m above it (θ_u = 90°, θ_f = 180°).
    // Half-way: the elbow at 45°, (0, 0.3 sin 45°, −0.3 cos 45°), the forearm 90° further, at 135°.
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let out = plugin(serde_json::json!({}))
        .angles(
            &request(None),
            &frames(&[
                ([0.0, 0.0, -0.3], [0.0, 0.25, -0.3]),
                (
                    [0.0, 0.3 * s, -0.3 * s],
                    [0.0, 0.3 * s + 0.25 * s, -0.3 * s + 0.25 * s],
                ),
                ([0.0, 0.3, 0.0], [0.0, 0.3, 0.25]),
            ]),
        )
        .expect("angles");
    let deg = |name: &str| -> Vec<f64> {
        out.get(name)
            .expect("column")
            .iter()
            .map(|v| v.to_degrees())
            .collect()
    };
    for (found, expected) in deg("theta_u").iter().zip([0.0, 45.0, 90.0]) {
        assert!((found - expected).abs() < 1e-9, "θ_u {found} vs {expected}");
    }
    for (found, expected) in deg("theta_f").iter().zip([90.0, 135.0, 180.0]) {
        assert!((found - expected).abs() < 1e-9, "θ_f {found} vs {expected}");
    }
    assert_eq!(out.meta["driving"], "theta_u");
    assert_eq!(out.meta["driven_joint"], "shoulder");
    let held = out.meta["elbow_deg"].as_f64().expect("elbow");
    assert!((held - 90.0).abs() < 1e-9, "{held}");
}

#[test]
fn the_static_posture_holds_the_configured_elbow() {
    let out = plugin(serde_json::json!({ "elbow_deg": 60 }))
        .angles(&request(Some(vec![0.0, 30.0, 90.0])), &Table::new())
        .expect("angles");
    let deg = |name: &str| -> Vec<f64> {
        out.get(name)
            .expect("column")
            .iter()
            .map(|v| v.to_degrees())
            .collect()
    };
    for (found, expected) in deg("theta_u").iter().zip([0.0, 30.0, 90.0]) {
        assert!((found - expected).abs() < 1e-9, "θ_u {found}");
    }
    for (found, expected) in deg("theta_f").iter().zip([60.0, 90.0, 150.0]) {
        assert!((found - expected).abs() < 1e-9, "θ_f {found}");
    }
}

#[test]
fn a_straight_arm_raise_is_refused_as_another_movement() {
    // The wrist straight on from the elbow: θ_f − θ_u = 0, 90° from what the exercise holds.
    let err = plugin(serde_json::json!({}))
        .angles(
            &request(None),
            &frames(&[
                ([0.0, 0.0, -0.3], [0.0, 0.0, -0.55]),
                ([0.0, 0.3, 0.0], [0.0, 0.55, 0.0]),
            ]),
        )
        .expect_err("straight");
    assert!(
        err.0
            .starts_with("the elbow is flexed 0° (the median of θ_f − θ_u over the trial)")
            && err.0.contains("at 90 ± 30°"),
        "{}",
        err.0
    );
}

#[test]
fn a_missing_marker_leaves_its_frame_out() {
    let mut t = frames(&[
        ([0.0, 0.0, -0.3], [0.0, 0.25, -0.3]),
        ([0.0, 0.3, 0.0], [0.0, 0.3, 0.25]),
    ]);
    t.push("RMWR.y", vec![f64::NAN, 0.3]);
    let out = plugin(serde_json::json!({}))
        .angles(&request(None), &t)
        .expect("angles");
    let f = out.get("theta_f").expect("column");
    assert!(
        f[0].is_nan() && (f[1].to_degrees() - 180.0).abs() < 1e-9,
        "{f:?}"
    );
    assert!(out.get("theta_u").expect("column")[0].is_finite());
}

#[test]
fn bad_settings_and_other_movements_are_refused() {
    for (config, needle) in [
        (
            serde_json::json!({ "movement": "front_raise" }),
            "movement: expected `bent_arm_front_raise`, found `front_raise`",
        ),
        (
            serde_json::json!({ "movement": MOVEMENT, "elbow_deg": 170 }),
            "elbow_deg: expected 0 to 150 degrees",
        ),
        (
            serde_json::json!({ "movement": MOVEMENT, "elbow_tolerance_deg": 0 }),
            "elbow_tolerance_deg: expected a positive angle",
        ),
        (
            serde_json::json!({ "movement": MOVEMENT, "elbow": 90 }),
            "unknown field `elbow`",
        ),
    ] {
        match Plugin::new(&config) {
            Ok(_) => panic!("{config} was accepted"),
            Err(e) => assert!(e.0.contains(needle), "{config}: {}", e.0),
        }
    }
    let mut other = request(None);
    other.movement = "curl".into();
    let err = plugin(serde_json::json!({}))
        .angles(&other, &Table::new())
        .expect_err("curl");
    assert!(err.0.contains("asked for `curl`"), "{}", err.0);
}

#[test]
fn past_the_vertical_the_forearm_angle_keeps_growing() {
    // A rep that overshoots to θ_u = 95°: the forearm leans 5° back past upright, θ_f = 185°, not −175°.
    let (u, f) = (95f64.to_radians(), 185f64.to_radians());
    let elbow = [0.0, 0.3 * u.sin(), -0.3 * u.cos()];
    let wrist = [0.0, elbow[1] + 0.25 * f.sin(), elbow[2] - 0.25 * f.cos()];
    let out = plugin(serde_json::json!({}))
        .angles(&request(None), &frames(&[(elbow, wrist)]))
        .expect("angles");
    let found = out.get("theta_f").expect("column")[0].to_degrees();
    assert!((found - 185.0).abs() < 1e-9, "{found}");
}
