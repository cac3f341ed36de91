use super::*;

fn refused(config: serde_json::Value, needle: &str) {
    match ElasticBand::new(&config) {
        Ok(_) => panic!("{config} was accepted"),
        Err(e) => assert!(e.0.contains(needle), "{config}: {}", e.0),
    }
}

#[test]
fn every_bad_setting_is_refused_by_name() {
    let base = |extra: serde_json::Value| {
        let mut c = serde_json::json!({ "anchor_m": [0.0, -1.4], "rest_length_m": 0.7 });
        if let (Some(c), Some(e)) = (c.as_object_mut(), extra.as_object()) {
            c.extend(e.clone());
        }
        c
    };
    let row = |s: f64, f: f64| serde_json::json!({ "stretch_m": s, "force_n": f });
    for (config, needle) in [
        (
            serde_json::json!({ "rest_length_m": 0.7, "stiffness_n_per_m": 40 }),
            "missing field `anchor_m`",
        ),
        (
            base(serde_json::json!({ "rest_length_m": 0.0, "stiffness_n_per_m": 40 })),
            "rest_length_m: expected a positive length in m, found 0",
        ),
        (
            base(serde_json::json!({ "stiffness_n_per_m": -5 })),
            "stiffness_n_per_m: expected a stiffness of zero or more N/m, found -5",
        ),
        (base(serde_json::json!({})), "expected a force law"),
        (
            base(serde_json::json!({ "stiffness_n_per_m": 40, "match_dumbbell_kg": "load" })),
            "stiffness_n_per_m and match_dumbbell_kg: give one",
        ),
        (
            base(serde_json::json!({ "stiffness_n_per_m": 40, "force_table": [row(0.1, 5.0)] })),
            "give one force law, not both",
        ),
        (
            base(serde_json::json!({ "match_dumbbell_kg": "heavy" })),
            "match_dumbbell_kg: expected a mass in kg or `load` (the condition's load), found \"heavy\"",
        ),
        (
            base(serde_json::json!({ "match_dumbbell_kg": -1 })),
            "match_dumbbell_kg: expected a mass of zero or more kg, found -1",
        ),
        (
            base(serde_json::json!({ "force_table": [] })),
            "force_table: expected at least one row",
        ),
        (
            base(serde_json::json!({ "force_table": [row(0.2, 5.0), row(0.2, 6.0)] })),
            "force_table[1].stretch_m: expected more than the row before (0.2 m), found 0.2",
        ),
        (
            base(serde_json::json!({ "force_table": [row(0.1, 5.0), row(0.2, 4.0)] })),
            "force_table[1].force_n: expected at least the row before (5 N)",
        ),
        (
            base(serde_json::json!({ "force_table": [row(0.0, 3.0), row(0.2, 4.0)] })),
            "force_table[0].force_n: a band pulls nothing at its rest length, found 3 N at stretch 0",
        ),
        (
            base(serde_json::json!({ "force_table": [row(0.1, -1.0)] })),
            "force_table[0].force_n: expected a force of zero or more N, found -1",
        ),
        (
            base(serde_json::json!({ "force_table": [row(0.1, 0.0)] })),
            "force_table: every force is 0",
        ),
        (
            base(serde_json::json!({ "stiffness_n_per_m": 40, "colour": "red" })),
            "unknown field `colour`",
        ),
        // The design analysis tries the paper's printed equations on every device; a band has none.
        (
            base(serde_json::json!({ "stiffness_n_per_m": 40, "formulation": "printed" })),
            "unknown field `formulation`",
        ),
    ] {
        refused(config, needle);
    }
}

#[test]
fn an_unknown_driven_joint_is_refused() {
    let mut req = raise(1.0);
    req.driven_joint = "wrist".into();
    let err = band(serde_json::json!({
        "anchor_m": [0.0, -1.4], "rest_length_m": 0.7, "stiffness_n_per_m": 40
    }))
    .torques(&req, &straight_at(&[10.0]))
    .expect_err("wrist");
    assert_eq!(
        err.0,
        "driven_joint: expected `shoulder` or `elbow`, found `wrist`"
    );
}
