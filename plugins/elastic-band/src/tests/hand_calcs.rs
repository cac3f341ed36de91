use super::*;
use armbench_plugin_api::requests::torque_columns as col;

use crate::force::ForceLaw;

/// The anchor on the floor 1.40 m below the shoulder, a 0.70 m band.
fn floor(extra: serde_json::Value) -> serde_json::Value {
    let mut config = serde_json::json!({ "anchor_m": [0.0, -1.4], "rest_length_m": 0.7 });
    if let (Some(c), Some(e)) = (config.as_object_mut(), extra.as_object()) {
        c.extend(e.clone());
    }
    config
}

#[test]
fn a_straight_arm_held_level_feels_the_tension_times_its_lever_arm() {
    // At θ = 90° the hand is at H = (0.632, 0) from the shoulder and the anchor at A = (0, −1.4):
    //   L = √(0.632² + 1.4²) = √2.359424 = 1.5360417 m, stretch 0.8360417 m, T = 40 · 0.8360417 = 33.441667 N.
    // T pulls H along (A − H)/L; the shoulder's moment arm about it is |S × û| = 0.632 · 1.4 / L = 0.5760261 m:
    //   τ_S = 33.441667 · 0.5760261 = 19.263271 N·m. The elbow's, with E = (0.28, 0):
    //   0.352 · 1.4 / L = 0.3208246 m, τ_E = 10.728910 N·m.
    let out = band(floor(serde_json::json!({ "stiffness_n_per_m": 40.0 })))
        .torques(&raise(1.0), &straight_at(&[90.0]))
        .expect("torques");
    near(
        column(&out, col::SHOULDER_SPRING)[0],
        19.263271,
        1e-6,
        "τ_S spring",
    );
    near(
        column(&out, col::ELBOW_SPRING)[0],
        10.728910,
        1e-6,
        "τ_E spring",
    );
    // The arm's own weight, g (m_u ζ r_u + m_f (r_u + ξ r_f)) = 9.81 · 0.8890334 = 8.721418 N·m; held still,
    // nothing is inertial; the band is massless, so it adds no inertia.
    near(
        column(&out, col::SHOULDER_GRAVITY)[0],
        8.721418,
        1e-6,
        "τ_S gravity",
    );
    assert_eq!(column(&out, col::SHOULDER_INERTIAL)[0], 0.0);
    near(
        column(&out, col::SHOULDER)[0],
        19.263271 + 8.721418,
        1e-6,
        "τ_S",
    );
    assert_eq!(column(&out, col::INERTIA_DEVICE)[0], 0.0);
    assert_eq!(out.meta["formulation"], "corrected");
    assert_eq!(out.meta["band"]["stiffness_n_per_m"], 40.0);
    assert_eq!(
        out.meta["geometry"],
        "massless elastic band from the hand to an anchor 1.40 m straight below the shoulder, 0.70 m long at \
         rest, with a linear force-stretch law of 40.0 N/m"
    );
}

#[test]
fn the_arm_keeps_its_inertia_and_the_band_adds_none() {
    // At θ = 0 with θ̈ = 2 rad/s² the band (0.768 m, stretched 0.068 m) pulls straight down the arm, so it has
    // no moment. The bare arm about the shoulder: I_u + m_u (ζ r_u)² + I_f + m_f (r_u + ξ r_f)²
    //   = 0.0133092 + 0.0545902 + 0.0117981 + 0.2431065 = 0.3228041 kg·m², so τ_inertial = 0.6456082 N·m.
    let out = band(floor(serde_json::json!({ "stiffness_n_per_m": 40.0 })))
        .torques(&raise(1.0), &states(&[[0.0, 0.0, 2.0, 0.0, 0.0, 2.0]]))
        .expect("torques");
    near(
        column(&out, col::SHOULDER_INERTIAL)[0],
        0.6456082,
        1e-6,
        "inertial",
    );
    near(
        column(&out, col::INERTIA)[0],
        0.3228041,
        1e-6,
        "inertia_eff",
    );
    near(column(&out, col::SHOULDER_SPRING)[0], 0.0, 1e-12, "spring");
    assert_eq!(column(&out, col::INERTIA_DEVICE)[0], 0.0);
}

#[test]
fn in_a_curl_the_band_pulls_on_both_joints() {
    // θ_u = 0, θ_f = 90°: E = (0, −0.28), H = (0.352, −0.28), A = (0, −1.4), H − A = (0.352, 1.12),
    //   L = √(0.352² + 1.12²) = 1.1740119 m, T = 40 (L − 0.7) = 18.960477 N.
    //   τ_E = T · 0.352 · 1.12 / L = 6.3670379 N·m; τ_S = T (0.28 · 0.352 + 0.352 · 1.12) / L = 7.9587974 N·m.
    let out = band(floor(serde_json::json!({ "stiffness_n_per_m": 40.0 })))
        .torques(
            &request(1.0, "curl", "elbow", [0.0, 130.0]),
            &states(&[[0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0]]),
        )
        .expect("torques");
    near(column(&out, col::ELBOW_SPRING)[0], 6.3670379, 1e-6, "τ_E");
    near(
        column(&out, col::SHOULDER_SPRING)[0],
        7.9587974,
        1e-6,
        "τ_S",
    );
}

#[test]
fn below_its_rest_length_the_band_pulls_nothing() {
    // Anchored 1.0 m below the shoulder, a 0.7 m band spans 1.0 − 0.632 = 0.368 m at θ = 0 and
    // √(0.632² + 1) = 1.1829 m at 90°; it becomes taut where L² = 0.632² + 1 − 2 · 0.632 cos θ = 0.49,
    // cos θ = 0.909424 / 1.264 = 0.7194810, θ = 43.99°.
    let out = band(serde_json::json!({
        "anchor_m": [0.0, -1.0], "rest_length_m": 0.7, "stiffness_n_per_m": 40.0
    }))
    .torques(&raise(1.0), &straight_at(&[0.0, 20.0, 43.9, 44.1, 90.0]))
    .expect("torques");
    let spring = column(&out, col::SHOULDER_SPRING);
    assert_eq!(&spring[..3], &[0.0, 0.0, 0.0], "{spring:?}");
    assert!(spring[3] > 0.0 && spring[4] > spring[3], "{spring:?}");
    let shortest = out.meta["band"]["length_m"][0].as_f64().expect("length");
    near(shortest, 0.368, 1e-12, "shortest");
}

#[test]
fn matched_to_the_load_its_peak_equals_the_dumbbells() {
    // A 3 kg dumbbell over 0–90°: the largest static moment is at 90°, 3 · 9.81 · 0.632 = 18.59976 N·m.
    // The unit band's moment T ∂L/∂θ = (L − 0.7) · 0.632 · 1.4 sin θ / L grows over the whole range (both
    // factors do), so its peak is at 90° too: 0.8360417 · 0.8848 / 1.5360417 = 0.4815818 N·m per N/m.
    // Matched: k = 18.59976 / 0.4815818 = 38.62223 N/m.
    let mut plugin = band(floor(serde_json::json!({ "match_dumbbell_kg": "load" })));
    let sweep: Vec<f64> = (0..=90).map(f64::from).collect();
    let out = plugin
        .torques(&raise(3.0), &straight_at(&sweep))
        .expect("torques");
    let k = out.meta["band"]["stiffness_n_per_m"].as_f64().expect("k");
    near(k, 38.62223, 5e-5, "matched stiffness");
    let spring = column(&out, col::SHOULDER_SPRING);
    let peak = spring.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    near(peak, 18.59976, 1e-5, "band's peak");
    near(spring[90], 18.59976, 1e-5, "band at 90°");
    near(
        out.meta["band"]["dumbbell_peak_static_nm"]
            .as_f64()
            .expect("peak"),
        18.59976,
        1e-5,
        "dumbbell's peak",
    );
    assert_eq!(out.meta["band"]["peak_at_deg"], 90.0);
    assert_eq!(
        out.meta["geometry"],
        "massless elastic band from the hand to an anchor 1.40 m straight below the shoulder, 0.70 m long at \
         rest, with a linear force-stretch law, its stiffness scaled for each subject and load so that its peak \
         static shoulder torque over the lateral raise's 0–90° equals that of a dumbbell of the condition's load \
         at the hand"
    );
    // Same peak, other shape: at 30° the dumbbell needs 3 · 9.81 · 0.632 · 0.5 = 9.29988 N·m, the band
    // 38.62223 · (0.9087 − 0.7) · 0.8848 · 0.5 / 0.9087 = 3.93354 N·m (L² = 2.359424 − 1.7696 · 0.8660254).
    near(spring[30], 3.93354, 1e-4, "band at 30°");
    // A fixed mass instead of the condition's load gives the stiffness in proportion: 1 kg, a third.
    let out = band(floor(serde_json::json!({ "match_dumbbell_kg": 1.0 })))
        .torques(&raise(3.0), &straight_at(&[90.0]))
        .expect("torques");
    let k1 = out.meta["band"]["stiffness_n_per_m"].as_f64().expect("k");
    near(k1, 38.62223 / 3.0, 2e-5, "matched to 1 kg");
}

#[test]
fn in_a_curl_the_matched_peak_lies_past_90_degrees() {
    // The dumbbell's static elbow moment 3 · 9.81 · 0.352 sin θ peaks at 90°: 10.35936 N·m. The band's
    // (L − 0.7) · 0.352 · 1.12 sin θ / L, with L² = 0.352² + 1.12² − 2 · 0.352 · 1.12 cos θ, keeps growing past
    // 90° while L does: its peak is where its derivative vanishes, at 106.3°.
    let mut plugin = band(floor(serde_json::json!({ "match_dumbbell_kg": "load" })));
    let out = plugin
        .torques(
            &request(3.0, "curl", "elbow", [0.0, 130.0]),
            &states(&[[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]]),
        )
        .expect("torques");
    let meta = &out.meta["band"];
    near(
        meta["dumbbell_peak_static_nm"].as_f64().expect("peak"),
        10.35936,
        1e-5,
        "dumbbell",
    );
    near(
        meta["dumbbell_peak_at_deg"].as_f64().expect("at"),
        90.0,
        1e-9,
        "at",
    );
    near(
        meta["peak_at_deg"].as_f64().expect("at"),
        106.3,
        0.1,
        "band's peak at",
    );
    near(
        meta["peak_static_nm"].as_f64().expect("peak"),
        10.35936,
        1e-5,
        "band's peak",
    );
}

#[test]
fn a_table_is_read_piecewise_linearly_from_the_rest_length() {
    let law = ForceLaw::Table(vec![[0.1, 5.0], [0.3, 25.0], [0.5, 35.0]]);
    for (stretch, force) in [
        (-0.2, 0.0),
        (0.0, 0.0),
        // From [0, 0] to the first row: 50 N/m.
        (0.05, 2.5),
        (0.1, 5.0),
        // 5 + 100 · 0.1.
        (0.2, 15.0),
        // 25 + 50 · 0.1.
        (0.4, 30.0),
        // The last segment's 50 N/m, extended.
        (0.7, 45.0),
    ] {
        near(law.tension(stretch), force, 1e-12, &format!("{stretch} m"));
    }
    assert!(law.tension(f64::NAN).is_nan());
    // One row: a straight line from the rest length through it.
    near(
        ForceLaw::Table(vec![[0.2, 10.0]]).tension(0.5),
        25.0,
        1e-12,
        "one row",
    );
    // Through the plugin: at 90° a 1.3 m band is stretched 1.5360417 − 1.3 = 0.2360417 m, so
    // T = 5 + 100 · 0.1360417 = 18.604167 N, and τ_S = T · 0.5760261 = 10.716484 N·m.
    let out = band(serde_json::json!({
        "anchor_m": [0.0, -1.4],
        "rest_length_m": 1.3,
        "force_table": [
            { "stretch_m": 0.1, "force_n": 5.0 },
            { "stretch_m": 0.3, "force_n": 25.0 },
            { "stretch_m": 0.5, "force_n": 35.0 }
        ]
    }))
    .torques(&raise(1.0), &straight_at(&[90.0]))
    .expect("torques");
    near(
        column(&out, col::SHOULDER_SPRING)[0],
        10.716484,
        1e-6,
        "table band",
    );
    assert_eq!(out.meta["band"]["force_scale"], 1.0);
}

#[test]
fn a_matched_table_is_scaled_to_the_dumbbell() {
    // The same table band matched to 1 kg: its peak over 0–90° is at 90° (10.716484 N·m unscaled, the stretch
    // and its moment arm both growing), and 9.81 · 0.632 = 6.19992 N·m is wanted: scale 0.5785409.
    let out = band(serde_json::json!({
        "anchor_m": [0.0, -1.4],
        "rest_length_m": 1.3,
        "force_table": [{ "stretch_m": 0.1, "force_n": 5.0 }, { "stretch_m": 0.3, "force_n": 25.0 }],
        "match_dumbbell_kg": "load"
    }))
    .torques(&raise(1.0), &straight_at(&[90.0]))
    .expect("torques");
    near(
        out.meta["band"]["force_scale"].as_f64().expect("scale"),
        0.5785409,
        1e-6,
        "scale",
    );
    near(
        column(&out, col::SHOULDER_SPRING)[0],
        6.19992,
        1e-5,
        "matched",
    );
}

#[test]
fn a_band_that_stays_slack_cannot_be_matched() {
    // Anchored at the shoulder's height, 0.5 m out: L² = 0.632² + 0.5² − 2 · 0.5 · 0.632 sin θ, longest at
    // θ = 0, 0.806 m; a 2 m band never tightens.
    let err = band(serde_json::json!({
        "anchor_m": [0.5, 0.0], "rest_length_m": 2.0, "match_dumbbell_kg": "load"
    }))
    .torques(&raise(1.0), &straight_at(&[0.0]))
    .expect_err("slack");
    assert!(
        err.0.contains("slack over the whole range") && err.0.contains("its rest length 2 m"),
        "{}",
        err.0
    );
}

#[test]
fn matching_needs_a_movement_whose_posture_it_knows() {
    let mut req = raise(1.0);
    req.movement = "bent_arm_front_raise".into();
    let err = band(floor(serde_json::json!({ "match_dumbbell_kg": "load" })))
        .torques(&req, &straight_at(&[45.0]))
        .expect_err("unknown");
    assert!(
        err.0.contains("movement `bent_arm_front_raise`"),
        "{}",
        err.0
    );
    // With its stiffness given, any posture can be computed.
    let out = band(floor(serde_json::json!({ "stiffness_n_per_m": 40.0 })))
        .torques(&req, &straight_at(&[90.0]))
        .expect("given stiffness");
    near(
        column(&out, col::SHOULDER_SPRING)[0],
        19.263271,
        1e-6,
        "τ_S",
    );
    assert!(out.meta["band"]["peak_static_nm"].is_null());
}
