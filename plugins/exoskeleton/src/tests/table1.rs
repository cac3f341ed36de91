//! Table 1: the exoskeleton's mass moment of inertia about the driven joint, kg·mm² (erratum 11: not N·mm²).

use armbench_plugin_api::requests::torque_columns as col;
use serde_json::json;

use super::*;

fn check(subject: SubjectParams, config: Value, movement: &str, table1_kg_mm2: f64) {
    let req = request(subject, movement, 3.0);
    // A still posture, anywhere: with the arm straight or the upper arm still, the inertia does not vary with θ.
    for theta in [0.0, 0.7, 1.4] {
        let out = run(
            config.clone(),
            &req,
            &motion_rows(movement, &[[theta, 0.0, 0.0]]),
        );
        let device = column(&out, col::INERTIA_DEVICE)[0] * 1e6;
        let error = (device - table1_kg_mm2) / table1_kg_mm2;
        assert!(
            error.abs() < 0.005,
            "{} {movement}: {device:.0} kg·mm² vs Table 1's {table1_kg_mm2} ({:+.2} %)",
            req.subject.id,
            100.0 * error
        );
    }
}

#[test]
fn table_1_male() {
    // Link 4 spans the male forearm, 352 mm.
    check(male(), json!({}), "lateral_raise", 510_275.0);
    check(male(), json!({}), "front_raise", 208_047.0);
    check(male(), json!({}), "curl", 35_865.0);
}

#[test]
fn table_1_female_with_the_309_mm_forearm_link() {
    check(female(), female_link(), "lateral_raise", 476_861.0);
    check(female(), female_link(), "front_raise", 174_634.0);
    check(female(), female_link(), "curl", 27_651.0);
}

#[test]
fn table_1_female_is_missed_with_her_335_mm_forearm() {
    // Erratum 13: link 4 as long as the printed forearm gives m_4 l_4²/3 = 0.867 · 335² / 3 = 32,433 kg·mm² at the
    // elbow, 17 % above Table 1's 27,651.
    let out = run(
        json!({}),
        &request(female(), "curl", 3.0),
        &motion_rows("curl", &[[0.5, 0.0, 0.0]]),
    );
    let device = column(&out, col::INERTIA_DEVICE)[0] * 1e6;
    assert!((device - 32_433.0).abs() < 1.0, "{device}");
}
