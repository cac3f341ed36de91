use super::*;

/// Markers for an arm at known angles, built by hand in a lab frame where the subject faces +y.
fn pose(theta_u: f64, theta_f: f64, plane: &str) -> Table {
    let s = [0.2, 0.0, 1.4];
    let h = match plane {
        "frontal" => [1.0, 0.0, 0.0],
        _ => [0.0, 1.0, 0.0],
    };
    let normal = match plane {
        "frontal" => [0.0, 1.0, 0.0],
        _ => [1.0, 0.0, 0.0],
    };
    let point = |base: [f64; 3], len: f64, th: f64| {
        [
            base[0] + len * th.sin() * h[0],
            base[1] + len * th.sin() * h[1],
            base[2] - len * th.cos(),
        ]
    };
    let off = |p: [f64; 3], k: f64| {
        [
            p[0] + k * normal[0],
            p[1] + k * normal[1],
            p[2] + k * normal[2],
        ]
    };
    let e = point(s, 0.28, theta_u);
    let w = point(e, 0.31, theta_f);
    let fin = point(e, 0.39, theta_f);
    let mut t = Table::new();
    let markers = [
        ("C7", [0.02, -0.07, 1.46]),
        ("CLAV", [0.02, 0.08, 1.38]),
        ("RSHO", s),
        ("RLEL", off(e, 0.035)),
        ("RMEL", off(e, -0.035)),
        ("RMWR", off(w, 0.025)),
        ("RLWR", off(w, -0.025)),
        ("RFIN", fin),
    ];
    for (name, p) in markers {
        for (axis, v) in ["x", "y", "z"].iter().zip(p) {
            t.push(format!("{name}.{axis}"), vec![v]);
        }
    }
    t
}

fn angles(movement: &str, markers: &Table) -> (f64, f64) {
    let mut plugin =
        UpperLimbExercises::new(&serde_json::json!({ "movement": movement })).expect("config");
    let request = AnglesRequest {
        trial_id: "t".into(),
        movement: movement.into(),
        rate_hz: 100.0,
        nominal_deg: None,
    };
    let out = plugin.angles(&request, markers).expect("angles");
    (
        out.get("theta_u").expect("theta_u")[0],
        out.get("theta_f").expect("theta_f")[0],
    )
}

#[test]
fn recovers_the_angles_the_markers_were_built_from() {
    for (movement, plane, tu, tf) in [
        ("lateral_raise", "frontal", 0.7, 0.7),
        ("front_raise", "sagittal", 1.4, 1.4),
        ("curl", "sagittal", 0.0, 1.9),
        ("curl", "sagittal", 0.05, 0.3),
    ] {
        let (u, f) = angles(movement, &pose(tu, tf, plane));
        assert!(
            (u - tu).abs() < 1e-12 && (f - tf).abs() < 1e-12,
            "{movement}: {u} {f} vs {tu} {tf}"
        );
    }
}

#[test]
fn missing_marker_is_named() {
    let mut t = pose(0.5, 0.5, "frontal");
    t.columns.retain(|(n, _)| !n.starts_with("RMEL"));
    let mut plugin = UpperLimbExercises::new(&serde_json::json!({ "movement": "lateral_raise" }))
        .expect("config");
    let request = AnglesRequest {
        trial_id: "t".into(),
        movement: "lateral_raise".into(),
        rate_hz: 100.0,
        nominal_deg: None,
    };
    let err = plugin.angles(&request, &t).expect_err("must fail");
    assert!(err.0.contains("RMEL"), "{}", err.0);
}

#[test]
fn unknown_movement_is_refused_with_the_choices() {
    let err = UpperLimbExercises::new(&serde_json::json!({ "movement": "squat" }))
        .err()
        .expect("must fail");
    assert!(
        err.0.contains("lateral_raise") && err.0.contains("squat"),
        "{}",
        err.0
    );
}

#[test]
fn nominal_posture_keeps_the_arm_straight_in_raises_and_the_upper_arm_still_in_curls() {
    for (movement, upper_follows) in [
        ("lateral_raise", true),
        ("front_raise", true),
        ("curl", false),
    ] {
        let mut plugin =
            UpperLimbExercises::new(&serde_json::json!({ "movement": movement })).expect("config");
        let request = AnglesRequest {
            trial_id: "design".into(),
            movement: movement.into(),
            rate_hz: 100.0,
            nominal_deg: Some(vec![0.0, 45.0, 90.0]),
        };
        let out = plugin.angles(&request, &Table::new()).expect("posture");
        let (u, f) = (
            out.get("theta_u").expect("theta_u"),
            out.get("theta_f").expect("theta_f"),
        );
        let quarter = std::f64::consts::FRAC_PI_4;
        assert!((f[1] - quarter).abs() < 1e-12, "{movement}: {f:?}");
        let expected_u = if upper_follows { quarter } else { 0.0 };
        assert!((u[1] - expected_u).abs() < 1e-12, "{movement}: {u:?}");
    }
}
