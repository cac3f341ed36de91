//! `formulation: printed`: Eqs 8, 10 and 12 as printed, against a hand calculation and against the corrected model
//! where the errata of `docs/model.md` say they differ.

use armbench_plugin_api::requests::torque_columns as col;
use serde_json::json;

use super::*;

fn printed(mut config: Value) -> Value {
    config["formulation"] = json!("printed");
    config
}

fn table3_male() -> Value {
    json!({ "settings": [{ "subject": "male", "load_kg": 1, "l_CA1_mm": 5, "l_SA2_mm": 9, "l_SA3_mm": 15 }] })
}

#[test]
fn eq_12_at_a_hand_computed_state() {
    // Male, curl, Table 3's l_SA3 = 15 mm for 1 kg; θ_u = 0, θ_f = 60°, θ̇_f = 0.7 rad/s, θ̈_f = 2 rad/s².
    // I_f = 1.25 (0.276 · 0.352)² = 0.0117981, m_f ξ² r_f² = 1.25 (0.4574 · 0.352)² = 0.0324032,
    // I_G4 = 0.867 · 0.352² / 12 = 0.0089521, ¼ m_4 l_4² = 0.0268562 (kg·m²).
    // Bracket: I_f/E + I_G4/E + m_f ξ² r_f² + ¼ m_4 l_4²
    //   = (0.0117981 + 0.0324032) + (0.0089521 + 0.0268562) + 0.0324032 + 0.0268562 = 0.1392690 → 0.2785379 N·m.
    // Device terms: 0.0089521 + 2 · 0.0268562 = 0.0626645 kg·m².
    // Gravity: (1.25 · 0.4574 · 0.352 + ½ · 0.867 · 0.352) · 9.81 · sin 60° = 0.353848 · 8.4957092 = 3.006190 N·m.
    // Springs, K2 at its zero position (l_SA2 = 0), l_EB2 = l_4 = 0.352 m:
    //   −(490 · 0.352 − 690 · 0.150) · 0.280 · sin 60° + (0 + 690 · 0.150 · 0.015) · sin 60°
    //   = (−19.3144 + 1.5525) · 0.8660254 = −15.382257 N·m.
    let th = 60f64.to_radians();
    let out = run(
        printed(table3_male()),
        &request(male(), "curl", 1.0),
        &kinematics(&[[0.0, 0.0, 0.0, th, 0.7, 2.0]]),
    );
    let near = |name: &str, expected: f64| {
        let v = column(&out, name)[0];
        assert!((v - expected).abs() < 5e-6, "{name}: {v} vs {expected}");
    };
    near(col::ELBOW_INERTIAL, 0.2785379);
    near(col::ELBOW_GRAVITY, 3.006190);
    near(col::ELBOW_SPRING, -15.382257);
    near(col::ELBOW, 0.2785379 + 3.006190 - 15.382257);
    near(col::INERTIA, 0.1392690);
    near(col::INERTIA_DEVICE, 0.0626645);
    assert_eq!(out.meta["formulation"], "printed");
    let geometry = out.meta["geometry"].as_str().expect("geometry");
    assert!(
        geometry.starts_with(
            "elbow torque from Eq 12 as printed; the shoulder columns from the corrected model"
        ),
        "{geometry}"
    );
    let note = out.meta["settings"][0]["note"].as_str().expect("note");
    assert!(note.contains("use the corrected model"), "{note}");
}

/// The printed and the corrected run of one request at the same states.
fn both(config: Value, movement: &str) -> (Table, Table, Vec<[f64; 3]>) {
    let req = request(male(), movement, 1.0);
    let kin = motion_rows(movement, &states());
    (
        run(printed(config.clone()), &req, &kin),
        run(config, &req, &kin),
        states(),
    )
}

#[test]
fn printed_differs_from_corrected_where_the_errata_say() {
    let (ru, l4) = (0.280, 0.352);
    let (k1, k2, k3, l_pb1, l_eb3) = (1421.0, 490.0, 690.0, 0.155, 0.150);
    let (m2, lg2, ig2, m3, m4) = (3.470, 0.2556, 0.075557, 0.716, 0.867);

    // Eq 8.
    let (p, c, st) = both(table3_male(), "lateral_raise");
    for (i, [th, _, _]) in st.iter().enumerate() {
        let pg = column(&p, col::SHOULDER_GRAVITY)[i];
        let cg = column(&c, col::SHOULDER_GRAVITY)[i];
        // Erratum 5: m_2 l_G2² where m_2 l_G2 belongs; everything else in the lever agrees.
        let expected = m2 * (lg2 * lg2 - lg2) * G * th.sin();
        assert!(close(pg - cg, expected, 1e-12), "{pg} − {cg} vs {expected}");
        // Erratum 8: the potential −K1 l_PB1 l_CA1 cos θ where the torque K1 l_PB1 l_CA1 sin θ belongs (l_CP = 0).
        let ps = column(&p, col::SHOULDER_SPRING)[i];
        let cs = column(&c, col::SHOULDER_SPRING)[i];
        assert!(close(ps, -k1 * l_pb1 * 0.005 * th.cos(), 1e-12), "{ps}");
        assert!(close(cs, k1 * l_pb1 * 0.005 * th.sin(), 1e-12), "{cs}");
    }
    // Erratum 3: Sec. 3's inequality counts the links' parallel-axis parts twice.
    let twice = ig2
        + 2.0 * m2 * lg2 * lg2
        + m3 * ru * ru / 12.0
        + 2.0 * 0.25 * m3 * ru * ru
        + m4 * l4 * l4 / 12.0
        + 2.0 * m4 * (ru + 0.5 * l4).powi(2);
    let device = column(&p, col::INERTIA_DEVICE)[0];
    assert!(close(device, twice, 1e-12), "{device} vs {twice}");
    let ratio = device / column(&c, col::INERTIA_DEVICE)[0];
    assert!((1.8..2.0).contains(&ratio), "{ratio}");
    // The elbow is not Eq 8's joint: it keeps the corrected columns.
    for name in [
        col::ELBOW,
        col::ELBOW_INERTIAL,
        col::ELBOW_GRAVITY,
        col::ELBOW_SPRING,
    ] {
        assert_eq!(column(&p, name), column(&c, name), "{name}");
    }

    // Eq 10, erratum 7: printed (K2 l_SA2 − K3 l_SA3) r_u sin θ − (K2 l_EB2 − K3 l_EB3) r_u sin θ
    // + 2 (K2 l_EB2 l_SA2 + K3 l_EB3 l_SA3) sin 2θ with l_SA3 = 0; corrected K2 l_SA2 (r_u + l_EB2) sin θ.
    let (p, c, st) = both(table3_male(), "front_raise");
    for (i, [th, _, _]) in st.iter().enumerate() {
        let sa2 = 0.009;
        let printed = (k2 * sa2 * ru - (k2 * l4 - k3 * l_eb3) * ru) * th.sin()
            + 2.0 * k2 * l4 * sa2 * (2.0 * th).sin();
        let ps = column(&p, col::SHOULDER_SPRING)[i];
        let cs = column(&c, col::SHOULDER_SPRING)[i];
        assert!(close(ps, printed, 1e-12), "{ps} vs {printed}");
        assert!(close(cs, k2 * sa2 * (ru + l4) * th.sin(), 1e-12), "{cs}");
        // The lever of Eq 10 is the corrected one (no link 2, no squared length).
        let (pg, cg) = (
            column(&p, col::SHOULDER_GRAVITY)[i],
            column(&c, col::SHOULDER_GRAVITY)[i],
        );
        assert!(close(pg, cg, 1e-12), "{pg} vs {cg}");
    }

    // Eq 12, erratum 9: at l_SA3's zero position the printed K3 term still resists, K3 l_EB3 r_u sin θ, less the
    // K2 term; the corrected K3 gives nothing.
    let zero = json!({ "settings": [{ "subject": "male", "load_kg": 1, "l_SA3_mm": 1 }] });
    let (p, c, st) = both(zero, "curl");
    for (i, [th, _, _]) in st.iter().enumerate() {
        let printed = (-(k2 * l4 - k3 * l_eb3) * ru + k3 * l_eb3 * 0.001) * th.sin();
        let ps = column(&p, col::ELBOW_SPRING)[i];
        assert!(close(ps, printed, 1e-12), "{ps} vs {printed}");
        let cs = column(&c, col::ELBOW_SPRING)[i];
        assert!(close(cs, k3 * l_eb3 * 0.001 * th.sin(), 1e-12), "{cs}");
        for name in [col::SHOULDER, col::SHOULDER_SPRING] {
            assert_eq!(column(&p, name)[i], column(&c, name)[i], "{name}");
        }
    }
}

#[test]
fn printed_has_no_equation_for_an_unknown_movement() {
    let err = try_run(
        printed(json!({})),
        &request(male(), "shrug", 1.0),
        &kinematics(&[[0.3, 0.0, 0.0, 0.3, 0.0, 0.0]]),
    )
    .expect_err("an error");
    assert!(err.0.contains("found movement `shrug`"), "{}", err.0);
}
